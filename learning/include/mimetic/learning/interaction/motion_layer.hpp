#pragma once
// The motion-primitive layer of mimetic communication (sec. 4.1, 4.3, 4.5, 6.4): the twelve
// motion primitives of the interaction experiment as periodic continuous HMMs, trained from
// synthetic people, and the online recognition of the partner's behaviour from live markers
// (partial observations allowed), with an UNKNOWN verdict for a motion outside the library and
// a hysteresis so the label stream the interaction layer receives does not flicker.
//
// Labels are motion-primitive indices in mocap::interactionMotions() (paper_interactions.hpp,
// motionLabel()): 0 Home Positioning, 1 High Ten, 2 Right Hand High Five, ...
//
// Score. The recognizer keeps hmm::OnlineRecognizer's window score of every model, the
// predictive log-likelihood of the last W frames, and divides it by the number of feature
// elements observed in those frames: the mean log-likelihood per observed element [nats]. A
// plain per-frame mean would fall with every hidden marker (each observed element adds a
// positive log-density of about +3 nats, sec. 6.2's "densities exceed 1"), so 20 % of the
// markers missing would read as an unknown motion; per observed element it does not.
//
// Unknown. Each model has a threshold on that score, calibrated at training time on held-out
// performances of its own motion (people not used for its training): a low quantile of the
// score the model gives its own motion, frame by frame, minus a margin. A frame whose best
// score is below the best model's threshold is unknown.
//
// Training and file I/O are not real-time code (they allocate, synthesize and train).
// OnlineMotionRecognizer::update and reset are real-time safe: noexcept, no allocation, no
// locks (they run hmm::OnlineRecognizer, which is, and fixed-size rings sized at construction).

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "mimetic/learning/hmm/gaussian_hmm.hpp"
#include "mimetic/learning/hmm/model_file.hpp"
#include "mimetic/learning/hmm/online_recognizer.hpp"
#include "mimetic/learning/mocap/features.hpp"
#include "mimetic/learning/mocap/synthetic_human.hpp"

namespace mimetic::interaction {

/// How the library is trained from synthetic people and calibrated. Defaults are the measured
/// settings of tests/learning/test_motion_layer.cpp (the reasons are in the .cpp constants).
struct MotionLibraryOptions {
  /// The primitives, each a motion of mocap::interactionMotions() at most once; the model index
  /// order is this order, the label of each is motionLabel(). Default: all twelve.
  std::vector<mocap::Motion> motions = mocap::interactionMotions();
  int exemplars = 5;  ///< training people per motion (the paper: 5), seeds firstSeed + 0..4
  /// Held-out people per motion for the unknown threshold, seeds after the training ones.
  int calibrationExemplars = 3;
  unsigned firstSeed = 1;   ///< mocap::randomSubject seed of the first training person
  int states = 20;          ///< per HMM (the paper: 20; "15-20 states work well")
  int decimation = 1;       ///< keep every decimation-th 100 Hz feature frame (1 = all)
  int maxIterations = 30;   ///< Baum-Welch M-steps at most (test_hmm_synthetic.cpp)
  double tolerance = 1e-4;  ///< relative log-likelihood gain that stops Baum-Welch
  /// The online filters: window W [frames at the library's rate] and restart probability.
  hmm::OnlineOptions online{kDefaultWindow, 0.98, kDefaultRestart};
  /// The threshold of a model: this quantile of its own held-out per-element scores ...
  double thresholdQuantile = kDefaultQuantile;
  /// ... minus this margin [nats per observed element].
  double thresholdMargin = kDefaultMargin;

  // Measured on 120 fresh clips (tests/learning/test_motion_layer.cpp, switch margin 0.6):
  // every primitive starts and ends at the home pose, so the window must reach back over the
  // return phase to keep the label at the clip's end. W = 50 (0.5 s): 84 % of clips right at
  // the end, chained switch 58 frames; W = 100: 86 %, 84 frames; W = 150: 89 %, 128 frames.
  // 100 keeps the switch under a second.
  static constexpr int kDefaultWindow = 100;
  /// hmm::OnlineOptions' default; lets a filter pick up a motion chained without a pause.
  static constexpr double kDefaultRestart = 1e-3;
  // Own-motion scores: medians 2.5-3.0 nats/element, 2 % quantiles 1.7-2.7 (Home Positioning
  // -0.3: its first frames start away from home); unknown motions' best score is below those
  // by 1-200 nats/element except Up&Down and conducting. Quantile 0.02 minus 1.0 gives 0.0 %
  // unknown frames on the 120 known clips (0.0 % with 20 % of the markers hidden).
  // The margin is 2.0: in a short-cut the window still holds the last interaction's return,
  // and a left high five straight after a right one scored -1.05 against its threshold of
  // -0.53 through its whole hold, unknown and unanswered. Short-cut experiments (seeds 1-3,
  // 17 minutes): 665 of 725 cooperative at 1.0, 671 of 726 at 1.5, 674 of 725 at 2.0; the
  // sec. 6.2 motions outside the library were unknown in 54.1 % of frames (a majority in 72
  // of 110 clips) at 1.0 and 51.5 % (70 of 110) at 2.0; known clips stay at 0.0 %.
  static constexpr double kDefaultQuantile = 0.02;
  static constexpr double kDefaultMargin = 2.0;
};

/// Per model, what calibration measured on its held-out performances [nats per element].
struct ThresholdCalibration {
  double quantile = 0.0;   ///< the options' quantile of the own-motion scores
  double median = 0.0;     ///< their median
  double threshold = 0.0;  ///< quantile - margin: below it, the model does not explain a frame
  int frames = 0;          ///< frames the distribution was taken over
};

/// The trained motion primitives: immutable after train() or load() (pass by const reference).
class MotionPrimitiveLibrary {
 public:
  /// Synthesizes options.exemplars people per motion (mocap::randomSubject, seeded), extracts
  /// the 67-D features (marker set config/markers/upper_body_20.yaml), decimates, trains one
  /// periodic diagonal-covariance HMM per motion (hmm::train), then calibrates the unknown
  /// thresholds on options.calibrationExemplars further people per motion. Deterministic.
  /// Takes about 1 s for the twelve at the defaults (RelWithDebInfo, one core).
  /// Throws std::invalid_argument on no motions, a motion not in interactionMotions() or
  /// repeated, exemplars < 1, calibrationExemplars < 1, states < 1, decimation < 1, a quantile
  /// outside [0, 1], a negative or non-finite margin, or bad online options;
  /// std::runtime_error naming the motion if training fails.
  static MotionPrimitiveLibrary train(const MotionLibraryOptions& options = {});

  /// Writes `dir`/motion_library.yaml (schema "mimetic-motion-library/1": labels, thresholds,
  /// decimation, online options, checksum) and each primitive as `dir`/primitives/NAME.yaml
  /// (hmm/model_file.hpp, NAME = mocap::motionName). Creates the folders; each file is written
  /// atomically. Throws std::runtime_error (I/O) or std::invalid_argument (a model the file
  /// format refuses), naming the path.
  void save(const std::string& dir) const;

  /// Reads what save() wrote. Throws ConfigError naming the file, key and problem: a missing
  /// or malformed file, wrong schema, an unknown motion name, a label that is not the motion's,
  /// a checksum mismatch, primitives of different dimensions or rates, or bad online options.
  static MotionPrimitiveLibrary load(const std::string& dir);

  int size() const noexcept { return static_cast<int>(motions_.size()); }
  /// Model m's motion, label (index in interactionMotions()) and primitive.
  const std::vector<mocap::Motion>& motions() const noexcept { return motions_; }
  const std::vector<int>& labels() const noexcept { return labels_; }
  const std::vector<hmm::MotionPrimitive>& primitives() const noexcept { return primitives_; }
  /// The HMMs alone, in model order (what hmm::OnlineRecognizer and hmm::recognize take).
  const std::vector<hmm::GaussianHmm>& models() const noexcept { return models_; }
  /// Model index of a label, -1 when the library has no such primitive.
  int modelOfLabel(int label) const noexcept;
  const std::vector<ThresholdCalibration>& calibration() const noexcept { return calibration_; }
  int decimation() const noexcept { return decimation_; }
  /// Frame rate the recognizer must be fed at: feature rate / decimation [Hz].
  double frameRate() const noexcept;
  const hmm::OnlineOptions& onlineOptions() const noexcept { return online_; }
  int dims() const noexcept { return models_.empty() ? 0 : models_.front().dims(); }

  /// Every decimation()-th frame of `features` as an observation sequence (what training used
  /// and what the recognizer is fed). Throws std::invalid_argument if the dims differ.
  hmm::Sequence observations(const mocap::FeatureSequence& features) const;

 private:
  std::vector<mocap::Motion> motions_;
  std::vector<int> labels_;
  std::vector<hmm::MotionPrimitive> primitives_;
  std::vector<hmm::GaussianHmm> models_;
  std::vector<ThresholdCalibration> calibration_;
  int decimation_ = 1;
  hmm::OnlineOptions online_;
};

/// The recognizer's verdict on the current frame.
enum class MotionVerdict : std::uint8_t {
  Pending,  ///< nothing has held for hysteresisFrames yet (after construction or reset)
  Known,    ///< `label` is the partner's motion primitive
  Unknown,  ///< the partner does a motion the library does not hold
};
const char* toString(MotionVerdict v) noexcept;

struct OnlineMotionOptions {
  /// A verdict (a label, or Unknown) must be the frame's raw verdict for this many consecutive
  /// frames before it is reported [frames at the library's rate].
  int hysteresisFrames = kDefaultHysteresis;
  /// A reported primitive is replaced by another only while the other's score exceeds its own
  /// by this much [nats per observed element] (a margin hysteresis on top of the frame count).
  double switchMargin = kDefaultSwitchMargin;
  // 8 frames (80 ms at 100 Hz) was not swept: it removes single-frame flicker at little
  // latency. The switch margin was: 0 -> 93 / 120 clips right at the end, 1.51 label changes
  // per clip (W = 50); 0.3 -> 101; 0.6 -> 103, 0.65 changes per clip; 1.0 -> 98 (a wrong early
  // label then sticks). Chained switch latency 43 -> 84 frames from 0 to 0.6 at W = 100.
  static constexpr int kDefaultHysteresis = 8;
  static constexpr double kDefaultSwitchMargin = 0.6;
};

/// What the recognizer reports after a frame.
struct MotionEstimate {
  MotionVerdict verdict = MotionVerdict::Pending;  ///< stabilized (hysteresis)
  int label = -1;                                  ///< stabilized label when Known, else -1
  /// Score of the reported label's model this frame [nats per observed element]; NaN unless
  /// Known.
  double score = 0.0;
  /// This frame's raw verdict, before the hysteresis.
  MotionVerdict rawVerdict = MotionVerdict::Pending;
  int rawLabel = -1;         ///< argmax label this frame (also when the raw verdict is Unknown)
  double rawScore = 0.0;     ///< its score [nats per observed element]
  double threshold = 0.0;    ///< its model's unknown threshold [nats per observed element]
  long framesInVerdict = 0;  ///< frames since the reported verdict/label last changed
};

/// Online recognition of the partner's motion primitive, one feature frame at a time.
class OnlineMotionRecognizer {
 public:
  /// Copies what it needs from `library` (it may be destroyed afterwards) and allocates every
  /// buffer. Throws std::invalid_argument on an empty library, hysteresisFrames < 1 or a negative
  /// or non-finite switchMargin.
  explicit OnlineMotionRecognizer(const MotionPrimitiveLibrary& library,
                                  const OnlineMotionOptions& options = {});

  /// Forgets everything (the next frame starts a new stream). Real-time safe.
  void reset() noexcept;

  /// Advances by one feature frame at library.frameRate(): `values` has dims() elements (the
  /// 67-D feature), `mask` dims() bytes, non-zero = observed, or null for all observed; a
  /// missing value is never read. A frame with a non-finite observed value is ignored (the
  /// estimate stays); a frame with nothing observed only advances the filters and keeps the
  /// verdict. Real-time safe: noexcept, no allocation.
  const MotionEstimate& update(const double* values, const std::uint8_t* mask) noexcept;
  /// Frame `frame` of a sequence (convenience for tests and offline runs). Real-time safe.
  const MotionEstimate& update(const hmm::Sequence& seq, int frame) noexcept;

  const MotionEstimate& estimate() const noexcept { return estimate_; }
  /// Per model, the window log-likelihood per observed element [nats], after the first frame.
  const Eigen::VectorXd& scores() const noexcept { return perElement_; }
  const hmm::OnlineRecognizer& filters() const noexcept { return filters_; }
  int dims() const noexcept { return filters_.dims(); }
  /// Frames that advanced the filters since reset.
  long frames() const noexcept { return filters_.frames(); }

 private:
  hmm::OnlineRecognizer filters_;
  OnlineMotionOptions options_;
  std::vector<int> labels_;
  Eigen::VectorXd thresholds_;
  Eigen::VectorXd perElement_;
  std::vector<int> observedRing_;  // observed elements of the last W frames
  long observedInWindow_ = 0;
  int window_ = 1;
  MotionEstimate estimate_;
  MotionVerdict candidate_ = MotionVerdict::Pending;
  int candidateLabel_ = -1;
  int candidateRun_ = 0;
  int reportedModel_ = -1;  // model index of the reported label, -1 unless Known
};

}  // namespace mimetic::interaction
