#!/usr/bin/env python3
"""`make bench`: every benchmark of halfcar's performance targets in one run, one table.

    python3 bench/run.py [--quick] [--skip criterion,cli,node,pairs,browser,numpy,sobol,persample,lecture] [--out bench/results.md]

Runs, one after the other on the same machine (ratios are taken within this
one run, because the machine is noisy):

1. `cargo bench --bench core` (criterion: one sample by each method, the paper
   study on one thread), short warm-up/measurement times;
2. the native CLI on the paper study (14 rows x 10 000), `--threads 1` and
   `--threads 2`, modal and exact, best of 3 wall times; plus `halfcar mean`
   against tools/reference/reference_values.json for the accuracy column;
3. bench/wasm_node.mjs: the wasm build in Node, single-threaded, same study;
   its row means are compared with the CLI's (they must be identical); then
   (stage `pairs`) the CLI and wasm_node.mjs in alternating pairs, modal, for
   issue 20's wasm/native ratio as the median of the pairs' ratios;
4. bench/browser.mjs: headless Chromium, the page's window.halfcar API with
   1 and 2 workers, and 10^6 samples with the page's responsiveness watched;
5. bench/numpy_baseline.py: the vectorised NumPy/SciPy implementation, grids
   chosen by measured accuracy, run with OPENBLAS_CORETYPE / OPENBLAS_L2_SIZE
   removed from its environment (only there);
6. Sobol indices at N = 10^4, 4·10^4, 10^5 natively (`halfcar sensitivity`)
   and 10^4, 4·10^4 on the page (bench/sobol_browser.mjs), issue 20.
7. bench/persample_browser.mjs: 10^6 samples on the page (2 workers) against
   10^6 x the wasm per-sample cost / 2 measured in the same browser session,
   issue 20.
8. bench/lecture.mjs: the lecture flow on the served site (dist/site/, `make
   serve`): the longest main-thread task of each step (open the page, a
   preset, the tabs, projector mode, Run, Ride, 10^6 samples; target
   <= 100 ms), and the page's requests and first-usable time, issue 29.

Prints the table (Markdown) and writes it to --out (default bench/results.md),
with the raw JSON of every stage beside it (bench/results.json).
Benchmarks only: nothing here is part of `make test`.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import platform
import re
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
CLI = ROOT / "target" / "release" / "halfcar"
REF = ROOT / "tools" / "reference" / "reference_values.json"
STUDY_SAMPLES = 140_000  # 14 rows x 10 000

#: halfcar output name -> reference JSON name
REF_NAMES = {
    "body": "body_disp", "pitch": "pitch", "front_wheel": "front_wheel", "rear_wheel": "rear_wheel",
    "front_suspension": "front_susp_defl", "rear_suspension": "rear_susp_defl",
    "front_tyre": "front_tyre_defl", "rear_tyre": "rear_tyre_defl",
    "front_tyre_load": "front_tyre_load", "rear_tyre_load": "rear_tyre_load",
    "body_accel": "body_acc", "pitch_accel": "pitch_acc",
}


def log(msg: str):
    print(f"[bench] {msg}", file=sys.stderr, flush=True)


def sh(cmd, timeout=600, env=None, check=True):
    """Run cmd in the repo; returns (process, wall seconds). The child's CPU
    seconds (user + sys) are left in sh.cpu."""
    log("+ " + " ".join(map(str, cmd)))
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t = time.perf_counter()
    p = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=timeout, env=env)
    dt = time.perf_counter() - t
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    sh.cpu = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
    if check and p.returncode != 0:
        raise RuntimeError(f"{cmd[0]} exited {p.returncode}:\n{p.stderr[-3000:]}")
    return p, dt


def loadavg():
    try:
        return Path("/proc/loadavg").read_text().split()[:3]
    except OSError:
        return None


def machine():
    cpu = "?"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    def ver(cmd):
        try:
            return subprocess.run(cmd, capture_output=True, text=True, timeout=30).stdout.strip().splitlines()[0]
        except Exception:  # noqa: BLE001
            return None
    commit = ver(["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"])
    dirty = ver(["git", "-C", str(ROOT), "status", "--porcelain", "--", "src", "Cargo.toml", "Cargo.lock", "www"])
    return {"nproc": os.cpu_count(), "cpu": cpu, "kernel": platform.release(), "rustc": ver(["rustc", "--version"]),
            "commit": f"{commit}{' (with uncommitted changes in src/ or www/)' if dirty else ''}",
            "node": ver(["node", "--version"]), "python": platform.python_version(), "loadavg_start": loadavg()}


# ---------------------------------------------------------------------------------------
# 1. criterion
# ---------------------------------------------------------------------------------------
UNITS = {"ps": 1e-12, "ns": 1e-9, "µs": 1e-6, "us": 1e-6, "ms": 1e-3, "s": 1.0}


def criterion(quick: bool):
    args = ["cargo", "bench", "--bench", "core", "--", "--warm-up-time", "1", "--measurement-time", "2" if quick else "4"]
    p, dt = sh(args, timeout=900)
    out = {}
    name = None
    for line in (p.stdout + "\n" + p.stderr).splitlines():
        m = re.match(r"^(\S+)\s*(time:\s*\[.*\])?\s*$", line.strip()) if line and not line.startswith(" ") else None
        if m and "/" in m.group(1):
            name = m.group(1)
        t = re.search(r"time:\s*\[\s*([\d.]+)\s*(\S+)\s+([\d.]+)\s*(\S+)\s+([\d.]+)\s*(\S+)\s*\]", line)
        if t and name:
            out[name] = {"low_s": float(t.group(1)) * UNITS[t.group(2)], "s": float(t.group(3)) * UNITS[t.group(4)],
                         "high_s": float(t.group(5)) * UNITS[t.group(6)]}
            name = None
    if not out:
        raise RuntimeError("could not parse criterion's output:\n" + p.stdout[-2000:])
    return {"results": out, "wall_s": dt}


# ---------------------------------------------------------------------------------------
# 2. native CLI
# ---------------------------------------------------------------------------------------
def cli(repeat: int):
    sh(["cargo", "build", "--release", "--bin", "halfcar"], timeout=900)  # no-op when up to date
    res = {}
    keys = [(m, t) for m in ("modal", "exact") for t in (1, 2)]
    runs = {k: [] for k in keys}
    data = {}
    # Interleaved rounds (modal 1, modal 2, exact 1, exact 2, then again): a
    # burst of load from elsewhere hits all four alike; the minimum is kept.
    for _ in range(repeat):
        for method, threads in keys:
            p, dt = sh([str(CLI), "paper", "--samples", "10000", "--seed", "1", "--method", method, "--threads", str(threads), "--json"])
            runs[(method, threads)].append((dt, sh.cpu))
            data.setdefault((method, threads), json.loads(p.stdout))
    for (method, threads), rs in runs.items():
        best = min(rs)
        d = data[(method, threads)]
        res[f"{method}_{threads}"] = {"seconds": best[0], "cpu_seconds": best[1], "all_seconds": [r[0] for r in rs],
                                      "means": {r["varied"]: {k: v["mean"] for k, v in r["outputs"].items()} for r in d["rows"]},
                                      "samples": sum(r["samples"] for r in d["rows"])}
    # the process start and JSON printing, for reference (tiny study)
    times = [sh([str(CLI), "paper", "--samples", "1", "--threads", "1", "--json"])[1] for _ in range(3)]
    res["startup_s"] = min(times)
    # accuracy: the mean vehicle against the independent NumPy reference
    p, _ = sh([str(CLI), "mean"])
    mean = json.loads(p.stdout)
    ref = json.loads(REF.read_text())["vehicles"]["table1"]["bands"]["0.5Hz-80Hz"]
    acc = {}
    for method in ("modal", "exact"):
        got = mean[f"mean_square_{method}"]
        acc[method] = max(abs(got[k] / ref[method][r] - 1.0) for k, r in REF_NAMES.items())
    res["accuracy_vs_reference"] = acc
    return res


# ---------------------------------------------------------------------------------------
# 3.-5. node, browser, numpy
# ---------------------------------------------------------------------------------------
PKG_ARGS: list = []  # ["--pkg", DIR] when --pkg is given


def node_json(args, timeout):
    """A benchmark script run with `--json` (its stderr echoed): its last stdout line parsed, or
    {"error": its last stderr line} when it fails (the other stages go on)."""
    p, _ = sh(args, timeout=timeout, check=False)
    sys.stderr.write(p.stderr)
    if p.returncode != 0:
        return {"error": (p.stderr.strip().splitlines() or ["failed"])[-1]}
    return json.loads(p.stdout.strip().splitlines()[-1])


def node_bench():
    p, dt = sh(["node", "bench/wasm_node.mjs", "--json", "--repeat", "3", *PKG_ARGS], timeout=600)
    sys.stderr.write(p.stderr)
    return json.loads(p.stdout.strip().splitlines()[-1])


def pairs_bench(quick: bool):
    """wasm in Node against the native CLI, one thread, modal paper study, in alternating pairs (native, then
    wasm, R times): this machine's speed drifts by a third over minutes, so the ratio of each pair, taken
    seconds apart, is steadier than the best of one stage against the best of another. About 5 s a pair."""
    sh(["cargo", "build", "--release", "--bin", "halfcar"], timeout=900)  # no-op when up to date
    pairs = []
    for _ in range(2 if quick else 5):
        _, native = sh([str(CLI), "paper", "--samples", "10000", "--seed", "1", "--method", "modal", "--threads", "1", "--json"])
        p, _ = sh(["node", "bench/wasm_node.mjs", "--json", "--methods", "modal", *PKG_ARGS], timeout=600)
        wasm = json.loads(p.stdout.strip().splitlines()[-1])["methods"]["modal"]["seconds"]
        pairs.append({"native_seconds": native, "wasm_seconds": wasm, "ratio": wasm / native})
    ratios = sorted(x["ratio"] for x in pairs)
    mid = len(ratios) // 2
    median = ratios[mid] if len(ratios) % 2 else (ratios[mid - 1] + ratios[mid]) / 2
    return {"pairs": pairs, "median_ratio": median}


def browser_bench(quick: bool):
    args = ["node", "bench/browser.mjs", "--json", "--repeat", "1" if quick else "2", *PKG_ARGS]
    if quick:
        args += ["--big", "200000"]
    return node_json(args, timeout=900)


def numpy_bench(quick: bool):
    env = {k: v for k, v in os.environ.items() if k not in ("OPENBLAS_CORETYPE", "OPENBLAS_L2_SIZE")}
    args = [sys.executable, "bench/numpy_baseline.py", "--rules", "simpson,gl8", "--repeat", "1" if quick else "2"]
    if quick:
        args += ["--rows", "none,all", "--check-vehicles", "300"]
    p, dt = sh(args, timeout=900, env=env)
    sys.stderr.write(p.stderr)
    return json.loads(p.stdout)


# ---------------------------------------------------------------------------------------
# 6. Sobol indices at scale (issue 20)
# ---------------------------------------------------------------------------------------
SOBOL_PARAMS = ["ms", "Is", "mu1", "mu2", "cs1", "cs2", "ks1", "ks2", "kt1", "kt2", "l1", "l2"]


def sobol_bench(quick: bool):
    """`halfcar sensitivity --json --threads 2` at N = 10^4, 4·10^4, 10^5 (all twelve parameters at CoV 0.1),
    wall time and peak RSS by /usr/bin/time (best of 2 for the two small sizes, 1 run at 10^5), then
    bench/sobol_browser.mjs (the page, 2 workers) at N = 10^4 and 4·10^4. About 40 s in all."""
    sh(["cargo", "build", "--release", "--bin", "halfcar"], timeout=900)
    res = {"native": {}, "browser": None}
    with tempfile.TemporaryDirectory() as d:
        for n, reps in ((10_000, 2), (40_000, 2), (100_000, 1)):
            cfg = Path(d) / f"sobol{n}.json"
            cfg.write_text(json.dumps({"parameters": {k: {"cov": 0.1} for k in SOBOL_PARAMS}, "samples": n, "seed": 7}))
            best = None
            for _ in range(1 if quick else reps):
                p, dt = sh(["/usr/bin/time", "-f", "%e %M %U %S", str(CLI), "sensitivity", "--config", str(cfg), "--threads", "2",
                            "--json"], timeout=900)
                wall, rss_kb, user, system = p.stderr.strip().splitlines()[-1].split()
                r = {"seconds": float(wall), "cpu_seconds": float(user) + float(system), "peak_mb": int(rss_kb) / 1024,
                     "evaluations": json.loads(p.stdout)["evaluations"]}
                if best is None or r["seconds"] < best["seconds"]:
                    best = r
            res["native"][str(n)] = best
    res["browser"] = node_json(["node", "bench/sobol_browser.mjs", "--json", "--sizes", "10000,40000", "--workers", "2",
                                *PKG_ARGS], timeout=600)
    return res


def sobol_targets(R):
    """The targets of issue 20 from `sobol_bench`'s figures (none when the stage was skipped)."""
    S = R.get("sobol") or {}
    nat = S.get("native") or {}
    br = (S.get("browser") or {}).get("runs") or {}
    out = []

    def target(name, value, ok, goal, how):
        out.append({"target": name, "goal": goal, "value": value, "met": None if ok is None else bool(ok), "how": how})

    if "10000" in nat and "40000" in nat:
        r = nat["40000"]["seconds"] / nat["10000"]["seconds"]
        target("Sobol cost linear in N, native: time(4·10⁴) / time(10⁴)", fmt(r), r <= 5, "≤ 5", "halfcar sensitivity --threads 2")
    if "100000" in nat:
        x = nat["100000"]
        target("Sobol N = 10⁵, native, 2 threads", f"{fmt(x['seconds'])} s", x["seconds"] <= 10, "≤ 10 s", "halfcar sensitivity --threads 2")
        target("Sobol N = 10⁵, peak memory (native)", f"{fmt(x['peak_mb'])} MB", x["peak_mb"] <= 100, "≤ 100 MB", "/usr/bin/time %M")
    if "10000" in br and "40000" in br:
        r = br["40000"]["seconds"] / br["10000"]["seconds"]
        target("Sobol cost linear in N, page (2 workers): time(4·10⁴) / time(10⁴)", fmt(r), r <= 5, "≤ 5",
               "bench/sobol_browser.mjs, window.halfcar.sensitivity")
    return out


def sobol_markdown(R):
    """The Sobol rows (issue 20): N, model runs, wall and CPU time, peak memory, per model run."""
    S = R.get("sobol") or {}
    if not S or "error" in S:
        return "" if not S else f"\nSobol stage failed: {S['error']}\n"
    lines = ["", "Sobol indices with 95 % intervals, all twelve parameters at CoV 0.1 (`halfcar sensitivity --json`, "
             "bench/sobol_browser.mjs):", "",
             "| where | N | model runs | wall s | CPU s | peak MB | µs per model run (wall) | longest frame gap ms |",
             "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |"]
    for n, x in sorted((S.get("native") or {}).items(), key=lambda kv: int(kv[0])):
        lines.append(f"| native, 2 threads | {int(n):,} | {int(x['evaluations']):,} | {fmt(x['seconds'])} | {fmt(x['cpu_seconds'])} | "
                     f"{fmt(x['peak_mb'])} | {fmt(x['seconds'] / x['evaluations'] * 1e6)} | – |")
    br = S.get("browser") or {}
    if "error" in br:
        lines.append(f"| page | – | – | – | – | – | – | – | (failed: {br['error']}) |")
    for n, x in sorted((br.get("runs") or {}).items(), key=lambda kv: int(kv[0])):
        lines.append(f"| page, {br.get('workers')} workers | {int(n):,} | {int(x['evaluations']):,} | {fmt(x['seconds'])} | – | – | "
                     f"{fmt(x['seconds'] / x['evaluations'] * 1e6)} | {fmt(x['max_frame_gap_ms'])} |")
    return "\n".join(lines) + "\n"


# ---------------------------------------------------------------------------------------
# 7. Per-sample cost in the browser (issue 20): 10^6 samples against 10^6 x the wasm cost / workers
# ---------------------------------------------------------------------------------------
def persample_bench(quick: bool):
    """bench/persample_browser.mjs: the all-parameters row, 10^6 samples through window.halfcar.run with 2
    workers, against 10^6 x the wasm per-sample compute (Runner.runBatch on the page's main thread) / 2, both
    in the same browser session: 3 rounds, each run against the probes either side of it, the median
    round's ratio. About 30 s."""
    args = ["node", "bench/persample_browser.mjs", "--json", "--workers", "2", "--repeat", "1" if quick else "3", *PKG_ARGS]
    if quick:
        args += ["--samples", "200000"]
    return node_json(args, timeout=600)


def persample_targets(R):
    """Issue 20's browser target from `persample_bench` (none when the stage was skipped or failed)."""
    P = R.get("persample") or {}
    if not P.get("ratio"):
        return []
    w = P["workers"]
    return [{"target": f"{P['samples']:,} samples in the browser ({w} workers) / ({P['samples']:,} × wasm per-sample ÷ {w})",
             "goal": "≤ 1.2", "value": f"{fmt(P['ratio'])} (rounds {', '.join(fmt(x) for x in P.get('round_ratios', []))}; "
             f"best run {fmt(P['run']['seconds'])} s)", "met": P["ratio"] <= 1.2,
             "how": "bench/persample_browser.mjs, same session, median of the rounds (each run against the probes either side)"}]


def persample_markdown(R):
    P = R.get("persample") or {}
    if not P:
        return ""
    if "error" in P:
        return f"\nPer-sample browser stage failed: {P['error']}\n"
    return ("\nPer-sample cost in the browser (bench/persample_browser.mjs, the all-parameters row, modal): "
            f"wasm {fmt(P['probe']['us_per_sample'])} µs per sample (Runner.runBatch on the main thread, "
            f"{P['probe']['samples']:,} samples; rounds {', '.join(fmt(x) for x in P['probe']['all_us_per_sample'])}); "
            f"{P['samples']:,} samples with {P['workers']} workers {fmt(P['run']['seconds'])} s "
            f"(rounds {', '.join(fmt(x) for x in P['run']['all_seconds'])}; {fmt(P['run'].get('tail_seconds'))} s of it after the last "
            f"worker message; longest frame gap {fmt(P['run']['max_frame_gap_ms'])} ms); each round's run against the mean "
            f"of the probes either side: ratios {', '.join(fmt(x) for x in P.get('round_ratios', []))}, median {fmt(P['ratio'])}.\n")


# ---------------------------------------------------------------------------------------
# 8. The lecture flow's main-thread tasks and the served page's loading (issue 29)
# ---------------------------------------------------------------------------------------
LECTURE_MS = 100


def lecture_bench(quick: bool):
    """bench/lecture.mjs on dist/site/ (the served site; `make build` assembles it): 3 loads (requests,
    first-usable time), then the lecture flow, each step's longest main-thread task. About 30 s."""
    site = ROOT / "dist" / "site"
    if not (site / "index.html").exists():
        raise RuntimeError(f"{site} is missing: run `make build` (scripts/build.py assembles it)")
    args = ["node", "bench/lecture.mjs", "--json", "--root", str(site), "--loads", "2" if quick else "3"]
    if quick:
        args += ["--samples", "200000"]
    return node_json(args, timeout=600)


def lecture_targets(R):
    """Issue 29's targets from `lecture_bench` (none when the stage was skipped or failed)."""
    L = R.get("lecture") or {}
    if not L.get("steps"):
        return []
    out = [{"target": f"lecture flow: longest main-thread task, {s['step']}", "goal": f"≤ {LECTURE_MS} ms",
            "value": f"{s['longest_task_ms']} ms", "met": s["longest_task_ms"] <= LECTURE_MS,
            "how": "bench/lecture.mjs on dist/site/, PerformanceObserver 'longtask'"} for s in L["steps"]]
    out.append({"target": "served page: requests per load", "goal": "a handful (≤ 8)", "value": str(L["requests"]),
                "met": L["requests"] <= 8, "how": "bench/lecture.mjs, median of the loads, the workers' included"})
    out.append({"target": "served page: first usable (window.halfcar.ready)", "goal": "–", "value": f"{L['usable_ms']} ms",
                "met": None, "how": "bench/lecture.mjs, median of the loads, from navigation start"})
    return out


def lecture_markdown(R):
    L = R.get("lecture") or {}
    if not L:
        return ""
    if "error" in L:
        return f"\nLecture-flow stage failed: {L['error']}\n"
    lines = ["", f"Lecture flow on the served site (bench/lecture.mjs, dist/site/, 1280×720, Chromium {L.get('chromium', '?')}): "
             f"{L['requests']} requests per load, usable after {L['usable_ms']} ms (median of {len(L['loads'])} loads: "
             f"{', '.join(str(x['usable_ms']) for x in L['loads'])} ms).", "",
             "| step | longest main-thread task, ms | tasks over 100 ms | wall ms |", "| --- | ---: | ---: | ---: |"]
    for s in L["steps"]:
        lines.append(f"| {s['step']} | {s['longest_task_ms']} | {s.get('tasks_over_100ms', '–')} | {s['wall_ms']} |")
    return "\n".join(lines) + "\n"


# ---------------------------------------------------------------------------------------
# the table
# ---------------------------------------------------------------------------------------
def fmt(x, digits=3):
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "–"
    if isinstance(x, str):
        return x
    if x == 0:
        return "0"
    if abs(x) >= 1e5 or abs(x) < 1e-3:
        return f"{x:.2e}"
    return f"{x:.{digits}g}" if abs(x) < 1000 else f"{x:,.0f}"


def build_table(R):
    rows = []  # (configuration, samples, seconds, us_per_sample, accuracy, note)
    acc_modal = R.get("cli", {}).get("accuracy_vs_reference", {}).get("modal")
    acc_exact = R.get("cli", {}).get("accuracy_vs_reference", {}).get("exact")
    acc_text = {"modal": f"{fmt(acc_modal)} (closed form)" if acc_modal is not None else "closed form",
                "exact": f"{fmt(acc_exact)} (closed form)" if acc_exact is not None else "closed form"}

    def add(name, samples, seconds, accuracy="", note="", cores=1, cpu=None):
        us = 1e6 * seconds / samples if seconds and samples else None
        rows.append({"name": name, "samples": samples, "seconds": seconds, "us": us, "accuracy": accuracy, "note": note, "cores": cores, "cpu": cpu})

    c = R.get("criterion", {}).get("results", {})
    for m in ("modal", "exact"):
        if f"sample/{m}" in c:
            add(f"criterion sample/{m} (native, 1 sample)", 1, c[f"sample/{m}"]["s"], acc_text[m])
    for m in ("modal", "exact"):
        if f"sample/{m}_delayed" in c:
            add(f"criterion sample/{m}_delayed (native, 1 sample, rear wheel on the front's track)", 1,
                c[f"sample/{m}_delayed"]["s"], acc_text[m])
    if "sample/draw" in c:
        add("criterion sample/draw (parameter draw only)", 1, c["sample/draw"]["s"])
    for scheme in ("random", "lhs", "sobol"):
        if f"sample/draw_{scheme}" in c:
            add(f"criterion sample/draw_{scheme} (draw through the input models, two correlated pairs)", 1,
                c[f"sample/draw_{scheme}"]["s"])
    for scheme in ("lhs", "sobol"):
        if f"sampling/{scheme}_point" in c:
            add(f"criterion sampling/{scheme}_point (one 12-coordinate design point)", 1, c[f"sampling/{scheme}_point"]["s"])
    for m in ("modal", "exact"):
        k = f"paper_study/{m}_1_thread"
        if k in c:
            add(f"criterion {k} (14 × 10 000, in-process)", STUDY_SAMPLES, c[k]["s"], acc_text[m])
    cl = R.get("cli", {})
    for m in ("modal", "exact"):
        for t in (1, 2):
            k = f"{m}_{t}"
            if k in cl:
                add(f"native CLI paper, {m}, --threads {t}", cl[k]["samples"], cl[k]["seconds"], acc_text[m], "wall incl. process start", cores=t,
                    cpu=cl[k].get("cpu_seconds"))
    nd = R.get("node", {}).get("methods", {})
    for m in ("modal", "exact"):
        if m in nd:
            add(f"wasm in Node, {m}, 1 thread (Runner + Accumulator)", nd[m]["samples"], nd[m]["seconds"], acc_text[m],
                f"compute {fmt(nd[m]['compute_us_per_sample'])} µs/sample, merge {100 * nd[m]['merge_fraction']:.1f} %", cpu=nd[m].get("cpu_seconds"))
    br = R.get("browser", {})
    if "error" in br:
        rows.append({"name": f"browser: NOT RUN ({br['error']})", "samples": None, "seconds": None, "us": None, "accuracy": "", "note": "", "cores": 1})
    else:
        for m in ("modal", "exact"):
            x = br.get("main_thread", {}).get(m)
            if x:
                add(f"Chromium main thread, {m}, no workers (Runner + Accumulator)", STUDY_SAMPLES, x["seconds"], acc_text[m],
                    f"compute only {fmt(1e6 * x['compute_seconds'] / STUDY_SAMPLES)} µs/sample")
        for m in ("modal", "exact"):
            for w in (1, 2):
                x = br.get("run", {}).get(f"{m}_{w}")
                if x:
                    add(f"Chromium halfcar.run × 14 rows, {m}, {w} worker{'s' if w > 1 else ''}", x["samples"], x["seconds"], acc_text[m],
                        "page run path (tables, plots, PSD after each row)", cores=w)
        for m, w in (("modal", 1), ("modal", 2), ("exact", 2)):
            x = br.get("study", {}).get(f"{m}_{w}")
            if x:
                add(f"Chromium halfcar.study (page study), {m}, {w} worker{'s' if w > 1 else ''}", STUDY_SAMPLES, x["seconds"], acc_text[m],
                    "the page's study path", cores=w)
        b = br.get("big")
        if b:
            add(f"Chromium halfcar.run {b['samples']:,} samples (all params), modal, 2 workers", b["samples"], b["seconds"], acc_text["modal"],
                f"longest frame gap {b['max_frame_gap_ms']:.0f} ms", cores=2)
    npb = R.get("numpy", {})
    for key, label in (("mean_vehicle", "grid for 1e-6 on the mean vehicle"), ("random_vehicles", "grid for 1e-6 on every checked random vehicle")):
        ch = npb.get("choices", {}).get(key)
        if not ch:
            continue
        accs = f"{fmt(ch['mean_vehicle_max_rel_error'])} mean vehicle; max {fmt(ch['random_vehicles']['max'])} over {ch['random_vehicles']['vehicles']} random"
        blas = npb.get("blas")
        threads = blas[0].get("num_threads") if isinstance(blas, list) and blas else 1
        o = ch.get("one_config")
        if o:
            add(f"NumPy {ch['rule']} × {ch['size']} ({label}), one config (all, N {o['samples']})", o["samples"], o["seconds"], accs,
                f"BLAS threads {threads}", cpu=o.get("cpu_seconds"))
        s = ch.get("study")
        if s:
            add(f"NumPy {ch['rule']} × {ch['size']} ({label}), study {len(s['rows'])} rows", s["samples"], s["seconds"], accs,
                f"BLAS threads {threads}", cpu=s.get("cpu_seconds"))
    return rows


def targets(R, rows):
    def find(prefix):
        for r in rows:
            if r["name"].startswith(prefix) and r["us"]:
                return r
        return None

    def ratio(a, b):
        return a["seconds"] / a["samples"] / (b["seconds"] / b["samples"]) if a and b else None

    out = []

    def target(name, value, ok, goal, how):
        out.append({"target": name, "goal": goal, "value": value, "met": None if ok is None else bool(ok), "how": how})

    n1m = find("native CLI paper, modal, --threads 1")
    n1e = find("native CLI paper, exact, --threads 1")
    cm = find("criterion sample/modal")
    target("per-sample work (native modal)", f"{fmt(cm['us'])} µs" if cm else None, cm and cm["us"] <= 1.0, "≈ 1 µs/sample/core",
           "criterion sample/modal")
    for m in ("modal", "exact"):
        r = ratio(find(f"criterion sample/{m}_delayed"), find(f"criterion sample/{m} (native"))
        target(f"delayed / independent rear input ({m}, native sample)", fmt(r), r is not None and r <= 2.5, "≤ 2.5",
               f"criterion sample/{m}_delayed / sample/{m}")
    for scheme in ("lhs", "sobol"):
        r = ratio(find(f"criterion sampling/{scheme}_point"), find("criterion sample/modal (native"))
        target(f"{scheme} design point / modal sample (native)", fmt(r), r is not None and r <= 0.10, "≤ 0.10",
               f"criterion sampling/{scheme}_point / sample/modal")
    for scheme in ("random", "lhs", "sobol"):
        r = ratio(find(f"criterion sample/draw_{scheme}"), find("criterion sample/modal (native"))
        target(f"whole draw ({scheme}, copula and marginals) / modal sample (native)", fmt(r), r is not None and r <= 0.10,
               "≤ 0.10", f"criterion sample/draw_{scheme} / sample/modal (the scheme's point plus Φ⁻¹, Cholesky, F⁻¹)")
    st = find("Chromium halfcar.study (page study), modal, 2 workers")
    st1 = find("Chromium halfcar.study (page study), modal, 1 worker")
    rn = find("Chromium halfcar.run × 14 rows, modal, 2 workers")
    target("browser paper study, modal, 2 workers", f"{fmt(st['seconds'])} s (study), {fmt(rn['seconds']) if rn else '–'} s (run × 14)" if st else None,
           st and st["seconds"] <= 0.5, "≤ 0.5 s", "halfcar.study wall; run × 14 for comparison")
    se2 = find("Chromium halfcar.study (page study), exact, 2 workers")
    r = ratio(se2, st)
    target("exact / modal (browser study, 2 workers)", fmt(r), r is not None and r <= 3, "≤ 3", "halfcar.study times")
    e2 = find("Chromium halfcar.run × 14 rows, exact, 2 workers")
    r = ratio(e2, rn)
    target("exact / modal (browser run × 14, 2 workers)", fmt(r), r is not None and r <= 3, "≤ 3", "halfcar.run × 14 times (include per-run page work)")
    r = ratio(find("Chromium main thread, exact"), find("Chromium main thread, modal"))
    target("exact / modal (browser wasm compute, 1 thread)", fmt(r), r is not None and r <= 3, "≤ 3", "main-thread Runner batches")
    r2 = ratio(n1e, n1m)
    target("exact / modal (native, 1 thread)", fmt(r2), r2 is not None and r2 <= 3, "≤ 3", "CLI times")
    for m in ("modal", "exact"):
        w = find(f"wasm in Node, {m}")
        n = find(f"native CLI paper, {m}, --threads 1")
        r = ratio(w, n)
        target(f"wasm Node / native 1 thread ({m})", fmt(r), r is not None and r <= 1.5, "≤ 1.5", "same study, wall")
        if m == "modal":
            pr = R.get("pairs") or {}
            if pr.get("median_ratio"):
                rs = [x["ratio"] for x in pr["pairs"]]
                target("wasm Node / native 1 thread (modal, issue 20's per-sample target)",
                       f"{fmt(pr['median_ratio'])} (pairs {fmt(min(rs))}–{fmt(max(rs))})", pr["median_ratio"] <= 1.25,
                       "≤ 1.25", f"median of {len(rs)} alternating native/wasm pairs, wall")
            else:
                target("wasm Node / native 1 thread (modal, issue 20's per-sample target)", fmt(r), r is not None and r <= 1.25,
                       "≤ 1.25", "same study, wall (best of each stage)")
        if w and n and w.get("cpu") and n.get("cpu"):
            rc = w["cpu"] / n["cpu"]
            target(f"wasm Node / native 1 thread ({m}, CPU time)", fmt(rc), rc <= 1.5, "≤ 1.5", "same study, user+sys CPU (less sensitive to load)")
    for m in ("modal", "exact"):
        w1 = find(f"Chromium halfcar.run × 14 rows, {m}, 1 worker")
        w2 = find(f"Chromium halfcar.run × 14 rows, {m}, 2 workers")
        r = ratio(w1, w2)
        target(f"2 workers / 1 worker speed-up ({m}, browser)", fmt(r), r is not None and r >= 1.7, "≥ 1.7", "halfcar.run × 14")
    r = ratio(st1, st)
    target("2 workers / 1 worker speed-up (modal, browser study path)", fmt(r), r is not None and r >= 1.7, "≥ 1.7", "halfcar.study")
    t1, t2 = find("native CLI paper, modal, --threads 1"), find("native CLI paper, modal, --threads 2")
    r = ratio(t1, t2)
    target("2 threads / 1 thread speed-up (native modal, reference)", fmt(r), r is not None and r >= 1.7, "(≥ 1.7)", "CLI")
    mt = R.get("browser", {}).get("main_thread", {}).get("modal")
    w1 = find("Chromium halfcar.run × 14 rows, modal, 1 worker")
    if mt and w1:
        ov = 1 - mt["compute_seconds"] / w1["seconds"]
        target("per-batch overhead (browser, 1 worker, modal)", f"{100 * ov:.0f} %", ov < 0.05, "< 5 %",
               "1 − (main-thread compute of the study) / (halfcar.run × 14, 1 worker)")
        if st1:
            ov1 = 1 - mt["compute_seconds"] / st1["seconds"]
            target("per-batch overhead (browser study, 1 worker, modal)", f"{100 * ov1:.0f} %", ov1 < 0.05, "< 5 %",
                   "1 − (main-thread compute of the study) / (halfcar.study, 1 worker)")
        if st:
            ov2 = 1 - mt["compute_seconds"] / 2 / st["seconds"]
            target("per-batch overhead (browser study, 2 workers, modal)", f"{100 * ov2:.0f} %", ov2 < 0.05, "< 5 %",
                   "1 − (main-thread compute / 2) / (halfcar.study, 2 workers)")
    nd = R.get("node", {}).get("methods", {}).get("modal")
    if nd:
        target("merge cost (Node, modal)", f"{100 * nd['merge_fraction']:.1f} %", nd["merge_fraction"] < 0.05, "< 5 %",
               "Accumulator.addBatch + summary / total")
    b = R.get("browser", {}).get("big")
    if b:
        heap = f", JS heap ≤ {b['js_heap_max_mb']:.0f} MB" if b.get("js_heap_max_mb") else ""
        target(f"{b['samples']:,} samples in the browser without freezing",
               f"{fmt(b['seconds'])} s; longest frame gap {b['max_frame_gap_ms']:.0f} ms, {b['long_tasks']} long tasks (≤ {b['longest_task_ms']:.0f} ms)"
               f"; main wasm memory {b['main_wasm_memory_start_mb']:.0f}→{b['main_wasm_memory_end_mb']:.0f} MB{heap}; browser RSS +{b['browser_rss_max_mb'] - b['browser_rss_start_mb']:.0f} MB",
               b["max_frame_gap_ms"] < 200 and b["longest_task_ms"] < 100,
               "completes; no main-thread task > 100 ms, no frame gap ≥ 200 ms; memory bounded", "rAF gaps, longtask observer, /proc RSS")
    for key, label in (("random_vehicles", "every random vehicle ≤ 1e-6"), ("mean_vehicle", "mean vehicle ≤ 1e-6 only")):
        ch = R.get("numpy", {}).get("choices", {}).get(key)
        if not ch or "study" not in ch:
            continue
        np_us = ch["study"]["us_per_sample"]
        for ref_name, ref in (("native 1 thread", n1m), ("browser study 2 workers", st)):
            if ref:
                r = np_us / ref["us"]
                equal = ch["random_vehicles"]["max"] <= R["numpy"]["tol"]
                target(f"NumPy ({ch['rule']} × {ch['size']}, {label}) / halfcar {ref_name}", fmt(r),
                       (r >= 50) if equal else False, "≥ 50 at equal or better accuracy",
                       "study µs/sample ratio" + ("" if equal else "; accuracy NOT equal (grid misses 1e-6 on random vehicles)"))
    return out


def markdown(R, rows, tg):
    m = R["machine"]
    blas = R.get("numpy", {}).get("blas", [])
    blas = ", ".join("%s %s, %s threads" % (b.get("internal_api"), b.get("architecture"), b.get("num_threads"))
                     for b in (blas if isinstance(blas, list) else []) if isinstance(b, dict))
    lines = [f"Commit {m.get('commit')}. Machine: {m['nproc']} cores, {m['cpu']}; {m['rustc']}; Node {m['node']}; "
             f"Chromium {R.get('browser', {}).get('chromium', '?')}; Python {m['python']}, NumPy {R.get('numpy', {}).get('numpy', '?')}"
             f" ({blas or 'BLAS unknown'})."
             f" Load average (1 min) at the start of each stage: {', '.join(f'{k} {v}' for k, v in R.get('load', {}).items())}; at the end {(R.get('loadavg_end') or ['?'])[0]}.",
             "",
             "| configuration | samples | wall s | CPU s | samples/s | µs/sample | × native 1 thread | accuracy (max rel. error, mean squares) | note |",
             "| --- | ---: | ---: | ---: | ---: | ---: | ---: | --- | --- |"]
    base = next((r for r in rows if r["name"].startswith("native CLI paper, modal, --threads 1")), None)
    base_e = next((r for r in rows if r["name"].startswith("native CLI paper, exact, --threads 1")), None)
    for r in rows:
        b = base_e if "exact" in r["name"] else base
        rel = r["us"] / b["us"] if (r["us"] and b) else None
        sps = 1e6 / r["us"] if r["us"] else None
        lines.append(f"| {r['name']} | {fmt(r['samples']) if r['samples'] else '–'} | {fmt(r['seconds']) if r['samples'] and r['samples'] > 1 else '–'} | {fmt(r['cpu'])} | "
                     f"{fmt(sps)} | {fmt(r['us'])} | {fmt(rel)} | {r['accuracy']} | {r['note']} |")
    if R.get("warning"):
        lines += ["", "**Warning:** " + R["warning"] + "."]
    lines += ["", "Ratios are of wall time per sample against the native CLI with one thread, same method; figures are the best of their repeats where repeated. CPU s: user + system time of the process (where measured).", "",
              "| target | goal | measured | met |", "| --- | --- | --- | --- |"]
    for t in tg:
        met = "–" if t["met"] is None else ("yes" if t["met"] else "**no**")
        lines.append(f"| {t['target']} | {t['goal']} | {t['value'] if t['value'] is not None else '–'} | {met} |")
    cl = R.get("cli", {})
    chk = R.get("identical")
    if chk is not None:
        lines += ["", f"wasm (Node) row means identical to the native CLI's: {chk}."]
    if "startup_s" in cl:
        lines.append(f"Native CLI process start + JSON for a 14-sample study: {cl['startup_s'] * 1000:.0f} ms (included in the CLI rows).")
    return "\n".join(lines) + "\n"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="shorter criterion times, 2 NumPy rows, 2·10^5-sample big run")
    ap.add_argument("--skip", default="", help="comma list of stages to skip: criterion,cli,node,pairs,browser,numpy,sobol,persample,lecture")
    ap.add_argument("--out", default=str(ROOT / "bench" / "results.md"))
    ap.add_argument("--pkg", help="wasm-pack --target web output to benchmark instead of www/pkg")
    args = ap.parse_args(argv)
    if args.pkg:
        PKG_ARGS[:] = ["--pkg", str(Path(args.pkg).resolve())]
    skip = set(filter(None, args.skip.split(",")))
    t0 = time.perf_counter()
    R = {"machine": machine()}
    pkg = Path(args.pkg) if args.pkg else ROOT / "www" / "pkg"
    wasm_file = pkg / "halfcar_bg.wasm"
    newest_src = max((f.stat().st_mtime for f in (ROOT / "src").rglob("*.rs")), default=0)
    if wasm_file.exists() and wasm_file.stat().st_mtime < newest_src:
        R["warning"] = f"{wasm_file} is older than src/ (run `make build`): wasm and native may not be the same code"
        log("WARNING: " + R["warning"])
    stages = [("criterion", lambda: criterion(args.quick)), ("cli", lambda: cli(3 if args.quick else 5)), ("node", node_bench),
              ("pairs", lambda: pairs_bench(args.quick)), ("browser", lambda: browser_bench(args.quick)), ("numpy", lambda: numpy_bench(args.quick)),
              ("sobol", lambda: sobol_bench(args.quick)), ("persample", lambda: persample_bench(args.quick)),
              ("lecture", lambda: lecture_bench(args.quick))]
    for name, fn in stages:
        if name in skip:
            continue
        log(f"== {name} (load {' '.join(loadavg() or [])})")
        R.setdefault("load", {})[name] = (loadavg() or ["?"])[0]
        t = time.perf_counter()
        try:
            R[name] = fn()
        except Exception as e:  # noqa: BLE001 - report and go on with the other stages
            log(f"{name} FAILED: {e}")
            R[name] = {"error": str(e)[:500]}
        log(f"== {name}: {time.perf_counter() - t:.1f} s")
    R["loadavg_end"] = loadavg()
    # native and wasm give the same numbers?
    if "cli" in R and "node" in R and "methods" in R["node"] and "modal_1" in R["cli"]:
        worst = 0.0
        for m in R["node"]["methods"]:
            if f"{m}_1" not in R["cli"]:
                continue
            a, b = R["node"]["methods"][m]["means"], R["cli"][f"{m}_1"]["means"]
            for row in b:
                for k, v in b[row].items():
                    w = a.get(row, {}).get(k)
                    if w is None or (v is not None and w != v):
                        worst = max(worst, math.inf if w is None or v is None else abs(w - v) / max(abs(v), 1e-300))
        R["identical"] = "yes (bit for bit)" if worst == 0 else (
            f"NO: max relative difference {worst:.1e} (are www/pkg and target/release built from the same source? `make build` first)")
    rows = build_table(R)
    tg = targets(R, rows) + sobol_targets(R) + persample_targets(R) + lecture_targets(R)
    md = markdown(R, rows, tg) + sobol_markdown(R) + persample_markdown(R) + lecture_markdown(R)
    R["wall_s"] = time.perf_counter() - t0
    md += f"\n`bench/run.py` took {R['wall_s']:.0f} s.\n"
    print(md)
    Path(args.out).write_text("# halfcar benchmark results (bench/run.py)\n\n" + md)
    for k in ("cli",):
        for v in R.get(k, {}).values():
            if isinstance(v, dict):
                v.pop("means", None)
    if "node" in R:
        for v in R["node"].get("methods", {}).values():
            v.pop("means", None)
    Path(args.out).with_suffix(".json").write_text(json.dumps(R, indent=1, default=str))
    log(f"wrote {args.out} and {Path(args.out).with_suffix('.json')}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
