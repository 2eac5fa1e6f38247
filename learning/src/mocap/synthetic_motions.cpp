// Joint trajectories of the 23 primitives. Values are joint angles of humanModel() [rad];
// the shapes follow the paper's descriptions (sec. 6.2, 6.4) and everyday gestures.
#include "synthetic_motions.hpp"

#include <algorithm>
#include <cmath>

namespace mimetic::mocap::synth {

namespace {

constexpr double kPi = 3.14159265358979323846;

double smooth(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}
// Rise over the first `r` of the phase, hold, fall over the last `r`.
double envelope(double s, double r = 0.25) {
  return smooth(s / r) * smooth((1.0 - s) / r);
}

// Joint offsets of one arm; `side` 0 right, 1 left (the axes are mirrored, so the same values
// give the mirrored motion).
void arm(BodyPose& p, int side, double flex, double abd, double rot, double elbow,
         double wrist = 0) {
  const std::size_t base = side == 0 ? kRFlex : kLFlex;
  p.q[base] += flex;
  p.q[base + 1] += abd;
  p.q[base + 2] += rot;
  p.q[base + 3] += elbow;
  p.q[base + 4] += wrist;
}

// Arms that hang under gravity when the trunk pitches by `trunkPitch`.
void hangingArms(BodyPose& p, double trunkPitch) {
  arm(p, 0, -0.8 * trunkPitch, 0, 0, 0);
  arm(p, 1, -0.8 * trunkPitch, 0, 0, 0);
}

void highFive(BodyPose& p, int side, double e) {
  arm(p, side, 2.4 * e, 0.2 * e, 0.0, 0.3 * e, -0.4 * e);
}

// The palm held up in front, waiting for the partner's slap. `turnOut` rotates the forearm
// out: one hand is offered to the side, two (the low ten) about shoulder width apart, where
// a partner's two-handed slap lands.
void lowFiveRequest(BodyPose& p, int side, double e, double turnOut = 0.7) {
  arm(p, side, 0.25 * e, 0.1 * e, -turnOut * e, 1.0 * e);
}

// Raise the hand, slap it down onto the partner's, return.
void lowFiveAnswer(BodyPose& p, int side, double s) {
  const double raise = smooth(s / 0.35);
  const double slap = smooth((s - 0.40) / 0.20);
  const double back = smooth((s - 0.70) / 0.30);
  const double k = 1.0 - back;
  arm(p, side, (1.7 * raise - 0.9 * slap) * k, 0.15 * raise * k, 0.3 * raise * k,
      (1.3 * raise - 0.8 * slap) * k, (0.5 * slap) * k);
}

}  // namespace

BodyPose homePose() {
  BodyPose p;
  p.q[kRElbow] = p.q[kLElbow] = 0.15;
  p.q[kRAbd] = p.q[kLAbd] = 0.08;
  return p;
}

BodyPose motionPose(Motion m, double s, double amplitude, double heightScale) {
  BodyPose p;  // offsets from home, scaled by amplitude at the end
  const double e = envelope(s);
  switch (m) {
    case Motion::DualArmCircle: {
      const double ee = envelope(s, 0.15);
      const double phi = 2.0 * kPi * 2.0 * s;  // two circles
      for (int side = 0; side < 2; ++side) {
        arm(p, side, ee * (1.3 + 0.75 * std::sin(phi)), ee * (0.5 + 0.45 * std::cos(phi)), 0,
            0.1 * ee);
      }
      break;
    }
    case Motion::LeaningBackward:
      p.q[kSpinePitch] = -0.35 * e;
      p.q[kNeckPitch] = -0.15 * e;
      p.pitch = -0.05 * e;
      hangingArms(p, -0.40 * e);
      break;
    case Motion::ForwardBow:
      p.q[kSpinePitch] = 0.65 * e;
      p.q[kNeckPitch] = 0.25 * e;
      p.pitch = 0.12 * e;
      p.dx = -0.04 * e;
      hangingArms(p, 0.77 * e);
      break;
    case Motion::ByeBye: {
      const double ee = envelope(s, 0.2);
      const double hold = envelope((s - 0.15) / 0.7, 0.1);
      const double wave = 0.35 * std::sin(2.0 * kPi * 5.0 * s) * hold;  // ~1.4 Hz at 3.5 s
      arm(p, 0, 0.25 * ee, 1.3 * ee, -1.3 * ee + wave, 1.6 * ee);
      break;
    }
    case Motion::LeaningLeft:
    case Motion::LeaningRight: {
      const double sign = m == Motion::LeaningLeft ? 1.0 : -1.0;
      p.q[kSpineRoll] = 0.30 * sign * e;
      p.roll = 0.05 * sign * e;
      // The arm on the lower side slides down the thigh, the other one rises a little.
      arm(p, m == Motion::LeaningLeft ? 1 : 0, 0, -0.1 * e, 0, 0);
      arm(p, m == Motion::LeaningLeft ? 0 : 1, 0, 0.15 * e, 0, 0.1 * e);
      break;
    }
    case Motion::LeftHandUpDown:
    case Motion::RightHandUpDown: {
      const double up = std::pow(std::sin(kPi * 2.0 * s), 2.0);  // two repetitions
      arm(p, m == Motion::RightHandUpDown ? 0 : 1, 2.7 * up, 0.1 * up, 0, 0.1 * up);
      break;
    }
    case Motion::Squat:
      p.dz = -0.35 * heightScale * e;
      p.pitch = 0.20 * e;
      p.dx = -0.08 * heightScale * e;
      p.q[kSpinePitch] = 0.25 * e;
      arm(p, 0, 1.45 * e, 0, 0, 0);
      arm(p, 1, 1.45 * e, 0, 0, 0);
      break;
    case Motion::RightHandPunch: {
      const double ee = envelope(s, 0.15);
      const double hit = std::pow(std::max(0.0, std::sin(2.0 * kPi * 3.0 * s)), 2.0) * ee;
      arm(p, 0, 0.6 * ee + 0.9 * hit, 0.1 * ee, 0.4 * ee - 0.4 * hit, 2.0 * ee - 1.9 * hit);
      arm(p, 1, 0.5 * ee, 0.1 * ee, 0.4 * ee, 1.9 * ee);
      p.q[kSpineYaw] = 0.15 * ee - 0.3 * hit;
      break;
    }
    case Motion::DualArm3BeatConducting: {
      const double ee = envelope(s, 0.15);
      const double mph = 2.0 * kPi * 2.0 * s;  // two bars of three beats
      const double down = 0.30 * std::cos(mph) + 0.10 * std::cos(3.0 * mph);
      const double out = 0.25 * std::sin(mph);
      for (int side = 0; side < 2; ++side)
        arm(p, side, ee * (0.9 + down), ee * (0.2 + out), 0, 1.0 * ee);
      break;
    }
    case Motion::HomePositioning: {
      // From the end pose of a typical interaction (arms raised, elbows bent) back home.
      const double k = 1.0 - smooth(s);
      arm(p, 0, 1.1 * k, 0.2 * k, -0.2 * k, 0.8 * k);
      arm(p, 1, 0.9 * k, 0.2 * k, -0.2 * k, 0.9 * k);
      break;
    }
    case Motion::HighTen:
      highFive(p, 0, e);
      highFive(p, 1, e);
      p.q[kSpinePitch] = 0.05 * e;
      break;
    case Motion::RightHandHighFive:
      highFive(p, 0, e);
      break;
    case Motion::LeftHandHighFive:
      highFive(p, 1, e);
      break;
    case Motion::LowTenRequest:
      lowFiveRequest(p, 0, e, 0.3);
      lowFiveRequest(p, 1, e, 0.3);
      p.q[kSpinePitch] = 0.10 * e;
      break;
    case Motion::LowTenAnswer:
      lowFiveAnswer(p, 0, s);
      lowFiveAnswer(p, 1, s);
      break;
    case Motion::RightHandLowFiveRequest:
      lowFiveRequest(p, 0, e);
      break;
    case Motion::RightHandLowFiveAnswer:
      lowFiveAnswer(p, 0, s);
      break;
    case Motion::LeftHandLowFiveRequest:
      lowFiveRequest(p, 1, e);
      break;
    case Motion::LeftHandLowFiveAnswer:
      lowFiveAnswer(p, 1, s);
      break;
    case Motion::FistHittingRequest:
      arm(p, 0, 1.35 * e, 0.05 * e, 0.3 * e, 0.5 * e);
      break;
    case Motion::FistHittingAnswer: {
      const double wind = smooth(s / 0.3);
      const double hit = smooth((s - 0.35) / 0.15);
      const double back = smooth((s - 0.7) / 0.3);
      const double k = 1.0 - back;
      arm(p, 0, (0.6 * wind + 0.8 * hit) * k, 0.05 * k * wind, 0.3 * k * wind,
          (1.9 * wind - 1.5 * hit) * k);
      break;
    }
  }
  BodyPose out = homePose();
  for (std::size_t j = 0; j < out.q.size(); ++j) out.q[j] += amplitude * p.q[j];
  out.dx = amplitude * p.dx;
  out.dz = amplitude * p.dz;
  out.pitch = amplitude * p.pitch;
  out.roll = amplitude * p.roll;
  return out;
}

}  // namespace mimetic::mocap::synth
