// C3D writer: Intel byte order, float point data in millimetres, Z-up, no analog channels.
// Layout: block 1 header, blocks 2.. parameters (POINT and ANALOG groups), then the frames.
// The file appears atomically (io/atomic_file.hpp): a crash mid-write keeps the earlier file.
#include <algorithm>
#include <cmath>
#include <string>
#include <system_error>

#include "c3d_format.hpp"
#include "mimetic/learning/io/atomic_file.hpp"
#include "mimetic/learning/mocap/c3d.hpp"

namespace mimetic::mocap {
namespace {

using c3d::store;

constexpr int kPointGroup = 1;
constexpr int kAnalogGroup = 2;
constexpr std::size_t kPerParameter = 255;  // a dimension is one byte: LABELS2 beyond that
// Float data: coordinates are stored in units and the scale only sizes the residual; -1
// also keeps any reader that wrongly multiplies floats by |scale| correct.
constexpr float kScale = -1.0f;

/// Builds the parameter records; each record's next-offset is patched when the next starts.
class ParameterWriter {
 public:
  void group(int id, const std::string& name) {
    begin(-id, name);
    out_ += '\0';  // no description
  }
  std::size_t int16(int group, const std::string& name, std::int16_t v) {
    return scalar(group, name, c3d::Type::Int16, &v, sizeof v);
  }
  void float32(int group, const std::string& name, float v) {
    scalar(group, name, c3d::Type::Float, &v, sizeof v);
  }
  /// A character array: dims {length, count}, or {length} for a single string.
  void text(int group, const std::string& name, const std::vector<std::string>& values,
            bool single = false) {
    std::size_t length = 1;
    for (const auto& v : values) length = std::max(length, v.size());
    begin(group, name);
    out_ += static_cast<char>(static_cast<signed char>(c3d::Type::Char));
    out_ += static_cast<char>(single ? 1 : 2);
    out_ += static_cast<char>(static_cast<unsigned char>(length));
    if (!single) out_ += static_cast<char>(static_cast<unsigned char>(values.size()));
    for (const auto& v : values) out_ += v + std::string(length - v.size(), ' ');
    out_ += '\0';
  }
  /// Ends the chain with an empty-name record and pads to whole blocks.
  std::string finish() {
    link();
    out_ += std::string(2, '\0');
    out_.resize((out_.size() + c3d::kBlock - 1) / c3d::kBlock * c3d::kBlock, '\0');
    return std::move(out_);
  }

 private:
  void begin(int id, const std::string& name) {
    link();
    out_ += static_cast<char>(static_cast<unsigned char>(name.size()));
    out_ += static_cast<char>(static_cast<signed char>(id));
    out_ += name;
    linkAt_ = out_.size();
    out_ += std::string(2, '\0');
  }
  std::size_t scalar(int group, const std::string& name, c3d::Type type, const void* v,
                     std::size_t size) {
    begin(group, name);
    out_ += static_cast<char>(static_cast<signed char>(type));
    out_ += '\0';  // no dimensions: a scalar
    const std::size_t at = out_.size();
    out_.append(static_cast<const char*>(v), size);
    out_ += '\0';
    return at;
  }
  void link() {
    if (linkAt_ == 0) return;
    store(out_, linkAt_, static_cast<std::int16_t>(out_.size() - linkAt_));
  }
  std::string out_ = std::string{'\x01', '\x50', '\0', static_cast<char>(c3d::kIntel)};
  std::size_t linkAt_ = 0;
};

/// Splits labels into LABELS, LABELS2, ... parameters of at most 255 entries.
void chunked(ParameterWriter& w, const std::string& name, const std::vector<std::string>& all) {
  for (std::size_t i = 0, k = 1; i == 0 || i < all.size(); i += kPerParameter, ++k) {
    const auto end = std::min(all.size(), i + kPerParameter);
    w.text(kPointGroup, k == 1 ? name : name + std::to_string(k),
           std::vector<std::string>(all.begin() + static_cast<std::ptrdiff_t>(i),
                                    all.begin() + static_cast<std::ptrdiff_t>(end)));
  }
}

void check(bool ok, const std::string& path, const std::string& where, const std::string& problem) {
  if (!ok) throw FormatError(path, where, "cannot write C3D: " + problem);
}

std::string encode(const MarkerSequence& seq, const std::string& path) {
  const int markers = seq.markerCount();
  const int frames = seq.frameCount();
  const auto samples = static_cast<std::size_t>(frames) * static_cast<std::size_t>(markers);
  check(seq.visible.size() == samples && static_cast<std::size_t>(seq.positions.cols()) == samples,
        path, "", "positions/visible do not hold frames x markers samples");
  check(markers <= INT16_MAX, path, "", std::to_string(markers) + " markers (at most 32767)");
  check(std::isfinite(seq.rateHz) && seq.rateHz > 0.0, path, "",
        "rate " + std::to_string(seq.rateHz) + " Hz is not positive");
  check(seq.firstFrame >= 0 && seq.firstFrame <= UINT16_MAX, path, "",
        "first frame " + std::to_string(seq.firstFrame) + " does not fit 16 bits");
  // 127 characters keep a record of 255 labels within its 16-bit next-record offset.
  for (const auto& l : seq.labels) {
    check(l.size() <= 127, path, "", "label longer than 127 characters: " + l);
  }

  ParameterWriter w;
  w.group(kPointGroup, "POINT");
  w.int16(kPointGroup, "USED", static_cast<std::int16_t>(markers));
  // FRAMES is int16, read unsigned up to 65535; beyond that a float (readers accept both).
  if (frames <= UINT16_MAX) {
    w.int16(kPointGroup, "FRAMES", static_cast<std::int16_t>(static_cast<std::uint16_t>(frames)));
  } else {
    w.float32(kPointGroup, "FRAMES", static_cast<float>(frames));
  }
  const std::size_t dataStartAt = w.int16(kPointGroup, "DATA_START", 0);
  w.float32(kPointGroup, "SCALE", kScale);
  w.float32(kPointGroup, "RATE", static_cast<float>(seq.rateHz));
  w.text(kPointGroup, "UNITS", {"mm"}, true);
  w.text(kPointGroup, "X_SCREEN", {"+X"}, true);
  w.text(kPointGroup, "Y_SCREEN", {"+Z"}, true);  // Z-up
  chunked(w, "LABELS", seq.labels);
  chunked(w, "DESCRIPTIONS", std::vector<std::string>(seq.labels.size()));
  w.group(kAnalogGroup, "ANALOG");
  w.int16(kAnalogGroup, "USED", 0);
  w.float32(kAnalogGroup, "RATE", static_cast<float>(seq.rateHz));
  w.float32(kAnalogGroup, "GEN_SCALE", 1.0f);
  std::string params = w.finish();
  const std::size_t blocks = params.size() / c3d::kBlock;
  check(blocks <= 255, path, "",
        "parameters need " + std::to_string(blocks) + " blocks (at most 255)");
  const auto dataBlock = static_cast<std::int16_t>(2 + blocks);
  store(params, dataStartAt, dataBlock);
  params[2] = static_cast<char>(blocks);

  std::string out(c3d::kBlock, '\0');
  out[c3d::header::kParameterBlock] = 2;
  out[c3d::header::kMagicByte] = static_cast<char>(c3d::kMagic);
  const int last = std::clamp(seq.firstFrame + frames - 1, 0, static_cast<int>(UINT16_MAX));
  store(out, c3d::header::kPointCount, static_cast<std::int16_t>(markers));
  store(out, c3d::header::kFirstFrame, static_cast<std::uint16_t>(seq.firstFrame));
  store(out, c3d::header::kLastFrame, static_cast<std::uint16_t>(last));
  store(out, c3d::header::kScale, kScale);
  store(out, c3d::header::kDataStart, dataBlock);
  store(out, c3d::header::kFrameRate, static_cast<float>(seq.rateHz));
  store(out, c3d::header::kEventLabelKey, static_cast<std::int16_t>(12345));
  out += params;

  // Frames: x, y, z in mm and the residual word (0 = visible with no residual, -1 = invisible).
  const std::size_t dataBegin = out.size();
  out.resize(dataBegin + samples * 16, '\0');
  for (int f = 0; f < frames; ++f) {
    for (int m = 0; m < markers; ++m) {
      const std::size_t at = dataBegin + (static_cast<std::size_t>(f) * markers + m) * 16;
      if (!seq.isVisible(f, m)) {
        store(out, at + 12, -1.0f);
        continue;
      }
      // A visible sample exactly at the origin reads back as occluded (the zero convention).
      const Eigen::Vector3d p = seq.position(f, m);
      check(p.allFinite() && p.cwiseAbs().maxCoeff() <= c3d::kMaxCoordinateM, path,
            "frame " + std::to_string(seq.firstFrame + f),
            "marker " + std::to_string(m) + " is visible but not at a finite, plausible position");
      for (int i = 0; i < 3; ++i) {
        store(out, at + 4 * static_cast<std::size_t>(i), static_cast<float>(p[i] * 1000.0));
      }
      store(out, at + 12, 0.0f);
    }
  }
  out.resize((out.size() + c3d::kBlock - 1) / c3d::kBlock * c3d::kBlock, '\0');
  return out;
}

}  // namespace

void writeC3d(const MarkerSequence& seq, const std::string& path) {
  const std::string bytes = encode(seq, path);
  try {
    writeFileAtomically(path, bytes);
  } catch (const std::system_error& e) {
    throw FormatError(path, "", std::string("cannot write C3D: ") + e.what());
  }
}

}  // namespace mimetic::mocap
