#pragma once
// mimeticd --sim: the firmware drives a simulated robot and meets a simulated partner.
//
// SimulatedRobot: the robot's CAN devices (tools/plant: CiA 402 drives, ATI F/T sensors) on
// in-process buses, stepped every period (WorldStep: in a thread of its own in real time,
// world_thread.hpp; inside the loop's tick after the firmware's sends in virtual time), with
// the partner's palms as the contact bodies the wrist sensors feel. Its base stands where its
// legs put it, the soles where they stood (StandingBase): the balancer turns and lowers it. The
// in-process buses are lock-free (hal/can/frame_queue.hpp), so the simulated tick takes no lock
// anywhere, as the HAL's SocketCAN path on the robot; test_fw_loop checks both shares.
//
// SimulatedPartner (its own thread, real time): a synthetic person (learning/mocap) facing the
// robot who starts interactions in random order -- the high ten, the high fives, and the
// requests of the low ten, low fives and fist hitting -- resting with the hands down in between,
// stepping to where each interaction is done (the nominal place the robot's primitive was
// learned at, plus a random offset), with its own body, speed and timing. Like a person waiting
// for a high five, it holds its hands at their farthest reach until the robot's palm meets them
// (or a timeout). Its markers go to the firmware as the motion-capture stream, UDP datagrams at
// 100 Hz to the daemon's mocap port (hal/mocap_stream.hpp), exactly as a Vicon bridge sends them.

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "mimetic/control/standing_base.hpp"
#include "mimetic/firmware/daemon/firmware_loop.hpp"
#include "mimetic/firmware/daemon/partner_arm_reach.hpp"
#include "mimetic/hal/can/inprocess_bus.hpp"
#include "mimetic/hal/udp_socket.hpp"
#include "mimetic/plant/plant.hpp"

namespace mimetic::firmware::daemon {

/// The partner's palms in the robot world, for the contact bodies (partner -> world step).
struct PartnerPalms {
  std::array<bool, 2> valid{};               ///< right, left
  std::array<std::array<double, 3>, 2> p{};  ///< [m]
};
/// The robot's palms in the world as the plant's joints place them (world step -> partner).
struct RobotPalms {
  std::array<std::array<double, 3>, 2> p{};
};

/// What the simulated partner sees of the world and puts into it: its palms become contact
/// bodies, and it watches the robot's palms. The in-process SimulatedRobot, or an external
/// mimetic-plant process (plant_process_world.hpp).
class PartnerWorld {
 public:
  virtual ~PartnerWorld() = default;
  virtual rt::LatestValue<PartnerPalms>& partnerPalms() noexcept = 0;
  virtual rt::LatestValue<RobotPalms>& robotPalms() noexcept = 0;
};

/// The partner's palm nearest to the robot palm `robotPalm` (plant frame), in the plant frame
/// (`worldToPlant` maps the robot world there); none without a valid palm. The robot's right
/// hand meets whichever of the partner's palms is nearer: both palms are bodies for both hands,
/// so the correspondence is decided by where the hands go.
std::optional<Eigen::Vector3d> nearestPartnerPalm(const PartnerPalms& palms,
                                                  const Pose& worldToPlant,
                                                  const Eigen::Vector3d& robotPalm) noexcept;

class SimulatedRobot final : public WorldStep, public PartnerWorld {
 public:
  /// Buses for `can`, the plant with `robot` (contact model), starting at the robot's home
  /// posture offset by `initialOffsetRad` on every joint (Homing then has work to do).
  SimulatedRobot(const hal::bus::CanConfig& can, const RobotModel& robot,
                 double initialOffsetRad = 0.1);
  ~SimulatedRobot() override;
  /// The master's channel factory (RobotIo's constructor argument).
  hal::ChannelFactory masterChannels();
  void step(std::int64_t nowNs) noexcept override;
  plant::Plant& plant() noexcept { return *plant_; }
  rt::LatestValue<PartnerPalms>& partnerPalms() noexcept override { return partnerPalms_; }
  rt::LatestValue<RobotPalms>& robotPalms() noexcept override { return robotPalms_; }
  double peakContactDepth() const noexcept { return peakDepth_; }
  std::int64_t peakContactDepthNs() const noexcept { return peakDepthNs_; }
  /// When a robot palm entered a partner's palm (contact began), in order (ground truth).
  const std::vector<std::int64_t>& contactStarts() const noexcept { return contactStarts_; }
  /// The deepest penetration of each of those contacts [m], in the same order.
  const std::vector<double>& contactPeakDepths() const noexcept { return contactPeaks_; }
  /// [N/m] the partner's palm: the force of a penetration is this times its depth.
  double contactStiffness() const noexcept { return stiffness_; }
  /// The largest move of a partner palm between two of its frames [m] (a teleport check).
  double largestPalmJump() const noexcept { return largestJump_; }

 private:
  const RobotModel& robot_;
  hal::bus::CanConfig can_;
  std::vector<std::unique_ptr<hal::can::InProcessBus>> buses_;
  std::unique_ptr<plant::Plant> plant_;
  StandingBase base_;  // the plant's base, where its legs put it (the plant works in its frame)
  rt::LatestValue<PartnerPalms> partnerPalms_;
  rt::LatestValue<RobotPalms> robotPalms_;
  std::uint64_t partnerSeq_ = 0;
  PartnerPalms palms_;
  const std::string right_ = "right", left_ = "left";
  double stiffness_ = 2000.0, radius_ = 0.04;
  double peakDepth_ = 0.0;
  std::int64_t peakDepthNs_ = 0;
  std::vector<std::int64_t> contactStarts_;
  std::vector<double> contactPeaks_;
  bool inContact_ = false;
  double largestJump_ = 0.0;
  std::array<bool, 4> seenCenter_{};
  std::array<Eigen::Vector3d, 4> previousCenter_{};
  std::uint64_t steps_ = 0;
};

/// One interaction the partner started (ground truth for the summary).
struct PartnerAction {
  mocap::Motion motion = mocap::Motion::HomePositioning;
  std::int64_t startNs = 0, endNs = 0;               ///< capture times of its first and last frame
  bool heldForContact = false;                       ///< the robot's palm met the held hand
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  ///< from the nominal place [m]
};

struct PartnerOptions {
  unsigned seed = 1;
  double restMin = 2.5, restMax = 4.0;  ///< [s] between interactions
  double placeJitter = 0.08;            ///< [m] per horizontal axis, uniform
  double holdTimeout = 3.0;             ///< [s] holding the hands out for the robot
  double meetDistance = 0.07;           ///< [m] palm to palm counts as met
  /// Holding their hands out, a person reaches with each meeting arm for the robot's hands
  /// (partner_arm_reach.hpp; its meetDistance is this one's). The arm alone moves: moving the
  /// whole body moved the pelvis, the feature's base, and the recognizer read the lean as a
  /// new action.
  ArmReachOptions reach;
  /// [m] how far from the nominal partner's place a person stands to bring their own meeting
  /// palms where the nominal partner's were (horizontally; the height is matched).
  double maxStepFromNominal = 0.15;
  std::uint16_t port = 0;  ///< the daemon's mocap port on 127.0.0.1
  /// Short-cut connections: the next interaction starts straight from the last one's held
  /// hands, without returning home or resting (the paper's two failures, sec. 6.4).
  bool shortcuts = false;
  double blendSeconds = 0.4;  ///< [s] from the held pose into the next performance
  /// Virtual time (virtual_session.hpp): frames at these times, in lock-step; null: real time.
  /// The clock's owner notifies it (std::atomic::notify_all) after each advance; the partner
  /// blocks on it in between instead of spinning on a core the loop could use. stop() bumps it
  /// by 1 ns to wake the partner.
  std::atomic<std::int64_t>* virtualNow = nullptr;
};

class SimulatedPartner {
 public:
  SimulatedPartner(const mocap::MarkerSet& set, const PrimitiveReferences& references,
                   PartnerWorld& world, const PartnerOptions& options);
  ~SimulatedPartner();
  SimulatedPartner(const SimulatedPartner&) = delete;
  SimulatedPartner& operator=(const SimulatedPartner&) = delete;
  void start();
  void stop();
  /// Read after stop().
  const std::vector<PartnerAction>& actions() const noexcept { return actions_; }
  std::uint64_t framesSent() const noexcept { return sent_; }
  /// Virtual time: the time of the last frame sent (every frame up to it is out).
  std::int64_t doneUpTo() const noexcept { return doneUpTo_.load(std::memory_order_acquire); }
  /// Virtual time: blocks until every frame up to `t` is out (or the partner stopped).
  void waitDoneUpTo(std::int64_t t) const noexcept;

 private:
  void run();
  void sendFrame(std::int64_t now, const std::vector<Eigen::Vector3d>& pos,
                 const std::vector<std::uint8_t>& vis);

  const mocap::MarkerSet& set_;
  const PrimitiveReferences& refs_;
  PartnerWorld& world_;
  PartnerOptions options_;
  std::mt19937 rng_;
  hal::UdpSocket socket_;
  std::vector<PartnerAction> actions_;
  std::uint64_t sent_ = 0;
  std::uint32_t sequence_ = 0;
  std::atomic<bool> running_{false};
  std::atomic<std::int64_t> doneUpTo_{0};
  std::thread thread_;
};

}  // namespace mimetic::firmware::daemon
