#!/usr/bin/env python3
"""Runs one of FreeFem's shipped MetricPk examples (Debian package freefem++-doc) twice:
as shipped (MetricPk), and with only `load "MetricPk"` -> `load "AnisoMetric"` and
`MetricPk(` -> `anisoMetric(` swapped (by sed). Each run is the unchanged script included by a
wrapper that appends <example>.measure.edp (errors on the final mesh, "MEASURE name value"
lines). Both runs must exit 0; the measures are printed side by side, with our errors also
rescaled to MetricPk's triangle count by the optimal rate of the error (equal count).

Exit 0: both ran; 1: a run failed or printed no measures (or --check failed); 77: the
example is not installed (CTest SKIP_RETURN_CODE).
"""
import argparse
import os
import re
import shutil
import subprocess
import sys
import time

SKIP = 77


def parse_args():
    a = argparse.ArgumentParser(description=__doc__)
    a.add_argument("--example", required=True, help="e.g. APk-MetricPk.edp")
    a.add_argument("--examples-dir", default="/usr/share/doc/freefem++/examples/plugin")
    a.add_argument("--freefem", default="FreeFem++")
    a.add_argument("--work", required=True, help="scratch folder (emptied)")
    a.add_argument("--degree", type=int, default=0, help="k: rates N^-k/2 (H1), N^-(k+1)/2 (L2) for equal count")
    a.add_argument("--max-ratio", type=float, default=0,
                   help="fail unless ours/MetricPk <= this at equal count for the errors of --check (0 = no check)")
    a.add_argument("--check", default="",
                   help="comma list of the errors --max-ratio applies to, e.g. H1_P3 (default: every error)")
    a.add_argument("--exact-derivatives", type=float, default=0,
                   help="fail unless our max|D - d^m f| <= this (0 = no check)")
    return a.parse_args()


def run_freefem(freefem, script, cwd):
    t0 = time.time()
    r = subprocess.run([freefem, "-nw", "-v", "0", script], cwd=cwd, capture_output=True, text=True)
    return r.returncode, r.stdout + r.stderr, time.time() - t0


def prepare(args, here, which):
    """The run folder of `which` ('MetricPk' or 'anisoMetric') with the (swapped) copy and its wrapper."""
    src = os.path.join(args.examples_dir, args.example)
    d = os.path.join(args.work, which)
    os.makedirs(d)
    dst = os.path.join(d, args.example)
    if which == "MetricPk":
        shutil.copyfile(src, dst)
    else:
        with open(dst, "w") as out:
            subprocess.run(["sed", "-e", 's/load "MetricPk"/load "AnisoMetric"/', "-e", "s/MetricPk(/anisoMetric(/g", src],
                           stdout=out, check=True)
    stem = os.path.splitext(args.example)[0]
    with open(os.path.join(here, stem + ".measure.edp")) as f:
        tail = f.read()
    with open(os.path.join(d, "run.edp"), "w") as f:
        f.write(f'include "{args.example}"\n{tail}')
    return d


def measures(output):
    return {m.group(1): float(m.group(2)) for m in re.finditer(r"^MEASURE (\S+) (\S+)$", output, re.M)}


def rate(name, k):
    """Optimal rate of an error named H1_* / L2_* for degree k (N^-k/2, N^-(k+1)/2)."""
    if not k:
        return None
    if name.startswith("H1"):
        return k / 2
    if name.startswith("L2"):
        return (k + 1) / 2
    return None


def print_table(pk, ours, k):
    n_pk, n_ours = pk.get("triangles"), ours.get("triangles")
    print(f"{'measure':<14} {'MetricPk':>12} {'anisoMetric':>12} {'ours@N_pk':>12} {'ratio':>7}")
    ratios = {}
    for name in pk:
        line = f"{name:<14} {pk[name]:>12.6g} {ours.get(name, float('nan')):>12.6g}"
        r = rate(name, k)
        if r and n_pk and n_ours and name in ours:
            eq = ours[name] * (n_ours / n_pk) ** r  # error ~ C N^-r: ours at MetricPk's count
            ratios[name] = eq / pk[name] if pk[name] > 0 else float("inf")
            line += f" {eq:>12.6g} {ratios[name]:>7.3f}"
        print(line)
    for label, m in (("MetricPk", pk), ("anisoMetric", ours)):
        if "mass" in m and "triangles" in m:
            print(f"{label}: mass {m['mass']:g} -> {m['triangles']:g} triangles = {m['triangles'] / m['mass']:.3f} x mass")
    return ratios


def main():
    args = parse_args()
    here = os.path.dirname(os.path.abspath(__file__))
    if not os.path.isfile(os.path.join(args.examples_dir, args.example)):
        print(f"skipped: {args.example} not found in {args.examples_dir} (Debian package freefem++-doc)")
        return SKIP
    shutil.rmtree(args.work, ignore_errors=True)
    os.makedirs(args.work)
    reference = os.path.join(here, os.path.splitext(args.example)[0] + ".reference.edp")
    if os.path.isfile(reference):
        shutil.copy(reference, args.work)
        rc, out, secs = run_freefem(args.freefem, os.path.basename(reference), args.work)
        print(f"reference solution: exit {rc}, {secs:.1f} s: " + " ".join(l for l in out.splitlines() if "reference" in l))
        if rc != 0:
            print(out)
            return 1
    results, ok = {}, True
    for which in ("MetricPk", "anisoMetric"):
        d = prepare(args, here, which)
        rc, out, secs = run_freefem(args.freefem, "run.edp", d)
        results[which] = measures(out)
        notes = sorted({l.strip() for l in out.splitlines() if "anisoMetric note" in l})
        print(f"{which}: exit {rc}, {secs:.1f} s wall" + "".join("\n  " + n for n in notes))
        if rc != 0 or not results[which]:
            print(out[-3000:])
            ok = False
    if not ok:
        return 1
    ratios = print_table(results["MetricPk"], results["anisoMetric"], args.degree)
    if args.max_ratio > 0:
        checked = args.check.split(",") if args.check else list(ratios)
        bad = {n: ratios.get(n, float("nan")) for n in checked if not ratios.get(n, float("nan")) <= args.max_ratio}
        if bad or not checked:
            print(f"FAIL: ours/MetricPk at equal count above {args.max_ratio}: {bad}")
            return 1
    if args.exact_derivatives > 0:
        err = results["anisoMetric"].get("max|D-d3f|", float("inf"))
        if not err <= args.exact_derivatives:
            print(f"FAIL: our recovered derivatives are off by {err} > {args.exact_derivatives}")
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
