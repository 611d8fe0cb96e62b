#!/usr/bin/env python3
"""Mutation fuzz of `anisometric adapt --mesh` with the program's own outputs as seeds.

A small run makes final.msh (gmsh 4.1 ASCII) and iter_001.vtu (VTK XML, appended zlib data)
with the nodal field "field"; each case mutates one of them (a number replaced by a hostile
value, a line deleted, duplicated or swapped, a block repeated, bytes flipped, inserted or cut,
an XML attribute changed) and runs

    anisometric adapt --mesh CASE --field field --target 300 --optimize off --out OUT

in an output folder that already holds a longer earlier run (three passes) and a user's file.
Each case is classified:
  crash      killed by a signal (exit status < 0) or an exit status other than 0, 1, 2, 3
  hang       still running after --timeout seconds (killed)
  memory     resident memory of the program and its gmsh child above --max-rss-mb (killed)
  mixed      after a failure (exit 1 or 2) the folder differs from before, or after a success
             (0 or 3) it still holds files of the earlier run (iter_002.vtu, iter_003.vtu,
             unchanged outputs) or lost the user's file, or a staging folder was left behind
Prints the counts per outcome and per exit status; writes every bad case to --keep.

Usage: fuzz/mutate_mesh_inputs.py --exe build/adapt/anisometric --cases 2500 --seed 12 [--jobs 2]
"""
import argparse
import hashlib
import os
import random
import re
import shutil
import signal
import subprocess
import sys
import threading
import time
from collections import Counter
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

HOSTILE = ["-1", "0", "2147483648", "-2147483649", "99999999999", "4294967296", "1e308", "-1e308",
           "1e-320", "nan", "inf", "-inf", "", "1.5", "3", "18446744073709551616", "0x10", "1e12"]
RUN_FILES = {"adapt.pvd", "iter_001.vtu", "final.msh", "final.png", "summary.json"}
USER_FILE = "my_notes.txt"


def folder_state(folder):
    return {p.name: hashlib.sha1(p.read_bytes()).hexdigest() for p in sorted(folder.iterdir()) if p.is_file()}


def mutate_text(rng, data):
    lines = data.split(b"\n")
    kind = rng.choice(["number", "number", "number", "delete", "duplicate", "swap", "block", "attribute"])
    if kind in ("number", "attribute"):
        pattern = rb'="[^"]*"' if kind == "attribute" else rb"-?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?"
        spans = [m.span() for m in re.finditer(pattern, data)]
        if spans:
            a, b = rng.choice(spans)
            value = rng.choice(HOSTILE).encode()
            return kind, data[:a] + (b'="' + value + b'"' if kind == "attribute" else value) + data[b:]
    i = rng.randrange(len(lines))
    if kind == "delete":
        del lines[i]
    elif kind == "duplicate":
        lines.insert(i, lines[i])
    elif kind == "swap":
        j = rng.randrange(len(lines))
        lines[i], lines[j] = lines[j], lines[i]
    else:  # repeat a block of lines
        j = min(len(lines), i + rng.randrange(1, 40))
        lines[j:j] = lines[i:j]
    return kind, b"\n".join(lines)


def mutate_bytes(rng, data):
    data = bytearray(data)
    kind = rng.choice(["flip", "insert", "cut", "truncate"])
    if kind == "flip":
        for _ in range(rng.randrange(1, 9)):
            data[rng.randrange(len(data))] = rng.randrange(256)
    elif kind == "insert":
        at = rng.randrange(len(data))
        data[at:at] = bytes(rng.randrange(256) for _ in range(rng.randrange(1, 64)))
    elif kind == "cut":
        a = rng.randrange(len(data))
        del data[a:a + rng.randrange(1, 256)]
    else:
        del data[rng.randrange(len(data)):]
    return kind, bytes(data)


def mutate(rng, data):
    return mutate_text(rng, data) if rng.random() < 0.6 else mutate_bytes(rng, data)


def resident_mb(pid):
    """Resident memory of pid and its children (the gmsh child), MiB; 0 once gone."""
    total = 0
    try:
        with open(f"/proc/{pid}/statm") as f:
            total += int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")
        with open(f"/proc/{pid}/task/{pid}/children") as f:
            children = [int(c) for c in f.read().split()]
    except (OSError, ValueError, IndexError):
        return 0
    return total / 2**20 + sum(resident_mb(c) for c in children)


def run_case(exe, case, out, timeout, max_rss_mb):
    cmd = [exe, "adapt", "--mesh", str(case), "--field", "field", "--target", "300", "--optimize", "off",
           "--out", str(out)]
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, start_new_session=True)
    start, peak = time.monotonic(), 0.0
    while True:
        pid, status, usage = os.wait4(p.pid, os.WNOHANG)
        if pid:
            break
        peak = max(peak, resident_mb(p.pid))
        late = time.monotonic() - start > timeout
        if late or peak > max_rss_mb:
            os.killpg(p.pid, signal.SIGKILL)
            os.wait4(p.pid, 0)
            p.stderr.close()
            return ("hang" if late else "memory"), None, peak, b""
        time.sleep(0.02)
    err = p.stderr.read()
    p.stderr.close()
    # ru_maxrss (KiB) of the waited process covers its waited children too (the gmsh child)
    peak = max(peak, usage.ru_maxrss / 1024)
    code = -os.WTERMSIG(status) if os.WIFSIGNALED(status) else os.WEXITSTATUS(status)
    return "ran", code, peak, err


def mixed(out, before, code):
    staging = [p.name for p in out.parent.iterdir() if p.name.startswith("." + out.name + ".staging")]
    if staging:
        return f"staging folder left: {staging}"
    after = folder_state(out) if out.exists() else {}
    if code in (1, 2):
        return None if after == before else "a failed run changed the folder"
    if after.get(USER_FILE) != before.get(USER_FILE):
        return "the user's file was lost"
    stale = [n for n in after if n != USER_FILE and (n not in RUN_FILES or after[n] == before.get(n))]
    return f"files of the earlier run left: {stale}" if stale else None


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--exe", required=True)
    ap.add_argument("--cases", type=int, default=2500)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--jobs", type=int, default=1, help="cases run at the same time")
    ap.add_argument("--timeout", type=float, default=120)
    ap.add_argument("--max-rss-mb", type=float, default=2048)
    ap.add_argument("--work", default="/tmp/anisometric_mesh_fuzz")
    ap.add_argument("--keep", default="/tmp/anisometric_mesh_fuzz_bad")
    args = ap.parse_args()
    exe = str(Path(args.exe).resolve())
    work, keep = Path(args.work), Path(args.keep)
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    keep.mkdir(parents=True, exist_ok=True)
    # the seeds, and an earlier, longer run for the output folder
    earlier = work / "earlier"
    subprocess.run([exe, "adapt", "--function", "tanh(10*(x-0.3*sin(3*y)))", "--target", "300", "--iterations", "3",
                    "--accept-count-miss", "--out", str(earlier)], check=True, stdout=subprocess.DEVNULL)
    (earlier / USER_FILE).write_text("not an output of anisometric\n")
    seeds = {"msh": (earlier / "final.msh").read_bytes(), "vtu": (earlier / "iter_001.vtu").read_bytes()}
    outcomes, statuses, kinds = Counter(), Counter(), Counter()
    peak = 0.0
    t0 = time.monotonic()
    lock = threading.Lock()

    def one(n):
        nonlocal peak
        rng = random.Random(f"{args.seed}-{n}")  # each case on its own: the same whatever --jobs
        fmt = "msh" if n % 2 == 0 else "vtu"
        kind, data = mutate(rng, seeds[fmt])
        slot = work / f"worker-{threading.get_ident()}"
        slot.mkdir(exist_ok=True)
        case, out = slot / f"case.{fmt}", slot / "out"
        case.write_bytes(data)
        shutil.rmtree(out, ignore_errors=True)
        shutil.copytree(earlier, out)
        before = folder_state(out)
        what, code, rss_mb, err = run_case(exe, case, out, args.timeout, args.max_rss_mb)
        verdict = what
        if what == "ran":
            if code not in (0, 1, 2, 3):
                verdict = "crash"
            elif rss_mb > args.max_rss_mb:
                verdict = "memory"
            else:
                problem = mixed(out, before, code)
                verdict = "mixed" if problem else "ok"
                if problem:
                    err += b"\n" + problem.encode()
        with lock:
            peak = max(peak, rss_mb)
            if what == "ran":
                statuses[code] += 1
            outcomes[verdict] += 1
            kinds[(fmt, kind)] += 1
            if verdict != "ok":
                (keep / f"{n:05d}-{verdict}.{fmt}").write_bytes(data)
                (keep / f"{n:05d}-{verdict}.txt").write_bytes(f"exit {code}, {rss_mb:.0f} MiB\n".encode() + err[-2000:])
            done = sum(outcomes.values())
            if done % 100 == 0:
                print(f"{done} cases, {time.monotonic() - t0:.0f} s: {dict(outcomes)}", flush=True)

    with ThreadPoolExecutor(max_workers=args.jobs) as pool:
        list(pool.map(one, range(args.cases)))
    print(f"cases {args.cases} (seed {args.seed}), outcomes {dict(outcomes)}")
    print(f"exit statuses {dict(sorted(statuses.items()))}, peak resident memory {peak:.0f} MiB")
    print("mutations " + ", ".join(f"{f}/{k} {c}" for (f, k), c in sorted(kinds.items())))
    return 0 if set(outcomes) <= {"ok"} else 1


if __name__ == "__main__":
    sys.exit(main())
