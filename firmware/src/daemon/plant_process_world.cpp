#include "mimetic/firmware/daemon/plant_process_world.hpp"

#include <chrono>
#include <cstdio>
#include <stdexcept>

#include "mimetic/firmware/rt/tick_clock.hpp"
#include "mimetic/plant/control_socket.hpp"

namespace mimetic::firmware::daemon {

PlantProcessWorld::PlantProcessWorld(hal::RobotIo& io, const RobotModel& robot,
                                     const PlantProcessOptions& options)
    : io_(io), robot_(robot), options_(options), q_(robot.homePosture()), base_(robot, q_) {
  for (const int fd : io.pollHandles()) waitSet_.push_back({fd, POLLIN, 0});
  for (const hal::bus::DriveSpec& d : io.config().drives) {
    const int c = robot.coordinateIndex(d.joint);
    if (c < 0) throw std::invalid_argument("drive '" + d.joint + "' is not a joint of the robot");
    driveCoordinate_.push_back(c);
  }
  lastError_.reserve(256);
}

void PlantProcessWorld::awaitFeedback(std::int64_t nowNs) noexcept {
  // As the HIL tests' lock-step cycle: only the readable buses are drained (an empty receive is
  // a system call, and system calls are what user-mode Linux makes slow).
  const std::int64_t deadline =
      rt::MonotonicClock{}.nowNs() + static_cast<std::int64_t>(options_.feedbackTimeoutS * 1e9);
  const auto now = static_cast<std::uint64_t>(nowNs);
  while (!io_.feedbackComplete()) {
    if (rt::MonotonicClock{}.nowNs() > deadline) {
      ++incomplete_;
      return;
    }
    const int ready = ::poll(waitSet_.data(), waitSet_.size(), 1);
    for (std::size_t b = 0; ready > 0 && b < waitSet_.size(); ++b) {
      if ((waitSet_[b].revents & POLLIN) != 0) io_.receiveBus(b, now);
    }
    io_.checkDeadlines(now);
  }
}

void PlantProcessWorld::sendContact(int side,
                                    const std::optional<Eigen::Vector3d>& centre) noexcept {
  const auto k = static_cast<std::size_t>(side);
  if (!centre && !bodyOn_[k]) return;
  // A control request is a round trip through the plant's loop (milliseconds in user-mode
  // Linux): a body that moved less than a millimetre is not sent again.
  if (centre && bodyOn_[k] && (*centre - bodyAt_[k]).norm() < 1e-3) return;
  const char* wrist = side == 0 ? "right" : "left";
  char command[160];
  if (centre) {
    std::snprintf(command, sizeof command, "contact %s %.6f %.6f %.6f %.4f %.1f", wrist,
                  centre->x(), centre->y(), centre->z(), options_.contactRadiusM,
                  options_.contactStiffness);
  } else {
    std::snprintf(command, sizeof command, "contact %s off", wrist);
  }
  ++commands_;
  try {
    const std::string reply =
        plant::controlRequest(options_.controlSocket, command, std::chrono::milliseconds(500));
    if (reply.rfind("ok", 0) != 0) {
      ++errors_;
      lastError_ = std::string(command) + ": " + reply;
      return;
    }
    bodyOn_[k] = centre.has_value();
    if (centre) bodyAt_[k] = *centre;
  } catch (const std::exception& e) {
    ++errors_;
    lastError_ = std::string(command) + ": " + e.what();
  }
}

void PlantProcessWorld::updatePalms() noexcept {
  for (std::size_t d = 0; d < driveCoordinate_.size(); ++d) {
    const hal::canopen::DriveFeedback& f = io_.feedback(d);
    if (f.received) q_[driveCoordinate_[d]] = f.position;
  }
  base_.update(q_);  // its kinematics (base at the origin) place the palms too
  RobotPalms robot;
  for (int side = 0; side < 2; ++side) {
    const Hand& h = robot_.hands[static_cast<std::size_t>(side)];
    Eigen::Vector3d::Map(robot.p[static_cast<std::size_t>(side)].data()) =
        base_.pose() * base_.kinematics().linkPose[static_cast<std::size_t>(h.link)].p;
  }
  robotPalms_.publish(robot);
  PartnerPalms palms;
  std::uint64_t seq = partnerSeq_;
  if (!partnerPalms_.readLatest(palms, seq) || seq == partnerSeq_) return;
  partnerSeq_ = seq;
  for (int side = 0; side < 2; ++side) {
    const Eigen::Vector3d palm =
        base_.inverse() * Eigen::Vector3d::Map(robot.p[static_cast<std::size_t>(side)].data());
    // Only a palm within reach of the robot's is a body (the others cannot touch it this
    // frame): most of the session no command is needed.
    std::optional<Eigen::Vector3d> body = nearestPartnerPalm(palms, base_.inverse(), palm);
    if (body && (*body - palm).norm() > options_.bodyRangeM) body.reset();
    sendContact(side, body);
  }
}

void PlantProcessWorld::step(std::int64_t nowNs) noexcept {
  awaitFeedback(nowNs);
  if (++steps_ % 5 == 0) updatePalms();  // 10 ms: the partner's frame rate
}

}  // namespace mimetic::firmware::daemon
