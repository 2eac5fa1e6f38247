#pragma once
// The marker "software safety layer" of sec. 3.1: the marker controller omits invisible markers
// from the sum of eq. 3, but "incorrect marker labeling and the possibility that markers are
// detaching from the human ... must be treated by an additional software safety layer". This is
// that layer. Markers on the same rigid body keep their mutual distances, so per mocap frame:
//   - jump:         a marker moved more than jumpLimitM per frame interval since the previous
//                   frame it was seen in consecutively (a swap across bodies or a tracking
//                   glitch);
//   - inconsistent: its distances to the other visible markers of its body disagree with the
//                   reference distances by more than distanceToleranceM. The markers to blame
//                   are found greedily: repeatedly exclude the marker with the most
//                   inconsistent pairs (ties: the larger summed error, then the lower index)
//                   until no inconsistent pair is left among the rest. A detached marker breaks
//                   all of its pairs and is the only one excluded; two swapped markers both
//                   break theirs. A marker that had pairs checked but is left with no consistent
//                   partner (e.g. a body of two whose distance is wrong) is excluded too: which
//                   one is wrong cannot be told. A swap inside one body can be mis-attributed by
//                   distances alone; the jump test catches it when the two are further apart
//                   than jumpLimitM.
// A flagged marker is excluded and re-admitted after readmitFrames consecutive plausible frames.
// An invisible marker is "missing", never implausible, and keeps its exclusion state (an
// excluded marker's run of plausible frames restarts when it reappears). Markers with body
// kNoBody, or without a visible partner, are checked for jumps only.
//
// Reference distances are either given (setReferenceDistance / setReferencePose; giving any
// ends learning) or learned over the first learnFrames frames: a pair's reference is its mean
// distance over those of these frames in which both markers are visible and did not jump (the
// operator holds the calibration pose meanwhile); a pair never seen together stays unchecked.
// While learning, only the jump test applies.
//
// Lifecycle: construct (configure; may throw), set or learn references, check() per frame
// (real-time safe: noexcept, no allocation, O(pairs * excluded markers), at most 64 markers).

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>

namespace mimetic::firmware::supervisor {

inline constexpr std::size_t kMaxMarkers = 64;
inline constexpr std::uint8_t kNoBody = 0xFF;  ///< a marker on no rigid body with others
inline constexpr std::size_t kMaxMarkerPairs = kMaxMarkers * (kMaxMarkers - 1) / 2;

struct MarkerPlausibilityConfig {
  std::size_t markerCount = 0;  ///< 1..kMaxMarkers
  /// Rigid-body index per marker (any value < kNoBody), or kNoBody.
  std::array<std::uint8_t, kMaxMarkers> body{};
  double distanceToleranceM = 0.02;  ///< [m] > 0; allowed error of a pair distance
  double jumpLimitM = 0.10;          ///< [m] > 0; largest move between consecutive frames
  /// [s] > 0; the stream's frame interval. jumpLimitM holds per interval: two checked frames
  /// further apart (frames the loop did not take, a stalled sender) may be n intervals apart,
  /// and a marker may then move n times as far (a bound on speed, not on a frame's step).
  double framePeriodS = 0.01;
  std::uint32_t readmitFrames = 10;  ///< >= 1; plausible frames before re-admission (K)
  std::uint32_t learnFrames = 0;     ///< 0: references are given; else frames to learn from
};

/// Per-frame result; bit i = marker i. Bits at or above markerCount are zero.
struct ExclusionMask {
  std::uint64_t excluded = 0;      ///< do not use: implausible now or not yet re-admitted
  std::uint64_t implausible = 0;   ///< flagged in this frame (jumped | inconsistent)
  std::uint64_t jumped = 0;        ///< moved more than jumpLimitM (or a non-finite position)
  std::uint64_t inconsistent = 0;  ///< failed the rigid-body distance test
  std::uint64_t missing = 0;       ///< not visible (not implausible)
  std::uint64_t usable = 0;        ///< visible and not excluded

  bool isExcluded(std::size_t i) const noexcept { return ((excluded >> i) & 1U) != 0; }
  bool isUsable(std::size_t i) const noexcept { return ((usable >> i) & 1U) != 0; }
  std::size_t usableCount() const noexcept;
};

enum class PlausibilityStatus : std::uint8_t {
  Ok,
  Learning,  ///< still learning reference distances: only the jump test applied
  BadInput,  ///< null pointer or count != markerCount: every marker reported excluded
};
const char* toString(PlausibilityStatus s) noexcept;

class MarkerPlausibility {
 public:
  /// Configure. Throws std::invalid_argument with validate()'s text on a bad configuration.
  explicit MarkerPlausibility(const MarkerPlausibilityConfig& config);

  /// nullptr if `config` is valid, else a static text naming the bad field.
  static const char* validate(const MarkerPlausibilityConfig& config) noexcept;

  /// Sets the reference distance [m] of markers a and b. False (nothing changed) if they are not
  /// two distinct markers of the same body or d is not finite and >= 0. Not RT (setup).
  bool setReferenceDistance(std::size_t a, std::size_t b, double d) noexcept;
  /// Sets every pair's reference from a pose of all markers (e.g. the marker model's nominal
  /// positions) [m]. False if pose is null, count != markerCount or a position is not finite.
  bool setReferencePose(const Eigen::Vector3d* pose, std::size_t count) noexcept;

  /// Forgets the frame history (previous positions, exclusions, streaks); keeps references.
  void resetHistory() noexcept;
  /// Forgets the references and learns them again from the next learnFrames frames (only when
  /// configured to learn).
  void relearn() noexcept;

  /// Checks one mocap frame: `positions` [m] and `visible` for `count` markers (the positions of
  /// invisible markers are not read), `secondsSincePrevious` after the previous frame checked
  /// (its capture time; 0 or anything up to framePeriodS: one interval). Fills `out`.
  /// Real-time safe.
  PlausibilityStatus check(const Eigen::Vector3d* positions, const bool* visible, std::size_t count,
                           ExclusionMask& out, double secondsSincePrevious = 0.0) noexcept;

  bool learning() const noexcept { return learnRemaining_ > 0; }
  std::size_t pairCount() const noexcept { return pairCount_; }
  /// Reference distance of markers a and b [m], or a negative value if unknown / not a pair.
  double referenceDistance(std::size_t a, std::size_t b) const noexcept;
  /// Learned pairs whose distance varied by more than distanceToleranceM while learning (the
  /// calibration pose was not held or a marker was loose): relearn() advised.
  std::size_t unsteadyLearnedPairs() const noexcept { return unsteadyPairs_; }
  const MarkerPlausibilityConfig& config() const noexcept { return config_; }

 private:
  struct Pair {
    std::uint8_t a = 0;
    std::uint8_t b = 0;
    bool known = false;  ///< reference available
    double reference = 0.0;
    // learning accumulators
    double sum = 0.0;
    double min = 0.0;
    double max = 0.0;
    std::uint32_t samples = 0;
  };
  int findPair(std::size_t a, std::size_t b) const noexcept;
  void finishLearning() noexcept;

  MarkerPlausibilityConfig config_;
  std::array<Pair, kMaxMarkerPairs> pairs_{};
  std::size_t pairCount_ = 0;
  std::uint32_t learnRemaining_ = 0;
  std::size_t unsteadyPairs_ = 0;
  // Frame history.
  std::array<Eigen::Vector3d, kMaxMarkers> previous_{};
  std::uint64_t previousValid_ = 0;
  std::uint64_t excluded_ = 0;
  std::array<std::uint32_t, kMaxMarkers> streak_{};
  // Per-frame workspace.
  std::array<double, kMaxMarkerPairs> pairError_{};  ///< > tolerance: an inconsistent pair
  std::array<std::uint16_t, kMaxMarkers> badCount_{};
  std::array<std::uint16_t, kMaxMarkers> checkedCount_{};
  std::array<double, kMaxMarkers> errorSum_{};
};

}  // namespace mimetic::firmware::supervisor
