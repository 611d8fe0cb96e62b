#!/usr/bin/env python3
"""The scale table: anisometric at 20k, 200k, 2M and 10^7 triangles.

For each size N (triangles) it runs, one at a time and at `nice -n 19`:
  * `anisometric adapt --case reference --norm L2 --degree 1 --target N` with each remesher
    (gmsh's BAMG, FreeFem's ffbamg): seconds per stage (summed over the passes, from
    summary.json; wall clock, so the machine's load average at the end of the run is
    printed next to them), the process tree's CPU seconds and peak resident memory
    (GNU time: the largest RSS of the program and of the children it waited for, gmsh's
    forked BAMG child or the ffbamg process), triangles per second (triangles produced by all
    passes / their wall seconds), bytes of peak memory per final triangle, the L2-P1 error;
  * with --freefem: FreeFem's own pass, MetricPk + adaptmesh (bench/scale/freefem_pass.edp,
    the same first background), with MetricPk's `mass` scaled once from a first run so that
    the count is near N; its errors measured by `anisometric measure`;
  * with --plugin: the plugin call against MetricPk in one FreeFem process on square(n, n),
    2 n^2 ~ N triangles (bench/freefem/bench_plugin_vs_metricpk.edp, CPU time, 1 thread).
Prints a Markdown table per part (and writes it to --markdown). A size whose run fails or
exceeds --timeout seconds is reported as such and the larger sizes of that part are skipped;
so is a size whose peak memory, extrapolated linearly in N from the previous size, would
exceed --memory-limit (default 20 GB of the machine's 24).

  bench/scale/scale_table.py --build build --sizes 20000,200000 --freefem --plugin
"""
import argparse
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from gallery import ff_msh_to_gmsh  # noqa: E402  (FreeFem .msh -> gmsh 2.2, one home)

STAGES = ["derivatives", "metric", "regularise", "remesh", "errors", "output", "final output"]


def run_tree(cmd, timeout, cwd=None, env=None):
    """Runs cmd at nice 19 under GNU time; returns (returncode, stdout, wall s, CPU s, peak RSS bytes).

    GNU time's wait4 gives the peak RSS of the program and of the children it waited for; a
    small process of its own forks it, so the peak is not the fork of this (large) script."""
    t0 = time.monotonic()
    with tempfile.TemporaryFile("w+") as out, tempfile.NamedTemporaryFile("r", suffix=".time") as usage:
        p = subprocess.Popen(["nice", "-n", "19", "/usr/bin/time", "-o", usage.name, "-f", "%M %U %S"] + cmd,
                             stdout=out, stderr=subprocess.STDOUT, cwd=cwd, env=env, start_new_session=True)
        try:
            rc = p.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGKILL)
            p.wait()
            rc = None
        out.seek(0)
        text = out.read()
        fields = (usage.read().strip().splitlines() or ["0 0 0"])[-1].split()
    try:
        rss_kb, user, system = int(fields[0]), float(fields[1]), float(fields[2])
    except (ValueError, IndexError):  # killed: GNU time wrote no figures
        rss_kb, user, system = 0, 0.0, 0.0
    return rc, text, time.monotonic() - t0, user + system, rss_kb * 1024


def ours(a, n, remesher):
    d = tempfile.mkdtemp(prefix=f"scale_{remesher}_{n}_", dir=a.tmp)
    cmd = [a.exe, "adapt", "--case", "reference", "--norm", "L2", "--degree", "1", "--target", str(n),
           "--iterations", str(a.iterations), "--remesher", remesher, "--out", os.path.join(d, "out"), "--quiet",
           "--accept-count-miss", "--threads", str(a.threads)]
    rc, text, wall, cpu, rss = run_tree(cmd, a.timeout)
    row = {"N": n, "remesher": remesher, "rc": rc, "wall": wall, "cpu": cpu, "rss": rss, "load": os.getloadavg()[0]}
    if rc == 0:
        with open(os.path.join(d, "out", "summary.json")) as f:
            s = json.load(f)
        row["stages"] = {k: sum(p["seconds"].get(k, 0.0) for p in s["passes"]) for k in STAGES}
        row["stages"]["final output"] = s.get("final_output_seconds", 0.0)
        row["passes"] = len(s["passes"])
        row["triangles"] = s["passes"][-1]["triangles"]
        row["produced"] = sum(p["triangles"] for p in s["passes"])
        errs = s["passes"][-1].get("errors") or {}
        row["L2_P1"] = errs.get("L2_P1")
    else:
        row["tail"] = text[-300:]
    shutil.rmtree(d, ignore_errors=True)
    return row


def freefem_pass(a, n):
    grid = min(max(round(2.5 * n ** 0.5), 60), 400)
    d = tempfile.mkdtemp(prefix=f"scale_ff_{n}_", dir=a.tmp)
    env = dict(os.environ, FF_LOADPATH="/usr/lib/freefem++")
    mass, row = n / 2.3, None  # MetricPk realises ~2.3 mass triangles here (200k: 62500 -> 144k)
    for attempt in range(2):
        out = os.path.join(d, "final.msh")
        cmd = ["FreeFem++", "-nw", "-v", "0", a.ff_pass, "-n", str(grid), "-mass", f"{mass:.6g}", "-passes",
               str(a.iterations), "-nbvx", str(max(1000000, n)), "-out", out]
        rc, text, wall, cpu, rss = run_tree(cmd, a.timeout, env=env)
        passes = [tuple(map(float, m)) for m in
                  re.findall(r"PASS \d+ TRIANGLES (\d+) METRIC ([0-9.e+-]+) ADAPT ([0-9.e+-]+)", text)]
        row = {"N": n, "rc": rc, "wall": wall, "cpu": cpu, "rss": rss, "mass": mass}
        if rc != 0 or not passes:
            row["tail"] = text[-300:]
            break
        row.update(triangles=int(passes[-1][0]), metric=sum(p[1] for p in passes), adapt=sum(p[2] for p in passes),
                   produced=sum(p[0] for p in passes), passes=len(passes))
        if abs(row["triangles"] / n - 1) <= 0.03 or attempt == 1:
            gm = os.path.join(d, "final_gmsh.msh")
            ff_msh_to_gmsh(out, gm)
            m = subprocess.run(["nice", "-n", "19", a.exe, "measure", "--mesh", gm, "--case", "reference"],
                               capture_output=True, text=True)
            row["L2_P1"] = json.loads(m.stdout)["errors"]["L2_P1"] if m.returncode == 0 else None
            break
        mass *= n / row["triangles"]
    shutil.rmtree(d, ignore_errors=True)
    return row


def plugin(a, n):
    side = round((n / 2) ** 0.5)
    env = dict(os.environ, FF_LOADPATH=f"{os.path.join(a.build, 'plugin')};/usr/lib/freefem++",
               OMP_WAIT_POLICY="passive")
    cmd = ["FreeFem++", "-nw", "-v", "0", a.ff_plugin, "-n", str(side), "-reps", "1" if n > 2500000 else "2",
           "-threads", "1"]
    rc, text, wall, cpu, rss = run_tree(cmd, a.timeout, env=env)
    rows = re.findall(r"^(func|P2FE)\s+(\S+)\s+([0-9.e+-]+)\s+([0-9.e+-]+)\s+([0-9.e+-]+)", text, re.M)
    return {"N": 2 * side * side, "rc": rc, "wall": wall, "rss": rss,
            "cells": [(k, m, float(o), float(p), float(r)) for k, m, o, p, r in rows],
            "tail": "" if rows else text[-300:]}


def mb(b):
    return f"{b / 2**20:.0f}"


def table_ours(rows):
    h = ("| N | remesher | triangles | passes | " + " | ".join(STAGES) +
         " | total s | CPU s | load | peak MB | B/triangle | triangles/s | L2-P1 |")
    lines = [h, "|" + "---|" * (h.count("|") - 1)]
    for r in rows:
        if r["rc"] == "skip":
            lines.append(f"| {r['N']} | {r.get('remesher', '')} | {r['why']} |")
            continue
        if r["rc"] != 0:
            why = "timeout" if r["rc"] is None else f"exit {r['rc']}"
            lines.append(f"| {r['N']} | {r['remesher']} | {why} after {r['wall']:.0f} s, peak {mb(r['rss'])} MB |")
            continue
        st = r["stages"]
        total = sum(st.values())
        e = f"{r['L2_P1']:.4g}" if r.get("L2_P1") else "-"
        lines.append(f"| {r['N']} | {r['remesher']} | {r['triangles']} | {r['passes']} | " +
                     " | ".join(f"{st[k]:.2f}" for k in STAGES) +
                     f" | {total:.1f} | {r['cpu']:.1f} | {r['load']:.1f} | {mb(r['rss'])} | {r['rss'] / r['triangles']:.0f} | "
                     f"{r['produced'] / total:.3g} | {e} |")
    return "\n".join(lines)


def table_freefem(rows):
    lines = ["| N | MetricPk mass | triangles | passes | MetricPk CPU s | adaptmesh CPU s | wall s | peak MB | "
             "B/triangle | L2-P1 |", "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if r["rc"] == "skip":
            lines.append(f"| {r['N']} | {r['why']} |")
            continue
        if "triangles" not in r:
            lines.append(f"| {r['N']} | failed or timeout after {r['wall']:.0f} s |")
            continue
        e = f"{r['L2_P1']:.4g}" if r.get("L2_P1") else "-"
        lines.append(f"| {r['N']} | {r['mass']:.0f} | {r['triangles']} | {r['passes']} | {r['metric']:.2f} | "
                     f"{r['adapt']:.2f} | {r['wall']:.1f} | {mb(r['rss'])} | {r['rss'] / r['triangles']:.0f} | {e} |")
    return "\n".join(lines)


def table_plugin(rows):
    lines = ["| triangles | data | metric | anisoMetric M vertices/s | MetricPk M vertices/s | ratio | peak MB |",
             "|---|---|---|---|---|---|---|"]
    for r in rows:
        if r["rc"] == "skip":
            lines.append(f"| {r['N']} | {r['why']} |")
        elif not r["cells"]:
            lines.append(f"| {r['N']} | failed or timeout after {r['wall']:.0f} s |")
        for k, m, o, p, q in r["cells"]:
            lines.append(f"| {r['N']} | {k} | {m} | {o:.3g} | {p:.3g} | {q:.2f} | {mb(r['rss'])} |")
    return "\n".join(lines)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--build", default="build", help="the CMake build folder (default: build)")
    p.add_argument("--sizes", default="20000,200000,2000000,10000000", help="triangle counts, comma-separated")
    p.add_argument("--remeshers", default="gmsh,ffbamg", help="remeshers of `anisometric adapt` (default: both)")
    p.add_argument("--iterations", type=int, default=2, help="passes per run (default 2)")
    p.add_argument("--threads", type=int, default=1,
                   help="--threads of the program (default 1: per-core figures on a shared machine; 0 = all cores)")
    p.add_argument("--freefem", action="store_true", help="also FreeFem's MetricPk + adaptmesh pass")
    p.add_argument("--plugin", action="store_true", help="also the plugin call against MetricPk")
    p.add_argument("--no-ours", action="store_true", help="skip the program's runs")
    p.add_argument("--timeout", type=float, default=3600, help="seconds per run before it is stopped (default 3600)")
    p.add_argument("--memory-limit", type=float, default=20, help="GB; larger extrapolated peaks are skipped")
    p.add_argument("--tmp", default=None, help="folder for the runs' outputs (default: the system's)")
    p.add_argument("--markdown", default=None, help="also write the tables to this file")
    a = p.parse_args()
    a.exe = os.path.join(a.build, "adapt", "anisometric")
    a.ff_pass = os.path.join(here, "freefem_pass.edp")
    a.ff_plugin = os.path.join(here, "..", "freefem", "bench_plugin_vs_metricpk.edp")
    sizes = [int(float(s)) for s in a.sizes.split(",")]
    parts = []

    def part(title, job, table):
        rows = []
        for n in sizes:
            if rows and rows[-1].get("rss") and rows[-1]["rss"] * n / rows[-1]["N"] > a.memory_limit * 2**30:
                need = rows[-1]["rss"] * n / rows[-1]["N"] / 2**30
                rows.append({"N": n, "rc": "skip", "wall": 0, "rss": 0, "cells": [], "remesher": rows[-1].get("remesher", ""),
                             "why": f"skipped: ~{need:.0f} GB extrapolated from {rows[-1]['N']}"})
                print(json.dumps({"part": title, **rows[-1]}), flush=True)
                break
            r = job(n)
            rows.append(r)
            print(json.dumps({"part": title, **{k: v for k, v in r.items() if k != "cells"}}), flush=True)
            if r.get("rc") != 0:
                break  # larger sizes would fail the same way
        parts.append(f"### {title}\n\n" + table(rows))
        print(parts[-1] + "\n", flush=True)

    if not a.no_ours:
        for rem in a.remeshers.split(","):
            part(f"anisometric adapt, --remesher {rem}", lambda n, rem=rem: ours(a, n, rem), table_ours)
    if a.freefem:
        part("FreeFem: MetricPk + adaptmesh", lambda n: freefem_pass(a, n), table_freefem)
    if a.plugin:
        part("the plugin call against MetricPk (one thread)", lambda n: plugin(a, n), table_plugin)
    if a.markdown:
        with open(a.markdown, "w") as f:
            f.write("\n\n".join(parts) + "\n")


if __name__ == "__main__":
    main()
