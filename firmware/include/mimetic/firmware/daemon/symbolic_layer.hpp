#pragma once
// The symbolic layer of mimetic communication on its own non-real-time thread (secs. 4.5-4.6):
// the partner's live markers (from the loop, rt::SpscRing) become the 67-D feature frame by
// frame (mocap::OnlineFeatureExtractor), the motion primitives recognize the partner's motion
// (OnlineMotionRecognizer, with the rest detector for Home Positioning), the label stream at the
// symbolic rate is recognized as an interaction (InteractionTracker), and each new decision goes
// to the loop (rt::LatestValue<Decision>). When the partner rests, the feature's base motion is
// re-anchored, as every training performance starts from its own rest pose.

#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

#include "mimetic/firmware/daemon/firmware_loop.hpp"
#include "mimetic/learning/interaction/interaction_primitives.hpp"
#include "mimetic/learning/interaction/interaction_tracker.hpp"
#include "mimetic/learning/interaction/motion_layer.hpp"
#include "mimetic/learning/interaction/paper_interactions.hpp"
#include "mimetic/learning/interaction/rest_detector.hpp"
#include "mimetic/learning/interaction/return_detector.hpp"
#include "mimetic/learning/mocap/features.hpp"

namespace mimetic::firmware::daemon {

/// One recognized segment or decision, for the session summary.
struct SymbolicEvent {
  std::int64_t captureNs = 0;
  Decision::Kind kind = Decision::Kind::Rest;
  int partnerLabel = -1;
  int robotLabel = -1;
  int interaction = -1;
};

struct SymbolicStats {
  std::uint64_t frames = 0;           ///< mocap frames processed
  std::uint64_t symbolicFrames = 0;   ///< frames given to the interaction tracker
  double cpuSeconds = 0.0;            ///< thread CPU time spent on them
  std::vector<SymbolicEvent> events;  ///< every change of decision
};

class SymbolicLayer {
 public:
  /// Mocap frames at the start taken as rest (0.5 s at 100 Hz: the windows fill).
  static constexpr std::uint64_t kWarmUpFrames = 50;

  /// Keeps references (all must outlive it). `symbolEvery`: mocap frames per symbolic frame (10
  /// at 100 Hz gives the 10 Hz of the interaction layer). Not real-time code.
  SymbolicLayer(const mocap::MarkerSet& set, const interaction::MotionPrimitiveLibrary& motions,
                const interaction::InteractionLibrary& interactions, MocapRing& frames,
                rt::LatestValue<Decision>& decisions, int symbolEvery = 10);
  ~SymbolicLayer();
  SymbolicLayer(const SymbolicLayer&) = delete;
  SymbolicLayer& operator=(const SymbolicLayer&) = delete;

  void start();
  void stop();
  /// Processes every frame waiting in the ring (the thread's body; also for tests).
  void drain();
  /// Read after stop().
  const SymbolicStats& stats() const noexcept { return stats_; }

 private:
  void process(const hal::MocapFrame& frame);

  const mocap::MarkerSet& set_;
  const interaction::MotionPrimitiveLibrary& motions_;
  MocapRing& frames_;
  rt::LatestValue<Decision>& decisions_;
  int symbolEvery_;
  mocap::OnlineFeatureExtractor features_;
  interaction::OnlineMotionRecognizer recognizer_;
  interaction::RestDetector rest_;
  interaction::ReturnDetector return_;  // a hand drawn back between chained interactions
  interaction::InteractionTracker tracker_;
  std::vector<Eigen::Vector3d> positions_;
  std::vector<std::uint8_t> visible_;
  std::vector<double> values_;
  std::vector<std::uint8_t> mask_;
  int label_ = -1, lastLabel_ = 0;
  std::uint64_t decisionId_ = 0;
  Decision decision_;
  SymbolicStats stats_;
  std::atomic<bool> running_{false};
  std::thread thread_;
};

}  // namespace mimetic::firmware::daemon
