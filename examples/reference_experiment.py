#!/usr/bin/env python3
"""The reference experiment of the thesis (W^{1,p} chapter, "Numerical results", table
comparativeRes): f = tanh((2x - sin 5y)/0.1) + x^3 + x y^2 on [-1,1]^2, meshes of 2000
triangles from the four metrics H1-P1 (alpha = 100), H1-P2, L2-P1, L2-P2; the 4x4 table of
interpolation errors and the quality table, next to the thesis' values.

Usage: examples/reference_experiment.py [--exe build/adapt/anisometric] [--out DIR]
                                        [--target 2000] [--iterations 3] [--no-metric-only]
Two tables: the default one (the metric with its default regularisation, BAMG, then the
error-driven post-processing `--optimize auto`) and the metric-only one (`--optimize off`:
what the metric alone gives the mesher). Exit status 0 when, in the DEFAULT table, every
metric wins in its own norm (the diagonal) and every diagonal value is at most the thesis'
value, 1 otherwise.
"""
import argparse
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

# rows: errors (with the thesis' scaling), columns: meshes
ROWS = [("|f - I1 f|_H1", "H1_P1", 1.0), ("10 |f - I2 f|_H1", "H1_P2", 10.0),
        ("100 ||f - I1 f||_L2", "L2_P1", 100.0), ("1e4 ||f - I2 f||_L2", "L2_P2", 1e4)]
METRICS = [  # name, adapt options (gmsh settings: see reference_experiment.md)
    ("H1-P1", ["--norm", "H1", "--degree", "1", "--alpha", "100"]),
    ("H1-P2", ["--norm", "H1", "--degree", "2", "--gradation", "0", "--smoothing", "0"]),
    ("L2-P1", ["--norm", "L2", "--degree", "1", "--gradation", "0", "--smoothing", "0"]),
    ("L2-P2", ["--norm", "L2", "--degree", "2", "--gradation", "0", "--smoothing", "0"]),
]
THESIS = {  # table comparativeRes, 2000 triangles
    "H1_P1": [1.35, 1.47, 1.43, 1.63],
    "H1_P2": [1.66, 1.17, 1.89, 1.47],
    "L2_P1": [1.54, 2.73, 0.759, 1.18],
    "L2_P2": [6.64, 6.61, 4.73, 3.17],
}
THESIS_QUALITY = {"H1-P1": (3.14, 6.02, 2.25), "H1-P2": (4.04, 4.18, 1.70)}


def find_exe():
    for b in ("build", "build-adapt", "build-release"):
        p = os.path.join(ROOT, b, "adapt", "anisometric")
        if os.path.exists(p):
            return p
    return "anisometric"


def run_all(a, variant, extra):
    """Run the four metrics; `extra` options for every run; results keyed by metric name."""
    results = {}
    for name, opts in METRICS:
        # the default runs where the README says (out/<metric>), the metric-only ones beside them
        out = os.path.join(a.out, name) if variant == "default" else os.path.join(a.out, variant, name)
        cmd = [a.exe, "adapt", "--case", "reference", "--target", str(a.target), "--iterations",
               str(a.iterations), "--out", out, "--quiet"] + opts + extra + a.extra
        print("$ " + " ".join(cmd), flush=True)
        r = subprocess.run(cmd)
        if r.returncode != 0:
            print(f"{name}: anisometric adapt failed ({r.returncode})", file=sys.stderr)
            return None
        with open(os.path.join(out, "summary.json")) as f:
            j = json.load(f)
        results[name] = j["passes"][-1]
        results[name]["regularisation"] = (j.get("grading", 0), j.get("lipschitz", 0))
    return results


def print_tables(a, results, title):
    """Print the error and quality tables; return whether every diagonal value wins its row and
    meets the thesis' value."""
    names = [m[0] for m in METRICS]
    print(f"\n=== {title} ===")
    print(f"Interpolation errors on the final meshes (thesis' value in brackets), target {a.target}:")
    print(f"{'':22s}" + "".join(f"{n + ' (' + str(results[n]['triangles']) + ')':>22s}" for n in names))
    ok = True
    for i, (label, key, scale) in enumerate(ROWS):
        line = f"{label:22s}"
        values = [scale * results[n]["errors"][key] for n in names]
        for j, v in enumerate(values):
            mark = "*" if j == i else " "
            line += f"{v:12.3f}{mark}[{THESIS[key][j]:6.3g}] "
        print(line)
        diagonal = values[i]
        if diagonal != min(values):
            ok = False
            print(f"  -> the {names[i]} metric does not give the smallest {label}")
        if a.target == 2000 and diagonal > THESIS[key][i]:
            ok = False
            print(f"  -> {names[i]}: {diagonal:.3f} above the thesis' {THESIS[key][i]}")
    print("Quality of the meshes (S: sliverness, Euclidean; rho, sigma: against the metric; thesis' value in brackets):")
    print(f"{'':10s}{'S':>16s}{'rho':>16s}{'sigma':>16s}{'triangles':>12s}{'passes':>8s}  regularisation")
    for n in names:
        q = results[n]["quality"]
        t = THESIS_QUALITY.get(n)
        cell = lambda v, k: f"{v:8.2f}" + (f" [{t[k]:5.2f}]" if t else "        ")
        g, l = results[n]["regularisation"]
        reg = ", ".join(x for x in ([f"grading {g:g}"] if g else []) + ([f"lipschitz {l:g}"] if l else [])) or "none"
        print(f"{n:10s}{cell(q['S'], 0)}{cell(q['rho'], 1)}{cell(q['sigma'], 2)}{results[n]['triangles']:12d}"
              f"{results[n]['pass']:8d}  {reg}")
    print("Per-stage seconds of the last pass:")
    for n in names:
        sec = results[n]["seconds"]
        print(f"{n:10s} " + ", ".join(f"{k} {v:.2f}" for k, v in sec.items()))
    return ok


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--exe", default=find_exe())
    ap.add_argument("--out", default="reference_experiment_out")
    ap.add_argument("--target", type=int, default=2000)
    ap.add_argument("--iterations", type=int, default=3)
    ap.add_argument("--no-metric-only", action="store_true", help="skip the second table (--optimize off)")
    ap.add_argument("extra", nargs="*", help="more options passed to every 'anisometric adapt' run")
    a = ap.parse_args()

    default = run_all(a, "default", [])
    if default is None:
        return 2
    metric_only = None
    if not a.no_metric_only:
        metric_only = run_all(a, "metric_only", ["--optimize", "off"])
        if metric_only is None:
            return 2
    ok = print_tables(a, default, "DEFAULT: the metric (with its default regularisation), BAMG, then the error-driven "
                                  "edge swaps and vertex moves (--optimize auto)")
    if metric_only is not None:
        print_tables(a, metric_only, "METRIC ONLY: the same without the post-processing (--optimize off): what the "
                                     "metric alone gives BAMG (informative; the exit status uses the table above)")
    print("\n" + ("OK: every metric wins in its own norm and meets the thesis' value (default table)"
                  if ok else "NOT OK: see the lines marked '->' in the default table"))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
