#!/usr/bin/env python3
"""BAMG's scatter on FreeFem's shipped P3 example APk-AdaptEpsDeltaPk.edp (Debian freefem++-doc):
the script run as shipped (MetricPk) and with the two swaps (anisoMetric, plus the options
--opts appends to the call), its initial `massRef = Th.nt/2` multiplied by each factor of
--factors, the errors of the final mesh against the reference solution (ref.msh, ref.txt in
--ref, as tests/plugin/shipped/APk-AdaptEpsDeltaPk.reference.edp writes them) and the ratios
ours/MetricPk at equal count (rates N^-1.5 in H1, N^-2 in L2), their geometric mean and worst.

  FF_LOADPATH="build/plugin;/usr/lib/freefem++" python3 bench/freefem/shipped_p3_sweep.py \\
      --ref <folder with ref.msh, ref.txt> [--opts ",alpha=0"] [--factors 0.9,0.95,1,1.05,1.1]
      [--sub "real eps=0.01;=>real eps=0.02;"]

--sub replaces a text of the script in both runs (another problem needs its own reference).
MetricPk's results are kept in <ref>/metricpk_<tag>.txt for the next runs with the same --tag.
"""
import argparse
import math
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
MEASURE = os.path.join(HERE, "..", "..", "tests", "plugin", "shipped", "APk-AdaptEpsDeltaPk.measure.edp")
CALL = "MetricPk(Th,u,kDeg=kDeg,rDeg=rdeg, mass=massRef)"


def parse_args():
    a = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    a.add_argument("--ref", required=True, help="folder with ref.msh and ref.txt")
    a.add_argument("--opts", default="", help="appended to anisoMetric's arguments, e.g. ',alpha=0'")
    a.add_argument("--factors", default="0.9,0.95,1,1.05,1.1")
    a.add_argument("--sub", default="", help="'old=>new': a text of the script replaced in both runs")
    a.add_argument("--tag", default="", help="name of MetricPk's kept results (one per --sub)")
    a.add_argument("--src", default="/usr/share/doc/freefem++/examples/plugin/APk-AdaptEpsDeltaPk.edp")
    return a.parse_args()


def script(a, which, factor):
    s = open(a.src, encoding="latin-1").read()
    if a.sub:
        old, new = a.sub.split("=>")
        if old not in s:
            sys.exit(f"--sub: '{old}' is not in {a.src}")
        s = s.replace(old, new)
    s = s.replace("real massRef = Th.nt/2;", f"real massRef = Th.nt/2*{factor};")
    if which == "ours":
        s = s.replace('load "MetricPk"', 'load "AnisoMetric"').replace(CALL, "anisoMetric" + CALL[8:-1] + a.opts + ")")
    return s


def run(a, which, factor):
    """(triangles, H1 error, L2 error) of the final mesh."""
    d = os.path.join(a.ref, f"run_{which}_{os.getpid()}")
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, "ex.edp"), "w", encoding="latin-1") as f:
        f.write(script(a, which, factor))
    with open(os.path.join(d, "run.edp"), "w") as f:
        f.write('include "ex.edp"\n' + open(MEASURE).read())
    r = subprocess.run(["FreeFem++", "-nw", "-v", "0", "run.edp"], cwd=d, capture_output=True, text=True)
    m = {x.group(1): float(x.group(2)) for x in re.finditer(r"^MEASURE (\S+) (\S+)$", r.stdout, re.M)}
    if r.returncode or "H1_P3" not in m:
        sys.exit(f"{which} f={factor}: exit {r.returncode}\n{r.stdout[-2000:]}{r.stderr[-2000:]}")
    return m["triangles"], m["H1_P3"], m["L2_P3"]


def metricpk_results(a):
    path = os.path.join(a.ref, f"metricpk_{a.tag}.txt")
    kept = {}
    if os.path.exists(path):
        for line in open(path):
            f, n, h1, l2 = line.split()
            kept[f] = (float(n), float(h1), float(l2))
    return path, kept


def main():
    a = parse_args()
    path, pk = metricpk_results(a)
    geo = lambda v: math.exp(sum(map(math.log, v)) / len(v))
    r1, r2 = [], []
    for f in a.factors.split(","):
        if f not in pk:
            pk[f] = run(a, "pk", f)
            with open(path, "a") as out:
                out.write(f"{f} {pk[f][0]} {pk[f][1]} {pk[f][2]}\n")
        n, h1, l2 = pk[f]
        no, h1o, l2o = run(a, "ours", f)
        r1.append(h1o * (no / n) ** 1.5 / h1)
        r2.append(l2o * (no / n) ** 2 / l2)
        print(f"f={f} MetricPk N={n:.0f} H1={h1:.4g} L2={l2:.4g} | ours N={no:.0f} H1={h1o:.4g} L2={l2o:.4g}"
              f" | ratio H1 {r1[-1]:.3f} L2 {r2[-1]:.3f}")
    print(f"opts '{a.opts}': H1 geometric mean {geo(r1):.3f} worst {max(r1):.3f} | L2 {geo(r2):.3f} worst {max(r2):.3f}")


if __name__ == "__main__":
    main()
