#pragma once
// Hardware-in-loop (`mimeticd --sim --plant SOCKET`): the robot is a `mimetic-plant` process on
// the configuration's SocketCAN interfaces (kernel vcan in the HIL guest) and the loop runs in
// virtual time, lock-step with it. After the tick's sends, step() waits until every drive and
// wrist sensor answered (RobotIo::feedbackComplete), so each tick reads the feedback of the last
// however slowly the host runs (inside user-mode Linux a cycle takes milliseconds). The simulated
// partner's palms go to the plant as contact bodies through its control socket
// ("contact WRIST X Y Z RADIUS STIFFNESS", the plant's base frame); the robot palms the partner
// watches are the forward kinematics of the measured joints.
// Not real-time code: it stands in for the world, as SimulatedRobot does in --sim.

#include <poll.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "mimetic/control/kinematics.hpp"
#include "mimetic/control/standing_base.hpp"
#include "mimetic/firmware/daemon/simulation.hpp"
#include "mimetic/hal/robot_io.hpp"

namespace mimetic::firmware::daemon {

struct PlantProcessOptions {
  std::string controlSocket;       ///< the plant's --control path ("@name": abstract namespace)
  double feedbackTimeoutS = 0.25;  ///< [s] of real time to wait for a cycle's feedback
  double contactRadiusM = 0.04, contactStiffness = 2000.0;  ///< the partner's palm as a body
  double bodyRangeM = 0.3;  ///< [m] a partner palm farther from the robot's is no body
};

class PlantProcessWorld final : public WorldStep, public PartnerWorld {
 public:
  /// `io` is the loop's (configured); `robot` places the palms. Throws std::invalid_argument
  /// when a drive's joint is not in the robot.
  PlantProcessWorld(hal::RobotIo& io, const RobotModel& robot, const PlantProcessOptions& options);

  void step(std::int64_t nowNs) noexcept override;
  rt::LatestValue<PartnerPalms>& partnerPalms() noexcept override { return partnerPalms_; }
  rt::LatestValue<RobotPalms>& robotPalms() noexcept override { return robotPalms_; }

  const PlantProcessOptions& options() const noexcept { return options_; }
  /// Cycles whose feedback had not all arrived within feedbackTimeoutS.
  std::uint64_t incompleteCycles() const noexcept { return incomplete_; }
  /// Contact commands sent, and those the plant refused or did not answer.
  std::uint64_t contactCommands() const noexcept { return commands_; }
  std::uint64_t controlErrors() const noexcept { return errors_; }
  const std::string& lastControlError() const noexcept { return lastError_; }

 private:
  void awaitFeedback(std::int64_t nowNs) noexcept;
  void updatePalms() noexcept;
  void sendContact(int side, const std::optional<Eigen::Vector3d>& centre) noexcept;

  hal::RobotIo& io_;
  const RobotModel& robot_;
  PlantProcessOptions options_;
  std::vector<pollfd> waitSet_;
  std::vector<int> driveCoordinate_;
  Eigen::VectorXd q_;
  StandingBase base_;  // the plant's base, where its legs put it (the plant works in its frame)
  rt::LatestValue<PartnerPalms> partnerPalms_;
  rt::LatestValue<RobotPalms> robotPalms_;
  std::uint64_t partnerSeq_ = 0, steps_ = 0, incomplete_ = 0, commands_ = 0, errors_ = 0;
  std::array<bool, 2> bodyOn_{false, false};
  std::array<Eigen::Vector3d, 2> bodyAt_{};
  std::string lastError_;
};

}  // namespace mimetic::firmware::daemon
