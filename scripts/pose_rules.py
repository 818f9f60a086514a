#!/usr/bin/env python3
"""Replays constriction selection rules on `bench_skeleton_eval --minima KIND` dumps (issue 6 item 3).

Usage:
  bench_skeleton_eval --noise 0 --poses 10 --first 1 --minima hand > g_hand.txt
  bench_skeleton_eval --noise 0 --poses 10 --first 1 --minima hand --perimeter 0.01 > p_hand.txt
  ... (same for humanoid, quadruped)
  scripts/pose_rules.py g_hand.txt:p_hand.txt g_humanoid.txt:p_humanoid.txt g_quadruped.txt:p_quadruped.txt

A third file per kind (g_hand.txt:p_hand.txt:s_hand.txt, from `--minima hand --section 0.0001`: every minimum of
the filtered perpendicular section girth, seventh session) adds the section rules.

Every `M` line of a dump is one strict local minimum of an arc's signal (the Gaussian-filtered g, or with
--perimeter the filtered contour perimeter) with its distance to the arc's top, value, dip depth, prominence,
prominence relative to the arc's g range (or to the perimeter) and the nearest true joint. A rule keeps the
minima that pass its test and thins them to be delta apart, lowest value first, as constriction_minima does
(it ignores end_margin = 0 and the rare same-vertex collision, so it can differ from the library by one
constriction on a pose). Printed per rule and kind: poses whose constriction count equals the most common
one (without noise the root / branch / extremity counts agree in 10/10, so this is item 3's figure), that
count, and the fraction of kept minima within 5 % of the diagonal of a true joint.
"""
import collections
import sys


def load(path):
    d = collections.defaultdict(lambda: collections.defaultdict(list))
    for line in open(path):
        if not line.startswith("M "):
            continue
        t = line.split()
        d[int(t[1])][t[2]].append(dict(top=float(t[6]), g=float(t[8]), dip=float(t[10]), prom=float(t[12]),
                                        rel=float(t[14]), dist=float(t[19])))
    return d


def thin(cands, delta):
    kept = []
    for m in sorted(cands, key=lambda m: m["g"]):
        if all(abs(m["top"] - k["top"]) >= delta for k in kept):
            kept.append(m)
    return kept


def evaluate(d, test, delta):
    total, good, n = {}, 0, 0
    for seed, arcs in d.items():
        total[seed] = 0
        for minima in arcs.values():
            kept = thin([m for m in minima if test(m)], delta)
            total[seed] += len(kept)
            n += len(kept)
            good += sum(1 for m in kept if m["dist"] <= 0.05)
    mode, agree = collections.Counter(total.values()).most_common(1)[0]
    return agree, mode, good / max(n, 1), [total[s] for s in sorted(total)]


def main():
    kinds = [arg.split(":") for arg in sys.argv[1:]]
    if not kinds:
        print(__doc__)
        return 2
    data = [tuple(load(f) for f in k) for k in kinds]
    sections = all(len(k) > 2 for k in kinds)
    rules = []
    for x in (0.03, 0.05, 0.08):
        rules.append(("g dip_depth >= %g (min_depth)" % x, 0, lambda m, x=x: m["dip"] >= x))
    for x in (0.02, 0.03, 0.04, 0.05, 0.06, 0.08, 0.1):
        rules.append(("g prominence >= %g" % x, 0, lambda m, x=x: m["prom"] >= x))
    for x in (0.1, 0.2, 0.3, 0.4, 0.5):
        rules.append(("g prominence >= %g x arc g range" % x, 0, lambda m, x=x: m["rel"] >= x))
    for x in (0.005, 0.01, 0.02, 0.03, 0.04, 0.06):
        rules.append(("perimeter prominence >= %g x perimeter" % x, 1, lambda m, x=x: m["rel"] >= x))
    if sections:
        for x in (0.005, 0.01, 0.02, 0.03, 0.04, 0.06):
            rules.append(("section prominence >= %g x girth" % x, 2, lambda m, x=x: m["rel"] >= x))
    best = None
    for name, signal, test in rules:
        for delta in (0.1, 0.125, 0.15):
            out = [evaluate(pair[signal], test, delta) for pair in data]
            cells = " | ".join("%d/10 (%d), %.0f %%" % (o[0], o[1], 100 * o[2]) for o in out)
            print("| %s, delta %g | %s |" % (name, delta, cells))
            worst = min(o[0] for o in out)
            if best is None or worst > best[0]:
                best = (worst, name, delta)
    print("\nbest worst-kind agreement: %d/10 (%s, delta %g)" % best)
    return 0


if __name__ == "__main__":
    sys.exit(main())
