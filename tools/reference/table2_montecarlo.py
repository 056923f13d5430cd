#!/usr/bin/env python3
"""Monte Carlo check of the paper's Table 2 (mean and std of natural frequencies).

Each listed parameter (or all twelve, row "all") is drawn from a normal
distribution with mean = Table 1 value and std = nu * mean (nu = 0.1), truncated to
positive values by rejection (never triggered at nu = 0.1 in practice).  For every
sample the undamped natural frequencies (rad/s, ascending) of the symmetric model
of halfcar_ref.py are computed exactly (batched symmetric eigenproblem), so the
result does not depend on mode tracking.

Reported per row: mean and std of w1..w4 with standard errors
  SE(mean) = s / sqrt(N),   SE(std) = sqrt((m4 - s^4) / (4 s^2 N))   (delta method),
next to the paper's numbers, and the ratio paper_std / MC_std.

Alternative hypotheses (option --hypotheses) for the anomalous std(w1) values:
  rayleigh_sym : w_j^2 = phi_j^T K phi_j / phi_j^T M phi_j with the *nominal*
                 (mean-vehicle) modes phi_j in the symmetric form (eq. 13 misused)
  rayleigh_ns  : same with the nominal right eigenvectors of the non-symmetric
                 matrices of eq. (8)
  uniform      : uniform distribution with the same mean and std

Usage:
    python3 tools/reference/table2_montecarlo.py [--n 10000] [--seed 1] [--nu 0.1]
        [--hypotheses] [--json out.json]
"""
from __future__ import annotations

import argparse
import json
import math
import os
import sys

import numpy as np
import scipy.linalg as sl

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import halfcar_ref as hr  # noqa: E402

#: Table 2 of the paper: row -> (means w1..w4, stds w1..w4).  "1.4463e6" read as e-6.
PAPER_TABLE2 = {
    "n=0":  ([4.6806, 6.3951, 29.2741, 44.2143], [0, 0, 0, 0]),
    "ms":   ([4.4124, 6.4156, 29.2744, 44.2159], [1.5346, 0.1570, 0.0030, 0.0181]),
    "Is":   ([4.5001, 6.4191, 29.2746, 44.2158], [1.2705, 0.1757, 0.0046, 0.0153]),
    "mu1":  ([4.6806, 6.3951, 29.2741, 44.3664], [1.7761e-5, 0.0046, 1.4463e-6, 2.2328]),
    "mu2":  ([4.6806, 6.3951, 29.3760, 44.2143], [0.0011, 3.0496e-5, 1.4738, 4.3299e-7]),
    "ks1":  ([4.6804, 6.3863, 29.2741, 44.2132], [0.0015, 0.1854, 1.9989e-7, 0.9091]),
    "ks2":  ([4.6745, 6.3953, 29.2753, 44.2143], [0.1929, 0.0027, 0.2373, 2.2220e-6]),
    "kt1":  ([4.6805, 6.3851, 29.2741, 44.1889], [0.0010, 0.1336, 1.9962e-6, 1.2904]),
    "kt2":  ([4.6768, 6.3951, 29.2400, 44.2143], [0.0394, 5.5457e-4, 1.2322, 1.4359e-7]),
    "l1":   ([4.3879, 6.4118, 29.2741, 44.2162], [1.5790, 0.3002, 1.3219e-5, 0.0294]),
    "l2":   ([4.3393, 6.4089, 29.2746, 44.2143], [1.7091, 0.0377, 0.0091, 3.9161e-5]),
    "all":  ([4.0998, 6.4495, 29.3639, 44.3473], [2.3417, 0.4498, 2.0153, 2.7629]),
}
ROWS = ["ms", "Is", "mu1", "mu2", "ks1", "ks2", "kt1", "kt2", "l1", "l2", "all"]


def sample_params(row, n, nu, rng, dist="normal"):
    """Dict of arrays (n,) of parameters; only the row's parameter(s) vary."""
    names = hr.PARAM_ORDER if row == "all" else [row]
    out = {k: np.full(n, v) for k, v in hr.TABLE1.items()}
    for k in names:
        mu = hr.TABLE1[k]
        if dist == "normal":
            x = rng.normal(mu, nu * mu, n)
            bad = x <= 0
            while bad.any():                       # truncation to positive values
                x[bad] = rng.normal(mu, nu * mu, bad.sum())
                bad = x <= 0
        elif dist == "uniform":
            half = math.sqrt(3.0) * nu * mu
            x = rng.uniform(mu - half, mu + half, n)
        else:
            raise ValueError(dist)
        out[k] = x
    return out


def batch_MK(P):
    n = P["ms"].size
    a1 = np.stack([np.ones(n), P["l1"], -np.ones(n), np.zeros(n)], axis=1)
    a2 = np.stack([np.ones(n), -P["l2"], np.zeros(n), -np.ones(n)], axis=1)
    K = P["ks1"][:, None, None] * a1[:, :, None] * a1[:, None, :] \
        + P["ks2"][:, None, None] * a2[:, :, None] * a2[:, None, :]
    K[:, 2, 2] += P["kt1"]
    K[:, 3, 3] += P["kt2"]
    m = np.stack([P["ms"], P["Is"], P["mu1"], P["mu2"]], axis=1)
    return m, K


def freqs_exact(P):
    m, K = batch_MK(P)
    s = 1.0 / np.sqrt(m)
    Kt = K * s[:, :, None] * s[:, None, :]          # M^-1/2 K M^-1/2
    lam = np.linalg.eigvalsh(Kt)
    return np.sqrt(lam)


def freqs_rayleigh_sym(P):
    _, Phi, _ = hr.modes(hr.params_with())
    m, K = batch_MK(P)
    num = np.einsum("ij,nik,kj->nj", Phi, K, Phi)
    den = np.einsum("ij,ni,ij->nj", Phi, m, Phi)
    return np.sort(np.sqrt(num / den), axis=1)


def _mats8_batch(P):
    ms, Is, mu1, mu2, l1, l2 = (P[k] for k in ("ms", "Is", "mu1", "mu2", "l1", "l2"))
    ks1, ks2, kt1, kt2 = (P[k] for k in ("ks1", "ks2", "kt1", "kt2"))
    l = l1 + l2
    z = np.zeros_like(ms)
    M = np.stack([np.stack([l2 * ms / l, z, l1 * ms / l, z], -1), np.stack([Is / l, z, -Is / l, z], -1),
                  np.stack([z, mu1, z, z], -1), np.stack([z, z, z, mu2], -1)], 1)
    K = np.stack([np.stack([ks1, -ks1, ks2, -ks2], -1),
                  np.stack([l1 * ks1, -l1 * ks1, -l2 * ks2, l2 * ks2], -1),
                  np.stack([-ks1, ks1 + kt1, z, z], -1), np.stack([z, z, -ks2, ks2 + kt2], -1)], 1)
    return M, K


def freqs_rayleigh_ns(P):
    nom = {k: np.array([v]) for k, v in hr.TABLE1.items()}
    M0, K0 = _mats8_batch(nom)
    lam, V = sl.eig(K0[0], M0[0])
    o = np.argsort(lam.real)
    V = V[:, o].real
    M, K = _mats8_batch(P)
    num = np.einsum("ij,nik,kj->nj", V, K, V)
    den = np.einsum("ij,nik,kj->nj", V, M, V)
    r = num / den
    return np.sort(np.sqrt(np.abs(r)), axis=1)


def stats(W):
    n = W.shape[0]
    mean = W.mean(0)
    s = W.std(0, ddof=1)
    m4 = ((W - mean) ** 4).mean(0)
    se_mean = s / math.sqrt(n)
    with np.errstate(invalid="ignore", divide="ignore"):
        se_std = np.sqrt(np.maximum(m4 - s**4, 0) / (4 * s**2 * n))
    return mean, s, se_mean, se_std


def run(n=10000, seed=1, nu=0.1, method=freqs_exact, dist="normal"):
    rng = np.random.default_rng(seed)
    res = {}
    for row in ROWS:
        P = sample_params(row, n, nu, rng, dist)
        W = method(P)
        mean, s, sem, ses = stats(W)
        res[row] = {"mean": mean.tolist(), "std": s.tolist(), "se_mean": sem.tolist(), "se_std": ses.tolist()}
    return res


def print_table(res, title):
    print(f"\n## {title}")
    print("row   j   MC mean ± SE            paper mean   MC std ± SE                paper std    paper/MC std")
    for row in ROWS:
        pm, ps = PAPER_TABLE2[row]
        r = res[row]
        for j in range(4):
            ratio = ps[j] / r["std"][j] if r["std"][j] > 0 else float("nan")
            print(f"{row:5s} w{j+1}  {r['mean'][j]:9.4f} ± {r['se_mean'][j]:.1e}   {pm[j]:9.4f}   "
                  f"{r['std'][j]:.4e} ± {r['se_std'][j]:.1e}   {ps[j]:.4e}   {ratio:8.3g}")


def _half_unit(x):
    """Half a unit of the last printed digit of a Table 2 entry (4 decimals or 5 sig. digits)."""
    if x == 0:
        return 0.0
    if abs(x) < 1e-3:                      # printed like 1.7761e-5
        return 0.5 * 10 ** (math.floor(math.log10(abs(x))) - 4)
    return 0.5e-4


def z_scores(res):
    """z = (paper - MC) / sqrt(2 SE^2 + rounding^2): the paper's own MC has the same SE."""
    out = {}
    for row in ROWS:
        pm, ps = PAPER_TABLE2[row]
        r = res[row]
        zm = [(pm[j] - r["mean"][j]) / math.hypot(math.sqrt(2) * r["se_mean"][j], _half_unit(pm[j])) for j in range(4)]
        zs = [(ps[j] - r["std"][j]) / math.hypot(math.sqrt(2) * r["se_std"][j], _half_unit(ps[j])) for j in range(4)]
        out[row] = (zm, zs)
    return out


def print_z(res):
    z = z_scores(res)
    print("\n## z-scores (paper - MC) / combined SE, for mean and std of w1..w4")
    for row in ROWS:
        zm, zs = z[row]
        print(f"{row:5s} mean " + " ".join(f"{x:+8.1f}" for x in zm) + "   std " + " ".join(f"{x:+8.1f}" for x in zs))
    flat = [(abs(v), row, kind, j + 1) for row in ROWS for kind, vals in (("mean", z[row][0]), ("std", z[row][1]))
            for j, v in enumerate(vals)]
    bad = sorted([f for f in flat if f[0] > 4], reverse=True)
    good = [f for f in flat if f[0] <= 4]
    print(f"entries with |z| <= 4: {len(good)} of {len(flat)};  |z| > 4: "
          + ", ".join(f"{r}:{k}(w{j}) {v:.0f}" for v, r, k, j in bad))


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=10000)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--nu", type=float, default=0.1)
    ap.add_argument("--hypotheses", action="store_true")
    ap.add_argument("--json", default=None)
    a = ap.parse_args(argv)
    out = {"n": a.n, "seed": a.seed, "nu": a.nu}
    out["normal_exact"] = run(a.n, a.seed, a.nu)
    print_table(out["normal_exact"], f"normal (truncated > 0), exact eigenvalues, N={a.n}, seed={a.seed}")
    print_z(out["normal_exact"])
    if a.hypotheses:
        for name, meth, dist in (("uniform_exact", freqs_exact, "uniform"),
                                 ("normal_rayleigh_sym", freqs_rayleigh_sym, "normal"),
                                 ("normal_rayleigh_ns", freqs_rayleigh_ns, "normal")):
            out[name] = run(a.n, a.seed, a.nu, meth, dist)
            print_table(out[name], name)
    if a.json:
        with open(a.json, "w") as fh:
            json.dump(out, fh, indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
