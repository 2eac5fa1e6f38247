#include "mimetic/learning/hmm/extension.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace mimetic::hmm {
namespace {

using Index = Eigen::Index;

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("hmm: adding output dimensions: " + what);
}

}  // namespace

GaussianHmm addOutputDimensions(const GaussianHmm& model, const std::vector<Sequence>& original,
                                const std::vector<Sequence>& added,
                                const ExtensionOptions& options) {
  validate(model);
  require(!original.empty(), "no sequences");
  require(original.size() == added.size(), std::to_string(original.size()) +
                                               " original sequences but " +
                                               std::to_string(added.size()) + " with new values");
  require(options.varianceFloor > 0.0, "varianceFloor must be > 0");
  const Index n = model.states(), d = model.dims(), e = added.front().dims();
  require(e >= 1, "no new dimensions");
  // Per state and new dimension: count, sum, sum of squares of the aligned observed elements.
  Eigen::MatrixXd count = Eigen::MatrixXd::Zero(e, n), sum = count, sq = count;
  for (std::size_t s = 0; s < original.size(); ++s) {
    const Sequence& o = original[s];
    const Sequence& a = added[s];
    const std::string which = "sequence " + std::to_string(s);
    require(o.dims() == d, which + " has " + std::to_string(o.dims()) +
                               " original dimensions, the model " + std::to_string(d));
    require(a.dims() == e, which + " has " + std::to_string(a.dims()) + " new dimensions, " +
                               "sequence 0 has " + std::to_string(e));
    require(a.frames() == o.frames(), which + ": " + std::to_string(a.frames()) +
                                          " frames of new values for " +
                                          std::to_string(o.frames()) + " frames");
    require(a.mask.empty() || a.mask.size() == static_cast<std::size_t>(a.values.size()),
            which + ": mask of the new values is not e x T");
    const ViterbiResult path = viterbi(model, o);  // the alignment, on the old dimensions only
    for (int t = 0; t < a.frames(); ++t) {
      const int j = path.path[static_cast<std::size_t>(t)];
      for (int k = 0; k < e; ++k) {
        if (!a.observed(k, t)) continue;
        const double x = a.values(k, t);
        count(k, j) += 1.0;
        sum(k, j) += x;
        sq(k, j) += x * x;
      }
    }
  }
  GaussianHmm out = model;  // everything old, bit for bit
  out.means.conservativeResize(d + e, n);
  out.variances.conservativeResize(d + e, n);
  for (Index k = 0; k < e; ++k) {
    const double total = count.row(k).sum();
    require(total > 0.0, "new dimension " + std::to_string(k) + " is never observed");
    const double globalMean = sum.row(k).sum() / total;
    const double globalVar =
        std::max(sq.row(k).sum() / total - globalMean * globalMean, options.varianceFloor);
    for (Index j = 0; j < n; ++j) {
      const double c = count(k, j);
      const double mean = c > 0.0 ? sum(k, j) / c : globalMean;
      const double var =
          c > 0.0 ? std::max(sq(k, j) / c - mean * mean, options.varianceFloor) : globalVar;
      out.means(d + k, j) = mean;
      out.variances(d + k, j) = var;
    }
  }
  if (model.covariance == Covariance::Full) {
    for (Index j = 0; j < n; ++j) {
      Eigen::MatrixXd& c = out.covariances[static_cast<std::size_t>(j)];
      c.conservativeResize(d + e, d + e);
      c.topRightCorner(d, e).setZero();
      c.bottomLeftCorner(e, d).setZero();
      c.bottomRightCorner(e, e) = out.variances.col(j).tail(e).asDiagonal();
    }
  }
  return out;
}

}  // namespace mimetic::hmm
