#!/usr/bin/env python3
"""The NumPy/SciPy baseline of the performance targets: what a user would write
instead of halfcar, vectorised over samples and frequencies.

Same model and outputs as halfcar's modal method (README "How it computes"):

* symmetric form z = [x_s, theta, x_u1, x_u2], M = diag(ms, Is, mu1, mu2),
  K = ks1 a1 a1^T + ks2 a2 a2^T + diag(0, 0, kt1, kt2), C = cs1 a1 a1^T + cs2 a2 a2^T,
  a1 = [1, l1, -1, 0], a2 = [1, -l2, 0, -1];
* batched np.linalg.eigh of M^-1/2 K M^-1/2 on (n, 4, 4): omega_j, mass-normalised
  phi_j, modal zeta_j = phi_j^T C phi_j / (2 omega_j) (paper eq. 14);
* modal receptance H(w) = sum_j phi_j phi_j^T / (w_j^2 - w^2 + 2 i zeta_j w_j w);
* the 12 mean squares 2 * int_lo^hi sum_i |T_i(w)|^2 S(w) dw, S = A_b v / w^2
  (two-sided, A_b = 1.4e-5 m, v = 50 m/s, independent tracks) over
  [pi, 160 pi] rad/s, on a FIXED grid uniform in u = ln w (composite Simpson,
  trapezoid or Gauss-Legendre panels), vectorised over (samples x frequencies)
  in chunks that bound the memory;
* per study row: N samples of the 12 parameters (normal, CoV 0.1 for the varied
  ones, truncated to > 0 by redrawing), then mean, std, min, max and the
  5/50/95 % quantiles of the 20 outputs (4 omega, 4 zeta, 12 mean squares),
  like `halfcar run`.

The random streams are NumPy's, not halfcar's ChaCha8 ones: the statistics
agree with halfcar's within Monte-Carlo error, the per-sample values are what
the accuracy figure is about. The grid error is measured, not assumed:
`--convergence` finds, for each rule, the smallest grid on which EVERY mean
square of the mean vehicle is within --tol (1e-6) of the converged values in
tools/reference/reference_values.json (vehicles.table1.bands["0.5Hz-80Hz"].modal),
and checks the chosen grid on random vehicles of the all-parameters row against
a 16x finer grid.

    python3 bench/numpy_baseline.py --convergence          # grid study
    python3 bench/numpy_baseline.py                        # timings (auto grid), JSON on stdout
    python3 bench/numpy_baseline.py --rule simpson --grid 2001 --samples 10000

For timings, run it with the environment's OpenBLAS overrides removed
(bench/run.py does): env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE python3 ...
"""
from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
REFERENCE = ROOT / "tools" / "reference" / "reference_values.json"

A_B = 1.4e-5
V = 50.0
LO, HI = math.pi, 160.0 * math.pi
COV = 0.1

TABLE1 = {
    "ms": 1794.4, "Is": 3443.05, "mu1": 87.15, "mu2": 140.4,
    "l1": 1.271, "l2": 1.716,
    "ks1": 66824.4, "ks2": 18615.0, "cs1": 1190.0, "cs2": 1000.0,
    "kt1": 101115.0, "kt2": 101115.0,
}
#: The 14 study rows in the paper's (and halfcar's) order.
ROWS = ["none", "ms", "Is", "mu1", "mu2", "cs1", "cs2", "ks1", "ks2", "kt1", "kt2", "l1", "l2", "all"]

#: The 12 mean squares, in halfcar's names, and the reference JSON's names.
OUTPUTS = ["body", "pitch", "front_wheel", "rear_wheel", "front_suspension", "rear_suspension",
           "front_tyre", "rear_tyre", "front_tyre_load", "rear_tyre_load", "body_accel", "pitch_accel"]
REF_NAMES = ["body_disp", "pitch", "front_wheel", "rear_wheel", "front_susp_defl", "rear_susp_defl",
             "front_tyre_defl", "rear_tyre_defl", "front_tyre_load", "rear_tyre_load", "body_acc", "pitch_acc"]
ALL_COLUMNS = [f"omega_{j}" for j in range(1, 5)] + [f"zeta_{j}" for j in range(1, 5)] + OUTPUTS


# ---------------------------------------------------------------------------------------
# the frequency grid: nodes and weights in u = ln w, including the factor 2 A_b v / w
# (S(w) dw = A_b v / w^2 * w du) so that a mean square is  sum_g |T(w_g)|^2 W_g
# ---------------------------------------------------------------------------------------
def grid(rule: str, size: int, lo: float = LO, hi: float = HI):
    """(omega (G,), W (G,)): nodes and weights of the mean-square sum."""
    a, b = math.log(lo), math.log(hi)
    if rule == "simpson":
        if size < 3 or size % 2 == 0:
            raise ValueError("simpson needs an odd grid size >= 3")
        u = np.linspace(a, b, size)
        h = (b - a) / (size - 1)
        wq = np.full(size, 2.0)
        wq[1::2] = 4.0
        wq[0] = wq[-1] = 1.0
        wq *= h / 3.0
    elif rule == "trapezoid":
        u = np.linspace(a, b, size)
        h = (b - a) / (size - 1)
        wq = np.full(size, h)
        wq[0] = wq[-1] = h / 2.0
    elif rule.startswith("gl"):
        order = int(rule[2:] or 8)
        if size % order:
            raise ValueError(f"{rule} needs a grid size that is a multiple of {order}")
        panels = size // order
        x, wt = np.polynomial.legendre.leggauss(order)
        edges = np.linspace(a, b, panels + 1)
        mid, half = 0.5 * (edges[:-1] + edges[1:]), 0.5 * (edges[1:] - edges[:-1])
        u = (mid[:, None] + half[:, None] * x[None, :]).ravel()
        wq = (half[:, None] * wt[None, :]).ravel()
    else:
        raise ValueError(f"unknown rule {rule!r}")
    w = np.exp(u)
    return w, wq * 2.0 * A_B * V / w


# ---------------------------------------------------------------------------------------
# sampling
# ---------------------------------------------------------------------------------------
def draw(varied: str, n: int, rng: np.random.Generator) -> dict:
    """n parameter sets of a study row: normal, CoV 0.1, truncated to > 0 by redrawing."""
    out = {}
    for k, mean in TABLE1.items():
        if varied == "all" or varied == k:
            x = rng.normal(mean, COV * mean, n)
            bad = x <= 0.0
            while bad.any():
                x[bad] = rng.normal(mean, COV * mean, int(bad.sum()))
                bad = x <= 0.0
            out[k] = x
        else:
            out[k] = np.full(n, mean)
    return out


# ---------------------------------------------------------------------------------------
# one chunk of samples: modes, then the 12 mean squares on the grid
# ---------------------------------------------------------------------------------------
def modes(p: dict):
    """omega (n,4) ascending, phi (n,4,4) mass-normalised (columns), zeta (n,4), a1, a2."""
    n = p["ms"].shape[0]
    one, zero = np.ones(n), np.zeros(n)
    a1 = np.stack([one, p["l1"], -one, zero], axis=1)       # (n,4)
    a2 = np.stack([one, -p["l2"], zero, -one], axis=1)
    K = p["ks1"][:, None, None] * (a1[:, :, None] * a1[:, None, :]) \
        + p["ks2"][:, None, None] * (a2[:, :, None] * a2[:, None, :])
    K[:, 2, 2] += p["kt1"]
    K[:, 3, 3] += p["kt2"]
    C = p["cs1"][:, None, None] * (a1[:, :, None] * a1[:, None, :]) \
        + p["cs2"][:, None, None] * (a2[:, :, None] * a2[:, None, :])
    s = 1.0 / np.sqrt(np.stack([p["ms"], p["Is"], p["mu1"], p["mu2"]], axis=1))  # M^-1/2
    lam, vec = np.linalg.eigh(s[:, :, None] * K * s[:, None, :])
    omega = np.sqrt(lam)
    phi = s[:, :, None] * vec
    zeta = np.einsum("nkj,nkl,nlj->nj", phi, C, phi) / (2.0 * omega)
    return omega, phi, zeta, a1, a2


def mean_squares(p: dict, w: np.ndarray, W: np.ndarray, chunk_elems: int = 4096):
    """omega (n,4), zeta (n,4), mean squares (n,12) of n parameter sets."""
    omega, phi, zeta, a1, a2 = modes(p)
    n = omega.shape[0]
    # Output combinations c.z: x_s, theta, x_u1, x_u2, a1.z, a2.z -> (n,6,4 modes).
    cz = np.concatenate([phi, np.einsum("nk,nkj->nj", a1, phi)[:, None], np.einsum("nk,nkj->nj", a2, phi)[:, None]], axis=1)
    # Road input i enters as kt_i e_{2+i}: modal gain kt_i phi[2+i, j].
    gain = np.stack([p["kt1"][:, None] * phi[:, 2, :], p["kt2"][:, None] * phi[:, 3, :]], axis=1)  # (n,2,4)
    # T_{c,i}(w) = sum_j A[c,i,j] d_j(w),  A[c,i,j] = (c.phi_j) kt_i phi_{2+i,j}; as (n, 4, 12).
    A = (cz[:, :, None, :] * gain[:, None, :, :]).reshape(n, 12, 4).transpose(0, 2, 1).copy()
    w2 = w * w
    W4 = W * w2 * w2                                        # accelerations: |(i w)^2 T|^2
    ms = np.empty((n, 12))
    # Samples per chunk: small chunks stay in cache (measured: 2-4 samples of
    # ~1000 frequencies are fastest here; 64 are ~30 % slower).
    step = max(1, chunk_elems // w.size)
    for s0 in range(0, n, step):
        sl = slice(s0, min(n, s0 + step))
        wj, zj = omega[sl], zeta[sl]
        # modal factors d_j(w) = 1 / (w_j^2 - w^2 + 2 i zeta_j w_j w): (m, G, 4), real and imaginary parts
        re = wj[:, None, :] ** 2 - w2[None, :, None]
        im = (2.0 * zj * wj)[:, None, :] * w[None, :, None]
        den = 1.0 / (re * re + im * im)
        Tr = (re * den) @ A[sl]                             # (m, G, 12): T_{c,i}(w), c-major
        Ti = (-im * den) @ A[sl]
        P = Tr * Tr + Ti * Ti                               # |T_{c,i}|^2
        Pc = P[:, :, 0::2] + P[:, :, 1::2]                  # sum over the two road inputs: (m, G, 6)
        ms[sl, 0:6] = W @ Pc
        # tyre deflections x_u - x_r: subtract the own road input
        ms[sl, 6] = ((Tr[:, :, 4] - 1.0) ** 2 + Ti[:, :, 4] ** 2 + P[:, :, 5]) @ W
        ms[sl, 7] = (P[:, :, 6] + (Tr[:, :, 7] - 1.0) ** 2 + Ti[:, :, 7] ** 2) @ W
        ms[sl, 10] = Pc[:, :, 0] @ W4
        ms[sl, 11] = Pc[:, :, 1] @ W4
    ms[:, 8] = p["kt1"] ** 2 * ms[:, 6]
    ms[:, 9] = p["kt2"] ** 2 * ms[:, 7]
    return omega, zeta, ms


def summary(values: np.ndarray) -> dict:
    """Per output column: mean, std (N-1), min, max, p05, p50, p95 (type 7)."""
    q = np.quantile(values, [0.05, 0.5, 0.95], axis=0)
    std = values.std(axis=0, ddof=1) if values.shape[0] > 1 else np.zeros(values.shape[1])
    return {
        name: {"mean": float(m), "std": float(s), "min": float(lo), "max": float(hi),
               "p05": float(a), "p50": float(b), "p95": float(c)}
        for name, m, s, lo, hi, a, b, c in zip(ALL_COLUMNS, values.mean(axis=0), std, values.min(axis=0),
                                               values.max(axis=0), q[0], q[1], q[2])
    }


def run_row(varied: str, n: int, seed: int, w, W, chunk_elems: int):
    rng = np.random.default_rng([seed, ROWS.index(varied)])
    p = draw(varied, n, rng)
    omega, zeta, ms = mean_squares(p, w, W, chunk_elems)
    return summary(np.concatenate([omega, zeta, ms], axis=1))


# ---------------------------------------------------------------------------------------
# accuracy
# ---------------------------------------------------------------------------------------
def reference():
    d = json.loads(REFERENCE.read_text())["vehicles"]["table1"]
    band = d["bands"]["0.5Hz-80Hz"]
    assert abs(band["band_rad_s"][0] - LO) < 1e-12 and abs(band["band_rad_s"][1] - HI) < 1e-9
    return (np.array([band["modal"][k] for k in REF_NAMES]), np.array(d["natural_frequencies_rad_s"]),
            np.array(d["modal_zeta"]))


def mean_vehicle_error(rule: str, size: int):
    """Max relative error over the 12 mean squares (and per output) of the Table 1 vehicle."""
    ref, _, _ = reference()
    w, W = grid(rule, size)
    p = {k: np.array([v]) for k, v in TABLE1.items()}
    _, _, ms = mean_squares(p, w, W)
    rel = np.abs(ms[0] / ref - 1.0)
    return float(rel.max()), rel


def size_unit(rule: str) -> int:
    """Grid sizes step by this: Simpson keeps an odd count, GL whole panels."""
    if rule == "simpson":
        return 2
    if rule.startswith("gl"):
        return int(rule[2:] or 8)
    return 1


def valid_size(rule: str, g: int) -> int:
    u = size_unit(rule)
    if rule == "simpson":
        return max(3, int(g) | 1)
    return max(u, u * int(round(g / u)))


def smallest_grid(rule: str, error, tol: float, start: int = 33, stop: int = 400_000):
    """Smallest grid size g with error(g) <= tol: scanned geometrically, bisected,
    then confirmed: every valid size up to 1.3x larger meets tol too (so that no
    lucky cancellation of errors is picked)."""
    unit = size_unit(rule)
    ok = lambda g: error(g) <= tol
    g = valid_size(rule, start)
    while not ok(g):
        g = valid_size(rule, g * 1.5 + unit)
        if g > stop:
            raise RuntimeError(f"{rule}: no grid up to {stop} reaches {tol}")
    lo_g, hi_g = valid_size(rule, g / 1.5), g          # lo_g fails (or is the start), hi_g meets
    while hi_g - lo_g > unit:
        mid = valid_size(rule, (lo_g + hi_g) / 2)
        if mid <= lo_g or mid >= hi_g:
            break
        lo_g, hi_g = (lo_g, mid) if ok(mid) else (mid, hi_g)
    g = hi_g
    while True:
        checks = sorted({valid_size(rule, g * f) for f in np.linspace(1.0, 1.3, 7)})
        bad = [x for x in checks if not ok(x)]
        if not bad:
            return g
        g = max(bad) + unit
        if g > stop:
            raise RuntimeError(f"{rule}: no stable grid up to {stop}")


#: Converged reference of the random-vehicle check: Gauss-Legendre, 8 nodes per
#: panel, 8000 nodes (error ~1e-15, see the convergence table in docs/performance.md).
FINE = ("gl8", 8000)


class RandomVehicles:
    """n random vehicles of a study row and their converged mean squares."""

    def __init__(self, n: int = 1000, seed: int = 7, varied: str = "all"):
        self.n, self.seed, self.varied = n, seed, varied
        self.p = draw(varied, n, np.random.default_rng([seed, 99]))
        self.ref = mean_squares(self.p, *grid(*FINE))[2]

    def rel_errors(self, rule: str, size: int):
        ms = mean_squares(self.p, *grid(rule, size))[2]
        return np.abs(ms / self.ref - 1.0).max(axis=1)     # worst output, per vehicle

    def max_error(self, rule: str, size: int) -> float:
        return float(self.rel_errors(rule, size).max())

    def report(self, rule: str, size: int, tol: float = 1e-6) -> dict:
        rel = self.rel_errors(rule, size)
        return {"row": self.varied, "vehicles": self.n, "reference_grid": f"{FINE[0]} x {FINE[1]}",
                "max": float(rel.max()), "p99": float(np.quantile(rel, 0.99)), "median": float(np.median(rel)),
                "fraction_above_tol": float((rel > tol).mean())}


def modes_error():
    _, wref, zref = reference()
    omega, _, zeta, _, _ = modes({k: np.array([v]) for k, v in TABLE1.items()})
    return float(max(np.abs(omega[0] / wref - 1).max(), np.abs(zeta[0] / zref - 1).max()))


# ---------------------------------------------------------------------------------------
# main
# ---------------------------------------------------------------------------------------
RULES = ["trapezoid", "simpson", "gl4", "gl8"]


def blas_info():
    try:
        from threadpoolctl import threadpool_info
        return [{k: d.get(k) for k in ("internal_api", "architecture", "num_threads", "version")} for d in threadpool_info()]
    except ImportError:
        return "threadpoolctl not installed (pip install threadpoolctl)"


def time_choice(args, rule: str, size: int) -> dict:
    """Time one configuration (best of --repeat) and the 14-row study on a grid."""
    w, W = grid(rule, size)
    N = args.samples
    out = {}
    run_row(args.one, min(N, 500), args.seed, w, W, args.chunk)  # warm-up
    times, cpus = [], []
    for _ in range(max(1, args.repeat)):
        t, c = time.perf_counter(), time.process_time()
        run_row(args.one, N, args.seed, w, W, args.chunk)
        times.append(time.perf_counter() - t)
        cpus.append(time.process_time() - c)
    out["one_config"] = {"row": args.one, "samples": N, "seconds": min(times), "all_seconds": times, "cpu_seconds": cpus[times.index(min(times))],
                         "samples_per_s": N / min(times), "us_per_sample": 1e6 * min(times) / N}
    log(f"{rule} x {size}: one config ({args.one}, N = {N}) {min(times):.3f} s = {1e6 * min(times) / N:.1f} us/sample")
    if args.rows != "none":
        rows = ROWS if args.rows == "all14" else args.rows.split(",")
        t, c = time.perf_counter(), time.process_time()
        summaries = {r: run_row(r, N, args.seed, w, W, args.chunk) for r in rows}
        dt = time.perf_counter() - t
        total = N * len(rows)
        out["study"] = {"rows": rows, "samples": total, "seconds": dt, "cpu_seconds": time.process_time() - c, "samples_per_s": total / dt,
                        "us_per_sample": 1e6 * dt / total, "extrapolated": False}
        if args.summaries:
            out["study"]["summaries"] = summaries
        log(f"{rule} x {size}: study ({len(rows)} rows x {N}) {dt:.3f} s = {1e6 * dt / total:.1f} us/sample")
    return out


def log(msg: str):
    print(f"[numpy] {msg}", file=sys.stderr, flush=True)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--convergence", action="store_true", help="grid study only (no timings)")
    ap.add_argument("--rule", default="auto", help="simpson | trapezoid | glN | auto (the cheapest of --rules meeting --tol)")
    ap.add_argument("--rules", default=",".join(RULES), help="rules tried by --rule auto (default: %(default)s)")
    ap.add_argument("--grid", type=int, default=0, help="grid size (with --rule; default: the smallest meeting --tol)")
    ap.add_argument("--basis", default="both", choices=["both", "mean", "random"],
                    help="grid chosen so that --tol holds for the mean vehicle, for every checked random vehicle, or both (two timings)")
    ap.add_argument("--tol", type=float, default=1e-6, help="relative accuracy target of every mean square")
    ap.add_argument("--samples", type=int, default=10_000)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--rows", default="all14", help="all14 (the paper study) | ROW[,ROW...] | none (skip the study)")
    ap.add_argument("--one", default="all", help="row timed alone (best of --repeat)")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--chunk", type=int, default=4096, help="samples x frequencies per chunk (~0.5 kB each)")
    ap.add_argument("--check-vehicles", type=int, default=1000, help="random vehicles (all-parameters row) for the grid check")
    ap.add_argument("--summaries", action="store_true", help="include the per-row summaries in the JSON")
    args = ap.parse_args(argv)

    t_start = time.perf_counter()
    res = {"numpy": np.__version__, "blas": blas_info(), "tol": args.tol,
           "env": {k: os.environ.get(k) for k in ("OPENBLAS_CORETYPE", "OPENBLAS_L2_SIZE", "OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS")}}
    try:
        import scipy
        res["scipy"] = scipy.__version__
    except ImportError:
        pass
    res["modes_max_rel_error"] = modes_error()
    vehicles = RandomVehicles(args.check_vehicles) if args.check_vehicles else None

    # ---- grids ----
    choices = {}
    if args.rule != "auto" and args.grid:
        choices["manual"] = (args.rule, args.grid)
    else:
        rules = args.rules.split(",") if args.rule == "auto" else [args.rule]
        conv = {}
        for r in rules:
            c = conv[r] = {}
            if args.basis in ("both", "mean") or args.convergence:
                g = smallest_grid(r, lambda g: mean_vehicle_error(r, g)[0], args.tol)
                err, per = mean_vehicle_error(r, g)
                c["mean_vehicle"] = {"grid": g, "max_rel_error": err, "worst_output": OUTPUTS[int(np.argmax(per))]}
                log(f"{r:9s}: {g:6d} points for {args.tol:g} on the mean vehicle ({err:.2e}, {c['mean_vehicle']['worst_output']})")
            if vehicles and (args.basis in ("both", "random") or args.convergence):
                g = smallest_grid(r, lambda g: vehicles.max_error(r, g), args.tol)
                c["random_vehicles"] = {"grid": g, **vehicles.report(r, g, args.tol)}
                log(f"{r:9s}: {g:6d} points for {args.tol:g} on all {vehicles.n} random vehicles ({c['random_vehicles']['max']:.2e})")
        res["convergence"] = conv
        for basis, key in (("mean", "mean_vehicle"), ("random", "random_vehicles")):
            if args.basis in ("both", basis) and all(key in conv[r] for r in rules):
                r = min(rules, key=lambda r: conv[r][key]["grid"])
                choices[key] = (r, conv[r][key]["grid"])

    res["choices"] = {}
    for name, (rule, size) in choices.items():
        err, per = mean_vehicle_error(rule, size)
        ch = res["choices"][name] = {"rule": rule, "size": size, "mean_vehicle_max_rel_error": err,
                                     "mean_vehicle_per_output": dict(zip(OUTPUTS, map(float, per)))}
        if vehicles:
            ch["random_vehicles"] = vehicles.report(rule, size, args.tol)
        log(f"{name}: {rule} x {size}: mean vehicle {err:.2e}, random vehicles max "
            + (f"{ch['random_vehicles']['max']:.2e}" if vehicles else "not checked"))
        if not args.convergence:
            ch.update(time_choice(args, rule, size))
    res["wall_seconds"] = time.perf_counter() - t_start
    json.dump(res, sys.stdout, indent=1)
    print()
    return 0


if __name__ == "__main__":
    sys.exit(main())
