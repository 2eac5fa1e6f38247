#!/usr/bin/python3
"""Our HMMs against GHMM and pomegranate in the same run, at the issue's size: 20 states x 67-D
Gaussians, forward over 200 frames, Baum-Welch over 5 sequences x 200 frames x 20 iterations.

usage: tools/bench/hmm_oracles.py [--no-build] [--repetitions N]
Builds bench_hmm and bench_hmm_oracles in build/release (under the shared build lock), runs
  bench_hmm          ours, diagonal (BM_Forward, BM_BaumWelch20Iterations)
  bench_hmm_oracles  GHMM (full covariance only), ours full covariance, ours 20 exact steps
  pomegranate_bench.py  pomegranate 0.14 (diagonal), on inputs written by bench_hmm_oracles
and prints one table: operation, ours, GHMM, pomegranate, ratios (theirs / ours; > 1 means ours
is faster). Times are medians over the repetitions, CPU time, except the "steps along ours" rows
(manual wall-clock time, see bench_hmm_oracles.cpp). Single-threaded: OPENBLAS_NUM_THREADS=1.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUILD = os.path.join(ROOT, "build", "release")
BENCH = os.path.join(BUILD, "tests", "benchmarks")
ENV = dict(os.environ, OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1")


def run_benchmark(exe, pattern, repetitions, cwd):
    out = subprocess.run(
        [os.path.join(BENCH, exe), "--benchmark_filter=" + pattern,
         "--benchmark_repetitions=%d" % repetitions, "--benchmark_report_aggregates_only=true",
         "--benchmark_format=json"],
        check=True, capture_output=True, text=True, env=ENV, cwd=cwd).stdout
    results = {}
    for b in json.loads(out)["benchmarks"]:
        name = b.get("run_name", b["name"])
        if b.get("error_occurred"):
            results[name] = {"error": b.get("error_message", "error")}
            continue
        if b.get("aggregate_name", "median") != "median" and repetitions > 1:
            continue
        scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[b["time_unit"]]
        manual = name.endswith("/manual_time")
        seconds = (b["real_time"] if manual else b["cpu_time"]) * scale
        counters = {k: v for k, v in b.items() if k in ("iterations_done", "logL", "iterations",
                                                      "relDiffToOurs", "relDiffLogLToOurs")}
        results[name.replace("/manual_time", "")] = {"s": seconds, **counters}
    return results


def fmt(seconds):
    if seconds is None:
        return "-"
    if isinstance(seconds, str):
        return seconds
    if seconds >= 1.0:
        return "%.3f s" % seconds
    return "%.3g ms" % (seconds * 1e3) if seconds >= 1e-3 else "%.3g us" % (seconds * 1e6)


def ratio(theirs, ours):
    return "-" if not isinstance(theirs, float) or ours is None else "%.2f" % (theirs / ours)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--no-build", action="store_true")
    ap.add_argument("--repetitions", type=int, default=5)
    args = ap.parse_args()
    if not args.no_build:
        subprocess.run(["flock", "/tmp/mimetic-build.lock", "cmake", "--build", BUILD, "-j2",
                        "--target", "bench_hmm", "bench_hmm_oracles"], check=True)
    with tempfile.TemporaryDirectory(prefix="mimetic_hmm_oracles_") as tmp:
        ours_diag = run_benchmark("bench_hmm", "^BM_(Forward|BaumWelch20Iterations)$",
                                  args.repetitions, tmp)
        oracles = run_benchmark("bench_hmm_oracles", ".", args.repetitions, tmp)  # cwd: GHMM logs
        subprocess.run([os.path.join(BENCH, "bench_hmm_oracles"),
                        "--write-pomegranate-inputs=" + tmp], check=True, env=ENV)
        ours_txt = open(os.path.join(tmp, "ours.txt")).read().split()
        pom = json.loads(subprocess.run(
            ["/usr/bin/python3", os.path.join(ROOT, "tools", "bench", "pomegranate_bench.py"), tmp,
             str(args.repetitions)], check=True, capture_output=True, text=True, env=ENV).stdout)

    def s(table, name):
        return table.get(name, {}).get("s")

    ghmm_straight = oracles.get("BM_GhmmBaumWelch20Iterations", {})
    rows = [
        ("forward 200 frames, diagonal", s(ours_diag, "BM_Forward"), None, pom["forward_s"]),
        ("forward 200 frames, full cov.", s(oracles, "BM_OursFullForward"),
         s(oracles, "BM_GhmmForward"), None),
        ("Baum-Welch 20 it., diagonal (exact 20 steps)",
         s(oracles, "BM_OursDiagonalBaumWelch20StepsAlongOurs"), None, pom["fit20_s"]),
        ("Baum-Welch 20 it., full cov. (exact 20 steps)",
         s(oracles, "BM_OursFullBaumWelch20StepsAlongOurs"),
         s(oracles, "BM_GhmmBaumWelch20StepsAlongOurs"), None),
        ("bench_hmm BM_BaumWelch20Iterations, diagonal (stops after %s it.)" % ours_txt[3],
         s(ours_diag, "BM_BaumWelch20Iterations"), None, None),
        ("baumWelch(maxIterations 20), full cov. (stops after %d it.)"
         % oracles.get("BM_OursFullBaumWelch20Iterations", {}).get("iterations", -1),
         s(oracles, "BM_OursFullBaumWelch20Iterations"),
         "fails (below)" if "error" in ghmm_straight else s(oracles, "BM_GhmmBaumWelch20Iterations"),
         None),
    ]
    head = ("operation", "ours", "GHMM", "pomegranate", "GHMM/ours", "pomegranate/ours")
    table = [head] + [(r[0], fmt(r[1]), fmt(r[2]), fmt(r[3]), ratio(r[2], r[1]),
                       ratio(r[3], r[1])) for r in rows]
    widths = [max(len(r[i]) for r in table) for i in range(len(head))]
    for i, r in enumerate(table):
        print("  ".join(c.ljust(w) if j == 0 else c.rjust(w) for j, (c, w) in
                        enumerate(zip(r, widths))))
        if i == 0:
            print("  ".join("-" * w for w in widths))
    print()
    print("20 states x 67-D, forward over 200 frames; Baum-Welch on 5 x 200 frames. Times: median"
          " of %d repetitions, CPU (exact-20-steps rows: wall clock, our extra E-step"
          " subtracted, GHMM's model conversion untimed)." % args.repetitions)
    print("GHMM has only full-covariance multivariate normals; pomegranate %s is run diagonal "
          "(IndependentComponentsDistribution of NormalDistribution)." % pom["pomegranate"])
    if "error" in ghmm_straight:
        print("GHMM Baum-Welch from our initial model, 20 x max_iter=1: " + ghmm_straight["error"])
    print("Agreement: GHMM forward rel. diff. to ours %.3g; GHMM step log-likelihoods %.3g; "
          "pomegranate forward %.3g, initial summed logL %.3g; pomegranate logL after 20 it. %.10g"
          " (ours after %s it. %s)." % (
              oracles.get("BM_GhmmForward", {}).get("relDiffToOurs", float("nan")),
              oracles.get("BM_GhmmBaumWelch20StepsAlongOurs", {}).get("relDiffLogLToOurs",
                                                                      float("nan")),
              pom["forward_rel_diff_to_ours"], pom["initial_logL_rel_diff_to_ours"],
              pom["fit20_final_logL"], ours_txt[3], ours_txt[2]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
