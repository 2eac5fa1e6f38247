// What FirmwareLoop's controller states do each tick (firmware_loop.hpp): the interaction (the
// decided primitive's markers, the partner's hands, the hand springs, the force back-off), the
// imitation of the live markers, SafeStop's compliant hold and the legs' balancing. The tick
// itself -- inputs, monitors, supervisor, drives, damping, telemetry -- is firmware_loop.cpp.
#include <algorithm>
#include <cmath>
#include <limits>

#include "loop_time.hpp"
#include "mimetic/firmware/daemon/firmware_loop.hpp"

namespace mimetic::firmware::daemon {

void FirmwareLoop::partnerHands(ContactInputs& in) noexcept {
  for (auto& p : in.partner) p.valid = false;
  if (!haveFrame_ || playing_ < 0) return;
  const PrimitiveReference& ref = parts_.references.primitives[static_cast<std::size_t>(playing_)];
  const double dt = havePrevious_ ? seconds(static_cast<std::int64_t>(frame_.captureTimeNs) -
                                            static_cast<std::int64_t>(previousFrame_.captureTimeNs))
                                  : 0.0;
  // The marker index of hand `hand`'s k-th marker (0, 1: wrist a, b; 2: hand).
  const auto handMarker = [&](int hand, int k) {
    const int slot = 3 * hand + k;
    return static_cast<std::size_t>(handMarkers_[static_cast<std::size_t>(slot)]);
  };
  const auto palmOf = [&](const std::array<Eigen::Vector3d, kMaxMarkers>& pos, int hand) {
    const auto id = [&](int k) { return handMarker(hand, k); };
    const Eigen::Vector3d wrist = 0.5 * (pos[id(0)] + pos[id(1)]);
    return Eigen::Vector3d(wrist + 0.6 * (pos[id(2)] - wrist));
  };
  for (int side = 0; side < 2; ++side) {
    const int hand = ref.partnerHand[static_cast<std::size_t>(side)];
    if (hand < 0) continue;
    bool usable = true, before = havePrevious_ && dt > 0.0;
    for (int k = 0; k < 3; ++k) {
      const std::size_t id = handMarker(hand, k);
      usable = usable && exclusion_.isUsable(id);
      before = before && previousVisible_[id];
    }
    if (!usable) continue;
    PartnerHand& p = in.partner[static_cast<std::size_t>(side)];
    p.palm = palmOf(markerPos_, hand);
    p.velocity = before ? Eigen::Vector3d((p.palm - palmOf(previousPos_, hand)) / dt)
                        : Eigen::Vector3d::Zero();
    p.wristA = markerPos_[handMarker(hand, 0)];
    p.wristB = markerPos_[handMarker(hand, 1)];
    p.valid = true;
  }
}

void FirmwareLoop::filterWrenches(ContactInputs& in) noexcept {
  for (int side = 0; side < 2; ++side) {
    const int s = sensorOfSide_[static_cast<std::size_t>(side)];
    WristWrench& w = in.measured[static_cast<std::size_t>(side)];
    if (s < 0) continue;
    const hal::ft::Wrench& f = parts_.io.wrench(static_cast<std::size_t>(s));
    // First-order low-pass (options_.ftCutoffHz): the contact loop through the drives' position
    // loops and the sensor's cycle of delay rings at contact otherwise (a bouncing palm).
    const double a =
        options_.ftCutoffHz > 0.0
            ? options_.periodS / (options_.periodS + 1.0 / (2.0 * M_PI * options_.ftCutoffHz))
            : 1.0;
    w.force += a * (Eigen::Vector3d(f[0], f[1], f[2]) - w.force);
    w.torque += a * (Eigen::Vector3d(f[3], f[4], f[5]) - w.torque);
  }
}

double FirmwareLoop::largestWristForce() const noexcept {
  return std::max(contact_.externalTorque().externalWrench(Side::Right).head<3>().norm(),
                  contact_.externalTorque().externalWrench(Side::Left).head<3>().norm());
}

void FirmwareLoop::imitate(std::int64_t now) noexcept {
  // Direct marker control (sec. 3): each robot marker's spring pulls it to the person's
  // corresponding marker, mapped onto the robot (control/marker_retargeting.hpp). The map is
  // calibrated on the first frame of the mode where the person's base markers are usable; until
  // then the robot holds its posture. Markers the safety layer excludes get no spring.
  ContactInputs& in = contactIn_;
  in.reshape = false;
  in.compliant = supervisor_.commands().softImpedance;  // stiff in Imitation, soft in Teaching
  for (auto& p : in.partner) p.valid = false;
  in.expectedDistance = {1e9, 1e9};
  filterWrenches(in);
  const std::vector<int>& setIndex = calibrator_->setIndex();
  for (std::size_t k = 0; k < humanSet_.size(); ++k) {
    humanSet_[k] = k < kMaxMarkers && haveFrame_ && exclusion_.isUsable(k)
                       ? markerPos_[k]
                       : Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  }
  if (!calibrated_ && haveFrame_ && calibrator_->calibrate(humanSet_, retargeting_)) {
    calibrated_ = true;
    imitationStartNs_ = now;
  }
  lastForce_ = 0.0;
  if (!calibrated_) return;
  const double e = std::clamp(seconds(now - imitationStartNs_) / options_.engageSeconds, 0.0, 1.0);
  const double blend = e * e * (3.0 - 2.0 * e);
  for (std::size_t i = 0; i < setIndex.size(); ++i) {
    const Eigen::Vector3d& p = humanSet_[static_cast<std::size_t>(setIndex[i])];
    const bool usable = p.allFinite();
    visible_[i] = usable ? 1 : 0;
    if (!usable) continue;
    const auto col = static_cast<Eigen::Index>(i);
    targets_.col(col) =
        startMarkers_.col(col) + blend * (retargeting_.target(i, p) - startMarkers_.col(col));
  }
  contact_.step(targets_, visible_, in, options_.periodS);
  qTarget_ = contact_.commanded();
  balance();
  lastForce_ = largestWristForce();
}

void FirmwareLoop::balance() noexcept {
  // The legs of q_c from the balancer (sec. 3.2): the marker controller's base orientation and
  // height, both soles fixed where they stood, the COG over their midpoint. Reset on the first
  // tick of a marker mode or primitive, from the posture the robot stands in then.
  if (!balancer_) return;
  BalanceStats& b = balanceStats_;
  if (!balancing_) {
    qBalanced_ = qTarget_;
    // At the base these legs stand the soles in (a primitive may begin before homing has
    // brought the legs home): at base0_, bent legs put the soles, and so the COG target, up to
    // 0.3 m from where they are, and balancing walked the base off after them.
    standing_->update(qBalanced_);
    balancer_->reset(qBalanced_, standing_->pose());
    balancing_ = true;
    balancedTicks_ = 0;
    b.initialCogErrorM =
        std::max(b.initialCogErrorM, (balancer_->cog() - balancer_->cogTarget()).head<2>().norm());
  }
  balanceRequest_ = balanceRequestOf(contact_.equilibrium());
  // The balancer integrates the legs: they carry over from its last tick, the upper body is
  // this tick's q_c.
  for (const int j : parts_.robot.upperBody) qBalanced_[j] = qTarget_[j];
  const BalanceStatus status =
      balancer_->update(qBalanced_, contact_.commandedRate(), balanceRequest_, options_.periodS);
  for (const Leg& leg : parts_.robot.legs) {
    for (const int j : leg.coordinates) qTarget_[j] = qBalanced_[j];
  }
  ++b.ticks;
  if (status == BalanceStatus::LegLimit || status == BalanceStatus::LegSingular) ++b.refused;
  if (status == BalanceStatus::RequestClamped || status == BalanceStatus::BaseMotionDropped) {
    ++b.clamped;
  }
  const KinematicsData& k = balancer_->kinematics();
  for (int side = 0; side < 2; ++side) {
    const Leg& leg = parts_.robot.legs[static_cast<std::size_t>(side)];
    b.maxSoleDriftM =
        std::max(b.maxSoleDriftM, (k.linkPose[static_cast<std::size_t>(leg.soleLink)].p -
                                   balancer_->sole(static_cast<Side>(side)).p)
                                      .norm());
  }
  // The COG starts where the posture has it (initialCogErrorM) and converges at cogGain; the
  // tracking error counts after that first approach (0.2 s).
  if (static_cast<double>(++balancedTicks_) * options_.periodS > 0.2) {
    b.maxCogErrorM =
        std::max(b.maxCogErrorM, (balancer_->cog() - balancer_->cogTarget()).head<2>().norm());
  }
}

void FirmwareLoop::compliantHold() noexcept {
  // SafeStop and the controlled stop hold the posture they began in with the soft impedance
  // (sec. 5.1): a person pushing the arm moves it by what the bounded torque of eq. 7 allows,
  // and it returns when released. Only with sensors tared this session (a mode with contact
  // ran): an untared reading holds the hands' weight, which would deflect the arm.
  ContactInputs& in = contactIn_;
  in.reshape = false;
  in.compliant = tared_ && supervisor_.commands().softImpedance;
  for (auto& p : in.partner) p.valid = false;
  in.expectedDistance = {1e9, 1e9};
  filterWrenches(in);
  contact_.step(holdMarkers_, holdVisible_, in, options_.periodS);
  qTarget_ = contact_.commanded();
  lastForce_ = largestWristForce();
}

void FirmwareLoop::startPrimitive(const Decision& d, std::int64_t now) noexcept {
  const bool revision = playing_ >= 0 && !performed_.empty();
  playing_ = d.robotLabel;
  playStartNs_ = now;
  settling_ = false;
  // Blend from where the robot's markers are now into the primitive's targets.
  forwardKinematics(parts_.robot, kin_, contact_.equilibrium().base, contact_.commanded());
  computeMarkerPositions(parts_.robot, kin_);
  startMarkers_ = kin_.markerPosition;
  if (revision) {
    PerformedPrimitive& p = performed_.back();  // the same interaction, a corrected answer
    p.robotLabel = d.robotLabel;
    p.interaction = d.interaction;
    ++p.revisions;
  } else if (performed_.size() < performed_.capacity()) {
    PerformedPrimitive p;
    p.robotLabel = d.robotLabel;
    p.interaction = d.interaction;
    p.decidedAtNs = d.decidedAtNs;
    p.partnerStartNs = d.partnerStartNs;
    p.receivedAtNs = now;
    performed_.push_back(p);
  }
}

void FirmwareLoop::interaction(std::int64_t now) noexcept {
  // A new decision starts the robot's primitive, unless one is being performed.
  const Decision* latest = parts_.decisions.latest(decisionSeq_);
  if (latest != nullptr) decision_ = *latest;
  const int home = 0;  // Home Positioning's label (interactionMotions() order)
  const bool fresh = decision_.kind == Decision::Kind::Act &&
                     decision_.decisionId != lastDecisionId_ && decision_.robotLabel > home &&
                     decision_.robotLabel < static_cast<int>(parts_.references.primitives.size());
  // A revised decision early in a primitive (the recognizer read the partner's onset wrongly
  // and corrected itself) switches to the new primitive, blending from where the robot is.
  const bool early = playing_ >= 0 && seconds(now - playStartNs_) < options_.revisionSeconds;
  // A revision of the interaction being answered, or the partner's next one, chained without
  // returning home (sec. 6.4's short-cuts): the next when its segment begins well after this
  // one's (a revision may move the start by a misread onset; no interaction motion is shorter
  // than 2.5 s).
  constexpr double kNextInteractionSeconds = 1.5;
  const bool nextSegment = playing_ >= 0 && !performed_.empty() &&
                           seconds(decision_.partnerStartNs - performed_.back().partnerStartNs) >
                               kNextInteractionSeconds;
  if (fresh && (playing_ < 0 || (early && !nextSegment && decision_.robotLabel != playing_))) {
    lastDecisionId_ = decision_.decisionId;
    startPrimitive(decision_, now);
  } else if (fresh) {
    // Too late to change course: this primitive is finished first; the next interaction's
    // answer follows it straight away, the revisions of this one are dropped.
    lastDecisionId_ = decision_.decisionId;
    if (nextSegment) {
      queued_ = decision_;
      haveQueued_ = true;
    }
  }
  ContactInputs& in = contactIn_;
  in.reshape = true;
  in.compliant = supervisor_.commands().softImpedance;
  filterWrenches(in);
  if (playing_ >= 0) {
    const PrimitiveReference& ref =
        parts_.references.primitives[static_cast<std::size_t>(playing_)];
    const double t = seconds(now - playStartNs_);
    ref.targetsAt(t, targets_, visible_);
    const double e = std::clamp(t / options_.engageSeconds, 0.0, 1.0);
    const double blend = e * e * (3.0 - 2.0 * e);
    for (Eigen::Index i = 0; i < targets_.cols(); ++i) {
      targets_.col(i) = startMarkers_.col(i) + blend * (targets_.col(i) - startMarkers_.col(i));
    }
    partnerHands(in);
    // The partner's hand is met relative to the base where the legs hold it (their odometry
    // on the measured joints; the drives lag the balancer's legs by up to 0.07 rad).
    standing_->update(qMeasured_);
    in.haveRealBase = true;
    in.realBase = standing_->pose();
    for (int side = 0; side < 2; ++side) {
      const auto k = static_cast<std::size_t>(side);
      const double force =
          contact_.externalTorque().externalWrench(static_cast<Side>(side)).head<3>().norm();
      if (!backingOff_[k] && force > 0.5 * options_.forceLimitN) {
        backingOff_[k] = true;
        ++backoffs_;
      } else if (backingOff_[k] && force < 0.25 * options_.forceLimitN) {
        backingOff_[k] = false;
      }
      in.expectedDistance[k] =
          backingOff_[k] ? 1e9 : ref.expectedDistance(static_cast<Side>(side), t);
    }
    contact_.step(targets_, visible_, in, options_.periodS);
    qTarget_ = contact_.commanded();
    balance();
    // The contact force: the wrists' readings less the hands' own weight (sec. 5.1's estimate).
    lastForce_ = largestWristForce();
    // What the session reports: contact felt by the wrists, how close the palms came.
    PerformedPrimitive& p = performed_.back();
    // Contact: the wrists feel the partner while a hand spring pulls the hand to its palm
    // (the hands' own dynamics alone stay under the threshold).
    const double delta = std::max(contact_.delta(Side::Right), contact_.delta(Side::Left));
    if (lastForce_ > options_.contactForceN && delta > 0.5) p.contact = true;
    p.peakForceN = std::max(p.peakForceN, lastForce_);
    for (int side = 0; side < 2; ++side) {
      if (!in.partner[static_cast<std::size_t>(side)].valid) continue;
      const Hand& h = parts_.robot.hands[static_cast<std::size_t>(side)];
      const Eigen::Vector3d palm =
          in.realBase * standing_->kinematics().linkPose[static_cast<std::size_t>(h.link)].p;
      const double d = (palm - in.partner[static_cast<std::size_t>(side)].palm).norm();
      p.closestPalmM = std::min(p.closestPalmM, d);
    }
    if (t > ref.duration()) {
      playing_ = -1;
      if (haveQueued_) {
        haveQueued_ = false;
        startPrimitive(queued_, now);  // blends from where this one ended; the legs balance on
      } else {
        settling_ = true;
        balancing_ = false;  // homing brings the legs home too
        planHoming(qTarget_, now);
      }
    }
    return;
  }
  lastForce_ = 0.0;
  const bool settling = settling_;
  if (settling) {
    homing_.sample(seconds(now - homingStartNs_), qTarget_);
    if (seconds(now - homingStartNs_) > homing_.duration()) settling_ = false;
  }
  // The partner's action has begun and the decision is a few frames away.
  const bool warm = options_.warmPendingPrimitive && decision_.kind == Decision::Kind::Pending;
  if (warm) keepPrimitiveWarm();
  if (settling || warm) {
    contact_.reset(qTarget_, base0_);
    contact_.markerController().setDamping(damping_);
  }
}

void FirmwareLoop::keepPrimitiveWarm() noexcept {
  // Beyond the paper, for the tick's timing: while a decision is pending, the tick does a
  // primitive's work on the held posture and drops the results (the caller resets the contact
  // controller; the balancer is reset when the primitive starts). Without it the first tick of
  // a primitive found the controllers' data evicted by seconds of idle ticks, the simulated
  // world and the host: 45-105 us against 17 for a primitive's other ticks; seven such ticks a
  // minute made a quarter of those above the compute p99.9 of 60 s sessions (now 22-37 us).
  // Done in every idle tick instead, it made all ticks as long as a primitive's and the p99.9
  // worse.
  ++warmTicks_;
  for (const PrimitiveReference& ref : parts_.references.primitives) {
    ref.targetsAt(0.0, warmTargets_, warmVisible_);  // where each primitive's targets begin
  }
  forwardKinematics(parts_.robot, kin_, contact_.equilibrium().base, qTarget_);  // startPrimitive
  computeMarkerPositions(parts_.robot, kin_);
  warmTargets_ = kin_.markerPosition;  // the springs at rest: the posture holds
  std::fill(warmVisible_.begin(), warmVisible_.end(), std::uint8_t{1});
  ContactInputs& in = contactIn_;
  for (auto& p : in.partner) p.valid = false;
  in.expectedDistance = {1e9, 1e9};
  standing_->update(qMeasured_);
  in.haveRealBase = true;
  in.realBase = standing_->pose();
  contact_.step(warmTargets_, warmVisible_, in, options_.periodS);
  if (!balancer_) return;
  warmQ_ = contact_.commanded();
  standing_->update(warmQ_);
  balancer_->reset(warmQ_, standing_->pose());
  balancer_->update(warmQ_, contact_.commandedRate(), balanceRequestOf(contact_.equilibrium()),
                    options_.periodS);
}

}  // namespace mimetic::firmware::daemon
