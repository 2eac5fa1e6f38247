#!/usr/bin/python3
"""pomegranate 0.14 timings of a diagonal Gaussian HMM, for tools/bench/hmm_oracles.py.

usage: pomegranate_bench.py DIR [REPEATS]
  DIR  written by `bench_hmm_oracles --write-pomegranate-inputs=DIR`: forward_model.txt and
       forward_data.txt (bench_hmm's BM_Forward problem), bw_model.txt and bw_data.txt (the
       initial model and 5 sequences of BM_BaumWelch20Iterations), ours.txt (our figures), in the
       MODEL / DATA formats of tests/oracle/pomegranate_oracle.py (models are built the same way:
       one IndependentComponentsDistribution of NormalDistributions per state, from_matrix with
       merge="None"; that script's parsing and building live inside its main(), so they are
       repeated here).
Prints one JSON object: seconds (CPU, median over REPEATS, default 5) of model.log_probability
over the 200-frame sequence and of model.fit for 20 Baum-Welch iterations on the 5 sequences, and
relative differences of pomegranate's log-likelihoods to ours (a check that the models agree).

20 iterations: in fit()'s loop each pass calls from_summaries (the M-step of the previous pass's
E-step; a no-op on the first) and breaks when iteration >= max_iterations + 1, before summarize
(the E-step), so max_iterations = min_iterations = 19 with stop_threshold = -inf makes exactly 20
E-steps and 20 M-steps.
"""
import json
import statistics
import sys
import time
import timeit

import numpy as np
import pomegranate as pg

ITERATIONS = 20


def read_model(path):
    m = np.array(open(path).read().split(), dtype=float)
    n, d = int(m[0]), int(m[1])
    pos = 2
    pi = m[pos:pos + n]
    pos += n
    a = m[pos:pos + n * n].reshape(n, n)
    pos += n * n
    means = m[pos:pos + n * d].reshape(n, d)
    pos += n * d
    variances = m[pos:pos + n * d].reshape(n, d)
    return pi, a, means, variances


def read_data(path, d):
    x = np.array(open(path).read().split(), dtype=float)
    count, pos, out = int(x[0]), 1, []
    for _ in range(count):
        t = int(x[pos])
        pos += 1
        out.append(x[pos:pos + t * d].reshape(t, d).copy())
        pos += t * d
    return out


def build(params):
    pi, a, means, variances = params
    n, d = means.shape
    dists = [pg.IndependentComponentsDistribution(
        [pg.NormalDistribution(means[j, k], np.sqrt(variances[j, k])) for k in range(d)])
        for j in range(n)]
    return pg.HiddenMarkovModel.from_matrix(a, dists, pi, merge="None")


def rel(a, b):
    return abs(a - b) / max(abs(b), 1e-300)


def main(argv):
    directory = argv[1]
    repeats = int(argv[2]) if len(argv) > 2 else 5
    ours = [float(v) for v in open(directory + "/ours.txt").read().split()]

    fwd_params = read_model(directory + "/forward_model.txt")
    fwd_model = build(fwd_params)
    seq = read_data(directory + "/forward_data.txt", fwd_params[2].shape[1])[0]
    timer = timeit.Timer(lambda: fwd_model.log_probability(seq), timer=time.process_time)
    number, _ = timer.autorange()
    forward = statistics.median(t / number for t in timer.repeat(repeats, number))
    forward_rel = rel(fwd_model.log_probability(seq), ours[0])

    bw_params = read_model(directory + "/bw_model.txt")
    data = read_data(directory + "/bw_data.txt", bw_params[2].shape[1])
    initial = build(bw_params)
    initial_rel = rel(sum(initial.log_probability(s) for s in data), ours[1])
    fits, final = [], None
    for _ in range(max(1, min(repeats, 3))):  # seconds each
        model = build(bw_params)
        t0 = time.process_time()
        model.fit(data, stop_threshold=float("-inf"), min_iterations=ITERATIONS - 1,
                  max_iterations=ITERATIONS - 1, n_jobs=1, verbose=False)
        fits.append(time.process_time() - t0)
        final = sum(model.log_probability(s) for s in data)
    json.dump({
        "pomegranate": pg.__version__,
        "forward_s": forward,
        "forward_rel_diff_to_ours": forward_rel,
        "initial_logL_rel_diff_to_ours": initial_rel,
        "fit20_s": statistics.median(fits),
        "fit20_final_logL": final,
    }, sys.stdout)
    print()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
