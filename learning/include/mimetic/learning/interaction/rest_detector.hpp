#pragma once
// Rest between interactions: the person stands still with the hands down by the body. The
// motion primitives model motions, and a held pose is none of them (the windowed recognizer
// then reports whichever model explains stillness least badly: measured, a held rest pose reads
// as Right Hand Low Five Answer). Rest is Home Positioning for the interaction layer, so the
// robot holds home while the person rests.
//
// Still: over the last `window` frames every observed upper-body coordinate (in the person's
// base frame, the 67-D feature of sec. 4.3) stays within `stillRange`. Hands down: both hand
// markers at least `handsBelowShoulders` below the shoulders and within `handsNearBody` of the
// base horizontally (a held low five or low ten is still too, but its hand is forward).
// update() is real-time safe after construction (a fixed ring buffer).

#include <cstdint>
#include <vector>

#include "mimetic/learning/mocap/marker_set.hpp"

namespace mimetic::interaction {

struct RestOptions {
  int window = 30;                   ///< frames (0.3 s at 100 Hz)
  double stillRange = 0.03;          ///< [m]: 2 mm marker noise spans about 8 mm over 30 frames
  double handsBelowShoulders = 0.3;  ///< [m]
  /// [m] horizontal distance of each hand from the base: a tall, broad person's hands hang
  /// 0.30 m from it (test_rest_detector: 40 synthetic people, 1.55-1.90 m).
  double handsNearBody = 0.4;
  /// [m] how far in front of the base (its x) a resting hand may be: a held low five or low ten
  /// request is still and low too, but its hand is held out in front (measured: rest 0.0-0.1 m).
  double handsForward = 0.15;
};

class RestDetector {
 public:
  /// Throws std::invalid_argument when the set lacks r_hand, l_hand, r_shoulder or l_shoulder
  /// among its upper-body markers, or the options are not positive.
  explicit RestDetector(const mocap::MarkerSet& set, const RestOptions& options = {});

  /// One 67-D feature frame (values, mask: non-zero = observed; null = all). Returns whether the
  /// person is at rest now. Real-time safe.
  bool update(const double* values, const std::uint8_t* mask) noexcept;
  void reset() noexcept;
  bool atRest() const noexcept { return rest_; }

 private:
  RestOptions options_;
  int dims_ = 0;
  int rh_ = 0, lh_ = 0, rs_ = 0, ls_ = 0;  // feature offsets of the markers' x coordinates
  std::vector<double> ring_;               // window x dims, NaN where unobserved
  int filled_ = 0, next_ = 0;
  bool rest_ = false;
};

}  // namespace mimetic::interaction
