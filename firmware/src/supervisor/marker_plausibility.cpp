#include "mimetic/firmware/supervisor/marker_plausibility.hpp"

#include <bit>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace mimetic::firmware::supervisor {

namespace {

constexpr std::uint64_t bit(std::size_t i) noexcept {
  return 1ULL << i;
}

constexpr std::uint64_t lowBits(std::size_t n) noexcept {
  return n >= 64 ? ~0ULL : (bit(n) - 1ULL);
}

bool positiveFinite(double v) noexcept {
  return std::isfinite(v) && v > 0.0;
}

}  // namespace

std::size_t ExclusionMask::usableCount() const noexcept {
  return static_cast<std::size_t>(std::popcount(usable));
}

const char* toString(PlausibilityStatus s) noexcept {
  switch (s) {
    case PlausibilityStatus::Ok:
      return "Ok";
    case PlausibilityStatus::Learning:
      return "Learning";
    case PlausibilityStatus::BadInput:
      return "BadInput";
  }
  return "?";
}

const char* MarkerPlausibility::validate(const MarkerPlausibilityConfig& c) noexcept {
  if (c.markerCount < 1 || c.markerCount > kMaxMarkers) return "markerCount: expected 1..64";
  if (!positiveFinite(c.distanceToleranceM)) {
    return "distanceToleranceM: expected a finite value > 0 [m]";
  }
  if (!positiveFinite(c.jumpLimitM)) return "jumpLimitM: expected a finite value > 0 [m]";
  if (!positiveFinite(c.framePeriodS)) return "framePeriodS: expected a finite value > 0 [s]";
  if (c.readmitFrames < 1) return "readmitFrames: expected >= 1";
  return nullptr;
}

MarkerPlausibility::MarkerPlausibility(const MarkerPlausibilityConfig& config) : config_(config) {
  if (const char* error = validate(config)) throw std::invalid_argument(error);
  for (std::size_t a = 0; a < config.markerCount; ++a) {
    if (config.body[a] == kNoBody) continue;
    for (std::size_t b = a + 1; b < config.markerCount; ++b) {
      if (config.body[b] != config.body[a]) continue;
      Pair& p = pairs_[pairCount_++];
      p.a = static_cast<std::uint8_t>(a);
      p.b = static_cast<std::uint8_t>(b);
    }
  }
  learnRemaining_ = config.learnFrames;
  resetHistory();
}

int MarkerPlausibility::findPair(std::size_t a, std::size_t b) const noexcept {
  if (a > b) std::swap(a, b);
  for (std::size_t k = 0; k < pairCount_; ++k) {
    if (pairs_[k].a == a && pairs_[k].b == b) return static_cast<int>(k);
  }
  return -1;
}

bool MarkerPlausibility::setReferenceDistance(std::size_t a, std::size_t b, double d) noexcept {
  if (!std::isfinite(d) || d < 0.0) return false;
  const int k = findPair(a, b);
  if (k < 0) return false;
  Pair& p = pairs_[static_cast<std::size_t>(k)];
  p.reference = d;
  p.known = true;
  learnRemaining_ = 0;
  return true;
}

bool MarkerPlausibility::setReferencePose(const Eigen::Vector3d* pose, std::size_t count) noexcept {
  if (pose == nullptr || count != config_.markerCount) return false;
  for (std::size_t i = 0; i < count; ++i) {
    if (!pose[i].allFinite()) return false;
  }
  for (std::size_t k = 0; k < pairCount_; ++k) {
    Pair& p = pairs_[k];
    p.reference = (pose[p.a] - pose[p.b]).norm();
    p.known = true;
  }
  learnRemaining_ = 0;
  return true;
}

void MarkerPlausibility::resetHistory() noexcept {
  previousValid_ = 0;
  excluded_ = 0;
  // A marker starts admitted: its first frames are checked like any other.
  streak_.fill(config_.readmitFrames);
}

void MarkerPlausibility::relearn() noexcept {
  if (config_.learnFrames == 0) return;
  for (std::size_t k = 0; k < pairCount_; ++k) {
    Pair& p = pairs_[k];
    p.known = false;
    p.reference = p.sum = p.min = p.max = 0.0;
    p.samples = 0;
  }
  unsteadyPairs_ = 0;
  learnRemaining_ = config_.learnFrames;
  resetHistory();
}

double MarkerPlausibility::referenceDistance(std::size_t a, std::size_t b) const noexcept {
  const int k = findPair(a, b);
  if (k < 0 || !pairs_[static_cast<std::size_t>(k)].known) return -1.0;
  return pairs_[static_cast<std::size_t>(k)].reference;
}

void MarkerPlausibility::finishLearning() noexcept {
  unsteadyPairs_ = 0;
  for (std::size_t k = 0; k < pairCount_; ++k) {
    Pair& p = pairs_[k];
    if (p.samples == 0) continue;
    p.reference = p.sum / static_cast<double>(p.samples);
    p.known = true;
    if (p.max - p.min > config_.distanceToleranceM) ++unsteadyPairs_;
  }
}

PlausibilityStatus MarkerPlausibility::check(const Eigen::Vector3d* positions, const bool* visible,
                                             std::size_t count, ExclusionMask& out,
                                             double secondsSincePrevious) noexcept {
  out = ExclusionMask{};
  const std::size_t n = config_.markerCount;
  if (positions == nullptr || visible == nullptr || count != n) {
    out.excluded = lowBits(n);
    return PlausibilityStatus::BadInput;
  }

  // Visibility and the jump test, over as many frame intervals as lie between the two frames
  // (a NaN or negative gap counts as one).
  const double intervals = std::fmax(1.0, secondsSincePrevious / config_.framePeriodS);
  const double jumpLimit = config_.jumpLimitM * intervals;
  std::uint64_t seen = 0;
  std::uint64_t jumped = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!visible[i]) continue;
    seen |= bit(i);
    const Eigen::Vector3d& p = positions[i];
    // A non-finite position counts as a jump: it cannot be placed anywhere.
    const bool moved =
        (previousValid_ & bit(i)) != 0 && p.allFinite() && (p - previous_[i]).norm() > jumpLimit;
    if (!p.allFinite() || moved) jumped |= bit(i);
  }
  const std::uint64_t candidates = seen & ~jumped;
  const auto isCandidate = [candidates](std::size_t i) { return (candidates & bit(i)) != 0; };

  std::uint64_t inconsistent = 0;
  const bool learningFrame = learnRemaining_ > 0;
  if (learningFrame) {
    for (std::size_t k = 0; k < pairCount_; ++k) {
      Pair& p = pairs_[k];
      if (!isCandidate(p.a) || !isCandidate(p.b)) continue;
      const double d = (positions[p.a] - positions[p.b]).norm();
      p.min = p.samples == 0 ? d : std::fmin(p.min, d);
      p.max = p.samples == 0 ? d : std::fmax(p.max, d);
      p.sum += d;
      ++p.samples;
    }
    if (--learnRemaining_ == 0) finishLearning();
  } else {
    // Rigid-body distance test.
    for (std::size_t i = 0; i < n; ++i) {
      badCount_[i] = 0;
      checkedCount_[i] = 0;
      errorSum_[i] = 0.0;
    }
    for (std::size_t k = 0; k < pairCount_; ++k) {
      const Pair& p = pairs_[k];
      pairError_[k] = 0.0;
      if (!p.known || !isCandidate(p.a) || !isCandidate(p.b)) continue;
      const double error = std::fabs((positions[p.a] - positions[p.b]).norm() - p.reference);
      ++checkedCount_[p.a];
      ++checkedCount_[p.b];
      if (error > config_.distanceToleranceM) {
        pairError_[k] = error;
        ++badCount_[p.a];
        ++badCount_[p.b];
        errorSum_[p.a] += error;
        errorSum_[p.b] += error;
      }
    }
    // Greedy: blame the marker with the most inconsistent pairs until none is left.
    for (;;) {
      std::size_t worst = kMaxMarkers;
      for (std::size_t i = 0; i < n; ++i) {
        if (!isCandidate(i) || (inconsistent & bit(i)) != 0 || badCount_[i] == 0) continue;
        if (worst == kMaxMarkers || badCount_[i] > badCount_[worst] ||
            (badCount_[i] == badCount_[worst] && errorSum_[i] > errorSum_[worst])) {
          worst = i;
        }
      }
      if (worst == kMaxMarkers) break;
      inconsistent |= bit(worst);
      for (std::size_t k = 0; k < pairCount_; ++k) {
        const Pair& p = pairs_[k];
        if (pairError_[k] <= 0.0 || (p.a != worst && p.b != worst)) continue;
        const std::size_t other = p.a == worst ? p.b : p.a;
        --badCount_[other];
        errorSum_[other] -= pairError_[k];
        pairError_[k] = 0.0;
      }
      badCount_[worst] = 0;
    }
    // A checked marker left without a consistent partner cannot be vouched for.
    std::array<std::uint16_t, kMaxMarkers> good{};
    const std::uint64_t survivors = candidates & ~inconsistent;
    for (std::size_t k = 0; k < pairCount_; ++k) {
      const Pair& p = pairs_[k];
      if (!p.known || (survivors & bit(p.a)) == 0 || (survivors & bit(p.b)) == 0) continue;
      ++good[p.a];
      ++good[p.b];
    }
    for (std::size_t i = 0; i < n; ++i) {
      if ((survivors & bit(i)) != 0 && checkedCount_[i] > 0 && good[i] == 0) {
        inconsistent |= bit(i);
      }
    }
  }

  // Exclusion, re-admission and the history for the next frame's jump test.
  const std::uint64_t implausible = jumped | inconsistent;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint64_t b = bit(i);
    if ((seen & b) == 0) {
      if ((excluded_ & b) != 0) streak_[i] = 0;
      previousValid_ &= ~b;
      continue;
    }
    if ((implausible & b) != 0) {
      excluded_ |= b;
      streak_[i] = 0;
    } else {
      if (streak_[i] < config_.readmitFrames) ++streak_[i];
      if ((excluded_ & b) != 0 && streak_[i] >= config_.readmitFrames) excluded_ &= ~b;
    }
    if (positions[i].allFinite()) {
      previous_[i] = positions[i];
      previousValid_ |= b;
    } else {
      previousValid_ &= ~b;
    }
  }

  out.excluded = excluded_;
  out.implausible = implausible;
  out.jumped = jumped;
  out.inconsistent = inconsistent;
  out.missing = lowBits(n) & ~seen;
  out.usable = seen & ~excluded_;
  return learningFrame ? PlausibilityStatus::Learning : PlausibilityStatus::Ok;
}

}  // namespace mimetic::firmware::supervisor
