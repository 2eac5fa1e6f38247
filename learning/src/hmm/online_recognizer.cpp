#include "mimetic/learning/hmm/online_recognizer.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace mimetic::hmm {
namespace {

using Index = Eigen::Index;

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("online recognizer: " + what);
}

}  // namespace

OnlineRecognizer::OnlineRecognizer(const std::vector<GaussianHmm>& models,
                                   const OnlineOptions& options)
    : options_(options) {
  require(!models.empty(), "no models");
  require(options.window >= 0, "window must be >= 0 frames");
  require(options.forgetting > 0.0 && options.forgetting <= 1.0, "forgetting must be in (0, 1]");
  require(options.restartProbability >= 0.0 && options.restartProbability < 1.0,
          "restartProbability must be in [0, 1)");
  dims_ = models.front().dims();
  Index maxStates = 0;
  for (std::size_t m = 0; m < models.size(); ++m) {
    const GaussianHmm& model = models[m];
    const std::string name = "model " + std::to_string(m);
    try {
      validate(model);
    } catch (const std::invalid_argument& e) {
      require(false, name + ": " + e.what());
    }
    require(model.dims() == dims_, name + " has " + std::to_string(model.dims()) +
                                       " dimensions, model 0 has " + std::to_string(dims_));
    require(model.covariance == Covariance::Diagonal,
            name + " has full covariances; online recognition takes diagonal models");
    Filter f;
    f.means = model.means;
    f.invVar = model.variances.cwiseInverse();
    f.logNorm = (model.variances.array() * (2.0 * std::numbers::pi)).log().matrix();
    f.At = model.A.transpose();
    f.pi = model.pi;
    f.alpha = model.pi;
    f.predicted.resize(model.states());
    f.logB.resize(model.states());
    f.ring.setZero(std::max(1, options.window));
    maxStates = std::max<Index>(maxStates, model.states());
    filters_.push_back(std::move(f));
  }
  scores_.setZero(static_cast<Index>(models.size()));
  lastLogScale_.setZero(static_cast<Index>(models.size()));
  x0_.setZero(dims_);
  w_.setZero(dims_);
  term_.setZero(dims_, maxStates);
  reset();
}

void OnlineRecognizer::reset() noexcept {
  frames_ = 0;
  scores_.setZero();
  lastLogScale_.setZero();
  for (Filter& f : filters_) {
    f.alpha = f.pi;
    f.ring.setZero();
  }
}

OnlineStatus OnlineRecognizer::update(const double* values, const std::uint8_t* mask) noexcept {
  int observed = 0;
  for (int k = 0; k < dims_; ++k) {
    const bool seen = mask == nullptr || mask[k] != 0;
    if (seen && !std::isfinite(values[k])) return OnlineStatus::NonFinite;
    w_(k) = seen ? 1.0 : 0.0;
    x0_(k) = seen ? values[k] : 0.0;  // a missing value (maybe NaN) is never read
    observed += seen ? 1 : 0;
  }
  const double eps = options_.restartProbability;
  const bool first = frames_ == 0;
  const Index window = options_.window;
  for (std::size_t m = 0; m < filters_.size(); ++m) {
    Filter& f = filters_[m];
    const Index n = f.pi.size();
    // log b_j(o_t) = -1/2 sum_k w_k [log(2 pi var_kj) + (x_k - mu_kj)^2 / var_kj]
    auto term = term_.leftCols(n);
    term.array() =
        (f.means.array().colwise() - x0_.array()).square() * f.invVar.array() + f.logNorm.array();
    // One dot product per state (clang-analyzer misreads Eigen's gemv kernel here).
    for (Index j = 0; j < n; ++j) f.logB(j) = -0.5 * term.col(j).dot(w_);
    // Prediction (with the restart mixture), then the update by the emission.
    if (first) {
      f.predicted = f.pi;
    } else {
      f.predicted.noalias() = f.At * f.alpha;
      f.predicted = (1.0 - eps) * f.predicted + eps * f.pi;
    }
    const double top = f.logB.maxCoeff();
    f.alpha = f.predicted.cwiseProduct((f.logB.array() - top).exp().matrix());
    double scale = f.alpha.sum();
    double logScale = 0.0;
    if (scale > 0.0 && std::isfinite(scale)) {
      logScale = std::log(scale) + top;
    } else {
      // Every likely state underflowed: redo the update in log space (rare, N logs).
      double best = -std::numeric_limits<double>::infinity();
      for (Index j = 0; j < n; ++j) {
        if (f.predicted(j) > 0.0) best = std::max(best, std::log(f.predicted(j)) + f.logB(j));
      }
      for (Index j = 0; j < n; ++j) {
        f.alpha(j) =
            f.predicted(j) > 0.0 ? std::exp(std::log(f.predicted(j)) + f.logB(j) - best) : 0.0;
      }
      scale = f.alpha.sum();
      logScale = std::log(scale) + best;
    }
    f.alpha /= scale;
    lastLogScale_(static_cast<Index>(m)) = logScale;
    if (window > 0) {
      const Index slot = frames_ % window;
      const double old = f.ring(slot);  // 0 until the ring is full
      f.ring(slot) = logScale;
      // The running sum is re-summed from the ring once per lap so rounding cannot drift.
      scores_(static_cast<Index>(m)) =
          slot == window - 1 ? f.ring.sum() : scores_(static_cast<Index>(m)) + logScale - old;
    } else {
      scores_(static_cast<Index>(m)) =
          options_.forgetting * scores_(static_cast<Index>(m)) + logScale;
    }
  }
  ++frames_;
  return observed == 0 ? OnlineStatus::NothingObserved : OnlineStatus::Ok;
}

int OnlineRecognizer::best() const noexcept {
  if (frames_ == 0) return -1;
  Index arg = 0;
  scores_.maxCoeff(&arg);
  return static_cast<int>(arg);
}

}  // namespace mimetic::hmm
