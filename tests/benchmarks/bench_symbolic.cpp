// The symbolic layer of mimetic communication (issue 8, secs. 4.5-4.6), as mimeticd runs it: the
// partner's markers at 100 Hz, frame by frame through SymbolicLayer::drain (67-D features,
// motion primitive recognition with rest detection, interaction tracking, the decision).
//   BM_SymbolicLayerPerFrame  CPU per mocap frame, over the partner's seven interactions in turn
//                             (each from rest, performed, back to rest), as the loop hands them on
//   BM_DecisionLatency        per interaction, the simulated time from the partner's last motion
//                             frame to the robot's decision (counter decision_after_end_ms; < 0:
//                             decided while the partner was still moving) and from its onset
//                             (onset_to_decision_ms); averages over the seven, with the count of
//                             interactions decided (decided) and decided right (right). The
//                             robot's decision is the one the loop acts on: the last within 2 s
//                             of the first (a revision replaces an early guess)
// The models come from config/mimeticd.yaml's state folder (trained there on first use).
// BENCH_DEBUG=1 prints each interaction's decision (labels, right or wrong, times).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <vector>

#include "mimetic/firmware/daemon/daemon_config.hpp"
#include "mimetic/firmware/daemon/session.hpp"
#include "mimetic/firmware/daemon/symbolic_layer.hpp"
#include "mimetic/learning/interaction/paper_interactions.hpp"
#include "mimetic/learning/mocap/synthetic_human.hpp"

namespace {

using namespace mimetic;
using namespace mimetic::firmware::daemon;
using mocap::Motion;

constexpr std::int64_t kFrameNs = 10'000'000;        // 100 Hz
constexpr std::int64_t kRevisionNs = 2'000'000'000;  // LoopOptions::revisionSeconds

struct Models {
  DaemonConfig config = loadDaemonConfig(MIMETIC_SOURCE_DIR "/config/mimeticd.yaml");
  std::unique_ptr<SessionModels> models = loadSessionModels(config);
};
Models& models() {
  static Models m;
  return m;
}

// One interaction the partner starts: 1.5 s at rest (the clip's first pose), the performance,
// 1.5 s at rest (its last pose); capture times from startNs on.
struct Performance {
  Motion motion = Motion::HomePositioning;
  std::vector<hal::MocapFrame> frames;
  std::int64_t onsetNs = 0, endNs = 0;
};

Performance perform(const SessionModels& m, Motion motion, unsigned seed, std::int64_t startNs) {
  const mocap::MarkerSet& set = m.markers;
  // Where the partner stands for this interaction, facing the robot (the place the robot's
  // answer was learned at), as the simulated partner does.
  const Pose place = m.references
                         .primitives[static_cast<std::size_t>(
                             interaction::motionLabel(interaction::cooperativeAnswer(motion)))]
                         .partnerPlace;
  // As the simulated partner of mimeticd --sim: no label swaps, and a body at rest holds
  // still (the clean clip's end poses).
  mocap::SynthesisOptions o = mocap::randomSubject(motion, seed);
  o.variation.labelSwapProbability = 0.0;
  o.variation.placement = Pose();
  const mocap::MarkerSequence clip = mocap::synthesize(o, set);
  o.variation.noise = 0.0;
  o.variation.occlusionRate = 0.0;
  const mocap::MarkerSequence still = mocap::synthesize(o, set);
  Performance p;
  p.motion = motion;
  const int rest = 150;
  const int total = rest + clip.frameCount() + rest;
  for (int k = 0; k < total; ++k) {
    const int f = std::clamp(k - rest, 0, clip.frameCount() - 1);
    const mocap::MarkerSequence& from = k - rest == f ? clip : still;
    hal::MocapFrame frame;
    frame.sequence = static_cast<std::uint32_t>(k);
    frame.captureTimeNs = static_cast<std::uint64_t>(startNs + k * kFrameNs);
    frame.count = static_cast<std::uint16_t>(
        std::min<std::size_t>(set.markers.size(), hal::kMaxStreamMarkers));
    for (std::uint16_t i = 0; i < frame.count; ++i) {
      const Eigen::Vector3d x = place * from.position(f, i);
      frame.markers[i] = {i, from.isVisible(f, i), static_cast<float>(x.x()),
                          static_cast<float>(x.y()), static_cast<float>(x.z())};
    }
    p.frames.push_back(frame);
  }
  p.onsetNs = startNs + rest * kFrameNs;
  p.endNs = startNs + (rest + clip.frameCount() - 1) * kFrameNs;
  return p;
}

std::vector<Performance> session(const SessionModels& m) {
  const Motion motions[] = {
      Motion::HighTen,           Motion::RightHandHighFive,       Motion::LeftHandHighFive,
      Motion::LowTenRequest,     Motion::RightHandLowFiveRequest, Motion::LeftHandLowFiveRequest,
      Motion::FistHittingRequest};
  std::vector<Performance> out;
  std::int64_t t = 1'000'000'000;
  unsigned seed = 11;
  for (const Motion motion : motions) {
    out.push_back(perform(m, motion, seed++, t));
    t = static_cast<std::int64_t>(out.back().frames.back().captureTimeNs) + kFrameNs;
  }
  return out;
}

void BM_SymbolicLayerPerFrame(benchmark::State& state) {
  const SessionModels& m = *models().models;
  const std::vector<Performance> performances = session(m);
  auto ring = std::make_unique<MocapRing>();
  mimetic::firmware::rt::LatestValue<Decision> decisions;
  SymbolicLayer layer(m.markers, m.motions, m.interactions, *ring, decisions);
  std::size_t p = 0, f = 0;
  for (auto _ : state) {
    ring->tryPush(performances[p].frames[f]);
    layer.drain();
    if (++f == performances[p].frames.size()) {
      f = 0;
      p = (p + 1) % performances.size();
    }
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_SymbolicLayerPerFrame)->Unit(benchmark::kMicrosecond);

void BM_DecisionLatency(benchmark::State& state) {
  const SessionModels& m = *models().models;
  const std::vector<Performance> performances = session(m);
  double afterEnd = 0.0, fromOnset = 0.0;
  int decided = 0, right = 0;
  for (auto _ : state) {
    auto ring = std::make_unique<MocapRing>();
    mimetic::firmware::rt::LatestValue<Decision> decisions;
    SymbolicLayer layer(m.markers, m.motions, m.interactions, *ring, decisions);
    // Every new decision to act, over the whole stream.
    std::vector<Decision> acts;
    std::uint64_t seq = 0, lastId = 0;
    for (const Performance& p : performances) {
      for (const hal::MocapFrame& frame : p.frames) {
        ring->tryPush(frame);
        layer.drain();
        Decision d;
        if (decisions.readLatest(d, seq) && d.kind == Decision::Kind::Act &&
            d.decisionId != lastId) {
          lastId = d.decisionId;
          acts.push_back(d);
        }
      }
    }
    // Each performance's decision: the first from its onset to the next one's.
    afterEnd = fromOnset = 0.0;
    decided = right = 0;
    for (std::size_t k = 0; k < performances.size(); ++k) {
      const Performance& p = performances[k];
      const std::int64_t until =
          k + 1 < performances.size() ? performances[k + 1].onsetNs : INT64_MAX;
      // The loop acts on the first decision and takes a revision within revisionSeconds of it
      // (2 s, FirmwareLoop): the robot's decision is the last one in that window.
      const Decision* first = nullptr;
      const Decision* last = nullptr;
      for (const Decision& d : acts) {
        if (d.decidedAtNs < p.onsetNs || d.decidedAtNs >= until) continue;
        if (first == nullptr) first = &d;
        if (d.decidedAtNs - first->decidedAtNs < kRevisionNs) last = &d;
      }
      if (last != nullptr) {
        const Decision& d = *last;
        ++decided;
        const bool ok =
            d.partnerLabel == interaction::motionLabel(p.motion) &&
            d.robotLabel == interaction::motionLabel(interaction::cooperativeAnswer(p.motion));
        right += ok ? 1 : 0;
        afterEnd += static_cast<double>(d.decidedAtNs - p.endNs) * 1e-6;
        fromOnset += static_cast<double>(d.decidedAtNs - p.onsetNs) * 1e-6;
        if (std::getenv("BENCH_DEBUG") != nullptr) {
          std::printf(
              "%s: robot %d partner %d (%s), %+.0f ms from the onset, %+.0f ms from the "
              "end\n",
              mocap::motionName(p.motion), d.robotLabel, d.partnerLabel, ok ? "right" : "wrong",
              static_cast<double>(d.decidedAtNs - p.onsetNs) * 1e-6,
              static_cast<double>(d.decidedAtNs - p.endNs) * 1e-6);
        }
      }
    }
  }
  const double n = std::max(decided, 1);
  state.counters["decision_after_end_ms"] = afterEnd / n;
  state.counters["onset_to_decision_ms"] = fromOnset / n;
  state.counters["decided"] = decided;
  state.counters["right"] = right;
  state.counters["interactions"] = static_cast<double>(performances.size());
}
BENCHMARK(BM_DecisionLatency)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
