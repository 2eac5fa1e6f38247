#pragma once
// The return of a raised hand between two chained interactions (short-cuts, sec. 6.4): after an
// interaction a person who does not go home still draws the hand back before the next. The rest
// detector never fires then (the hands are not still and down), so a second high five straight
// after the first read as one long high five, and the robot answered only the first (measured:
// 28 of the 48 unanswered short-cuts of a 17-minute run were such repeats).
//
// Each hand's extension is its distance from where it hangs (under the shoulder, `hangBelow`,
// in the person's base frame of the 67-D feature). A hand is returning while it moves back
// (faster than `minSpeed`) and has come back `minDrop` from the farthest it reached since its
// last return (at least `minPeak` out). A return is Home Positioning for the interaction layer:
// the paper's primitive for going back, which ends the tracker's segment. update() is real-time
// safe after construction (fixed buffers).

#include <array>
#include <cstdint>

#include "mimetic/learning/mocap/marker_set.hpp"

namespace mimetic::interaction {

struct ReturnOptions {
  double hangBelow = 0.55;  ///< [m] the hanging hand under its shoulder
  double minPeak = 0.30;    ///< [m] a hand this far out was raised for an interaction
  double minDrop = 0.12;    ///< [m] back from its farthest: a return, not a wobble at the hold
  /// [m/s] moving back at least this fast (over `speedFrames`): faster than the simulated
  /// partner reaches for a robot hand at the hold (0.15 m/s), slower than a return.
  double minSpeed = 0.25;
  int speedFrames = 10;  ///< frames (0.1 s at 100 Hz)
  /// Frames a return lasts at least (1.0 s at 100 Hz): the motion recognizer's window
  /// (MotionLibraryOptions::kDefaultWindow, 100 frames). Shorter, the window still held the last
  /// interaction's hold when the next motion's onset was judged: a fist rising straight after
  /// a right high five read as another high five for 0.5 s, and was answered as one. The
  /// interaction layer needs 3 symbolic frames of Home to end a segment (homeFramesToRest, 10
  /// Hz); a quick return takes 0.2-0.3 s. Short-cut experiments, cooperative answers (seeds
  /// 1-3 / held-out 4-6): 675 of 724 / 673 of 719 at 40 frames, 669 of 720 at 80, 672 of 708 /
  /// 659 of 701 at 100, 663 of 700 at 120, 656 of 693 at 150; without short-cuts unchanged.
  int minFrames = 100;
  double rateHz = 100.0;  ///< the feature rate
};

class ReturnDetector {
 public:
  /// Throws std::invalid_argument when the set lacks r_hand, l_hand, r_shoulder or l_shoulder
  /// among its upper-body markers, or the options are not positive.
  explicit ReturnDetector(const mocap::MarkerSet& set, const ReturnOptions& options = {});

  /// One 67-D feature frame (values, mask: non-zero = observed; null = all). Returns whether a
  /// hand is returning now. Real-time safe.
  bool update(const double* values, const std::uint8_t* mask) noexcept;
  /// At rest: the next raise starts from here.
  void reset() noexcept;
  bool returning() const noexcept { return returning_; }

 private:
  static constexpr int kMaxSpeedFrames = 64;
  struct Hand {
    int hand = 0, shoulder = 0;  // feature offsets of the markers' x coordinates
    double peak = 0.0;           // farthest out since the last return [m]
    bool returned = false;       // this raise's return was seen: the next raise starts anew
    std::array<double, kMaxSpeedFrames> history{};  // extension, a ring of speedFrames
  };
  ReturnOptions options_;
  std::array<Hand, 2> hands_{};
  int filled_ = 0, next_ = 0;
  int holding_ = 0;  // frames the current return still lasts at least
  bool returning_ = false;
};

}  // namespace mimetic::interaction
