#pragma once
// Test support for the GHMM oracle: builds GHMM models and sequence sets from ours (field by
// field: the installed header declares ghmm_cmodel_calloc with the wrong arguments) and reads
// their parameters back. Owning wrappers free everything they allocate.

#include <ghmm/ghmm.h>
#include <ghmm/model.h>
#include <ghmm/smodel.h>

#include <memory>
#include <vector>

#include "mimetic/learning/hmm/discrete_hmm.hpp"
#include "mimetic/learning/hmm/gaussian_hmm.hpp"

namespace mimetic::oracle {

/// A GHMM discrete model with one emission stream, allocated by ghmm_dmodel_calloc.
struct DModel {
  ghmm_dmodel* mo = nullptr;
  DModel() = default;
  DModel(const DModel&) = delete;
  DModel& operator=(const DModel&) = delete;
  ~DModel();
};
/// Copies pi, A (non-zero or topology-allowed edges) and the single stream's emissions.
/// Throws std::invalid_argument unless the model has exactly one stream.
std::unique_ptr<DModel> toGhmm(const hmm::DiscreteHmm& model);
/// Reads pi, A and B back into a copy of `like` (same topology).
hmm::DiscreteHmm fromGhmm(const DModel& g, const hmm::DiscreteHmm& like);

/// A GHMM discrete sequence set (single stream; no missing symbols).
struct DSeqs {
  ghmm_dseq* sq = nullptr;
  DSeqs() = default;
  DSeqs(const DSeqs&) = delete;
  DSeqs& operator=(const DSeqs&) = delete;
  ~DSeqs();
};
std::unique_ptr<DSeqs> toGhmm(const std::vector<hmm::DiscreteSequence>& sequences);

/// A GHMM continuous model with one multivariate-normal component per state; all arrays are
/// owned by this struct (never by GHMM).
struct CModel {
  ghmm_cmodel mo{};
  std::vector<ghmm_cstate> states;
  std::vector<ghmm_c_emission> emissions;
  std::vector<std::vector<int>> outId, inId;
  std::vector<std::vector<double>> outA, inA;  // one row each (cos = 1)
  std::vector<double*> outARows, inARows;
  std::vector<std::vector<double>> mean, cov, inv, chol;
  std::vector<double> weight;
};
/// Copies a full-covariance model; sigmainv, det and sigmacd computed here (row-major).
std::unique_ptr<CModel> toGhmm(const hmm::GaussianHmm& model);
/// Reads pi, A, means and covariances back into a copy of `like`.
hmm::GaussianHmm fromGhmm(const CModel& g, const hmm::GaussianHmm& like);

/// A GHMM continuous sequence set; frames stored as T x d row-major.
struct CSeqs {
  ghmm_cseq* sq = nullptr;
  CSeqs() = default;
  CSeqs(const CSeqs&) = delete;
  CSeqs& operator=(const CSeqs&) = delete;
  ~CSeqs();
};
std::unique_ptr<CSeqs> toGhmm(const std::vector<hmm::Sequence>& sequences);

}  // namespace mimetic::oracle
