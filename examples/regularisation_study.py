#!/usr/bin/env python3
"""Study: what graded / quasi-acute regularisation of the metric (thesis Part III,
`anisometric adapt --grading G --lipschitz L`) does to the meshes BAMG realises, on the
thesis' reference function at ~2000 triangles, WITHOUT the error-driven optimiser
(`--optimize off`): the metric alone. The parts "defaults" and "sliverness" add the optimiser
(`--optimize auto|on`, `--sliverness-weight W`: its objective is the local error plus
W * (mean error) * S(T)^2); in --part pde-study every configuration is metric only except the
row "default + optimiser" (the optimiser driven by the recovered derivatives' local models).

Each configuration is run at 5 nearby targets (1900..2100) and the median of each quantity
is reported (the scatter of one configuration is +-2-4%, measured over 5 runs).

Usage:
  examples/regularisation_study.py [--exe build/adapt/anisometric] [--out DIR] [--jobs 2]
      [--part h1p1|all4|pde|pde-study|tune|tune2|defaults|sliverness|all] [--remeshers gmsh,ffbamg]
      [--markdown FILE]
Runs already present in --out (summary.json) are reused, so the study can be resumed.

--part pde-study runs `anisometric study` instead (PDE case, the finite element solution u_h
solved on every pass, derivatives recovered from u_h, TRUE errors |u - u_h|_H1 and
||u - u_h||_L2 plus the interpolation errors of u on the final mesh), one target per run:
  examples/regularisation_study.py --part pde-study [--case interior_layer] [--metrics H1-P1,L2-P1]
      [--alphas 10,30,100] [--remeshers gmsh,ffbamg] [--study-iterations 4]
Runs with a study.csv in --out are reused.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
TARGETS = [1900, 1950, 2000, 2050, 2100]
REG = [("none", 0, 0), ("G0.5", 0.5, 0), ("G1", 1, 0), ("G2", 2, 0),
       ("L0.25", 0, 0.25), ("L0.5", 0, 0.5), ("L1", 0, 1), ("G1+L0.5", 1, 0.5)]
METRICS = {  # as in examples/reference_experiment.py
    "H1-P1": ["--norm", "H1", "--degree", "1"],
    "H1-P2": ["--norm", "H1", "--degree", "2", "--gradation", "0", "--smoothing", "0"],
    "L2-P1": ["--norm", "L2", "--degree", "1", "--gradation", "0", "--smoothing", "0"],
    "L2-P2": ["--norm", "L2", "--degree", "2", "--gradation", "0", "--smoothing", "0"],
}
OWN = {"H1-P1": ("H1_P1", 1.0), "H1-P2": ("H1_P2", 10.0), "L2-P1": ("L2_P1", 100.0), "L2-P2": ("L2_P2", 1e4)}
THESIS = {"H1-P1": 1.35, "H1-P2": 1.17, "L2-P1": 0.759, "L2-P2": 3.17}


def find_exe():
    for b in ("build", "build-reg", "build-adapt", "build-release"):
        p = os.path.join(ROOT, b, "adapt", "anisometric")
        if os.path.exists(p):
            return p
    return "anisometric"


def emit(rows, markdown):
    """Print the table (and write it to `markdown` if given); the exit status 0."""
    text = "\n".join(rows)
    print(text)
    if markdown:
        with open(markdown, "w") as f:
            f.write(text + "\n")
    return 0


def execute(cmd):
    """Run cmd; None on success, else the reason (the end of its stderr)."""
    for attempt in range(3):  # the executable may be relinked while a long study runs
        try:
            r = subprocess.run(cmd, capture_output=True, text=True)
            break
        except OSError:
            time.sleep(2)
    else:
        return "cannot start " + cmd[0]
    return None if r.returncode == 0 else (r.stderr.strip()[-300:] or f"exit status {r.returncode}")


def run(exe, out, args):
    summary = os.path.join(out, "summary.json")
    if not os.path.exists(os.path.join(out, "final.png")):  # written last: the run completed
        cmd = [exe, "adapt", "--out", out, "--quiet"] + ([] if "--optimize" in args else ["--optimize", "off"]) + args
        failure = execute(cmd)
        if failure:
            return {"failed": failure}
    with open(summary) as f:
        j = json.load(f)
    last = j["passes"][-1]
    sec = sum(sum(p["seconds"].values()) for p in j["passes"])
    reg = sum(p["seconds"].get("regularise", 0) for p in j["passes"])
    return {"triangles": last["triangles"], "errors": last.get("errors"), "quality": last["quality"],
            "seconds": sec, "regularise": reg}


def run_study(exe, out, args):
    """One `anisometric study` run (a single target, no uniform mesh): its adapted row."""
    csv_path = os.path.join(out, "study.csv")
    wall_path = os.path.join(out, "wall_seconds.txt")
    if not (os.path.exists(csv_path) and os.path.exists(wall_path)):
        cmd = [exe, "study", "--out", out, "--quiet", "--no-uniform"] + args
        t0 = time.time()
        failure = execute(cmd)
        if failure:
            return {"failed": failure}
        with open(wall_path, "w") as f:
            f.write(f"{time.time() - t0:.3f}\n")
    with open(csv_path) as f:
        lines = f.read().splitlines()
    head = lines[0].split(",")
    row = next(dict(zip(head, l.split(","))) for l in lines[1:] if l.split(",")[head.index("mesh")] == "adapted")
    with open(wall_path) as f:
        wall = float(f.read())
    g = lambda k: float(row[k])
    return {"triangles": int(row["triangles"]), "h1": g("h1_error"), "l2": g("l2_error"), "interp_h1": g("interp_h1"),
            "interp_l2": g("interp_l2"), "S": g("S"), "rho": g("rho"), "sigma": g("sigma"),
            "regularise": g("regularise_passes_s"), "seconds": wall}


PDE_REG = [("none", 0, 0), ("G1", 1, 0), ("L0.5", 0, 0.5), ("G1+L0.5", 1, 0.5)]


def default_reg(metric, alpha):
    """The label of the PDE_REG row `anisometric study` uses by default (as `anisometric adapt`)."""
    return "L0.5" if metric == "H1-P1" and (alpha == 0 or alpha >= 30) else "G1"


def study_configurations(case, metrics, remeshers, alphas):
    """(label, metric, remesher, reg label, study options): the 4 regularisations of PDE_REG,
    on gmsh with gmsh's BAMG gradation 1.8 and smoothing 1 passed explicitly (as the `adapt`
    tables), plus the study's default where it differs from them (gmsh with the bound: BAMG
    gradation and smoothing off). On ffbamg (-ratio 0) the default is one of the 4 rows."""
    gmsh_defaults = {"gmsh": ["--gradation", "1.8", "--smoothing", "1"], "ffbamg": []}
    out = []
    for m in metrics:
        for rm in remeshers:
            for alpha in alphas:
                label = f"{case} {m} alpha={alpha}"
                base = ["--case", case] + METRICS[m][:4] + ["--alpha", str(alpha), "--remesher", rm]
                off = ["--optimize", "off"]  # the metric alone (the rows below "default + optimiser" add it)
                for rl, g, l in PDE_REG:
                    out.append((label, m, rm, rl, base + ["--grading", str(g), "--lipschitz", str(l)] + gmsh_defaults[rm] + off))
                if rm == "gmsh" and default_reg(m, alpha).startswith("L"):
                    out.append((label, m, rm, "default (L0.5 grad0)", base + off))
                # the program's defaults: regularisation and the optimiser driven by the recovered
                # derivatives' local models with the sliverness penalty
                out.append((label, m, rm, "default + optimiser", base + ["--optimize", "on"]))
    return out


def pde_study(a):
    metrics = a.metrics.split(",")
    confs = study_configurations(a.case, metrics, a.remeshers.split(","), [int(x) for x in a.alphas.split(",")])
    jobs = []
    for c in confs:
        label, metric, rm, rl, opts = c
        for t in TARGETS:
            d = os.path.join(a.out, "study", f"{label}_{rm}_{rl}_{t}".replace(" ", "_").replace("=", "").replace("(", "")
                             .replace(")", ""))
            jobs.append((c, t, d, opts + ["--targets", str(t), "--iterations", str(a.study_iterations)]))
    done = 0

    def one(j):
        nonlocal done
        r = run_study(a.exe, j[2], j[3])
        done += 1
        if done % 10 == 0:
            print(f"  {done}/{len(jobs)} runs", file=sys.stderr, flush=True)
        return r

    with ThreadPoolExecutor(max_workers=a.jobs) as pool:
        results = list(pool.map(one, jobs))
    by_conf = {}
    for (c, t, d, _), r in zip(jobs, results):
        by_conf.setdefault(c[:4], []).append(r)
    head = ("| case | remesher | regularisation | H1 true (min-max) | 100 L2 true (min-max) | H1 interp. | 100 L2 interp. "
            "| S | rho | sigma | triangles | reg. s / run s |")
    rows = [head, "|" + "|".join(["---"] * (head.count("|") - 1)) + "|"]
    for key, rs in by_conf.items():
        label, metric, rm, rl = key
        ok = [r for r in rs if "failed" not in r]
        if not ok:
            rows.append(f"| {label} | {rm} | {rl} | failed: {rs[0]['failed']} |")
            continue
        med = lambda k: statistics.median(r[k] for r in ok)
        alpha = int(label.split("alpha=")[1])
        # the study's default metric is one of the 4 rows except on gmsh with the bound (own row)
        is_default = rl == default_reg(metric, alpha) and (rm == "ffbamg" or not rl.startswith("L"))
        shown = rl + " (default)" if is_default else rl
        own = "h1" if metric.startswith("H1") else "l2"
        bold = lambda k, s: f"**{s}**" if k == own else s
        rows.append(f"| {label} | {rm} | {shown} | "
                    + bold("h1", f"{med('h1'):.3f}") + f" ({min(r['h1'] for r in ok):.3f}-{max(r['h1'] for r in ok):.3f}) | "
                    + bold("l2", f"{1e2 * med('l2'):.3f}") + f" ({1e2 * min(r['l2'] for r in ok):.3f}-{1e2 * max(r['l2'] for r in ok):.3f}) | "
                    f"{med('interp_h1'):.3f} | {1e2 * med('interp_l2'):.3f} | "
                    f"{med('S'):.2f} | {med('rho'):.2f} | {med('sigma'):.2f} | {int(med('triangles'))} | "
                    f"{med('regularise'):.2f} / {med('seconds'):.1f} |"
                    + ("" if len(ok) == len(rs) else f" ({len(rs) - len(ok)} failed)"))
    return emit(rows, a.markdown)


def configurations(part, remeshers, alphas=(10, 30, 100), regs=None):
    """(label, metric, remesher, reg label, adapt options) of the runs in `part`."""
    out = []
    # gmsh's BAMG gradation and smoothing at gmsh's defaults, explicitly (the program turns them
    # off by default when --lipschitz > 0; the rows labelled "grad0" measure that); ffbamg
    # always runs with -ratio 0.
    gmsh_defaults = {"gmsh": ["--gradation", "1.8", "--smoothing", "1"], "ffbamg": []}
    REG_ = [r for r in REG if regs is None or r[0] in regs]
    for rm in remeshers:
        if part in ("h1p1", "all"):
            for alpha in alphas:
                for rl, g, l in REG_:
                    out.append((f"reference H1-P1 alpha={alpha}", "H1-P1", rm, rl,
                                ["--case", "reference", "--alpha", str(alpha)] + METRICS["H1-P1"] +
                                ["--grading", str(g), "--lipschitz", str(l), "--remesher", rm] + gmsh_defaults[rm]))
        if part in ("all4", "all"):
            for m in ("H1-P2", "L2-P1", "L2-P2"):
                for rl, g, l in REG_:
                    if rl not in ("none", "G1", "L0.5", "G1+L0.5"):
                        continue
                    out.append((f"reference {m}", m, rm, rl, ["--case", "reference"] + METRICS[m] +
                                ["--grading", str(g), "--lipschitz", str(l), "--remesher", rm]))
        if part == "tune":  # the H1-P1 check: finer lipschitz values, alpha 30/50/100, BAMG gradation off
            for alpha in (30, 50, 100):
                for l in (0.35, 0.5, 0.75):
                    for extra, el in ((gmsh_defaults[rm], ""), (["--gradation", "0", "--smoothing", "0"], " grad0")):
                        out.append((f"reference H1-P1 alpha={alpha}", "H1-P1", rm, f"L{l}{el}",
                                    ["--case", "reference", "--alpha", str(alpha)] + METRICS["H1-P1"] +
                                    ["--grading", "0", "--lipschitz", str(l), "--remesher", rm] + extra))
        if part == "tune2":  # around the best of "tune": alpha 20/30, L 0.4-0.6, with grading, BAMG gradation off
            g0 = ["--gradation", "0", "--smoothing", "0"]
            for alpha, g, l in ((30, 0, 0.4), (30, 0, 0.6), (30, 1, 0.5), (30, 2, 0.5), (20, 0, 0.5), (20, 0, 0.75),
                                (100, 0, 0.5), (100, 0, 0.75)):
                out.append((f"reference H1-P1 alpha={alpha}", "H1-P1", rm, (f"G{g}+" if g else "") + f"L{l} grad0",
                            ["--case", "reference", "--alpha", str(alpha)] + METRICS["H1-P1"] +
                            ["--grading", str(g), "--lipschitz", str(l), "--remesher", rm] + g0))
        if part in ("defaults", "all"):  # the program's defaults against no regularisation, both with the optimiser
            for m in METRICS:
                base = ["--case", "reference"] + METRICS[m] + (["--alpha", "100"] if m == "H1-P1" else [])
                for opt in ("off", "auto"):
                    none = ["--grading", "0", "--lipschitz", "0"] + (gmsh_defaults[rm] if m == "H1-P1" else [])
                    out.append((f"reference {m} optimize={opt}", m, rm, "none", base + none + ["--optimize", opt, "--remesher", rm]))
                    out.append((f"reference {m} optimize={opt}", m, rm, "default", base + ["--optimize", opt, "--remesher", rm]))
        if part in ("sliverness", "all"):  # the optimiser's sliverness penalty (--sliverness-weight)
            for m in METRICS:
                base = (["--case", "reference", "--remesher", rm] + METRICS[m] +
                        (["--alpha", "100"] if m == "H1-P1" else []))
                out.append((f"reference {m} sliverness", m, rm, "metric only", base + ["--optimize", "off"]))
                weights = ("0", "0.003", "0.01", "0.03") if m == "H1-P1" else ("0", "0.003", "0.01")
                for w in weights:
                    out.append((f"reference {m} sliverness", m, rm, f"optimiser W{w}",
                                base + ["--optimize", "on", "--sliverness-weight", w]))
                if m == "H1-P1":  # the optimiser on the unregularised metric's mesh
                    out.append((f"reference {m} sliverness", m, rm, "no regularisation, optimiser W0.01",
                                base + ["--grading", "0", "--lipschitz", "0", "--optimize", "on"] + gmsh_defaults[rm]))
        if part in ("pde", "all"):
            for m in ("H1-P1", "L2-P1"):
                for rl, g, l in REG_:
                    if rl not in ("none", "G1", "L0.5", "G1+L0.5"):
                        continue
                    out.append((f"interior_layer {m} alpha=10", m, rm, rl,
                                ["--case", "interior_layer", "--alpha", "10"] + METRICS[m][:4] +
                                ["--grading", str(g), "--lipschitz", str(l), "--remesher", rm] + gmsh_defaults[rm]))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--exe", default=find_exe())
    ap.add_argument("--out", default="regularisation_study_out")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--part", default="all", choices=["h1p1", "all4", "pde", "pde-study", "tune", "tune2", "defaults", "sliverness", "all"])
    ap.add_argument("--remeshers", default="gmsh,ffbamg")
    ap.add_argument("--iterations", type=int, default=3)
    ap.add_argument("--alphas", default="10,30,100", help="alpha values of the H1-P1 part")
    ap.add_argument("--regs", help="comma-separated regularisation labels to run (default: all of "
                    + ", ".join(r[0] for r in REG) + ")")
    ap.add_argument("--markdown", help="also write the table to this file")
    ap.add_argument("--case", default="interior_layer", help="PDE case of --part pde-study")
    ap.add_argument("--metrics", default="H1-P1", help="metrics of --part pde-study (H1-P1, L2-P1, ...)")
    ap.add_argument("--study-iterations", type=int, default=4, help="passes per `anisometric study` run (its default)")
    a = ap.parse_args()
    if a.part == "pde-study":
        return pde_study(a)

    confs = configurations(a.part, a.remeshers.split(","), [int(x) for x in a.alphas.split(",")],
                           a.regs.split(",") if a.regs else None)
    jobs = []
    for c in confs:
        label, metric, rm, rl, opts = c
        for t in TARGETS:
            d = os.path.join(a.out, f"{label}_{rm}_{rl}_{t}".replace(" ", "_").replace("=", ""))
            jobs.append((c, t, d, opts + ["--target", str(t), "--iterations", str(a.iterations)]))
    with ThreadPoolExecutor(max_workers=a.jobs) as pool:
        results = list(pool.map(lambda j: run(a.exe, j[2], j[3]), jobs))

    rows = []
    by_conf = {}
    for (c, t, d, _), r in zip(jobs, results):
        by_conf.setdefault(c[:4], []).append(r)
    head = ("| case | remesher | regularisation | own error (median) | H1-P1 | 10 H1-P2 | 100 L2-P1 | 1e4 L2-P2 "
            "| S | rho | sigma | triangles | reg. s / run s |")
    rows.append(head)
    rows.append("|" + "|".join(["---"] * (head.count("|") - 1)) + "|")
    for key, rs in by_conf.items():
        label, metric, rm, rl = key
        ok = [r for r in rs if "failed" not in r]
        if not ok:
            rows.append(f"| {label} | {rm} | {rl} | failed: {rs[0]['failed']} |")
            continue
        med = lambda f: statistics.median(f(r) for r in ok)
        cell = lambda k, s: f"{med(lambda r: s * r['errors'][k]):.3f}" if ok[0]["errors"] else "-"
        own_key, own_scale = OWN[metric]
        lo = min(own_scale * r["errors"][own_key] for r in ok) if ok[0]["errors"] else float("nan")
        hi = max(own_scale * r["errors"][own_key] for r in ok) if ok[0]["errors"] else float("nan")
        rows.append(f"| {label} | {rm} | {rl} | **{cell(own_key, own_scale)}** ({lo:.3f}-{hi:.3f}) | "
                    f"{cell('H1_P1', 1)} | {cell('H1_P2', 10)} | {cell('L2_P1', 100)} | {cell('L2_P2', 1e4)} | "
                    f"{med(lambda r: r['quality']['S']):.2f} | {med(lambda r: r['quality']['rho']):.2f} | "
                    f"{med(lambda r: r['quality']['sigma']):.2f} | {int(med(lambda r: r['triangles']))} | "
                    f"{med(lambda r: r['regularise']):.2f} / {med(lambda r: r['seconds']):.1f} |"
                    + ("" if len(ok) == len(rs) else f" ({len(rs) - len(ok)} failed)"))
    return emit(rows, a.markdown)


if __name__ == "__main__":
    sys.exit(main())
