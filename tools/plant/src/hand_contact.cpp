// The wrist sensors' load from the hand's weight and a contact body.
#include "mimetic/plant/hand_contact.hpp"

#include <stdexcept>
#include <string>

namespace mimetic::plant {

namespace {
const Eigen::Vector3d kGravity(0.0, 0.0, -9.81);  // [m/s^2], base frame (upright, fixed)
}

HandContact::HandContact(const RobotModel& robot) : robot_(robot), data_(robot) {
  for (const Hand& h : robot.hands) {
    if (h.link < 0 || h.sensorLink < 0) {
      throw std::invalid_argument("robot '" + robot.name +
                                  "': the plant's contact model needs both hands with a hand "
                                  "frame and an F/T sensor frame");
    }
  }
}

hal::ft::Wrench HandContact::sensorWrench(Side side, const Eigen::VectorXd& q,
                                          const std::optional<ContactBody>& body, double* depth) {
  const Hand& hand = robot_.hands[static_cast<std::size_t>(side)];
  forwardKinematics(robot_, data_, Pose(), q);
  const Pose& sensor = data_.linkPose[static_cast<std::size_t>(hand.sensorLink)];
  const Eigen::Vector3d palm = pointPosition(data_, hand.link, Eigen::Vector3d::Zero());
  palm_[static_cast<std::size_t>(side)] = palm;

  // The hand's weight at its COG beyond the sensor.
  const Eigen::Vector3d cog = sensor * hand.cogBeyondSensor;
  Eigen::Vector3d force = hand.massBeyondSensor * kGravity;
  Eigen::Vector3d torque = (cog - sensor.p).cross(force);

  double d = 0.0;
  if (body) {
    const Eigen::Vector3d out = palm - body->center;
    const double r = out.norm();
    d = body->radius - r;
    if (d > 0.0 && r > 1e-9) {
      const Eigen::Vector3d f = body->stiffness * d * (out / r);  // pushes the palm out
      force += f;
      torque += (palm - sensor.p).cross(f);
    } else {
      d = 0.0;
    }
  }
  if (depth != nullptr) *depth = d;
  const Eigen::Vector3d fs = sensor.R.transpose() * force;
  const Eigen::Vector3d ts = sensor.R.transpose() * torque;
  return {fs.x(), fs.y(), fs.z(), ts.x(), ts.y(), ts.z()};
}

}  // namespace mimetic::plant
