#include "mimetic/firmware/daemon/symbolic_layer.hpp"

#include <chrono>
#include <ctime>

namespace mimetic::firmware::daemon {

namespace {

// A return holds Home for as long as the recognizer's window reaches back (ReturnOptions::
// minFrames, both at 100 Hz): the next motion's onset is judged on a window the last
// interaction's hold has left.
static_assert(interaction::ReturnOptions{}.minFrames ==
                  interaction::MotionLibraryOptions::kDefaultWindow,
              "ReturnOptions::minFrames is the motion recognizer's window");

double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

Decision::Kind kindOf(interaction::StrategyDecision::Kind k) {
  switch (k) {
    case interaction::StrategyDecision::Kind::Rest:
      return Decision::Kind::Rest;
    case interaction::StrategyDecision::Kind::Pending:
      return Decision::Kind::Pending;
    case interaction::StrategyDecision::Kind::Act:
      return Decision::Kind::Act;
    case interaction::StrategyDecision::Kind::Unknown:
      return Decision::Kind::Unknown;
  }
  return Decision::Kind::Rest;
}

// The partner starts every interaction while the robot stands at home: the robot answers and
// never requests (TrackerOptions::excludedRobotActions).
interaction::TrackerOptions answeringRobot() {
  interaction::TrackerOptions o;
  o.excludedRobotActions = interaction::requestLabelMask();
  return o;
}

}  // namespace

SymbolicLayer::SymbolicLayer(const mocap::MarkerSet& set,
                             const interaction::MotionPrimitiveLibrary& motions,
                             const interaction::InteractionLibrary& interactions, MocapRing& frames,
                             rt::LatestValue<Decision>& decisions, int symbolEvery)
    : set_(set),
      motions_(motions),
      frames_(frames),
      decisions_(decisions),
      symbolEvery_(symbolEvery),
      features_(set),
      recognizer_(motions),
      rest_(set),
      return_(set),
      tracker_(interactions, answeringRobot()),
      positions_(set.markers.size(), Eigen::Vector3d::Zero()),
      visible_(set.markers.size(), 0),
      values_(static_cast<std::size_t>(features_.dims()), 0.0),
      mask_(static_cast<std::size_t>(features_.dims()), 0) {
  stats_.events.reserve(100000);
}

SymbolicLayer::~SymbolicLayer() {
  stop();
}

void SymbolicLayer::start() {
  running_ = true;
  thread_ = std::thread([this] {
    while (running_.load(std::memory_order_relaxed)) {
      drain();
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    drain();
  });
}

void SymbolicLayer::stop() {
  running_ = false;
  if (thread_.joinable()) thread_.join();
}

void SymbolicLayer::drain() {
  const double cpu0 = threadCpuSeconds();
  hal::MocapFrame f;
  while (frames_.tryPop(f)) process(f);
  stats_.cpuSeconds += threadCpuSeconds() - cpu0;  // the layer's own work, on whichever thread
}

void SymbolicLayer::process(const hal::MocapFrame& frame) {
  std::fill(visible_.begin(), visible_.end(), std::uint8_t{0});
  for (std::uint16_t i = 0; i < frame.count; ++i) {
    const hal::StreamMarker& m = frame.markers[i];
    if (m.id >= visible_.size()) continue;
    visible_[m.id] = m.visible ? 1 : 0;
    positions_[m.id] = Eigen::Vector3d(m.x, m.y, m.z);
  }
  ++stats_.frames;
  if (!features_.update(positions_.data(), visible_.data(), values_.data(), mask_.data())) return;
  const interaction::MotionEstimate& e = recognizer_.update(values_.data(), mask_.data());
  const bool resting = rest_.update(values_.data(), mask_.data());
  // A hand drawn back after an interaction, home or not: the end of that interaction's segment
  // (a short-cut into the next, or a repeat of the same, starts a new one).
  const bool returning = return_.update(values_.data(), mask_.data());
  if (resting) {
    features_.reanchor();  // the next action is measured from this rest pose
    return_.reset();
  }
  const int home = interaction::motionLabel(mocap::Motion::HomePositioning);
  // Until the rest detector's and the recognizer's windows have filled, a label is a guess from
  // a few frames: the partner counts as at rest (they start the session standing still).
  const bool warmingUp = stats_.frames < kWarmUpFrames;
  label_ = resting || returning || warmingUp                  ? home
           : e.verdict == interaction::MotionVerdict::Known   ? e.label
           : e.verdict == interaction::MotionVerdict::Unknown ? interaction::kUnknownLabel
                                                              : -1;
  if (stats_.frames % static_cast<std::uint64_t>(symbolEvery_) != 0) return;
  const int l = label_ == -1 ? lastLabel_ : label_;  // Pending: as before
  lastLabel_ = l;
  ++stats_.symbolicFrames;
  const interaction::StrategyDecision& s = tracker_.update(l);
  if (!s.changed) return;
  decision_.kind = kindOf(s.kind);
  decision_.interaction = s.interaction;
  decision_.robotLabel = s.robotLabel;
  decision_.partnerLabel = l;
  decision_.correspondence = static_cast<std::uint8_t>(s.correspondence);
  decision_.margin = s.margin;
  decision_.decidedAtNs = static_cast<std::int64_t>(frame.captureTimeNs);
  // The tracker counts symbolic frames; the segment's start in capture time from the rate.
  const double framesAgo = static_cast<double>(tracker_.frames() - 1 - s.segmentStart);
  decision_.partnerStartNs =
      decision_.decidedAtNs - static_cast<std::int64_t>(framesAgo * symbolEvery_ * 1e7);
  if (s.kind == interaction::StrategyDecision::Kind::Act) decision_.decisionId = ++decisionId_;
  decisions_.publish(decision_);
  if (stats_.events.size() < stats_.events.capacity()) {
    stats_.events.push_back(
        {decision_.decidedAtNs, decision_.kind, l, s.robotLabel, s.interaction});
  }
}

}  // namespace mimetic::firmware::daemon
