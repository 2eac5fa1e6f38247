#include "mimetic/firmware/daemon/simulation.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <ctime>
#include <optional>

#include "mimetic/firmware/rt/tick_clock.hpp"
#include "mimetic/hal/mocap_stream.hpp"
#include "mimetic/learning/interaction/paper_interactions.hpp"
#include "mimetic/learning/mocap/synthetic_human.hpp"

namespace mimetic::firmware::daemon {

namespace {

using mocap::Motion;

hal::can::InProcessEndpointConfig endpoint(const std::string& name) {
  hal::can::InProcessEndpointConfig c;
  c.name = name;
  // A bus's traffic is a few frames a cycle (3 RPDOs and a SYNC one way, 6 TPDOs the other) and
  // a heartbeat per drive every 100 ms: 128 frames hold 20 cycles, or a 1 s stall's heartbeats.
  // A ring much larger than that is cold when the loop comes back to a cell (1024 cells of 96
  // bytes, 24 queues: 2.3 MB streamed through the caches and the TLB every 340 ms).
  c.queueCapacity = 128;
  c.fd = false;
  return c;
}

// A chained interaction picks up its performance from its start, blended from the held pose:
// the hands draw back part of the way and rise again, as a person's do between two high fives.
// (Entered 0.3 s in, where the hands are already a third of the way up, a repeat held the hand
// up throughout: no observer could tell two interactions from one long hold.)
constexpr double kShortcutEntrySeconds = 0.0;

Eigen::Vector3d palmOf(const mocap::MarkerSet& set, const std::vector<Eigen::Vector3d>& p,
                       bool right) {
  const Eigen::Vector3d wrist =
      0.5 * (p[static_cast<std::size_t>(set.index(right ? "r_wrist_a" : "l_wrist_a"))] +
             p[static_cast<std::size_t>(set.index(right ? "r_wrist_b" : "l_wrist_b"))]);
  return wrist +
         0.6 * (p[static_cast<std::size_t>(set.index(right ? "r_hand" : "l_hand"))] - wrist);
}

}  // namespace

// ---- the robot ----

SimulatedRobot::SimulatedRobot(const hal::bus::CanConfig& can, const RobotModel& robot,
                               double initialOffsetRad)
    : robot_(robot), can_(can), base_(robot, robot.homePosture()) {
  for (const hal::bus::BusSpec& b : can_.buses) {
    buses_.push_back(std::make_unique<hal::can::InProcessBus>(b.name));
  }
  plant::PlantOptions o;
  o.robot = &robot;
  const Eigen::VectorXd home = robot.homePosture();
  for (const hal::bus::DriveSpec& d : can_.drives) {
    const int c = robot.coordinateIndex(d.joint);
    if (c < 0) continue;
    const Coordinate& j = robot.coordinates[static_cast<std::size_t>(c)];
    o.initialJointRad[d.joint] = std::clamp(home[c] + initialOffsetRad, j.lower, j.upper);
    if (j.velocity > 0.0) o.maxVelocityRadPerS[d.joint] = j.velocity;
  }
  plant_ = std::make_unique<plant::Plant>(
      can_,
      [this](const hal::bus::BusSpec& b) -> std::unique_ptr<hal::can::CanChannel> {
        for (std::size_t i = 0; i < can_.buses.size(); ++i) {
          if (can_.buses[i].name == b.name) {
            return std::make_unique<hal::can::InProcessChannel>(*buses_[i],
                                                                endpoint("plant-" + b.name));
          }
        }
        throw std::invalid_argument("no bus '" + b.name + "'");
      },
      o);
  contactStarts_.reserve(100000);
  contactPeaks_.reserve(100000);
}

SimulatedRobot::~SimulatedRobot() = default;

std::optional<Eigen::Vector3d> nearestPartnerPalm(const PartnerPalms& palms,
                                                  const Pose& worldToPlant,
                                                  const Eigen::Vector3d& robotPalm) noexcept {
  std::optional<Eigen::Vector3d> nearest;
  double best = 1e9;
  for (int h = 0; h < 2; ++h) {
    if (!palms.valid[static_cast<std::size_t>(h)]) continue;
    const Eigen::Vector3d c =
        worldToPlant * Eigen::Vector3d::Map(palms.p[static_cast<std::size_t>(h)].data());
    const double d = (c - robotPalm).norm();
    if (d < best) {
      best = d;
      nearest = c;
    }
  }
  return nearest;
}

hal::ChannelFactory SimulatedRobot::masterChannels() {
  return [this](const hal::bus::BusSpec& b) -> std::unique_ptr<hal::can::CanChannel> {
    for (std::size_t i = 0; i < can_.buses.size(); ++i) {
      if (can_.buses[i].name == b.name) {
        return std::make_unique<hal::can::InProcessChannel>(*buses_[i],
                                                            endpoint("master-" + b.name));
      }
    }
    throw std::invalid_argument("no bus '" + b.name + "'");
  };
}

void SimulatedRobot::step(std::int64_t nowNs) noexcept {
  // The partner's palms as the contact bodies (the plant works in the robot's base frame).
  std::uint64_t seq = partnerSeq_;
  if (partnerPalms_.readLatest(palms_, seq) && seq != partnerSeq_) {
    partnerSeq_ = seq;
    for (int side = 0; side < 2; ++side) {
      const std::string& wrist = side == 0 ? right_ : left_;
      const Eigen::Vector3d* palm = plant_->palm(wrist);
      std::optional<plant::ContactBody> nearest;
      if (palm != nullptr) {
        if (const auto c = nearestPartnerPalm(palms_, base_.inverse(), *palm)) {
          nearest = plant::ContactBody{*c, radius_, stiffness_};
        }
      }
      for (int h = 0; h < 2; ++h) {
        if (!palms_.valid[static_cast<std::size_t>(h)]) continue;
        const Eigen::Vector3d c =
            base_.inverse() * Eigen::Vector3d::Map(palms_.p[static_cast<std::size_t>(h)].data());
        const auto k = static_cast<std::size_t>(2 * side) + static_cast<std::size_t>(h);
        if (seenCenter_[k]) largestJump_ = std::max(largestJump_, (c - previousCenter_[k]).norm());
        previousCenter_[k] = c;
        seenCenter_[k] = true;
      }
      // Throws only for an unknown wrist, a plant without a robot or a bad sphere: none can
      // happen here (the names are the configuration's, the robot and sphere are fixed).
      plant_->setContactBody(wrist, nearest);
    }
  }
  plant_->poll(static_cast<std::uint64_t>(nowNs));
  if (const Eigen::VectorXd* q = plant_->jointPositions()) base_.update(*q);
  double deepest = 0.0;
  for (int side = 0; side < 2; ++side) {
    const double depth = plant_->contactDepth(side == 0 ? right_ : left_);
    deepest = std::max(deepest, depth);
    if (depth > peakDepth_) {
      peakDepth_ = depth;
      peakDepthNs_ = nowNs;
    }
  }
  const bool touching = deepest > 0.0;
  if (touching && !inContact_ && contactStarts_.size() < contactStarts_.capacity()) {
    contactStarts_.push_back(nowNs);  // reserved at construction: no allocation here
    contactPeaks_.push_back(deepest);
  } else if (touching && inContact_ && !contactPeaks_.empty()) {  // pushed with the start
    contactPeaks_.back() = std::max(contactPeaks_.back(), deepest);
  }
  inContact_ = touching;
  if (++steps_ % 5 == 0) {  // 10 ms: the partner looks at the robot's hands
    RobotPalms r;
    for (int side = 0; side < 2; ++side) {
      const Eigen::Vector3d* palm = plant_->palm(side == 0 ? right_ : left_);
      if (palm == nullptr) continue;
      Eigen::Vector3d::Map(r.p[static_cast<std::size_t>(side)].data()) = base_.pose() * *palm;
    }
    robotPalms_.publish(r);
  }
}

// ---- the partner ----

SimulatedPartner::SimulatedPartner(const mocap::MarkerSet& set, const PrimitiveReferences& refs,
                                   PartnerWorld& world, const PartnerOptions& options)
    : set_(set),
      refs_(refs),
      world_(world),
      options_(options),
      rng_(options.seed),
      socket_("127.0.0.1", 0) {
  actions_.reserve(4096);
}

SimulatedPartner::~SimulatedPartner() {
  stop();
}

void SimulatedPartner::start() {
  running_ = true;
  thread_ = std::thread([this] { run(); });
}

void SimulatedPartner::waitDoneUpTo(std::int64_t t) const noexcept {
  for (std::int64_t v = doneUpTo_.load(std::memory_order_acquire);
       v < t && running_.load(std::memory_order_relaxed);
       v = doneUpTo_.load(std::memory_order_acquire)) {
    doneUpTo_.wait(v, std::memory_order_acquire);
  }
}

void SimulatedPartner::stop() {
  running_ = false;
  doneUpTo_.fetch_add(1);  // wakes a waitDoneUpTo()
  doneUpTo_.notify_all();
  if (options_.virtualNow != nullptr) {
    options_.virtualNow->fetch_add(1);  // wakes the partner blocked on the clock
    options_.virtualNow->notify_all();
  }
  if (thread_.joinable()) thread_.join();
}

void SimulatedPartner::sendFrame(std::int64_t now, const std::vector<Eigen::Vector3d>& pos,
                                 const std::vector<std::uint8_t>& vis) {
  hal::MocapFrame f;
  f.sequence = sequence_++;
  f.captureTimeNs = static_cast<std::uint64_t>(now);
  f.count = static_cast<std::uint16_t>(std::min<std::size_t>(pos.size(), hal::kMaxStreamMarkers));
  for (std::uint16_t i = 0; i < f.count; ++i) {
    f.markers[i].id = i;
    f.markers[i].visible = vis[i] != 0;
    f.markers[i].x = static_cast<float>(pos[i].x());
    f.markers[i].y = static_cast<float>(pos[i].y());
    f.markers[i].z = static_cast<float>(pos[i].z());
  }
  std::array<std::byte, hal::kMaxMocapDatagram> buffer{};
  const std::size_t n = hal::encodeMocapFrame(f, buffer);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(options_.port);
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  std::error_code ec;
  socket_.sendTo(std::span<const std::byte>(buffer.data(), n), to, ec);
  if (!ec) ++sent_;
}

void SimulatedPartner::run() {
  const int markers = static_cast<int>(set_.markers.size());
  std::vector<Eigen::Vector3d> pos(static_cast<std::size_t>(markers), Eigen::Vector3d::Zero());
  std::vector<Eigen::Vector3d> local(pos.size(), Eigen::Vector3d::Zero());
  std::vector<Eigen::Vector3d> meetingPath;  // the meeting palms of the clip, frame by frame
  std::vector<std::uint8_t> vis(pos.size(), 0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto pick = [&](double lo, double hi) { return lo + (hi - lo) * unit(rng_); };
  // One person for the session (their body); each performance varies speed, amplitude, timing
  // and marker noise.
  const mocap::HumanBody body = mocap::randomSubject(Motion::HomePositioning, options_.seed).body;
  unsigned performance = options_.seed * 1000U;

  enum class Phase { Rest, Reach, Hold, Return };
  Phase phase = Phase::Rest;
  mocap::MarkerSequence clip, cleanClip;
  Pose place = refs_.primitives.front().partnerPlace, from = place, to = place;
  std::int64_t restStart = 0, restUntil = 0, holdStart = 0;
  double clipTime = 0.0;  // [s] into the performance (stops while holding)
  int holdFrame = 0;
  bool met = false;
  bool meetRight = true, meetLeft = false;  // the partner's hands that meet the robot's
  // The arms reaching for the robot's hands while holding theirs out (partner_arm_reach.hpp).
  ArmReachOptions reachOptions = options_.reach;
  reachOptions.meetDistance = options_.meetDistance;  // the one meet distance of the partner
  PartnerArmReach arms(set_, reachOptions);
  const auto reached = [&](int k) { return arms.offset(k); };
  std::vector<Eigen::Vector3d> blendFrom(pos.size(), Eigen::Vector3d::Zero());
  std::int64_t blendStart = -1;

  const auto planNext = [&](std::int64_t now) {
    restStart = now;
    // Chained interactions (short-cuts) follow one another without a rest; the first one
    // begins after one, so the partner has stepped to where it is done.
    const bool chained = options_.shortcuts && !actions_.empty();
    restUntil = now + static_cast<std::int64_t>(
                          (chained ? 0.0 : pick(options_.restMin, options_.restMax)) * 1e9);
    const Motion motion = interaction::startingMotions()[std::min(
        interaction::startingMotions().size() - 1,
        static_cast<std::size_t>(unit(rng_) *
                                 static_cast<double>(interaction::startingMotions().size())))];
    from = place;
    const PrimitiveReference& answer = refs_.primitives[static_cast<std::size_t>(
        interaction::motionLabel(interaction::cooperativeAnswer(motion)))];
    const Eigen::Vector3d offset(pick(-options_.placeJitter, options_.placeJitter),
                                 pick(-options_.placeJitter, options_.placeJitter), 0.0);
    mocap::SynthesisOptions o = mocap::randomSubject(motion, ++performance);
    o.body = body;
    o.variation.labelSwapProbability = 0.0;
    o.variation.placement = Pose();
    clip = mocap::synthesize(o, set_);
    o.variation.noise = 0.0;
    o.variation.occlusionRate = 0.0;
    cleanClip = mocap::synthesize(o, set_);  // the held and rest poses: a body holds still
    // Where the person holds their hands out for the robot: where the meeting hands hold still
    // away from home (meetingFrame, as the robot's references meet them), a high five's top.
    // Not the farthest reach towards the robot: a high five swings forward at chest height
    // before it rises, and held there it looked like a low request for 3 s.
    const bool left =
        motion == Motion::LeftHandHighFive || motion == Motion::LeftHandLowFiveRequest;
    const bool both = motion == Motion::HighTen || motion == Motion::LowTenRequest;
    meetRight = both || !left;
    meetLeft = both || left;
    meetingPath.clear();
    for (int f = 0; f < cleanClip.frameCount(); ++f) {
      for (int k = 0; k < markers; ++k)
        local[static_cast<std::size_t>(k)] = cleanClip.position(f, k);
      Eigen::Vector3d palms = Eigen::Vector3d::Zero();  // the middle of the meeting palms
      if (meetRight) palms += palmOf(set_, local, true);
      if (meetLeft) palms += palmOf(set_, local, false);
      meetingPath.push_back(both ? Eigen::Vector3d(0.5 * palms) : palms);
    }
    holdFrame = meetingFrame(meetingPath, cleanClip.rateHz);
    // A person steps to where the interaction works for their own body: their meeting palms
    // where the nominal partner's were (answer.partnerMeetingPalm), give or take the jitter.
    // Vertically that stands in for a tall person lowering their hand to the robot's (and a
    // short one raising it): held at the top, a tall partner's high ten was 0.34 m above the
    // robot's reach. Horizontally at most maxStepFromNominal from where the nominal partner
    // stood: placed by the palm alone, a short partner stood so close that its arms swung down
    // through the robot's resting hand (69 N).
    to = answer.partnerPlace;
    if (answer.partnerMeetingPalm.allFinite() && !meetingPath.empty()) {
      const Eigen::Vector3d own =
          answer.partnerMeetingPalm - to.R * meetingPath[static_cast<std::size_t>(holdFrame)];
      Eigen::Vector2d step = (own - to.p).head<2>();
      if (step.norm() > options_.maxStepFromNominal) {
        step *= options_.maxStepFromNominal / step.norm();
      }
      to.p.head<2>() += step;
      to.p.z() = own.z();
    }
    to.p += offset;
    // No step either: the symbolic layer's features are anchored on the last rest, and a body
    // that moves without resting reads as another motion (stepping during a chained reach:
    // 8 of 673 short-cuts answered). So a chain's palms stay where its first interaction was
    // done, and the later ones often beyond the robot's reach.
    if (chained) to = place;
    PartnerAction a;
    a.motion = motion;
    a.offset = offset;
    if (actions_.size() < actions_.capacity()) actions_.push_back(a);
  };

  const std::int64_t period = 10'000'000;  // 100 Hz
  const bool virtualTime = options_.virtualNow != nullptr;
  std::int64_t next = virtualTime ? options_.virtualNow->load() : rt::MonotonicClock{}.nowNs();
  planNext(next);
  std::uint64_t robotSeq = 0;
  RobotPalms robot, robotHome;
  bool haveRobotHome = false;
  while (running_.load(std::memory_order_relaxed)) {
    const std::int64_t now = next;
    world_.robotPalms().readLatest(robot, robotSeq);
    // Where the robot's hands rest (its first report): a person waits for or slows down to a
    // robot hand that is coming out to meet theirs, not for one hanging at the robot's side.
    if (!haveRobotHome && robotSeq > 0) {
      robotHome = robot;
      haveRobotHome = true;
    }
    const auto reaching = [&](int side) {
      const auto k = static_cast<std::size_t>(side);
      return haveRobotHome &&
             (Eigen::Vector3d::Map(robot.p[k].data()) - Eigen::Vector3d::Map(robotHome.p[k].data()))
                     .norm() > 0.10;
    };
    // The closest of the partner's palms (at frame f of seq, placed; left in pos) to a robot palm
    // that is reaching out [m]; 1e9 when none is.
    const auto closestToRobot = [&](const mocap::MarkerSequence& seq, int f) {
      for (int k = 0; k < markers; ++k)
        pos[static_cast<std::size_t>(k)] = place * seq.position(f, k) + reached(k);
      double closest = 1e9;
      for (int h = 0; h < 2; ++h) {
        for (int side = 0; side < 2; ++side) {
          if (!reaching(side)) continue;
          const Eigen::Vector3d robotPalm =
              Eigen::Vector3d::Map(robot.p[static_cast<std::size_t>(side)].data());
          closest = std::min(closest, (palmOf(set_, pos, h == 0) - robotPalm).norm());
        }
      }
      return closest;
    };
    // One period's reach towards the robot from the held pose in p, for the meeting palms.
    const auto reachTowardsRobot = [&](const std::vector<Eigen::Vector3d>& p) {
      std::array<std::optional<Eigen::Vector3d>, 2> robotPalms;
      for (int side = 0; side < 2; ++side) {
        if (reaching(side)) {
          robotPalms[static_cast<std::size_t>(side)] =
              Eigen::Vector3d::Map(robot.p[static_cast<std::size_t>(side)].data());
        }
      }
      arms.reachTowards({palmOf(set_, p, true), palmOf(set_, p, false)}, {meetRight, meetLeft},
                        robotPalms, static_cast<double>(period) * 1e-9);
    };
    const mocap::MarkerSequence* source = &cleanClip;
    int frame = 0;
    double frameTime = 0.0;  // the clip's frame with its fraction: a body moves between samples
    if (phase == Phase::Rest) {
      // Step to the next place over the first 1.5 s of the rest, hands down.
      const double s = std::clamp(static_cast<double>(now - restStart) * 1e-9 / 1.5, 0.0, 1.0);
      place.p = from.p + (s * s * (3.0 - 2.0 * s)) * (to.p - from.p);
      place.R = to.R;
      if (now >= restUntil) {
        phase = Phase::Reach;
        clipTime = 0.0;
        met = false;
        actions_.back().startNs = now;
      }
    }
    if (phase != Phase::Rest) {
      frame = std::min(static_cast<int>(clipTime * clip.rateHz), clip.frameCount() - 1);
      frameTime = clipTime * clip.rateHz;
      source = &clip;
      if (phase == Phase::Reach) {
        // Like a person meeting a hand, it stops reaching where the robot's palm already is;
        // not in the first half of the way there, where a robot palm still out from the last
        // interaction (a short-cut from a low five into a low ten) is not the one it reaches for.
        const double closest = closestToRobot(clip, frame);
        if (frame >= holdFrame ||
            (2 * frame >= holdFrame && closest < options_.meetDistance + 0.03)) {
          phase = Phase::Hold;
          arms.beginHold();
          holdStart = now;
          holdFrame = frame;
        }
      }
      if (phase == Phase::Hold) {
        frame = holdFrame;
        frameTime = frame;
        source = &cleanClip;
        const double closest = closestToRobot(cleanClip, holdFrame);
        if (closest < options_.meetDistance) met = true;
        // Until each meeting palm has touched the robot's, the person reaches to bring it
        // there (pos holds the held pose from closestToRobot): a person meets a hand where it
        // is. Not only until "met" (7 cm): a high ten's hands then stopped 7-12 cm apart.
        reachTowardsRobot(pos);
        // Released once the robot's hand has met it and drawn back, or after the timeout.
        if ((met && closest > 2.0 * options_.meetDistance) ||
            static_cast<double>(now - holdStart) * 1e-9 > options_.holdTimeout) {
          phase = Phase::Return;
          if (options_.shortcuts) {
            // A short-cut: straight from the held hands into the next interaction, without
            // returning home (blended over blendSeconds from the held pose).
            for (int k = 0; k < markers; ++k) {
              blendFrom[static_cast<std::size_t>(k)] =
                  place * cleanClip.position(holdFrame, k) + reached(k);
            }
            // The reach is in the held pose the blend starts from: drawn back with it, not at
            // reachSpeed after it (0.15 m/s, slower than any return a person makes).
            arms.release();
            actions_.back().endNs = now;
            actions_.back().heldForContact = met;
            planNext(now);
            phase = Phase::Reach;
            clipTime = kShortcutEntrySeconds;
            met = false;
            blendStart = now;
            actions_.back().startNs = now;
          }
        }
      } else {
        // Near the robot's palm a person slows down (hands meet, they do not collide): the
        // performance runs at down to 15 % of its speed within 5-15 cm of the robot's palm.
        const double closest = closestToRobot(clip, frame);
        const double pace = std::clamp((closest - 0.05) / 0.10, 0.15, 1.0);
        clipTime += pace * static_cast<double>(period) * 1e-9;
      }
      if (phase == Phase::Return && frame >= clip.frameCount() - 1) {
        actions_.back().endNs = now;
        actions_.back().heldForContact = met;
        phase = Phase::Rest;
        planNext(now);
        source = &cleanClip;
        frame = 0;
        frameTime = 0.0;
      }
    }
    if (phase != Phase::Hold) arms.withdraw(static_cast<double>(period) * 1e-9);
    PartnerPalms palms;
    const double blend = blendStart >= 0
                             ? static_cast<double>(now - blendStart) * 1e-9 / options_.blendSeconds
                             : 1.0;
    if (blend >= 1.0) blendStart = -1;
    for (int k = 0; k < markers; ++k) {
      vis[static_cast<std::size_t>(k)] = source->isVisible(frame, k) ? 1 : 0;
      // Between the clip's frames: slowed down near the robot's palm, a 100 Hz clip held at
      // one frame and then the next jumped its palm by up to 2.5 cm at once (into the robot's).
      pos[static_cast<std::size_t>(k)] = place * source->positionBetween(frameTime, k) + reached(k);
      if (blend < 1.0) {
        const double b = blend * blend * (3.0 - 2.0 * blend);
        pos[static_cast<std::size_t>(k)] =
            blendFrom[static_cast<std::size_t>(k)] +
            b * (pos[static_cast<std::size_t>(k)] - blendFrom[static_cast<std::size_t>(k)]);
      }
    }
    for (int h = 0; h < 2; ++h) {
      palms.valid[static_cast<std::size_t>(h)] = true;
      Eigen::Vector3d::Map(palms.p[static_cast<std::size_t>(h)].data()) = palmOf(set_, pos, h == 0);
    }
    world_.partnerPalms().publish(palms);
    sendFrame(now, pos, vis);
    next += period;
    if (virtualTime) {
      // Lock-step with the experiment's clock: this frame is done; wait for the next one's time.
      doneUpTo_.store(now, std::memory_order_release);
      doneUpTo_.notify_all();
      for (std::int64_t v = options_.virtualNow->load(std::memory_order_acquire);
           running_.load(std::memory_order_relaxed) && v < next;
           v = options_.virtualNow->load(std::memory_order_acquire)) {
        options_.virtualNow->wait(v, std::memory_order_acquire);
      }
    } else {
      const timespec ts{static_cast<time_t>(next / 1'000'000'000),
                        static_cast<long>(next % 1'000'000'000)};
      clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
    }
  }
}

}  // namespace mimetic::firmware::daemon
