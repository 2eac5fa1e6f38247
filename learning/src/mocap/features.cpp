#include "mimetic/learning/mocap/features.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

namespace mimetic::mocap {

namespace {

Eigen::Vector3d mean(const std::vector<int>& ids, const std::vector<Eigen::Vector3d>& p) {
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  for (int k : ids) s += p[static_cast<std::size_t>(k)];
  return s / static_cast<double>(ids.size());
}

bool allVisible(const MarkerSequence& seq, int frame, const std::vector<int>& ids) {
  for (int k : ids) {
    if (!seq.isVisible(frame, k)) return false;
  }
  return true;
}

std::vector<Eigen::Vector3d> framePositions(const MarkerSequence& seq, int frame) {
  std::vector<Eigen::Vector3d> p(static_cast<std::size_t>(seq.markerCount()));
  for (int k = 0; k < seq.markerCount(); ++k)
    p[static_cast<std::size_t>(k)] = seq.position(frame, k);
  return p;
}

Eigen::Vector4d toWxyz(const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond q(R);
  return {q.w(), q.x(), q.y(), q.z()};
}

// The 67-D feature of one frame from its fitted base pose: the base relative to the initial pose
// (position, continuous quaternion), then the upper-body markers in the base frame.
void writeFeatureFrame(const MarkerSet& set, const Pose& base, const Pose& initialInverse,
                       Eigen::Vector4d& previousQ, const Eigen::Vector3d* positions,
                       const std::uint8_t* visible, double* values, std::uint8_t* mask) {
  const Pose relative = initialInverse * base;
  const Eigen::Vector4d q = continuousQuaternion(toWxyz(relative.R), previousQ);
  previousQ = q;
  Eigen::Vector3d::Map(values) = relative.p;
  Eigen::Vector4d::Map(values + 3) = q;
  std::fill(mask, mask + kBaseFeatureDims, std::uint8_t{1});
  const Pose toBase = base.inverse();
  for (std::size_t u = 0; u < set.upperBody.size(); ++u) {
    const int k = set.upperBody[u];
    if (visible[k] == 0) continue;
    const auto row = static_cast<std::size_t>(kBaseFeatureDims) + 3 * u;
    Eigen::Vector3d::Map(values + row) = toBase * positions[k];
    std::fill(mask + row, mask + row + 3, std::uint8_t{1});
  }
}

}  // namespace

Pose anatomicalFrame(const BaseFrameSpec& spec, const std::vector<Eigen::Vector3d>& positions) {
  const Eigen::Vector3d origin = mean(spec.markers, positions);
  const Eigen::Vector3d y = (mean(spec.left, positions) - mean(spec.right, positions)).normalized();
  Eigen::Vector3d x = mean(spec.front, positions) - mean(spec.back, positions);
  x = (x - x.dot(y) * y).normalized();
  Pose frame;
  frame.R.col(0) = x;
  frame.R.col(1) = y;
  frame.R.col(2) = x.cross(y);
  frame.p = origin;
  return frame;
}

BaseFrameModel buildBaseFrameModel(const MarkerSequence& seq, const MarkerSet& set) {
  BaseFrameModel model;
  for (const BaseFrameSpec* spec : {&set.baseFrame, &set.fallbackBaseFrame}) {
    for (int f = 0; f < seq.frameCount(); ++f) {
      if (!allVisible(seq, f, spec->markers)) continue;
      const std::vector<Eigen::Vector3d> p = framePositions(seq, f);
      const Pose frame = anatomicalFrame(*spec, p);
      if (!frame.R.allFinite()) continue;  // coincident groups: no axis; try a later frame
      const Pose inv = frame.inverse();
      model.markers = spec->markers;
      for (int k : spec->markers) model.points.push_back(inv * p[static_cast<std::size_t>(k)]);
      model.fallback = spec == &set.fallbackBaseFrame;
      model.referenceFrame = f;
      return model;
    }
  }
  return model;
}

Eigen::Vector4d continuousQuaternion(const Eigen::Vector4d& q, const Eigen::Vector4d& previous) {
  return q.dot(previous) < 0.0 ? Eigen::Vector4d(-q) : q;
}

int upperBodyFeatureOffset(const MarkerSet& set, const char* id) {
  const int marker = set.index(id);
  for (std::size_t k = 0; k < set.upperBody.size(); ++k) {
    if (set.upperBody[k] == marker) return kBaseFeatureDims + 3 * static_cast<int>(k);
  }
  throw std::invalid_argument("marker set '" + set.name + "' has no upper-body marker '" + id +
                              "'");
}

FeatureSequence extractFeatures(const MarkerSequence& seq, const MarkerSet& set) {
  FeatureSequence out;
  out.rateHz = seq.rateHz;
  out.dims = kBaseFeatureDims + 3 * static_cast<int>(set.upperBody.size());
  const int frames = seq.frameCount();
  out.values.setConstant(out.dims, frames, std::numeric_limits<double>::quiet_NaN());
  out.mask.assign(static_cast<std::size_t>(out.dims) * static_cast<std::size_t>(frames), 0);
  out.basePose.assign(static_cast<std::size_t>(frames), Pose::identity());
  out.baseValid.assign(static_cast<std::size_t>(frames), 0);
  out.baseModel = buildBaseFrameModel(seq, set);
  if (out.baseModel.referenceFrame < 0) return out;

  const std::size_t nb = out.baseModel.markers.size();
  std::vector<Eigen::Vector3d> measured(nb);
  std::vector<double> weights(nb);
  std::vector<Eigen::Vector3d> positions(static_cast<std::size_t>(seq.markerCount()));
  std::vector<std::uint8_t> visible(positions.size());
  bool haveInitial = false;
  Pose initialInverse;
  Eigen::Vector4d previousQ(1, 0, 0, 0);
  for (int f = 0; f < frames; ++f) {
    for (std::size_t i = 0; i < nb; ++i) {
      const int k = out.baseModel.markers[i];
      const bool vis = seq.isVisible(f, k);
      weights[i] = vis ? 1.0 : 0.0;
      measured[i] = vis ? seq.position(f, k) : Eigen::Vector3d::Zero();
    }
    const HornResult fit = absoluteOrientation(out.baseModel.points, measured, weights);
    if (fit.status != HornStatus::Ok) continue;  // this frame's features stay missing
    const Pose& base = fit.transform;
    const auto fi = static_cast<std::size_t>(f);
    out.basePose[fi] = base;
    out.baseValid[fi] = 1;
    if (!haveInitial) {
      initialInverse = base.inverse();  // footnote 11: motion relative to the initial pose
      haveInitial = true;
    }
    for (int k = 0; k < seq.markerCount(); ++k) {
      positions[static_cast<std::size_t>(k)] = seq.position(f, k);
      visible[static_cast<std::size_t>(k)] = seq.isVisible(f, k) ? 1 : 0;
    }
    writeFeatureFrame(set, base, initialInverse, previousQ, positions.data(), visible.data(),
                      out.values.col(f).data(), &out.mask[fi * static_cast<std::size_t>(out.dims)]);
  }
  return out;
}

OnlineFeatureExtractor::OnlineFeatureExtractor(const MarkerSet& set)
    : set_(set), dims_(kBaseFeatureDims + 3 * static_cast<int>(set.upperBody.size())) {
  std::size_t most = std::max(set.baseFrame.markers.size(), set.fallbackBaseFrame.markers.size());
  measured_.reserve(most);
  weights_.reserve(most);
}

bool OnlineFeatureExtractor::update(const Eigen::Vector3d* positions, const std::uint8_t* visible,
                                    double* values, std::uint8_t* mask) noexcept {
  std::fill(values, values + dims_, std::numeric_limits<double>::quiet_NaN());
  std::fill(mask, mask + dims_, std::uint8_t{0});
  ++frames_;
  if (model_.referenceFrame < 0) {
    // The base-frame model from the first frame that shows all of a spec's markers.
    for (const BaseFrameSpec* spec : {&set_.baseFrame, &set_.fallbackBaseFrame}) {
      bool all = !spec->markers.empty();
      for (int k : spec->markers) all = all && visible[k] != 0;
      if (!all) continue;
      const std::vector<Eigen::Vector3d> p(positions, positions + markerCount());
      const Pose frame = anatomicalFrame(*spec, p);
      if (!frame.R.allFinite()) continue;
      const Pose inv = frame.inverse();
      model_.markers = spec->markers;
      model_.points.clear();
      for (int k : spec->markers) model_.points.push_back(inv * positions[k]);
      model_.fallback = spec == &set_.fallbackBaseFrame;
      model_.referenceFrame = static_cast<int>(frames_ - 1);
      measured_.resize(model_.markers.size());
      weights_.resize(model_.markers.size());
      break;
    }
    if (model_.referenceFrame < 0) return false;
  }
  for (std::size_t i = 0; i < model_.markers.size(); ++i) {
    const int k = model_.markers[i];
    weights_[i] = visible[k] != 0 ? 1.0 : 0.0;
    measured_[i] = visible[k] != 0 ? positions[k] : Eigen::Vector3d::Zero();
  }
  const HornResult fit = absoluteOrientation(model_.points, measured_, weights_);
  if (fit.status != HornStatus::Ok) return false;
  base_ = fit.transform;
  if (!haveInitial_) {
    initialInverse_ = base_.inverse();
    previousQ_ = Eigen::Vector4d(1.0, 0.0, 0.0, 0.0);
    haveInitial_ = true;
  }
  writeFeatureFrame(set_, base_, initialInverse_, previousQ_, positions, visible, values, mask);
  return true;
}

MarkerSequence markersFromFeatures(const Eigen::MatrixXd& features, const MarkerSet& set,
                                   const BaseFrameModel& baseModel, const Pose& initialBase,
                                   double rateHz) {
  const auto dims = static_cast<Eigen::Index>(kBaseFeatureDims + 3 * set.upperBody.size());
  if (features.rows() != dims) {
    throw std::invalid_argument("features have " + std::to_string(features.rows()) +
                                " rows, marker set '" + set.name + "' needs " +
                                std::to_string(dims));
  }
  const int markers = static_cast<int>(set.markers.size());
  if (baseModel.points.size() != baseModel.markers.size()) {
    throw std::invalid_argument("base model has " + std::to_string(baseModel.markers.size()) +
                                " markers but " + std::to_string(baseModel.points.size()) +
                                " points");
  }
  for (int k : baseModel.markers) {
    if (k < 0 || k >= markers) {
      throw std::invalid_argument("base model marker index " + std::to_string(k) +
                                  " is not in marker set '" + set.name + "'");
    }
  }
  MarkerSequence out;
  out.format = SourceFormat::Synthetic;
  out.sourceFile = "generated";
  out.rateHz = rateHz;
  for (const MarkerSetEntry& e : set.markers) out.labels.push_back(e.id);
  const int frames = static_cast<int>(features.cols());
  out.resize(frames, markers);
  out.declaredFrames = frames;
  for (int f = 0; f < frames; ++f) {
    const auto col = features.col(f);
    const Eigen::Vector4d q = col.segment<4>(3);  // (w, x, y, z)
    Pose relative;
    relative.R = Eigen::Quaterniond(q(0), q(1), q(2), q(3)).normalized().toRotationMatrix();
    relative.p = col.head<3>();
    const Pose base = initialBase * relative;  // footnote 11, inverted
    for (std::size_t u = 0; u < set.upperBody.size(); ++u) {
      const auto row = kBaseFeatureDims + 3 * static_cast<Eigen::Index>(u);
      out.set(f, set.upperBody[u], base * Eigen::Vector3d(col.segment<3>(row)));
    }
    for (std::size_t i = 0; i < baseModel.markers.size(); ++i) {
      out.set(f, baseModel.markers[i], base * baseModel.points[i]);
    }
  }
  return out;
}

}  // namespace mimetic::mocap
