#!/usr/bin/env python3
"""The gallery benchmark: anisometric against FreeFem's MetricPk and adaptmesh, with the
defaults, on every function of the gallery (`anisometric adapt --case list`, the cases whose
description ends "f = <expression> on <domain>").

For every function, metric (L2-P1, L2-P2, H1-P1, H1-P2) and target N (2000, 8000) it makes
four final meshes:
  ours      `anisometric adapt --case F --norm .. --degree .. --target N` (the defaults, no
            other flag; the program itself meets N within 3%),
  plugin    FreeFem: the domain's initial mesh (square(30,30) mapped to the domain, or a
            buildmesh of the L-shape with 30 segments per unit), 8 plain passes of
            `adaptmesh(Th, m11, m12, m22, IsMetric=1)` with FreeFem's default options, the
            metric from `anisoMetric(Th, f, degree=k, norm=.., target=T)`,
  metricpk  the same loop with `MetricPk(Th, f, kDeg=k, rDeg=0|1, mass=M)`,
  adaptmesh the same initial mesh, 8 passes of FreeFem's default `adaptmesh(Th, f, err=E)`
            (one mesh per function and N, measured in all four norms),
(only nbvx, a capacity, is raised in FreeFem). T, M and E are tuned by a secant on
log(count) until the final count is within 3% of N (at most 6 loops). Every final mesh is
measured by ONE quadrature, `anisometric measure` (each triangle split in 16, degree-6 rule),
whoever made it. Errors are compared at N by the optimal rate, e * (count/N)^r, r = m/2 (L2)
or (m-1)/2 (H1), m = k+1 (a correction below 3% * r).

Outputs in --out (default bench/results/gallery): gallery.csv (one row per mesh: function,
metric, target, method, size parameter, count, the four errors), gallery.md (per cell: the
errors at N of ours, plugin, MetricPk, adaptmesh and the ratios ours/best peer and
plugin/best peer, with the geometric means and worst cells). FreeFem results are cached in
--cache (default bench/results/gallery/cache, keyed by the function, the method, the metric,
the size parameter and the plugin's .so hash), so a rerun only computes what changed; ours
are cached by the program's binary hash and flags.

Examples:
  bench/gallery.py --jobs 2                     # everything (slow: hours of CPU)
  bench/gallery.py --targets 2000 --jobs 2      # the 2000 column
  bench/gallery.py --quick                      # CI smoke: one function, one metric, 2000
  bench/gallery.py --targets 2000 --cached-only # the tables of what the cache holds
  bench/gallery.py --functions ridge,radial-xy2 --metrics L2-P2 --ours-flags="--alpha 30"
  bench/gallery.py --held-out --out bench/results/gallery/held-out   # the functions outside

--held-out measures, the same way, the functions of bench/gallery/held_out.txt instead of the
gallery: functions no default was chosen on (ours runs `anisometric adapt --function E --domain D`).
"""
import argparse
import concurrent.futures as cf
import csv
import hashlib
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import threading

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
HELD_OUT = os.path.join(HERE, "gallery", "held_out.txt")
METRICS = {"L2-P1": ("L2", 1), "L2-P2": ("L2", 2), "H1-P1": ("H1", 1), "H1-P2": ("H1", 2)}
KEY = {"L2-P1": "L2_P1", "L2-P2": "L2_P2", "H1-P1": "H1_P1", "H1-P2": "H1_P2"}
PEERS = ("metricpk", "adaptmesh")
QUICK = (["ridge"], ["L2-P1"], [2000])
LOCK = threading.Lock()


def rate(metric):
    norm, k = METRICS[metric]
    m = k + 1
    return m / 2 if norm == "L2" else (m - 1) / 2


def sha(path):
    with open(path, "rb") as f:
        return hashlib.sha1(f.read()).hexdigest()[:12]


def gallery(exe):
    """name -> (expression, domain) from the program's registry."""
    out = subprocess.run([exe, "adapt", "--case", "list"], capture_output=True, text=True, check=True).stdout
    cases = {}
    for line in out.splitlines():
        m = re.match(r"\s*(\S+)\s+.*; f = (.*) on (\S+)$", line)
        if m:
            cases[m.group(1)] = (m.group(2), m.group(3))
    return cases


def held_out(path):
    """name -> (expression, domain) from `name | expression | domain | description` lines."""
    cases = {}
    with open(path) as f:
        for line in f:
            if line.strip() and not line.lstrip().startswith("#"):
                name, expr, domain, _ = [x.strip() for x in line.split("|")]
                cases[name] = (expr, domain)
    return cases


def freefem_mesh(domain):
    """FreeFem statements building `mesh Th` for the domain text of the registry."""
    if domain == "square":
        return "mesh Th = square(30, 30, [2*x - 1, 2*y - 1]);"
    m = re.match(r"rect:([-\d.e]+),([-\d.e]+),([-\d.e]+),([-\d.e]+)$", domain)
    if m:
        x0, x1, y0, y1 = m.groups()
        return f"mesh Th = square(30, 30, [{x0} + ({x1} - {x0})*x, {y0} + ({y1} - {y0})*y]);"
    if domain == "lshape":  # [-1,1]^2 minus (0,1]^2, 30 segments per unit length
        return ("border b1(t=0,1){x=-1+2*t; y=-1;} border b2(t=0,1){x=1; y=-1+t;}\n"
                "border b3(t=0,1){x=1-t; y=0;} border b4(t=0,1){x=0; y=t;}\n"
                "border b5(t=0,1){x=-t; y=1;} border b6(t=0,1){x=-1; y=1-2*t;}\n"
                "mesh Th = buildmesh(b1(60) + b2(30) + b3(30) + b4(30) + b5(30) + b6(60));")
    raise SystemExit(f"gallery.py: no FreeFem mesh for the domain '{domain}'")


def ff_msh_to_gmsh(src, dst):
    """FreeFem's .msh (nv nt nbe / x y label / i j k label / ...) -> gmsh 2.2 ASCII."""
    with open(src) as f:
        tok = f.read().split()
    nv, nt = int(tok[0]), int(tok[1])
    pos = 3
    verts = [(tok[pos + 3 * i], tok[pos + 3 * i + 1]) for i in range(nv)]
    pos += 3 * nv
    tris = [tok[pos + 4 * t: pos + 4 * t + 3] for t in range(nt)]
    with open(dst, "w") as f:
        f.write("$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n%d\n" % nv)
        for i, (x, y) in enumerate(verts):
            f.write(f"{i + 1} {x} {y} 0\n")
        f.write("$EndNodes\n$Elements\n%d\n" % nt)
        for t, (a, b, c) in enumerate(tris):
            f.write(f"{t + 1} 2 2 1 1 {a} {b} {c}\n")
        f.write("$EndElements\n")
    return nt


class Bench:
    def __init__(self, a):
        self.a = a
        self.cases = held_out(HELD_OUT) if a.held_out else gallery(a.exe)
        self.so = os.path.join(a.plugin_dir, "AnisoMetric.so")
        self.so_hash = sha(self.so) if os.path.exists(self.so) else "none"
        self.exe_hash = sha(a.exe)
        os.makedirs(a.cache, exist_ok=True)
        self.template = open(os.path.join(HERE, "gallery", "peer_loop.edp")).read()

    # --- cache -------------------------------------------------------------------------
    def cached(self, key, compute):
        h = hashlib.sha1(json.dumps(key, sort_keys=True).encode()).hexdigest()[:16]
        path = os.path.join(self.a.cache, h + ".json")
        if os.path.exists(path) and not self.a.no_cache:
            with open(path) as f:
                return json.load(f)
        if self.a.cached_only:
            return {"failed": "not in the cache (--cached-only)"}
        r = compute()
        r["key"] = key
        if "failed" in r:  # not cached: a failure may be transient
            return r
        with open(path + ".tmp", "w") as f:
            json.dump(r, f)
        os.replace(path + ".tmp", path)
        return r

    def source(self, case):
        """The program's options naming the function: its case, or its expression and domain."""
        if self.a.held_out:
            return ["--function", self.cases[case][0], "--domain", self.cases[case][1]]
        return ["--case", case]

    def measure(self, case, mesh):
        out = subprocess.run(["nice", self.a.exe, "measure", "--mesh", mesh] + self.source(case),
                             capture_output=True, text=True)
        if out.returncode != 0:
            raise RuntimeError(f"measure {case} {mesh}: {out.stderr.strip()}")
        return json.loads(out.stdout)

    # --- FreeFem loops -----------------------------------------------------------------
    def freefem_once(self, case, method, metric, size):
        expr, domain = self.cases[case]
        norm, k = METRICS[metric] if metric else ("L2", 1)
        key = {"case": case, "expr": expr, "domain": domain, "method": method, "metric": metric,
               "size": size, "passes": self.a.passes, "so": self.so_hash if method == "plugin" else ""}
        if method == "plugin" and self.a.plugin_args:
            key["plugin_args"] = self.a.plugin_args

        def compute():
            with tempfile.TemporaryDirectory(prefix="gallery-") as d:
                script = os.path.join(d, "loop.edp")
                with open(script, "w") as f:
                    extra = "".join(", " + x for x in self.a.plugin_args.split()) if method == "plugin" else ""
                    f.write(self.template.replace("@FUNCTION@", expr).replace("@MESH@", freefem_mesh(domain))
                            .replace("@PLUGIN_ARGS@", extra))
                ffmsh, gm = os.path.join(d, "final.msh"), os.path.join(d, "final_gmsh.msh")
                env = dict(os.environ, FF_LOADPATH=f"{self.a.plugin_dir};/usr/lib/freefem++")
                cmd = ["nice", "FreeFem++", "-nw", "-ns", "-v", "0", script, "-method", method, "-degree", str(k),
                       "-norm", norm, "-size", repr(size), "-passes", str(self.a.passes), "-out", ffmsh]
                r = subprocess.run(cmd, capture_output=True, text=True, env=env, cwd=d)
                if r.returncode != 0 or not os.path.exists(ffmsh):
                    return {"failed": (r.stdout + r.stderr)[-400:]}
                ff_msh_to_gmsh(ffmsh, gm)
                res = self.measure(case, gm)
                if self.a.keep_meshes:
                    dst = os.path.join(self.a.out, "meshes", f"{case}_{method}_{metric or 'any'}_{size:.6g}.msh")
                    os.makedirs(os.path.dirname(dst), exist_ok=True)
                    shutil.copy(gm, dst)
                return res
        return self.cached(key, compute)

    def tune(self, case, method, metric, target, guess):
        """Secant on log(count) over the size parameter; returns the closest run and its size."""
        gamma = -1.0 if method == "adaptmesh" else 1.0  # count ~ size^gamma
        hist = []
        size = guess
        for _ in range(self.a.max_loops):
            r = self.freefem_once(case, method, metric, float("%.6g" % size))
            if "failed" in r:
                if self.a.cached_only:
                    break
                size *= 0.7 if gamma > 0 else 1.4
                continue
            hist.append((size, r))
            n = r["triangles"]
            if abs(n / target - 1) <= self.a.count_tolerance:
                break
            if len(hist) >= 2:
                (s0, r0), (s1, r1) = hist[-2], hist[-1]
                if r0["triangles"] != r1["triangles"] and s0 != s1:
                    g = math.log(r1["triangles"] / r0["triangles"]) / math.log(s1 / s0)
                    if (g > 0) == (gamma > 0) and 0.3 < abs(g) < 3:
                        gamma = g
            size = size * (target / n) ** (1 / gamma)
        if not hist:
            return None
        size, r = min(hist, key=lambda h: abs(h[1]["triangles"] / target - 1))
        return dict(r, size=size, loops=len(hist))

    # --- ours ----------------------------------------------------------------------------
    def ours(self, case, metric, target):
        norm, k = METRICS[metric]
        flags = self.a.ours_flags.split()
        key = {"case": case, "metric": metric, "target": target, "exe": self.exe_hash, "flags": flags,
               "expr": self.cases[case][0]}

        def compute():
            with tempfile.TemporaryDirectory(prefix="gallery-ours-") as d:
                cmd = ["nice", self.a.exe, "adapt"] + self.source(case) + ["--norm", norm, "--degree", str(k),
                       "--target", str(target), "--out", d, "--quiet"] + flags
                r = subprocess.run(cmd, capture_output=True, text=True)
                if r.returncode != 0:
                    return {"failed": r.stderr[-400:]}
                return self.measure(case, os.path.join(d, "final.msh"))
        return self.cached(key, compute)

    # --- one cell ----------------------------------------------------------------------
    def guess(self, method, target):
        # measured first guesses (count / size of a plain loop): MetricPk realises ~3.2 mass
        return {"plugin": target / 1.2, "metricpk": target / 3.2, "adaptmesh": 0.0006 * 2000 / target}[method]

    def scaled_guess(self, case, method, metric, target):
        """Start from a smaller target's tuned size, scaled linearly in the count."""
        for t in sorted(self.a.targets):
            if t >= target:
                break
            prev = self.results.get((case, method, metric, t))
            if prev:
                s = prev["size"] * (target / prev["triangles"]) ** (-1 if method == "adaptmesh" else 1)
                return s
        return self.guess(method, target)

    def run(self):
        a = self.a
        self.results = {}
        jobs = []
        for t in sorted(a.targets):
            for case in a.functions:
                for metric in a.metrics:
                    if "ours" in a.methods:
                        jobs.append(("ours", case, metric, t))
                    for meth in ("plugin", "metricpk"):
                        if meth in a.methods:
                            jobs.append((meth, case, metric, t))
                if "adaptmesh" in a.methods:
                    jobs.append(("adaptmesh", case, None, t))

        def do(job):
            meth, case, metric, t = job
            if meth == "ours":
                r = self.ours(case, metric, t)
            else:
                r = self.tune(case, meth, metric, t, self.scaled_guess(case, meth, metric, t))
            with LOCK:
                self.results[(case, meth, metric, t)] = r
                n = r.get("triangles", "FAILED") if r else "FAILED"
                print(f"  {case:18s} {meth:9s} {metric or 'all':6s} N={t}: {n}", flush=True)
        # jobs of a smaller target first (their sizes seed the larger ones)
        for t in sorted(a.targets):
            batch = [j for j in jobs if j[3] == t]
            with cf.ThreadPoolExecutor(max_workers=a.jobs) as ex:
                list(ex.map(do, batch))
        return self.results


def at_target(r, metric, target):
    if not r or "errors" not in r:
        return None
    return r["errors"][KEY[metric]] * (r["triangles"] / target) ** rate(metric)


def write_tables(a, results):
    os.makedirs(a.out, exist_ok=True)
    rows = []
    for (case, meth, metric, t), r in sorted(results.items(), key=lambda kv: str(kv[0])):
        if not r:
            continue
        rows.append({"function": case, "metric": metric or "all", "target": t, "method": meth,
                     "size": r.get("size", ""), "triangles": r.get("triangles", ""),
                     **{k: r.get("errors", {}).get(k, "") for k in KEY.values()}})
    with open(os.path.join(a.out, "gallery.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["function", "metric", "target", "method", "size", "triangles"] + list(KEY.values()))
        w.writeheader()
        w.writerows(rows)
    lines = ["# Gallery: errors at the target count (own norm), ours / best peer", "",
             "Made by `bench/gallery.py " + " ".join(sys.argv[1:]) + "`. Errors rescaled to the target by the optimal rate;",
             "best peer = min(MetricPk, adaptmesh default). Ratio < 1: ours wins; the goal is <= 0.8.", "",
             "| function | metric | N | ours | plugin | MetricPk | adaptmesh | ours/best | plugin/best |",
             "|---|---|---:|---:|---:|---:|---:|---:|---:|"]
    ratios = {"ours": [], "plugin": []}
    for t in sorted(a.targets):
        for case in a.functions:
            for metric in a.metrics:
                e = {m: at_target(results.get((case, m, metric, t)), metric, t) for m in ("ours", "plugin", "metricpk")}
                e["adaptmesh"] = at_target(results.get((case, "adaptmesh", None, t)), metric, t)
                peers = [e[p] for p in PEERS if e[p]]
                best = min(peers) if peers else None
                cells = []
                for m in ("ours", "plugin"):
                    if e[m] and best:
                        q = e[m] / best
                        ratios[m].append((q, case, metric, t))
                        cells.append(f"{q:.2f}" + ("" if q <= 0.8 else (" *" if q <= 1 else " **")))
                    else:
                        cells.append("–")
                fmt = lambda v: f"{v:.3e}" if v else "–"
                lines.append(f"| {case} | {metric} | {t} | {fmt(e['ours'])} | {fmt(e['plugin'])} | {fmt(e['metricpk'])} | "
                             f"{fmt(e['adaptmesh'])} | {cells[0]} | {cells[1]} |")
    lines += ["", "`*`: ours better but above 0.8; `**`: ours worse than the best peer.", ""]
    for m, qs in ratios.items():
        if qs:
            gm = math.exp(sum(math.log(q[0]) for q in qs) / len(qs))
            worst = max(qs)
            won = sum(1 for q in qs if q[0] <= 0.8)
            lines.append(f"- {m}: geometric mean {gm:.3f}, worst {worst[0]:.2f} ({worst[1]} {worst[2]} {worst[3]}), "
                         f"{won}/{len(qs)} cells at or below 0.8, {sum(1 for q in qs if q[0] <= 1)}/{len(qs)} below 1")
    with open(os.path.join(a.out, "gallery.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines[-2:]))
    return ratios


def find(*cands):
    for c in cands:
        if os.path.exists(c):
            return c
    return cands[-1]


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--exe", default=find(os.path.join(ROOT, "build", "adapt", "anisometric"), "anisometric"),
                   help="the anisometric program")
    p.add_argument("--plugin-dir", default=os.path.join(ROOT, "build", "plugin"), help="folder of AnisoMetric.so")
    p.add_argument("--out", default=os.path.join(ROOT, "bench", "results", "gallery"), help="output folder")
    p.add_argument("--cache", default=None, help="cache folder (default <out>/cache)")
    p.add_argument("--functions", default="", help="comma list of gallery functions (default: all)")
    p.add_argument("--metrics", default=",".join(METRICS), help="comma list of L2-P1,L2-P2,H1-P1,H1-P2")
    p.add_argument("--targets", default="2000,8000", help="comma list of triangle counts")
    p.add_argument("--methods", default="ours,plugin,metricpk,adaptmesh", help="comma list of the four methods")
    p.add_argument("--ours-flags", default="", help="extra flags for `anisometric adapt` (for trying candidate defaults)")
    p.add_argument("--plugin-args", default="", help="extra anisoMetric arguments, space-separated, e.g. 'grading=1 diameter=5'")
    p.add_argument("--passes", type=int, default=8, help="FreeFem adaptmesh passes")
    p.add_argument("--max-loops", type=int, default=6, help="FreeFem loops per secant tuning")
    p.add_argument("--count-tolerance", type=float, default=0.03, help="relative tolerance on the count")
    p.add_argument("--jobs", type=int, default=2, help="runs in parallel")
    p.add_argument("--quick", action="store_true", help="CI smoke: ridge, L2-P1, 2000; exit 1 unless ours < best peer")
    p.add_argument("--no-cache", action="store_true", help="recompute everything")
    p.add_argument("--cached-only", action="store_true", help="tables from the cache only (nothing is run; partial tables)")
    p.add_argument("--held-out", action="store_true",
                   help="the functions of bench/gallery/held_out.txt (outside the gallery) instead of the gallery's")
    p.add_argument("--keep-meshes", action="store_true", help="copy FreeFem's final meshes to <out>/meshes")
    a = p.parse_args()
    a.cache = a.cache or os.path.join(a.out, "cache")
    a.metrics = [m for m in a.metrics.split(",") if m]
    a.targets = [int(t) for t in a.targets.split(",") if t]
    a.methods = [m for m in a.methods.split(",") if m]
    for m in a.metrics:
        if m not in METRICS:
            p.error(f"unknown metric '{m}'")
    b = Bench(a)
    a.functions = [f for f in a.functions.split(",") if f] or list(b.cases)
    if a.quick:
        a.functions, a.metrics, a.targets = QUICK
    for f in a.functions:
        if f not in b.cases:
            p.error(f"'{f}' is not a gallery function (known: {', '.join(b.cases)})")
    results = b.run()
    ratios = write_tables(a, results)
    if a.quick:
        q = ratios["ours"]
        return 0 if q and all(x[0] < 1 for x in q) else 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
