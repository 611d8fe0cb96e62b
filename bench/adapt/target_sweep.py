#!/usr/bin/env python3
"""Triangle count against the requested --target, 500 to 200,000 (within +-3%).

Usage: bench/adapt/target_sweep.py [--exe build/adapt/anisometric] [targets...]
Runs `anisometric adapt --case reference` for the L2-P1 and H1-P1 (alpha = 100) metrics.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--exe", default=os.path.join(ROOT, "build", "adapt", "anisometric"))
    ap.add_argument("--iterations", type=int, default=2)
    ap.add_argument("targets", nargs="*", type=int,
                    default=[500, 1000, 2000, 5000, 10000, 20000, 50000, 100000, 200000])
    a = ap.parse_args()
    worst = 0.0
    print(f"{'metric':8s} {'target':>8s} {'triangles':>10s} {'dev%':>7s} {'remeshings':>10s} {'seconds':>8s}")
    for name, opts in (("L2-P1", ["--norm", "L2"]), ("H1-P1", ["--norm", "H1", "--alpha", "100"])):
        for n in a.targets:
            with tempfile.TemporaryDirectory() as out:
                cmd = [a.exe, "adapt", "--case", "reference", "--target", str(n), "--iterations",
                       str(a.iterations), "--out", out, "--quiet", "--no-errors"] + opts
                r = subprocess.run(cmd)
                if r.returncode != 0:
                    print(f"{name} {n}: failed ({r.returncode})")
                    return 2
                p = json.load(open(os.path.join(out, "summary.json")))["passes"][-1]
                dev = 100.0 * (p["triangles"] / n - 1)
                worst = max(worst, abs(dev))
                secs = sum(p["seconds"].values())
                print(f"{name:8s} {n:8d} {p['triangles']:10d} {dev:+7.2f} {p['remeshings']:10d} {secs:8.2f}", flush=True)
    print(f"largest deviation {worst:.2f}% ({'OK' if worst <= 3 else 'NOT OK'}: tolerance 3%)")
    return 0 if worst <= 3 else 1


if __name__ == "__main__":
    sys.exit(main())
