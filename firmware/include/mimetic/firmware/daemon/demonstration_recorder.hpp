#pragma once
// Teaching's demonstrations (sec. 4.3, learning by imitation): while the operator records
// (`record start` ... `record stop` in Teaching), the loop hands every mocap frame it accepts to
// this non-real-time thread through a lock-free ring; at the end of a demonstration the thread
// writes it as a C3D file (lab frame, the marker set's ids as labels), atomically
// (io/atomic_file.hpp), into its folder as demonstration-0001.c3d, -0002, ... Numbering
// continues after the newest file there, so nothing saved earlier is ever overwritten.
// `mimetic train motion --name NAME <folder>/demonstration-*.c3d` makes a primitive of them.

#include <array>
#include <atomic>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

#include "mimetic/firmware/rt/latest_value.hpp"
#include "mimetic/firmware/rt/spsc_ring.hpp"
#include "mimetic/hal/mocap_stream.hpp"
#include "mimetic/learning/mocap/marker_set.hpp"

namespace mimetic::firmware::daemon {

/// What the loop hands the recorder: a demonstration's start, its frames, its end.
struct RecorderItem {
  enum class Kind : std::uint8_t { Start, Frame, Stop };
  Kind kind = Kind::Frame;
  hal::MocapFrame frame{};  ///< Kind::Frame
};
using RecorderRing = rt::SpscRing<RecorderItem, 256>;  // 2.5 s of frames at 100 Hz

/// The recorder's state for the shell (rt::LatestValue: plain and fixed-size).
struct RecorderStatus {
  bool recording = false;
  std::uint32_t frames = 0;          ///< of the demonstration being recorded
  std::uint32_t saved = 0;           ///< demonstrations written since start
  std::uint32_t lastFrames = 0;      ///< frames in the newest saved one
  std::uint32_t cutFrames = 0;       ///< frames beyond maxSeconds, not kept (all demonstrations)
  std::array<char, 128> lastFile{};  ///< path of the newest saved one ("" none)
  std::array<char, 192> error{};     ///< why the last save failed ("" it did not)
};

struct DemonstrationRecorderOptions {
  std::string directory;         ///< created if missing
  double maxSeconds = 120.0;     ///< longer demonstrations are cut here (counted in cutFrames)
  double nominalRateHz = 100.0;  ///< for preallocation; the file's rate is measured
};

class DemonstrationRecorder {
 public:
  /// Preallocates maxSeconds of frames. Keeps references to `set` and `ring`. Throws
  /// std::filesystem::filesystem_error if the folder cannot be created. Not real-time code.
  DemonstrationRecorder(const mocap::MarkerSet& set, RecorderRing& ring,
                        const DemonstrationRecorderOptions& options);
  ~DemonstrationRecorder();
  DemonstrationRecorder(const DemonstrationRecorder&) = delete;
  DemonstrationRecorder& operator=(const DemonstrationRecorder&) = delete;

  void start();
  /// Ends the thread; a demonstration still open is saved first.
  void stop();
  /// Takes every waiting item (the thread's body; also for tests).
  void drain();
  /// Saves the open demonstration, if any (stop() and the daemon's shutdown).
  void finish();

  /// The newest status, for one reader thread (the shell). Real-time safe.
  RecorderStatus status() noexcept;
  /// The recorder thread's own status (after stop(), or from drain()'s thread).
  const RecorderStatus& ownStatus() const noexcept { return status_; }
  /// The file name the next demonstration gets.
  std::string nextFileName() const;

 private:
  void take(const RecorderItem& item);
  void save();
  void publish();

  // Largest alignment first (the mailbox's slots own cache lines), then by size.
  rt::LatestValue<RecorderStatus> published_;
  RecorderStatus status_;
  DemonstrationRecorderOptions options_;
  std::vector<float> positions_;  // capacity x markers x 3, lab frame [m]
  std::vector<std::uint8_t> visible_;
  std::vector<std::uint64_t> captureNs_;
  std::thread thread_;
  const mocap::MarkerSet& set_;
  RecorderRing& ring_;
  std::size_t capacity_ = 0;  // frames
  std::size_t frames_ = 0;
  int next_ = 1;
  std::atomic<bool> running_{false};
  bool open_ = false;
};

}  // namespace mimetic::firmware::daemon
