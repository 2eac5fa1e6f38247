#include "mimetic/learning/hmm/observations.hpp"

#include <stdexcept>

namespace mimetic::hmm {

Sequence observationsFromFeatures(const mocap::FeatureSequence& features, int decimation) {
  if (decimation < 1) throw std::invalid_argument("hmm: decimation must be >= 1");
  const int d = features.dims, t = (features.frames() + decimation - 1) / decimation;
  Sequence s;
  s.values.resize(d, t);
  s.mask.resize(static_cast<std::size_t>(d) * static_cast<std::size_t>(t));
  for (int c = 0; c < t; ++c) {
    s.values.col(c) = features.values.col(c * decimation);
    for (int k = 0; k < d; ++k) {
      s.mask[static_cast<std::size_t>(c) * static_cast<std::size_t>(d) +
             static_cast<std::size_t>(k)] = features.observed(k, c * decimation) ? 1 : 0;
    }
  }
  return s;
}

Sequence hideMarkers(Sequence seq, double fraction, std::mt19937_64& rng) {
  const int d = seq.dims();
  if (seq.mask.empty()) seq.mask.assign(static_cast<std::size_t>(seq.values.size()), 1);
  std::bernoulli_distribution drop(fraction);
  for (int c = 0; c < seq.frames(); ++c) {
    for (int row = mocap::kBaseFeatureDims; row + 3 <= d; row += 3) {
      if (!drop(rng)) continue;
      for (int e = 0; e < 3; ++e) {
        seq.mask[static_cast<std::size_t>(c) * static_cast<std::size_t>(d) +
                 static_cast<std::size_t>(row + e)] = 0;
      }
    }
  }
  return seq;
}

}  // namespace mimetic::hmm
