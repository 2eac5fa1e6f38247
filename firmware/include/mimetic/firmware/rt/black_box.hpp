#pragma once
// The black-box recorder: the loop records its state and commands every tick into a ring of
// the last N records, preallocated, and on a fault requests a dump. A non-real-time thread
// (the daemon's housekeeping thread calls BlackBoxWriter::serviceOnce()) then copies a
// consistent snapshot while the loop keeps recording, formats it as text and writes it to
// disk atomically. A flight recorder must be cheap when nothing goes wrong: record() is a
// copy into one slot and three atomic stores.
//
// Consistency without locks: each slot is a sequence lock. The writer marks the slot busy,
// stores the record as 64-bit atomic words, then stores the record's index; the reader keeps
// a copy only if it saw the same index before and after copying (else the loop overwrote it
// meanwhile, and it is dropped: it was the oldest).

#include <time.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "mimetic/firmware/rt/atomic_file.hpp"
#include "mimetic/firmware/rt/cache_line.hpp"
#include "mimetic/firmware/rt/spsc_ring.hpp"

namespace mimetic::firmware::rt {

/// A dump asked for by the loop.
struct DumpRequest {
  std::uint32_t reason = 0;       ///< caller's code (e.g. the supervisor's fault code)
  std::uint64_t recordIndex = 0;  ///< records written when asked (the newest was index - 1)
  std::int64_t monotonicNs = 0;   ///< CLOCK_MONOTONIC when asked, ns
};

/// Ring of the last N records. One thread (the loop) calls record() and requestDump(); one
/// non-real-time thread calls takeRequest() and snapshot(). Holds N * (sizeof(Record) + 8)
/// bytes or so inline: create it once at start-up (static storage or std::make_unique).
template <typename Record, std::size_t N>
class BlackBox {
  static_assert(N > 0);
  static_assert(std::is_trivially_copyable_v<Record> && std::is_default_constructible_v<Record>,
                "black-box records are copied as bytes");

 public:
  static constexpr std::size_t kCapacity = N;

  /// Loop thread. Stores `record` as the newest, overwriting the oldest once full. Wait-free;
  /// real-time safe.
  void record(const Record& record) noexcept {
    const std::uint64_t index = next_++;
    Slot& slot = slots_[index % N];
    slot.sequence.store(kBusy, std::memory_order_relaxed);
    std::atomic_thread_fence(std::memory_order_release);  // busy is seen before any new word
    std::array<std::uint64_t, kWords> words{};
    std::memcpy(words.data(), &record, sizeof(Record));
    for (std::size_t w = 0; w < kWords; ++w)
      slot.words[w].store(words[w], std::memory_order_relaxed);
    slot.sequence.store(index + 1, std::memory_order_release);
    recorded_.store(index + 1, std::memory_order_release);
  }

  /// Loop thread. Queues a dump with `reason`; false (and counted in droppedRequests()) if
  /// kMaxPendingDumps are already waiting. Wait-free; real-time safe.
  bool requestDump(std::uint32_t reason) noexcept {
    timespec now{};
    clock_gettime(CLOCK_MONOTONIC, &now);  // vDSO, no system call
    DumpRequest request;
    request.reason = reason;
    request.recordIndex = next_;
    request.monotonicNs = static_cast<std::int64_t>(now.tv_sec) * 1'000'000'000 + now.tv_nsec;
    if (requests_.tryPush(request)) return true;
    dropped_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }

  /// Records written so far (any thread). Real-time safe.
  std::uint64_t recorded() const noexcept { return recorded_.load(std::memory_order_acquire); }
  /// Dump requests refused because the queue was full (any thread). Real-time safe.
  std::uint64_t droppedRequests() const noexcept {
    return dropped_.load(std::memory_order_relaxed);
  }

  /// Reader thread. Takes the oldest pending dump request; false if none. Real-time safe.
  bool takeRequest(DumpRequest& out) noexcept { return requests_.tryPop(out); }

  /// Reader thread. Replaces `out` with the newest records, oldest first, contiguous and each
  /// one whole: the last N written when the call began, minus any the loop overwrote during the
  /// copy. Returns the index of out.front() (records are numbered 0, 1, ... from the first
  /// record()). Allocates: not real-time safe.
  std::uint64_t snapshot(std::vector<Record>& out) const {
    out.clear();
    out.reserve(N);
    const std::uint64_t end = recorded_.load(std::memory_order_acquire);
    const std::uint64_t begin = end > N ? end - N : 0;
    std::uint64_t first = begin;
    for (std::uint64_t index = begin; index < end; ++index) {
      Record copy;
      if (!tryCopy(index, copy)) {
        out.clear();  // overwritten: keep only the run of newer records after it
        first = index + 1;
        continue;
      }
      out.push_back(copy);
    }
    return first;
  }

 private:
  static constexpr std::size_t kWords = (sizeof(Record) + 7) / 8;
  static constexpr std::uint64_t kBusy = ~std::uint64_t{0};
  static constexpr std::size_t kMaxPendingDumps = 8;

  struct Slot {
    std::atomic<std::uint64_t> sequence{0};  // index + 1 of the record held; 0 empty; kBusy
    std::array<std::atomic<std::uint64_t>, kWords> words{};
  };

  bool tryCopy(std::uint64_t index, Record& out) const noexcept {
    const Slot& slot = slots_[index % N];
    const std::uint64_t before = slot.sequence.load(std::memory_order_acquire);
    if (before != index + 1) return false;
    std::array<std::uint64_t, kWords> words{};
    for (std::size_t w = 0; w < kWords; ++w)
      words[w] = slot.words[w].load(std::memory_order_relaxed);
    std::atomic_thread_fence(std::memory_order_acquire);  // the words are read before the recheck
    if (slot.sequence.load(std::memory_order_relaxed) != before) return false;
    std::memcpy(static_cast<void*>(&out), words.data(), sizeof(Record));  // trivially copyable
    return true;
  }

  // Everything the loop writes besides the slots shares one line; the request queue pads its
  // own indices apart.
  alignas(kCacheLineBytes) std::atomic<std::uint64_t> recorded_{0};
  std::atomic<std::uint64_t> dropped_{0};
  std::uint64_t next_ = 0;  // loop-private
  SpscRing<DumpRequest, kMaxPendingDumps> requests_;
  std::array<Slot, N> slots_{};
};

/// Where and how a BlackBoxWriter writes its files.
struct BlackBoxFileOptions {
  std::filesystem::path directory;      ///< must exist
  std::string filePrefix = "blackbox";  ///< files are <prefix>-<UTC time>-r<reason>-<index>.csv
  std::string columns;                  ///< CSV header of the formatter's fields, e.g. "t_ns,q0"
  /// Names a reason code in the header (e.g. the supervisor's fault names); empty: number only.
  std::function<std::string(std::uint32_t)> reasonName;
};

/// The first line of a dump file: "# mimetic <version> black box: reason <code> (<name>),
/// requested at record <index> (monotonic <ns> ns), written <UTC ISO 8601>, records
/// <first>..<last>". Not real-time safe.
std::string blackBoxHeaderLine(const DumpRequest& request, std::string_view reasonName,
                               std::uint64_t firstIndex, std::size_t records);
/// "<prefix>-<YYYYmmddTHHMMSSZ>-r<reason>-<recordIndex>.csv" for the current UTC time.
std::string blackBoxFileName(std::string_view prefix, const DumpRequest& request);

/// Turns a BlackBox's dump requests into files. Non-real-time: call serviceOnce() from a
/// housekeeping thread (every 100 ms or so; a request waits for it, the loop does not).
template <typename Record, std::size_t N>
class BlackBoxWriter {
 public:
  /// Appends one record's fields, comma-separated, without a newline.
  using Formatter = std::function<void(std::string& out, const Record& record)>;

  /// Keeps a reference to `box` (must outlive this). Not real-time safe.
  BlackBoxWriter(BlackBox<Record, N>& box, BlackBoxFileOptions options, Formatter formatter)
      : box_(box), options_(std::move(options)), formatter_(std::move(formatter)) {}

  /// Writes one file per pending request (a snapshot taken now: the newest N records, which
  /// include those recorded after the request) and returns how many. Each file: the header
  /// line, "index,<columns>", then one "<index>,<fields>" row per record, oldest first. A
  /// request is consumed even if writing fails. Throws std::system_error (writeFileAtomically).
  std::size_t serviceOnce() {
    std::size_t files = 0;
    DumpRequest request;
    while (box_.takeRequest(request)) {
      const std::uint64_t first = box_.snapshot(records_);
      const std::string name = options_.reasonName ? options_.reasonName(request.reason) : "";
      text_ = blackBoxHeaderLine(request, name, first, records_.size());
      text_ += "index,";
      text_ += options_.columns;
      text_ += '\n';
      for (std::size_t i = 0; i < records_.size(); ++i) {
        text_ += std::to_string(first + i);
        text_ += ',';
        formatter_(text_, records_[i]);
        text_ += '\n';
      }
      std::filesystem::path path =
          options_.directory / blackBoxFileName(options_.filePrefix, request);
      writeFileAtomically(path, text_);
      lastPath_ = std::move(path);
      ++files;
    }
    return files;
  }

  /// The file the last successful dump wrote; empty before the first.
  const std::filesystem::path& lastPath() const noexcept { return lastPath_; }

 private:
  BlackBox<Record, N>& box_;
  BlackBoxFileOptions options_;
  Formatter formatter_;
  std::vector<Record> records_;  // reused between dumps
  std::string text_;
  std::filesystem::path lastPath_;
};

}  // namespace mimetic::firmware::rt
