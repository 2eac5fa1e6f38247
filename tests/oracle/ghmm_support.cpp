#include "ghmm_support.hpp"

#include <ghmm/sequence.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace mimetic::oracle {
namespace {

using Index = Eigen::Index;

/// Edges GHMM gets: the topology's allowed transitions (EM keeps the others at 0 anyway).
Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic> edges(hmm::Topology t, int n) {
  return hmm::allowedTransitions(t, n);
}

/// malloc'd copy (GHMM frees sequences with free()).
template <class T>
T* mallocCopy(const T* src, std::size_t n) {
  auto* p = static_cast<T*>(std::malloc(n * sizeof(T)));  // NOLINT(bugprone-*): C API buffer
  if (p == nullptr) throw std::bad_alloc();
  std::memcpy(p, src, n * sizeof(T));
  return p;
}

}  // namespace

DModel::~DModel() {
  if (mo != nullptr) ghmm_dmodel_free(&mo);
}

DSeqs::~DSeqs() {
  if (sq != nullptr) ghmm_dseq_free(&sq);
}

CSeqs::~CSeqs() {
  if (sq != nullptr) ghmm_cseq_free(&sq);
}

std::unique_ptr<DModel> toGhmm(const hmm::DiscreteHmm& model) {
  if (model.streams() != 1) throw std::invalid_argument("GHMM models have exactly one stream");
  const int n = model.states(), k = model.symbols(0);
  const auto allowed = edges(model.topology, n);
  std::vector<int> inDeg(static_cast<std::size_t>(n), 0), outDeg(static_cast<std::size_t>(n), 0);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (allowed(i, j)) {
        ++outDeg[static_cast<std::size_t>(i)];
        ++inDeg[static_cast<std::size_t>(j)];
      }
    }
  }
  auto g = std::make_unique<DModel>();
  g->mo = ghmm_dmodel_calloc(k, n, GHMM_kDiscreteHMM, inDeg.data(), outDeg.data());
  if (g->mo == nullptr) throw std::runtime_error("ghmm_dmodel_calloc failed");
  g->mo->prior = -1.0;
  for (int i = 0; i < n; ++i) {
    ghmm_dstate& s = g->mo->s[i];
    s.pi = model.pi(i);
    for (int m = 0; m < k; ++m) s.b[m] = model.emissions[0](m, i);
    s.out_states = 0;
    s.in_states = 0;
  }
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (!allowed(i, j)) continue;
      ghmm_dstate& from = g->mo->s[i];
      ghmm_dstate& to = g->mo->s[j];
      from.out_id[from.out_states] = j;
      from.out_a[from.out_states++] = model.A(i, j);
      to.in_id[to.in_states] = i;
      to.in_a[to.in_states++] = model.A(i, j);
    }
  }
  if (ghmm_dmodel_check(g->mo) != 0) throw std::runtime_error("ghmm_dmodel_check failed");
  return g;
}

hmm::DiscreteHmm fromGhmm(const DModel& g, const hmm::DiscreteHmm& like) {
  hmm::DiscreteHmm m = like;
  const int n = g.mo->N;
  m.A.setZero(n, n);
  for (int i = 0; i < n; ++i) {
    const ghmm_dstate& s = g.mo->s[i];
    m.pi(i) = s.pi;
    for (int e = 0; e < s.out_states; ++e) m.A(i, s.out_id[e]) = s.out_a[e];
    for (int k = 0; k < g.mo->M; ++k) m.emissions[0](k, i) = s.b[k];
  }
  return m;
}

std::unique_ptr<DSeqs> toGhmm(const std::vector<hmm::DiscreteSequence>& sequences) {
  auto g = std::make_unique<DSeqs>();
  g->sq = ghmm_dseq_calloc(static_cast<long>(sequences.size()));
  if (g->sq == nullptr) throw std::runtime_error("ghmm_dseq_calloc failed");
  for (std::size_t q = 0; q < sequences.size(); ++q) {
    const hmm::SymbolMatrix& s = sequences[q].symbols;
    if (s.rows() != 1) throw std::invalid_argument("GHMM sequences have exactly one stream");
    g->sq->seq[q] = mallocCopy(s.data(), static_cast<std::size_t>(s.cols()));
    g->sq->seq_len[q] = static_cast<int>(s.cols());
    g->sq->seq_w[q] = 1.0;
  }
  g->sq->total_w = static_cast<double>(sequences.size());
  return g;
}

std::unique_ptr<CModel> toGhmm(const hmm::GaussianHmm& model) {
  const int n = model.states(), d = model.dims();
  const auto allowed = edges(model.topology, n);
  auto g = std::make_unique<CModel>();
  const auto un = static_cast<std::size_t>(n);
  g->states.resize(un);
  g->emissions.resize(un);
  g->outId.resize(un);
  g->inId.resize(un);
  g->outA.resize(un);
  g->inA.resize(un);
  g->outARows.resize(un);
  g->inARows.resize(un);
  g->mean.resize(un);
  g->cov.resize(un);
  g->inv.resize(un);
  g->chol.resize(un);
  g->weight.assign(un, 1.0);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (!allowed(i, j)) continue;
      g->outId[static_cast<std::size_t>(i)].push_back(j);
      g->outA[static_cast<std::size_t>(i)].push_back(model.A(i, j));
      g->inId[static_cast<std::size_t>(j)].push_back(i);
      g->inA[static_cast<std::size_t>(j)].push_back(model.A(i, j));
    }
  }
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  for (std::size_t i = 0; i < un; ++i) {
    const Eigen::MatrixXd& c = model.covariances[i];
    const RowMajor cov = c, inv = c.inverse();
    const RowMajor chol = c.llt().matrixL();
    g->mean[i].assign(model.means.col(static_cast<Index>(i)).data(),
                      model.means.col(static_cast<Index>(i)).data() + d);
    g->cov[i].assign(cov.data(), cov.data() + cov.size());
    g->inv[i].assign(inv.data(), inv.data() + inv.size());
    g->chol[i].assign(chol.data(), chol.data() + chol.size());
    ghmm_c_emission& e = g->emissions[i];
    e.type = multinormal;
    e.dimension = d;
    e.mean.vec = g->mean[i].data();
    e.variance.mat = g->cov[i].data();
    e.sigmainv = g->inv[i].data();
    e.det = c.determinant();
    e.sigmacd = g->chol[i].data();
    e.fixed = 0;
    g->outARows[i] = g->outA[i].data();
    g->inARows[i] = g->inA[i].data();
    ghmm_cstate& s = g->states[i];
    s.M = 1;
    s.pi = model.pi(static_cast<Index>(i));
    s.out_id = g->outId[i].data();
    s.in_id = g->inId[i].data();
    s.out_a = &g->outARows[i];
    s.in_a = &g->inARows[i];
    s.out_states = static_cast<int>(g->outId[i].size());
    s.in_states = static_cast<int>(g->inId[i].size());
    s.c = &g->weight[i];
    s.fix = 0;
    s.e = &e;
  }
  g->mo.N = n;
  g->mo.M = 1;
  g->mo.dim = d;
  g->mo.cos = 1;
  g->mo.prior = -1.0;
  g->mo.model_type = GHMM_kContinuousHMM | GHMM_kMultivariate;
  g->mo.s = g->states.data();
  return g;
}

hmm::GaussianHmm fromGhmm(const CModel& g, const hmm::GaussianHmm& like) {
  hmm::GaussianHmm m = like;
  const int n = g.mo.N, d = g.mo.dim;
  m.A.setZero(n, n);
  for (int i = 0; i < n; ++i) {
    const ghmm_cstate& s = g.mo.s[i];
    m.pi(i) = s.pi;
    for (int e = 0; e < s.out_states; ++e) m.A(i, s.out_id[e]) = s.out_a[0][e];
    for (int k = 0; k < d; ++k) {
      m.means(k, i) = s.e[0].mean.vec[k];
      for (int l = 0; l < d; ++l) {
        m.covariances[static_cast<std::size_t>(i)](k, l) = s.e[0].variance.mat[k * d + l];
      }
    }
    m.variances.col(i) = m.covariances[static_cast<std::size_t>(i)].diagonal();
  }
  return m;
}

std::unique_ptr<CSeqs> toGhmm(const std::vector<hmm::Sequence>& sequences) {
  auto g = std::make_unique<CSeqs>();
  g->sq = ghmm_cseq_calloc(static_cast<long>(sequences.size()));
  if (g->sq == nullptr) throw std::runtime_error("ghmm_cseq_calloc failed");
  for (std::size_t q = 0; q < sequences.size(); ++q) {
    const Eigen::MatrixXd& v = sequences[q].values;  // d x T column-major = T x d row-major
    g->sq->seq[q] = mallocCopy(v.data(), static_cast<std::size_t>(v.size()));
    g->sq->seq_len[q] = static_cast<int>(v.size());
    g->sq->seq_w[q] = 1.0;
  }
  g->sq->total_w = static_cast<double>(sequences.size());
  g->sq->dim = sequences.empty() ? 0 : sequences.front().dims();
  return g;
}

}  // namespace mimetic::oracle
