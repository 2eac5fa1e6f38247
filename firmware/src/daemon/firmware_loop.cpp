#include "mimetic/firmware/daemon/firmware_loop.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "loop_time.hpp"
#include "mimetic/control/balancer.hpp"
#include "mimetic/firmware/rt/tick_clock.hpp"

namespace mimetic::firmware::daemon {

namespace {

using supervisor::Controller;
using supervisor::Event;
using supervisor::EventType;
using supervisor::State;

constexpr double kTargetMarginRad = 0.01;

// The rigid bodies of the human marker set for the safety layer: the head, the pelvis and the
// upper trunk each keep their markers' distances; arms and hands are checked for jumps only.
std::uint8_t bodyOf(const std::string& id) {
  if (id.rfind("head_", 0) == 0) return 0;
  if (id.rfind("pelvis_", 0) == 0) return 1;
  if (id == "chest" || id == "back") return 2;
  return supervisor::kNoBody;
}

}  // namespace

const char* toString(TickPhase phase) noexcept {
  switch (phase) {
    case TickPhase::kInputs:
      return "inputs";
    case TickPhase::kSupervision:
      return "supervision";
    case TickPhase::kControl:
      return "control";
    case TickPhase::kSend:
      return "send";
    case TickPhase::kPublish:
      return "publish";
  }
  return "?";
}

FirmwareLoop::FirmwareLoop(const LoopParts& parts, const LoopOptions& options)
    : parts_(parts), options_(options), contact_(parts.robot, options.contact), kin_(parts.robot) {
  const RobotModel& robot = parts.robot;
  const hal::bus::CanConfig& can = parts.io.config();
  for (const hal::bus::DriveSpec& d : can.drives) {
    const int c = robot.coordinateIndex(d.joint);
    if (c < 0) {
      throw std::invalid_argument("drive '" + d.joint + "' (bus " + d.bus +
                                  ") is not a joint of robot '" + robot.name + "'");
    }
    driveCoordinate_.push_back(c);
  }
  if (driveCoordinate_.size() > static_cast<std::size_t>(kMaxDrivesTelemetry)) {
    throw std::invalid_argument("mimeticd supports up to " + std::to_string(kMaxDrivesTelemetry) +
                                " drives, the CAN config has " +
                                std::to_string(driveCoordinate_.size()));
  }
  for (std::size_t s = 0; s < can.sensors.size(); ++s) {
    sensorOfSide_[can.sensors[s].wrist == "left" ? 1 : 0] = static_cast<int>(s);
  }
  qHome_ = robot.homePosture();
  qMeasured_ = qHome_;
  qTarget_ = qHome_;
  driveTargets_.assign(driveCoordinate_.size(), 0.0);
  base0_ = standingBasePose(robot, qHome_);
  standing_ = std::make_unique<StandingBase>(robot, qHome_);

  const int nm = static_cast<int>(robot.markers.size());
  targets_.setZero(3, nm);
  startMarkers_.setZero(3, nm);
  holdMarkers_.setZero(3, nm);
  holdVisible_.assign(static_cast<std::size_t>(nm), 1);
  warmTargets_.setZero(3, nm);
  warmVisible_.assign(static_cast<std::size_t>(nm), 1);
  warmQ_ = qHome_;
  visible_.assign(static_cast<std::size_t>(nm), 0);
  const char* hands[6] = {"r_wrist_a", "r_wrist_b", "r_hand", "l_wrist_a", "l_wrist_b", "l_hand"};
  for (int i = 0; i < 6; ++i) {
    handMarkers_[static_cast<std::size_t>(i)] = parts.markers.index(hands[i]);
    if (handMarkers_[static_cast<std::size_t>(i)] < 0) {
      throw std::invalid_argument(std::string("marker set '") + parts.markers.name + "' has no '" +
                                  hands[i] + "' marker (the partner's hands)");
    }
  }
  supervisor::MarkerPlausibilityConfig pc;
  pc.markerCount = std::min<std::size_t>(parts.markers.markers.size(), supervisor::kMaxMarkers);
  for (std::size_t i = 0; i < pc.markerCount; ++i) pc.body[i] = bodyOf(parts.markers.markers[i].id);
  pc.learnFrames = 50;
  plausibility_ = std::make_unique<supervisor::MarkerPlausibility>(pc);
  performed_.reserve(4096);
  velocityLimits_.resize(robot.nq());
  for (int j = 0; j < robot.nq(); ++j) {
    velocityLimits_[j] = robot.coordinates[static_cast<std::size_t>(j)].velocity;
  }
  homing_.plan(qHome_, qHome_, velocityLimits_, options.homing);
  damping_ = contact_.markerController().damping();
  bool legs = true;
  for (const Leg& leg : robot.legs) legs = legs && leg.coordinates.size() == 6 && leg.soleLink >= 0;
  if (legs) {
    balancer_ = std::make_unique<Balancer>(robot, BalancerParams{});
    // One update now, at configure time: Eigen's matrix products initialise their cache sizes
    // (function-local statics, a lock) on first use, which must not happen in a tick.
    qBalanced_ = qHome_;
    balancer_->reset(qBalanced_, base0_);
    balanceRequest_.baseOrientation = base0_.R;
    balanceRequest_.baseHeight = base0_.p.z();
    balancer_->update(qBalanced_, Eigen::VectorXd::Zero(robot.nq()), balanceRequest_,
                      options.periodS);
  }
  calibrator_ = std::make_unique<RetargetingCalibrator>(parts.markers, robot, base0_, qHome_);
  calibrator_->prepare(retargeting_);
  humanSet_.assign(parts.markers.markers.size(),
                   Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN()));
}

FirmwareLoop::~FirmwareLoop() = default;

void FirmwareLoop::bootDone(bool drivesConfigured) {
  handle(Event::of(EventType::BootDone), 0);
  if (!drivesConfigured) handle(Event::of(EventType::ConfigureFailed), 0);
}

void FirmwareLoop::handle(const Event& e, std::uint64_t tick) noexcept {
  supervisor_.handle(e, guards(), tick);
}

supervisor::Guards FirmwareLoop::guards() const noexcept {
  supervisor::Guards g;
  g.shellArmed = armedRequest_;
  g.drivesEnabled = parts_.io.allEnabled();
  g.alarmsClear = supervisor::alarmsClear(alarms_);
  g.mocapFresh = haveFrame_ && exclusion_.usableCount() >= options_.monitors.minUsableMarkers;
  g.primitivesReady = primitivesReady_;
  g.faultsCleared = supervisor::faultsCleared(alarms_) && parts_.io.healthy();
  g.estopReleased = !estop_;
  return g;
}

void FirmwareLoop::readInputs(std::int64_t now) noexcept {
  parts_.io.receive(static_cast<std::uint64_t>(now));
  for (std::size_t d = 0; d < driveCoordinate_.size(); ++d) {
    const hal::canopen::DriveFeedback& f = parts_.io.feedback(d);
    if (f.received) qMeasured_[driveCoordinate_[d]] = f.position;
  }
  readMocap(now);
}

const hal::MocapFrame* FirmwareLoop::takeMocapFrame() noexcept {
  if (parts_.mocapFeed != nullptr) {
    std::uint64_t seq = mocapFeedSeq_;
    const hal::MocapFrame* f = parts_.mocapFeed->latest(seq);
    if (f == nullptr || seq == mocapFeedSeq_) return nullptr;
    mocapFeedSeq_ = seq;
    return f;
  }
  if (parts_.mocap == nullptr) return nullptr;
  const std::uint64_t before = parts_.mocap->stats().accepted;
  parts_.mocap->poll();
  if (parts_.mocap->stats().accepted == before) return nullptr;
  return &parts_.mocap->latest();
}

void FirmwareLoop::readMocap(std::int64_t now) noexcept {
  const hal::MocapFrame* next = takeMocapFrame();
  if (next == nullptr) return;
  previousFrame_ = frame_;
  havePrevious_ = haveFrame_;
  previousPos_ = markerPos_;
  previousVisible_ = markerVisible_;
  frame_ = *next;
  haveFrame_ = true;
  frameReceivedNs_ = now;
  ++framesSeen_;
  parts_.toSymbolic.tryPush(frame_);  // a full ring drops the frame: the layer is behind
  if (recording_ && !startPending_ && parts_.toRecorder != nullptr) {
    recorderItem_.kind = RecorderItem::Kind::Frame;
    recorderItem_.frame = frame_;
    if (parts_.toRecorder->tryPush(recorderItem_)) {
      ++recordedFrames_;
    } else {
      ++recorderDrops_;  // the recorder thread is behind: the frame is missing from the file
    }
  }
  // The software safety layer: detached, mislabeled or jumping markers are excluded.
  markerVisible_.fill(false);
  for (std::uint16_t i = 0; i < frame_.count; ++i) {
    const hal::StreamMarker& m = frame_.markers[i];
    if (m.id >= kMaxMarkers) continue;
    markerVisible_[m.id] = m.visible;
    markerPos_[m.id] = options_.labToRobot * Eigen::Vector3d(m.x, m.y, m.z);
  }
  // The jump test allows for the frames between this one and the last one taken: after a
  // stall of the loop (or of the sender) the newest frame is many intervals on, and a hand in a
  // high five moves well over the limit of one.
  const double sincePrevious =
      havePrevious_ && frame_.captureTimeNs > previousFrame_.captureTimeNs
          ? static_cast<double>(frame_.captureTimeNs - previousFrame_.captureTimeNs) * 1e-9
          : 0.0;
  plausibility_->check(markerPos_.data(), markerVisible_.data(),
                       std::min<std::size_t>(parts_.markers.markers.size(), kMaxMarkers),
                       exclusion_, sincePrevious);
}

void FirmwareLoop::checkMonitors(const rt::TickTiming& timing, std::int64_t now) noexcept {
  supervisor::MonitorInputs in;
  const RobotModel& robot = parts_.robot;
  in.driveCount = driveCoordinate_.size();
  for (std::size_t d = 0; d < driveCoordinate_.size(); ++d) {
    const hal::canopen::DriveFaults& f = parts_.io.faults(d);
    const hal::canopen::DriveFeedback& fb = parts_.io.feedback(d);
    const std::uint32_t bit = 1U << d;
    if ((f.bits &
         (hal::canopen::drive_fault::kDriveFault | hal::canopen::drive_fault::kTransitionTimeout |
          hal::canopen::drive_fault::kBadFrame | hal::canopen::drive_fault::kBadCommand |
          hal::canopen::drive_fault::kNmtState)) != 0) {
      in.driveFaultMask |= bit;
    }
    if ((f.bits & hal::canopen::drive_fault::kEmergency) != 0) in.emcyMask |= bit;
    if ((f.bits & hal::canopen::drive_fault::kHeartbeatLost) != 0) in.heartbeatLostMask |= bit;
    in.staleFeedbackCycles[d] = static_cast<std::uint16_t>(std::min<std::uint32_t>(
        (f.bits & hal::canopen::drive_fault::kFeedbackStale) != 0 ? 0xFFFF : fb.staleCycles,
        0xFFFF));
    const Coordinate& c = robot.coordinates[static_cast<std::size_t>(driveCoordinate_[d])];
    in.q[d] = fb.position;
    in.qd[d] = fb.velocity;
    in.qMin[d] = c.lower;
    in.qMax[d] = c.upper;
    in.qdMax[d] = c.velocity > 0.0 ? c.velocity : 10.0;
  }
  in.jointCount = driveCoordinate_.size();
  for (int side = 0; side < 2; ++side) {
    const int s = sensorOfSide_[static_cast<std::size_t>(side)];
    if (s < 0) continue;
    const hal::SensorState& st = parts_.io.sensorState(static_cast<std::size_t>(s));
    in.ftSaturated[static_cast<std::size_t>(side)] =
        st.status == hal::ft::NetCanOemReader::Status::Saturated;
    in.ftSilent[static_cast<std::size_t>(side)] = st.silent;
  }
  in.mocapAgeMs = haveFrame_ ? static_cast<double>(now - frameReceivedNs_) * 1e-6 : 1e9;
  in.markerExcludedMask = exclusion_.excluded;
  in.markersUsable = static_cast<std::uint32_t>(exclusion_.usableCount());
  in.loopOverrunFault = timing.overrunFault;
  in.dampingAgeMs = static_cast<double>(now - dampingAtNs_) * 1e-6;
  const supervisor::Commands& cmd = supervisor_.commands();
  in.markersInUse = cmd.usesMarkers;
  in.ftInUse = cmd.usesForceTorque;
  alarms_ = supervisor::evaluateMonitors(options_.monitors, in, monitorState_);
  if (supervisor::atLeast(alarms_.worst(), supervisor::Reaction::SafeStop)) {
    handle(supervisor::alarmEvent(alarms_), timing.index);
  }
}

void FirmwareLoop::handleRequests(std::uint64_t tick) noexcept {
  OperatorRequest r;
  while (parts_.requests.tryPop(r)) {
    armedRequest_ = r.armed;
    switch (r.kind) {
      case OperatorRequest::Kind::Mode:
        handle(Event::of(r.modeEvent), tick);
        break;
      case OperatorRequest::Kind::Estop:
        estop_ = true;
        handle(Event::of(EventType::Estop), tick);
        break;
      case OperatorRequest::Kind::Reset:
        estop_ = false;
        if (supervisor_.state() == State::Fault) parts_.io.clearFaults();
        handle(Event::of(EventType::Reset), tick);
        break;
      case OperatorRequest::Kind::RecordStart:
        // Only where the state records demonstrations (Teaching); the shell says so first.
        if (supervisor_.commands().recordDemonstrations) setRecording(true);
        break;
      case OperatorRequest::Kind::RecordStop:
        setRecording(false);
        break;
      case OperatorRequest::Kind::SetGain:
        if (r.armed) applyGain(r.gain, r.value);  // the shell checked the config's bounds
        break;
    }
    armedRequest_ = false;
  }
}

void FirmwareLoop::applyGain(GainId gain, double value) noexcept {
  switch (gain) {
    case GainId::HandSpring:
      contact_.markerController().setHandSpringStiffness(value);
      break;
    case GainId::WristSpring:
      contact_.markerController().setWristSpringStiffness(value);
      break;
    case GainId::ForceLimit:
      options_.forceLimitN = value;
      break;
    case GainId::DampingRatio:
      options_.dampingRatio = value;  // the next DampingRequest carries it
      break;
  }
}

void FirmwareLoop::setRecording(bool on) noexcept {
  if (on == recording_ || parts_.toRecorder == nullptr) return;
  recording_ = on;
  if (on) {
    startPending_ = true;
    stopPending_ = false;
  } else if (startPending_) {
    startPending_ = false;  // the start never reached the recorder: nothing to end
  } else {
    stopPending_ = true;
  }
  flushRecorder();
}

void FirmwareLoop::flushRecorder() noexcept {
  if (parts_.toRecorder == nullptr) return;
  recorderItem_.frame.count = 0;
  if (startPending_) {
    recorderItem_.kind = RecorderItem::Kind::Start;
    startPending_ = !parts_.toRecorder->tryPush(recorderItem_);
  }
  if (stopPending_) {
    recorderItem_.kind = RecorderItem::Kind::Stop;
    stopPending_ = !parts_.toRecorder->tryPush(recorderItem_);
  }
}

void FirmwareLoop::beginImitation() noexcept {
  // The targets blend from where the robot's markers are into the person's (mapped) markers.
  forwardKinematics(parts_.robot, kin_, contact_.equilibrium().base, contact_.commanded());
  computeMarkerPositions(parts_.robot, kin_);
  startMarkers_ = kin_.markerPosition;
}

void FirmwareLoop::onStateEntry(State s, std::int64_t now) noexcept {
  // Leaving Teaching (for any state, a fault included) ends the demonstration being recorded.
  if (!supervisor_.commands().recordDemonstrations) setRecording(false);
  calibrated_ = false;  // Imitation and Teaching calibrate anew on their first usable frame
  balancing_ = false;   // the legs are balanced from the posture the next marker mode starts at
  switch (s) {
    case State::Configuring:
      parts_.io.clearFaults();
      break;
    case State::Homing:
      planHoming(qMeasured_, now);
      break;
    case State::Interaction:
    case State::Imitation:
    case State::Teaching:
      // Hands unloaded at home: the sensors' zero, and the estimator's bias for that zero.
      for (int side = 0; side < 2; ++side) {
        const int sensor = sensorOfSide_[static_cast<std::size_t>(side)];
        if (sensor >= 0) parts_.io.tare(static_cast<std::size_t>(sensor));
      }
      contact_.reset(qMeasured_, base0_);
      contact_.markerController().setDamping(damping_);
      for (int side = 0; side < 2; ++side) {
        contact_.externalTorque().setBias(static_cast<Side>(side), WristWrench{}, qMeasured_,
                                          base0_);
      }
      tared_ = true;
      playing_ = -1;
      haveQueued_ = false;
      settling_ = false;
      qTarget_ = qMeasured_;
      if (s != State::Interaction) beginImitation();
      break;
    case State::Stopping:
    case State::SafeStop:
      // Hold where the joints are: the robot's own markers there are the targets of a
      // compliant hold (compliantHold()).
      qTarget_ = qMeasured_.allFinite() ? qMeasured_ : qTarget_;
      contact_.reset(qTarget_, base0_);
      contact_.markerController().setDamping(damping_);
      forwardKinematics(parts_.robot, kin_, base0_, qTarget_);
      computeMarkerPositions(parts_.robot, kin_);
      holdMarkers_ = kin_.markerPosition;
      stopStartNs_ = now;
      playing_ = -1;
      haveQueued_ = false;
      break;
    default:
      break;
  }
}

void FirmwareLoop::planHoming(const Eigen::VectorXd& from, std::int64_t now) noexcept {
  // Planned once at construction with these sizes, so a new plan only assigns (no allocation);
  // a non-finite start (a drive that never reported) holds where the targets are instead.
  // plan() throws only on sizes and options, both fixed and checked at construction.
  homing_.plan(from.allFinite() ? from : qTarget_, qHome_, velocityLimits_, options_.homing);
  homingStartNs_ = now;
}

void FirmwareLoop::runController(std::int64_t now) noexcept {
  const supervisor::Commands& cmd = supervisor_.commands();
  switch (cmd.controller) {
    case Controller::HomingTrajectory: {
      const double t = seconds(now - homingStartNs_);
      homing_.sample(t, qTarget_);
      if (t > homing_.duration()) handle(Event::of(EventType::HomingDone), 0);
      break;
    }
    case Controller::Interaction:
      interaction(now);
      break;
    case Controller::MarkerImitation:
      imitate(now);
      break;
    case Controller::CompliantHold:
      compliantHold();
      if (supervisor_.state() == State::Stopping &&
          seconds(now - stopStartNs_) > options_.stopSeconds) {
        handle(Event::of(EventType::ControlledStopDone), 0);
      }
      break;
    case Controller::HoldPosition:
    case Controller::None:
      break;
  }
  // The drives: enabled as the state commands (Configuring enables them: the CiA 402 power-up
  // is the last step of configuring, the targets then re-seeded from the measured position),
  // the targets from q_c.
  if (supervisor_.state() == State::Configuring) {
    if (!parts_.io.allEnabled()) parts_.io.enable(static_cast<std::uint64_t>(now));
    qTarget_ = qMeasured_;
  } else if (cmd.drivesEnabled) {
    if (!parts_.io.allEnabled()) parts_.io.enable(static_cast<std::uint64_t>(now));
  } else if (supervisor_.state() == State::Fault) {
    parts_.io.disable(static_cast<std::uint64_t>(now));
  }
  // Targets inside the joints' limits, with a margin the drives' position loops can overshoot
  // into (the monitors trip beyond the limits themselves).
  for (std::size_t d = 0; d < driveCoordinate_.size(); ++d) {
    const int c = driveCoordinate_[d];
    const Coordinate& j = parts_.robot.coordinates[static_cast<std::size_t>(c)];
    const double q = cmd.drivesEnabled ? qTarget_[c] : qMeasured_[c];
    driveTargets_[d] = std::clamp(q, j.lower + kTargetMarginRad, j.upper - kTargetMarginRad);
  }
  markPhase(TickPhase::kControl);
  parts_.io.send(driveTargets_, static_cast<std::uint64_t>(now));
  markPhase(TickPhase::kSend);
}

void FirmwareLoop::exchangeDamping(std::uint64_t tick) noexcept {
  // Hand the posture to the 50 ms thread and take its newest D (the last valid one stays).
  const MarkerControlState& s = contact_.equilibrium();
  DampingRequest& r = dampingRequest_;
  r.stamp = tick;
  r.nq = static_cast<int>(std::min<Eigen::Index>(s.q.size(), kMaxJoints));
  for (int j = 0; j < r.nq; ++j) r.q[static_cast<std::size_t>(j)] = s.q[j];
  for (int k = 0; k < 3; ++k) r.baseP[static_cast<std::size_t>(k)] = s.base.p[k];
  for (int k = 0; k < 9; ++k) r.baseR[static_cast<std::size_t>(k)] = s.base.R.data()[k];
  r.markers = static_cast<int>(std::min<std::size_t>(visible_.size(), kMaxMarkers));
  for (int i = 0; i < r.markers; ++i) {
    r.visible[static_cast<std::size_t>(i)] =
        playing_ >= 0 || calibrated_ ? visible_[static_cast<std::size_t>(i)] : 1;
  }
  r.zeta = options_.dampingRatio;
  if (tick % 5 == 0) parts_.dampingRequests.publish(r);  // 10 ms: the thread takes the newest
  // The newest D in place, copied only when new: a slot holds kMaxControlDofs^2 doubles, and
  // copying it out every tick (readLatest) took 13 k instructions a tick and flushed the
  // tick's own data from the L1 cache.
  std::uint64_t seq = dampingSeq_;
  const DampingResult* result = parts_.dampingResults.latest(seq);
  if (result != nullptr && seq != dampingSeq_) {
    dampingSeq_ = seq;
    const int n = result->n;
    if (n == contact_.markerController().dofs()) {
      damping_.D = Eigen::Map<const Eigen::MatrixXd>(result->D.data(), n, n);
      damping_.stamp = result->stamp;
      damping_.valid = true;
      if (contact_.markerController().setDamping(damping_)) {
        dampingAtNs_ = telemetry_.nowNs;
        ++dampingUpdates_;
      }
    }
  }
}

void FirmwareLoop::markPhase(TickPhase phase) noexcept {
  phases_.mark(static_cast<std::size_t>(phase), rt::MonotonicClock{}.nowNs());
}

void FirmwareLoop::publish(const rt::TickTiming& timing, std::int64_t now) noexcept {
  Telemetry& t = telemetry_;
  t.tick = timing.index;
  t.nowNs = now;
  t.state = supervisor_.state();
  t.alarms = alarms_.raisedMask();
  t.drives = static_cast<int>(driveCoordinate_.size());
  for (std::size_t d = 0; d < driveCoordinate_.size(); ++d) {
    t.q[d] = qMeasured_[driveCoordinate_[d]];
    t.target[d] = driveTargets_[d];
    t.faultBits[d] = parts_.io.faults(d).bits;
  }
  for (int side = 0; side < 2; ++side) {
    const int s = sensorOfSide_[static_cast<std::size_t>(side)];
    if (s >= 0)
      t.wrench[static_cast<std::size_t>(side)] = parts_.io.wrench(static_cast<std::size_t>(s));
  }
  t.mocapFrames = framesSeen_;
  t.mocapAgeMs = haveFrame_ ? static_cast<double>(now - frameReceivedNs_) * 1e-6 : -1.0;
  t.markersUsable = static_cast<std::uint32_t>(exclusion_.usableCount());
  t.dampingAgeMs = static_cast<double>(now - dampingAtNs_) * 1e-6;
  t.playing = playing_;
  t.playTime = playing_ >= 0 ? seconds(now - playStartNs_) : 0.0;
  t.delta = {contact_.delta(Side::Right), contact_.delta(Side::Left)};
  t.contactForce = lastForce_;
  if (timing.missedPeriods > 0) ++overruns_;
  t.overruns = overruns_;
  t.recording = recording_;
  t.recordedFrames = recordedFrames_;
  t.recorderDrops = recorderDrops_;
  t.imitating = calibrated_ && supervisor_.commands().controller == Controller::MarkerImitation;
  parts_.telemetry.publish(t);
  if (parts_.telemetryMirror != nullptr) parts_.telemetryMirror->publish(t);

  LoopRecord rec;
  rec.tick = timing.index;
  rec.nowNs = now;
  rec.state = static_cast<std::uint8_t>(t.state);
  rec.alarms = t.alarms;
  rec.playing = static_cast<std::int16_t>(playing_);
  rec.delta = static_cast<float>(t.delta[0]);
  rec.force = static_cast<float>(lastForce_);
  rec.mocapAgeMs = static_cast<float>(t.mocapAgeMs);
  for (std::size_t d = 0; d < driveCoordinate_.size(); ++d) {
    rec.q[d] = static_cast<float>(t.q[d]);
    rec.target[d] = static_cast<float>(t.target[d]);
  }
  parts_.blackBox.record(rec);
}

rt::TickVerdict FirmwareLoop::tick(const rt::TickTiming& timing) noexcept {
  const std::int64_t computeStart = rt::MonotonicClock{}.nowNs();  // vDSO: no system call
  phases_.begin(computeStart);
  const std::int64_t now = timing.wakeNs;
  telemetry_.nowNs = now;
  if (dampingAtNs_ == 0) dampingAtNs_ = now;  // the configure-time D is fresh at the start
  readInputs(now);
  markPhase(TickPhase::kInputs);
  checkMonitors(timing, now);
  handleRequests(timing.index);
  if (supervisor_.state() == State::Configuring && parts_.io.allEnabled()) {
    handle(Event::of(EventType::DrivesConfigured), timing.index);
  }
  if (supervisor_.state() != lastState_) {
    if (supervisor_.state() == State::Fault || supervisor_.state() == State::Stopping ||
        supervisor_.state() == State::SafeStop) {
      parts_.blackBox.requestDump(static_cast<std::uint32_t>(supervisor_.state()));
    }
    onStateEntry(supervisor_.state(), now);
    lastState_ = supervisor_.state();
  }
  exchangeDamping(timing.index);
  if (!contact_.markerController().damping().valid ||
      static_cast<double>(now - dampingAtNs_) * 1e-6 > options_.monitors.staleDampingLimitMs) {
    ++staleDampingTicks_;
  }
  markPhase(TickPhase::kSupervision);
  runController(now);  // marks kControl and kSend
  flushRecorder();
  publish(timing, now);
  const std::int64_t computeEnd = rt::MonotonicClock{}.nowNs();
  phases_.mark(static_cast<std::size_t>(TickPhase::kPublish), computeEnd);
  firmwareCompute_.record(computeEnd - computeStart);
  if (world_ != nullptr) world_->step(now);
  return rt::TickVerdict::kContinue;
}

}  // namespace mimetic::firmware::daemon
