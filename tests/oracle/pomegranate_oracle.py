#!/usr/bin/python3
"""Oracle for tests/oracle/test_pomegranate_oracle.cpp: forward log-likelihoods of a diagonal
Gaussian HMM computed by pomegranate 0.14.

usage: pomegranate_oracle.py MODEL DATA OUT
  MODEL  whitespace-separated numbers: N d, pi (N), A (N x N row-major), means (N x d, state
         by state), variances (N x d)
  DATA   S, then per sequence: T, values (T x d, frame by frame)
  OUT    written: one log P(O|lambda) per sequence, one a line
Exit status 77 when numpy or pomegranate cannot be imported (the C++ test then skips).
"""
import sys


def main(argv):
    try:
        import numpy as np
        import pomegranate as pg
    except Exception as e:  # noqa: BLE001 - any import failure means "oracle unavailable"
        print("cannot import numpy/pomegranate: %s" % e)
        return 77
    model_path, data_path, out_path = argv[1:4]
    m = np.array(open(model_path).read().split(), dtype=float)
    n, d = int(m[0]), int(m[1])
    pos = 2
    pi = m[pos:pos + n]
    pos += n
    a = m[pos:pos + n * n].reshape(n, n)
    pos += n * n
    means = m[pos:pos + n * d].reshape(n, d)
    pos += n * d
    variances = m[pos:pos + n * d].reshape(n, d)
    dists = [pg.IndependentComponentsDistribution(
        [pg.NormalDistribution(means[j, k], np.sqrt(variances[j, k])) for k in range(d)])
        for j in range(n)]
    model = pg.HiddenMarkovModel.from_matrix(a, dists, pi, merge="None")

    x = np.array(open(data_path).read().split(), dtype=float)
    sequences, pos = int(x[0]), 1
    out = []
    for _ in range(sequences):
        t = int(x[pos])
        pos += 1
        obs = x[pos:pos + t * d].reshape(t, d)
        pos += t * d
        out.append(model.log_probability(obs))
    with open(out_path, "w") as f:
        for v in out:
            f.write("%.17g\n" % v)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
