#pragma once
// The 2 ms tick of mimeticd (issue 9): read the drives and wrist sensors (RobotIo) and the
// newest mocap frame (from the real-time daemon's receive thread, mocap_thread.hpp: the tick
// makes no system call for it; virtual-time sessions poll the receiver here), check the markers
// (the software safety layer) and every monitor, step the supervisor, run the controller its state
// commands -- homing, hold, or the interaction: the decided primitive's marker targets with the
// hand springs, the F/T external torques and the joint impedance (control/contact_motion.hpp); or,
// in Imitation and Teaching, the person's live markers mapped onto the robot (sec. 3, calibrated on
// the mode's first usable frame); or SafeStop's compliant hold -- and send the joint targets. The
// soft impedance (q_c yields to the wrists' forces) is on where the supervisor commands it
// (Interaction, Teaching, the stops); Imitation follows the markers stiffly. In Teaching, while the
// operator records, every accepted mocap frame also goes to the demonstration recorder
// (demonstration_recorder.hpp). The damping matrix comes from the 50 ms thread, the decisions from
// the symbolic layer, the operator's requests from the shell, all through lock-free buffers
// (messages.hpp).
//
// firmware_loop.cpp has the tick and its plumbing, firmware_loop_modes.cpp what each controller
// state does in it.
//
// tick() is real-time safe: noexcept, no allocation, no lock, no I/O but the CAN and UDP
// sockets (test_fw_loop proves it with the allocation and lock guards). Construction allocates.
// Where the robot follows markers (Imitation, Teaching, a primitive in Interaction), the legs
// come from the balancer (sec. 3.2, control/balancer.hpp): both soles stay where they stood,
// the base realizes the marker controller's orientation and height, and the centre of gravity
// stays over the soles' midpoint; elsewhere (homing, hold, the stops) they move with the rest.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "mimetic/control/balancer.hpp"
#include "mimetic/control/contact_motion.hpp"
#include "mimetic/control/homing_trajectory.hpp"
#include "mimetic/control/kinematics.hpp"
#include "mimetic/control/standing_base.hpp"
#include "mimetic/firmware/daemon/demonstration_recorder.hpp"
#include "mimetic/firmware/daemon/messages.hpp"
#include "mimetic/firmware/rt/black_box.hpp"
#include "mimetic/firmware/rt/latency_histogram.hpp"
#include "mimetic/firmware/rt/latest_value.hpp"
#include "mimetic/firmware/rt/periodic_thread.hpp"
#include "mimetic/firmware/rt/phase_profile.hpp"
#include "mimetic/firmware/rt/spsc_ring.hpp"
#include "mimetic/firmware/supervisor/marker_plausibility.hpp"
#include "mimetic/firmware/supervisor/monitors.hpp"
#include "mimetic/firmware/supervisor/supervisor.hpp"
#include "mimetic/hal/mocap_receiver.hpp"
#include "mimetic/hal/robot_io.hpp"
#include "mimetic/learning/contact/primitive_references.hpp"
#include "mimetic/learning/imitation/retargeting_calibration.hpp"
#include "mimetic/learning/mocap/marker_set.hpp"

namespace mimetic::firmware::daemon {

/// One black-box row: the last seconds of state and commands (rt/black_box.hpp).
struct LoopRecord {
  std::uint64_t tick = 0;
  std::int64_t nowNs = 0;
  std::uint8_t state = 0;
  std::uint32_t alarms = 0;
  std::int16_t playing = -1;
  float delta = 0.0F, force = 0.0F, mocapAgeMs = 0.0F;
  std::array<float, kMaxDrivesTelemetry> q{}, target{};
};
inline constexpr std::size_t kBlackBoxRecords = 2500;  // 5 s at 2 ms
using LoopBlackBox = rt::BlackBox<LoopRecord, kBlackBoxRecords>;

using MocapRing = rt::SpscRing<hal::MocapFrame, 64>;
using RequestRing = rt::SpscRing<OperatorRequest, 16>;

/// What the loop is tuned with (mimeticd.yaml, daemon_config.hpp).
struct LoopOptions {
  double periodS = 0.002;
  supervisor::MonitorConfig monitors;
  HomingOptions homing;
  ContactMotionParams contact;
  Pose labToRobot;           ///< mocap lab frame -> robot world
  double stopSeconds = 0.5;  ///< the controlled stop before Fault
  /// |F| beyond this on a wrist with its hand spring engaged counts as contact [N].
  double contactForceN = 4.0;
  /// The contact force limit (mimeticd.yaml contact.force_limit_n) [N]. Beyond the paper: a hand
  /// whose external force passes half of it releases its hand spring (delta 0, the approach
  /// guard then backs it off the partner's palm) until the force is under a quarter of it.
  double forceLimitN = 50.0;
  double ftCutoffHz = 10.0;    ///< low-pass of the wrist wrenches fed to the impedance; 0: none
  double settleSeconds = 1.0;  ///< back to home after a primitive
  double engageSeconds = 0.5;  ///< blend from the current posture into a primitive's targets
  /// A revised decision within this long of a primitive's start replaces it [s]. A raised
  /// hand reads as a low five for up to 1.2 s before the high five shows: over 3 x 17 minutes
  /// (seeds 1-3) 1 s answered 329 of 349 cooperatively (94.3 %), 2 s 340 of 348 (97.7 %).
  double revisionSeconds = 2.0;
  /// zeta the 50 ms thread designs the damping with (sent in each DampingRequest); 0: its own.
  double dampingRatio = 0.0;
  /// While a decision is pending, do a primitive's work on the held posture and drop it, so
  /// the primitive's first tick finds its data in the caches (keepPrimitiveWarm). Off only
  /// for the test that proves the robot moves the same either way.
  bool warmPendingPrimitive = true;
};

/// What the loop reads and writes, all owned by the daemon and outliving the loop.
struct LoopParts {
  const RobotModel& robot;
  const mocap::MarkerSet& markers;
  const PrimitiveReferences& references;
  hal::RobotIo& io;
  /// Polled in the tick (virtual time: frames in lock-step); none: no live markers, unless
  /// mocapFeed (below) brings them.
  hal::MocapReceiver* mocap = nullptr;
  MocapRing& toSymbolic;
  rt::LatestValue<Decision>& decisions;
  rt::LatestValue<DampingRequest>& dampingRequests;
  rt::LatestValue<DampingResult>& dampingResults;
  RequestRing& requests;
  rt::LatestValue<Telemetry>& telemetry;
  LoopBlackBox& blackBox;
  rt::LatestValue<Telemetry>* telemetryMirror = nullptr;  ///< a second reader (the session)
  RecorderRing* toRecorder = nullptr;  ///< Teaching's demonstrations; none: `record` is refused
  /// The real-time daemon's mocap receive thread hands frames over here (mocap_thread.hpp);
  /// when set, `mocap` is not polled.
  rt::LatestValue<hal::MocapFrame>* mocapFeed = nullptr;
};

/// The simulated world's step (--sim): inside the tick after the firmware's sends (virtual time,
/// setWorld) or every period in a thread of its own (real time, world_thread.hpp).
/// Real-time safe.
class WorldStep {
 public:
  virtual ~WorldStep() = default;
  virtual void step(std::int64_t nowNs) noexcept = 0;
};

/// What the balancer did over the loop's life (read while the loop does not run).
struct BalanceStats {
  std::uint64_t ticks = 0;        ///< ticks the legs were balanced
  std::uint64_t refused = 0;      ///< ... LegLimit or LegSingular: the last legs were kept
  std::uint64_t clamped = 0;      ///< ... RequestClamped or BaseMotionDropped
  double maxSoleDriftM = 0.0;     ///< largest sole displacement from where it stood [m]
  double initialCogErrorM = 0.0;  ///< largest COG offset of a posture balancing began from [m]
  double maxCogErrorM = 0.0;  ///< largest horizontal COG distance from its target after 0.2 s [m]
};

/// The phases of the firmware's tick, in order (FirmwareLoop::phases()).
enum class TickPhase : std::uint8_t {
  kInputs,       ///< drive feedback and F/T from the buses, the newest mocap frame, safety layer
  kSupervision,  ///< monitors, operator requests, state entries, the damping exchange
  kControl,      ///< the state's controller (homing, interaction, imitation, hold), balancing
  kSend,         ///< targets and SYNC to the drives
  kPublish,      ///< the recorder, telemetry and the black box
};
inline constexpr std::size_t kTickPhases = 5;
/// e.g. "inputs". Static storage.
const char* toString(TickPhase phase) noexcept;

/// One performed primitive, for the session summary (written by the loop; read after join()).
struct PerformedPrimitive {
  int robotLabel = -1;
  int interaction = -1;
  std::int64_t decidedAtNs = 0;     ///< capture time of the mocap frame that decided
  std::int64_t partnerStartNs = 0;  ///< capture time where the partner's segment began
  std::int64_t receivedAtNs = 0;    ///< when the loop took the decision
  bool contact = false;             ///< a wrist felt more than contactForceN
  double peakForceN = 0.0;
  double closestPalmM = 1e9;  ///< robot palm (measured joints) to the partner's palm
  int revisions = 0;          ///< corrected decisions that replaced the primitive
};

class FirmwareLoop final : public rt::TickHandler {
 public:
  /// Sizes everything for `parts.robot` and the drives of `parts.io`. Throws
  /// std::invalid_argument when a drive's joint is not a coordinate of the robot or a robot
  /// marker is not in the marker set. Not real-time safe.
  FirmwareLoop(const LoopParts& parts, const LoopOptions& options);
  ~FirmwareLoop() override;

  /// Before the loop runs (the daemon's boot and drive configuration): BootDone, then
  /// DrivesConfigured once the tick has enabled every drive, or ConfigureFailed. Not RT.
  void bootDone(bool drivesConfigured);
  void setWorld(WorldStep* world) noexcept { world_ = world; }
  /// Trained primitives are loaded (guard PrimitivesReady).
  void setPrimitivesReady(bool ready) noexcept { primitivesReady_ = ready; }

  rt::TickVerdict tick(const rt::TickTiming& timing) noexcept override;

  const supervisor::Supervisor& supervisor() const noexcept { return supervisor_; }
  /// The marker controller whose damping the 50 ms thread designs: its columns and inertia are
  /// fixed at construction, so that thread may read them.
  const MarkerController& markerController() const noexcept { return contact_.markerController(); }
  /// The session's primitives (read only while the loop does not run).
  const std::vector<PerformedPrimitive>& performed() const noexcept { return performed_; }
  std::uint64_t staleDampingTicks() const noexcept { return staleDampingTicks_; }
  std::uint64_t dampingUpdates() const noexcept { return dampingUpdates_; }
  /// Ticks that did a primitive's work on the held posture while a decision was pending, to
  /// keep its data in the caches for the primitive's first tick (results dropped).
  std::uint64_t warmTicks() const noexcept { return warmTicks_; }
  /// The contact force limit now (LoopOptions::forceLimitN, or the operator's gain) [N].
  double forceLimitN() const noexcept { return options_.forceLimitN; }
  /// The damping ratio the loop asks the 50 ms thread for (0: the thread's own).
  double dampingRatio() const noexcept { return options_.dampingRatio; }
  /// Times a hand released its spring because the contact force passed half the limit.
  std::uint64_t forceBackoffs() const noexcept { return backoffs_; }
  /// The legs' balancing; ticks stay 0 for a robot without two 6-joint legs.
  const BalanceStats& balanceStats() const noexcept { return balanceStats_; }
  /// The firmware's own compute per tick: from the tick's start to its last send (monotonic
  /// clock), without the simulated world's step; measured in virtual time too.
  const rt::LatencyHistogram& firmwareCompute() const noexcept { return firmwareCompute_; }
  /// The same time by phase (TickPhase): mean and longest of each.
  const rt::PhaseProfile<kTickPhases>& phases() const noexcept { return phases_; }

 private:
  void readInputs(std::int64_t now) noexcept;
  void readMocap(std::int64_t now) noexcept;
  /// The newest frame not taken yet, from the feed or the polled receiver (valid until the
  /// next call); null when none came.
  const hal::MocapFrame* takeMocapFrame() noexcept;
  void checkMonitors(const rt::TickTiming& timing, std::int64_t now) noexcept;
  void handleRequests(std::uint64_t tick) noexcept;
  void onStateEntry(supervisor::State s, std::int64_t now) noexcept;
  void runController(std::int64_t now) noexcept;
  void interaction(std::int64_t now) noexcept;
  void imitate(std::int64_t now) noexcept;
  void compliantHold() noexcept;
  void balance() noexcept;
  void filterWrenches(ContactInputs& in) noexcept;
  /// |F| of the wrist that feels more: the contact force, the hands' own weight removed [N].
  double largestWristForce() const noexcept;
  void beginImitation() noexcept;
  void setRecording(bool on) noexcept;
  void applyGain(GainId gain, double value) noexcept;
  void flushRecorder() noexcept;
  void startPrimitive(const Decision& d, std::int64_t now) noexcept;
  /// Between primitives: a primitive's tick on the held posture, its results dropped (warm*_).
  void keepPrimitiveWarm() noexcept;
  void partnerHands(ContactInputs& in) noexcept;
  void planHoming(const Eigen::VectorXd& from, std::int64_t now) noexcept;
  void exchangeDamping(std::uint64_t tick) noexcept;
  void publish(const rt::TickTiming& timing, std::int64_t now) noexcept;
  /// `phase` of this tick ended now (phases_).
  void markPhase(TickPhase phase) noexcept;
  supervisor::Guards guards() const noexcept;
  void handle(const supervisor::Event& e, std::uint64_t tick) noexcept;

  LoopParts parts_;
  LoopOptions options_;
  WorldStep* world_ = nullptr;
  bool primitivesReady_ = false;
  supervisor::Supervisor supervisor_;
  supervisor::MonitorState monitorState_;
  supervisor::Alarms alarms_;
  std::unique_ptr<supervisor::MarkerPlausibility> plausibility_;
  supervisor::ExclusionMask exclusion_;

  // Drives <-> robot coordinates.
  std::vector<int> driveCoordinate_;
  std::array<int, 2> sensorOfSide_{-1, -1};
  Eigen::VectorXd qMeasured_, qTarget_, qHome_, velocityLimits_;
  std::vector<double> driveTargets_;
  Pose base0_;
  std::unique_ptr<StandingBase> standing_;  // the base where the measured legs put it

  // Controllers.
  HomingTrajectory homing_;
  std::int64_t homingStartNs_ = 0;
  ContactMotionController contact_;
  KinematicsData kin_;
  Eigen::Matrix3Xd targets_, startMarkers_;
  std::vector<std::uint8_t> visible_;
  Eigen::Matrix3Xd holdMarkers_;  // SafeStop's targets: the robot's markers where it stopped
  std::vector<std::uint8_t> holdVisible_;
  // keepPrimitiveWarm's scratch: the held posture's markers (all visible) and configuration.
  Eigen::Matrix3Xd warmTargets_;
  std::vector<std::uint8_t> warmVisible_;
  Eigen::VectorXd warmQ_;
  std::uint64_t warmTicks_ = 0;
  bool tared_ = false;  // the wrist sensors were tared at home (a mode with contact began)
  std::unique_ptr<Balancer> balancer_;  // none for a robot without two 6-joint legs
  bool balancing_ = false;              // the balancer was reset on the posture it holds
  std::uint64_t balancedTicks_ = 0;     // since that reset
  BalanceRequest balanceRequest_;
  Eigen::VectorXd qBalanced_;  // the balancer's whole-body configuration (legs integrated)
  BalanceStats balanceStats_;
  rt::LatencyHistogram firmwareCompute_;
  rt::PhaseProfile<kTickPhases> phases_;
  ContactInputs contactIn_;
  int playing_ = -1;
  std::int64_t playStartNs_ = 0;
  bool settling_ = false;
  std::uint64_t lastDecisionId_ = 0;
  Decision decision_;
  // A decision for the partner's next interaction that came while a primitive was still being
  // performed (a short-cut): it starts when that one ends.
  Decision queued_;
  bool haveQueued_ = false;
  std::uint64_t decisionSeq_ = 0;

  // Mocap.
  hal::MocapFrame frame_{}, previousFrame_{};
  std::uint64_t mocapFeedSeq_ = 0;  // the feed's last frame taken
  bool haveFrame_ = false, havePrevious_ = false;
  std::int64_t frameReceivedNs_ = 0;
  std::uint64_t framesSeen_ = 0;
  std::array<Eigen::Vector3d, kMaxMarkers> markerPos_{};
  std::array<bool, kMaxMarkers> markerVisible_{};
  std::array<Eigen::Vector3d, kMaxMarkers> previousPos_{};
  std::array<bool, kMaxMarkers> previousVisible_{};
  std::array<int, 6> handMarkers_{};  // r_wrist_a, r_wrist_b, r_hand, l_wrist_a, l_wrist_b, l_hand

  // Imitation and Teaching: the person-to-robot map, calibrated on the first usable frame.
  std::unique_ptr<RetargetingCalibrator> calibrator_;
  MarkerRetargeting retargeting_;
  bool calibrated_ = false;
  std::int64_t imitationStartNs_ = 0;
  std::vector<Eigen::Vector3d> humanSet_;  // the live markers in set order, NaN where unusable

  // Teaching's recording: the start and stop markers wait here while the ring is full.
  bool recording_ = false, startPending_ = false, stopPending_ = false;
  std::uint64_t recordedFrames_ = 0, recorderDrops_ = 0;
  RecorderItem recorderItem_;

  // Damping from the 50 ms thread.
  DampingMatrix damping_;
  std::uint64_t dampingSeq_ = 0;
  std::int64_t dampingAtNs_ = 0;
  std::uint64_t staleDampingTicks_ = 0, dampingUpdates_ = 0;
  DampingRequest dampingRequest_;

  // Operator.
  bool armedRequest_ = false, estop_ = false;
  std::int64_t stopStartNs_ = 0;
  supervisor::State lastState_ = supervisor::State::Boot;

  std::vector<PerformedPrimitive> performed_;
  Telemetry telemetry_;
  std::uint64_t overruns_ = 0;
  double lastForce_ = 0.0;
  std::array<bool, 2> backingOff_{false, false};
  std::uint64_t backoffs_ = 0;
};

}  // namespace mimetic::firmware::daemon
