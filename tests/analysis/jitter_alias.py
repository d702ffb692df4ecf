#!/usr/bin/env python3
"""How well can a count log tell edge jitter from sampling jitter? (docs/analysis.md, "What the
counts can and cannot tell apart")

Both leave the cumulative count at each sampling instant off by an independent error e_n, so both
give the counts the same correlation (a flip moves one count from a sample to the next). They
differ only in e_n's distribution given the boundary's phase u in its pulse spacing (pulses at
j - u, spacings as unit, s = sigma times the pulse rate):

  sampling jitter: the instant moves by x ~ N(0, s^2): e = floor(u + x);
  edge jitter:     each pulse moves on its own: e = sum of independent +-1 crossings.

The information per boundary to tell them apart is the Kullback-Leibler divergence of the edge
jitter's e from the sampling jitter's nearest e (its s fitted), averaged over u. Times the number
of boundaries it is the expected log-likelihood ratio of a log (nats); delta BIC between the two
(one parameter each) is twice that. Standard library only.

usage: jitter_alias.py [--samples N] [S ...]   (S: sigma times the pulse rate; default the grid's)
"""
import argparse
import math


def phi(z):
    return 0.5 * math.erfc(-z / math.sqrt(2.0))


def sampling(u, s, k_max=14):
    return {k: max(phi((k + 1 - u) / s) - phi((k - u) / s), 1e-300) for k in range(-k_max, k_max + 1)}


def edge(u, s, k_max=14):
    dist = {0: 1.0}
    for j in range(-k_max, k_max + 1):
        pos = j - u
        if j >= 1:  # after the boundary: counted before it when it moves back past it
            q, step = phi(-pos / s), 1
        else:  # before it: lost to the next sample when it moves past it
            q, step = 1.0 - phi(-pos / s), -1
        nxt = {}
        for k, p in dist.items():
            nxt[k] = nxt.get(k, 0.0) + p * (1.0 - q)
            nxt[k + step] = nxt.get(k + step, 0.0) + p * q
        dist = nxt
    return dist


def divergence(s_edge, s_samp, phases=40):
    total = 0.0
    for i in range(phases):
        u = (i + 0.5) / phases
        pe = edge(u, s_edge)
        ps = sampling(u, s_samp)
        total += sum(p * math.log(p / ps.get(k, 1e-300)) for k, p in pe.items() if p > 1e-15)
    return total / phases


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--samples", type=int, default=20000)
    ap.add_argument("s", nargs="*", type=float, default=[0.1125, 0.225, 0.45, 0.9, 1.8])
    a = ap.parse_args()
    print("sigma x rate | nearest sampling jitter | KL per boundary | log-likelihood ratio over %d samples"
          % a.samples)
    for s in a.s:
        best = min((divergence(s, s * f / 100.0), s * f / 100.0) for f in range(30, 121, 2))
        print("%.4g | %.4g | %.3g | %.3g nats" % (s, best[1], best[0], best[0] * a.samples))


if __name__ == "__main__":
    main()
