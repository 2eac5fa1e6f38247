#include "mimetic/learning/interaction/hand_correspondence.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace mimetic::interaction {

const char* toString(Correspondence c) noexcept {
  switch (c) {
    case Correspondence::None:
      return "none";
    case Correspondence::Same:
      return "same hands";
    case Correspondence::Opposite:
      return "opposite hands";
  }
  return "?";
}

namespace {

// The path with gaps filled: each non-finite sample holds the last finite one; leading gaps
// take the first finite one.
std::vector<Eigen::Vector3d> filled(const std::vector<Eigen::Vector3d>& path, const char* name) {
  std::vector<Eigen::Vector3d> out(path);
  std::size_t first = 0;
  while (first < out.size() && !out[first].allFinite()) ++first;
  if (first == out.size()) {
    throw std::invalid_argument(std::string("hand correspondence: the ") + name +
                                " hand is never visible");
  }
  for (std::size_t t = 0; t < first; ++t) out[t] = out[first];
  for (std::size_t t = first + 1; t < out.size(); ++t) {
    if (!out[t].allFinite()) out[t] = out[t - 1];
  }
  return out;
}

double trapezoid(const std::vector<double>& f, double dt) {
  double sum = 0.0;
  for (std::size_t t = 1; t < f.size(); ++t) sum += 0.5 * (f[t - 1] + f[t]) * dt;
  return sum;
}

}  // namespace

CorrespondenceScores correspondenceScores(const HandPaths& paths, double dt) {
  const std::size_t T = paths.selfRight.size();
  if (T == 0 || paths.selfLeft.size() != T || paths.partnerRight.size() != T ||
      paths.partnerLeft.size() != T) {
    throw std::invalid_argument(
        "hand correspondence: the four hand paths must be non-empty and of one length (got " +
        std::to_string(T) + ", " + std::to_string(paths.selfLeft.size()) + ", " +
        std::to_string(paths.partnerRight.size()) + ", " +
        std::to_string(paths.partnerLeft.size()) + ")");
  }
  if (!(dt > 0.0)) throw std::invalid_argument("hand correspondence: dt must be > 0 s");
  const auto r1 = filled(paths.selfRight, "robot's right");
  const auto l1 = filled(paths.selfLeft, "robot's left");
  const auto r2 = filled(paths.partnerRight, "partner's right");
  const auto l2 = filled(paths.partnerLeft, "partner's left");

  CorrespondenceScores s;
  // (eq. 4): the change of p_1i^T p_2j since the first frame.
  const auto corr = [&](const std::vector<Eigen::Vector3d>& a,
                        const std::vector<Eigen::Vector3d>& b, std::vector<double>& out) {
    out.resize(T);
    const double start = a[0].dot(b[0]);
    for (std::size_t t = 0; t < T; ++t) out[t] = a[t].dot(b[t]) - start;
  };
  corr(r1, r2, s.rr);
  corr(l1, l2, s.ll);
  corr(r1, l2, s.rl);
  corr(l1, r2, s.lr);
  s.chi1 = trapezoid(s.rr, dt) + trapezoid(s.ll, dt);
  s.chi2 = trapezoid(s.rl, dt) + trapezoid(s.lr, dt);
  return s;
}

ClosestApproach closestApproach(const HandPaths& paths) {
  (void)correspondenceScores(paths, 1.0);  // the same input checks
  const auto r1 = filled(paths.selfRight, "robot's right");
  const auto l1 = filled(paths.selfLeft, "robot's left");
  const auto r2 = filled(paths.partnerRight, "partner's right");
  const auto l2 = filled(paths.partnerLeft, "partner's left");
  ClosestApproach c{1e9, 1e9, 1e9, 1e9};
  for (std::size_t t = 0; t < r1.size(); ++t) {
    c.rr = std::min(c.rr, (r1[t] - r2[t]).norm());
    c.ll = std::min(c.ll, (l1[t] - l2[t]).norm());
    c.rl = std::min(c.rl, (r1[t] - l2[t]).norm());
    c.lr = std::min(c.lr, (l1[t] - r2[t]).norm());
  }
  return c;
}

Correspondence correspondenceType(const HandPaths& paths, double range) {
  const ClosestApproach c = closestApproach(paths);
  const double same = std::min(c.rr, c.ll), opposite = std::min(c.rl, c.lr);
  if (std::min(same, opposite) > range) return Correspondence::None;
  return same <= opposite ? Correspondence::Same : Correspondence::Opposite;
}

Correspondence classify(const CorrespondenceScores& scores) noexcept {
  return scores.chi1 > scores.chi2 ? Correspondence::Same : Correspondence::Opposite;
}

}  // namespace mimetic::interaction
