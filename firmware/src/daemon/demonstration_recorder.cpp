#include "mimetic/firmware/daemon/demonstration_recorder.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "mimetic/learning/io/atomic_file.hpp"
#include "mimetic/learning/mocap/c3d.hpp"

namespace mimetic::firmware::daemon {

namespace fs = std::filesystem;

namespace {

constexpr const char* kPrefix = "demonstration-";
constexpr const char* kSuffix = ".c3d";

// The number in "demonstration-0042.c3d"; 0 for any other name.
int numberOf(const std::string& name) {
  const std::string prefix = kPrefix, suffix = kSuffix;
  if (name.size() <= prefix.size() + suffix.size() || name.rfind(prefix, 0) != 0 ||
      name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) {
    return 0;
  }
  const std::string digits =
      name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
  if (digits.empty() || !std::all_of(digits.begin(), digits.end(), ::isdigit)) return 0;
  return digits.size() > 9 ? 0 : std::stoi(digits);
}

template <std::size_t N>
void copyText(std::array<char, N>& out, const std::string& text) {
  std::snprintf(out.data(), N, "%s", text.c_str());
}

}  // namespace

DemonstrationRecorder::DemonstrationRecorder(const mocap::MarkerSet& set, RecorderRing& ring,
                                             const DemonstrationRecorderOptions& options)
    : options_(options), set_(set), ring_(ring) {
  fs::create_directories(options_.directory);
  removeStaleTemporaries(options_.directory);
  for (const fs::directory_entry& e : fs::directory_iterator(options_.directory))
    next_ = std::max(next_, numberOf(e.path().filename().string()) + 1);
  capacity_ = static_cast<std::size_t>(
      std::ceil(options_.maxSeconds * std::max(options_.nominalRateHz, 1.0)));
  const std::size_t markers = set_.markers.size();
  positions_.resize(capacity_ * markers * 3);
  visible_.resize(capacity_ * markers);
  captureNs_.resize(capacity_);
  publish();
}

DemonstrationRecorder::~DemonstrationRecorder() {
  stop();
}

void DemonstrationRecorder::start() {
  if (running_.exchange(true)) return;
  thread_ = std::thread([this] {
    while (running_.load(std::memory_order_relaxed)) {
      drain();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  });
}

void DemonstrationRecorder::stop() {
  if (running_.exchange(false) && thread_.joinable()) thread_.join();
  drain();
  finish();
}

void DemonstrationRecorder::drain() {
  RecorderItem item;
  bool changed = false;
  while (ring_.tryPop(item)) {
    take(item);
    changed = true;
  }
  if (changed) publish();
}

void DemonstrationRecorder::finish() {
  if (!open_) return;
  save();
  publish();
}

RecorderStatus DemonstrationRecorder::status() noexcept {
  RecorderStatus s;
  std::uint64_t seq = 0;
  published_.readLatest(s, seq);
  return s;
}

std::string DemonstrationRecorder::nextFileName() const {
  char name[64];
  std::snprintf(name, sizeof name, "%s%04d%s", kPrefix, next_, kSuffix);
  return name;
}

void DemonstrationRecorder::take(const RecorderItem& item) {
  switch (item.kind) {
    case RecorderItem::Kind::Start:
      if (open_) save();  // a start without a stop: keep what came before
      open_ = true;
      frames_ = 0;
      break;
    case RecorderItem::Kind::Stop:
      if (open_) save();
      break;
    case RecorderItem::Kind::Frame: {
      if (!open_) break;
      if (frames_ >= capacity_) {
        ++status_.cutFrames;
        break;
      }
      const std::size_t markers = set_.markers.size();
      float* p = &positions_[frames_ * markers * 3];
      std::uint8_t* v = &visible_[frames_ * markers];
      std::fill(v, v + markers, std::uint8_t{0});
      for (std::uint16_t i = 0; i < item.frame.count; ++i) {
        const hal::StreamMarker& m = item.frame.markers[i];
        if (m.id >= markers) continue;
        v[m.id] = m.visible ? 1 : 0;
        p[3 * m.id] = m.x;
        p[3 * m.id + 1] = m.y;
        p[3 * m.id + 2] = m.z;
      }
      captureNs_[frames_] = item.frame.captureTimeNs;
      ++frames_;
      break;
    }
  }
  status_.recording = open_;
  status_.frames = static_cast<std::uint32_t>(frames_);
}

void DemonstrationRecorder::save() {
  open_ = false;
  status_.recording = false;
  const std::size_t n = frames_, markers = set_.markers.size();
  frames_ = 0;
  if (n < 2) {
    copyText(status_.error, "demonstration of " + std::to_string(n) +
                                " frame(s) not saved: record at least two mocap frames");
    return;
  }
  mocap::MarkerSequence seq;
  seq.format = mocap::SourceFormat::C3D;
  // The rate the frames came at (the stream's own clock), to the nearest Hz.
  const double span = static_cast<double>(captureNs_[n - 1] - captureNs_[0]) * 1e-9;
  seq.rateHz = span > 0.0 ? std::round(static_cast<double>(n - 1) / span) : options_.nominalRateHz;
  for (const mocap::MarkerSetEntry& e : set_.markers) seq.labels.push_back(e.id);
  seq.positions.resize(3, static_cast<Eigen::Index>(n * markers));
  seq.visible.assign(visible_.begin(), visible_.begin() + static_cast<std::ptrdiff_t>(n * markers));
  for (std::size_t s = 0; s < n * markers; ++s) {
    for (int k = 0; k < 3; ++k) {
      seq.positions(k, static_cast<Eigen::Index>(s)) =
          visible_[s] != 0 ? static_cast<double>(positions_[3 * s + static_cast<std::size_t>(k)])
                           : std::numeric_limits<double>::quiet_NaN();
    }
  }
  seq.declaredFrames = static_cast<int>(n);
  std::error_code ec;  // a file someone else put there since is skipped, never overwritten
  while (fs::exists(fs::path(options_.directory) / nextFileName(), ec)) ++next_;
  const fs::path path = fs::path(options_.directory) / nextFileName();
  seq.sourceFile = path.string();
  try {
    mocap::writeC3d(seq, path.string());
    ++next_;
    ++status_.saved;
    status_.lastFrames = static_cast<std::uint32_t>(n);
    copyText(status_.lastFile, path.string());
    status_.error[0] = '\0';
  } catch (const std::exception& e) {
    copyText(status_.error, e.what());
  }
}

void DemonstrationRecorder::publish() {
  published_.publish(status_);
}

}  // namespace mimetic::firmware::daemon
