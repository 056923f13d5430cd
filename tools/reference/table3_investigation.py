#!/usr/bin/env python3
"""Investigation of the paper's Table 3 (mean-square responses).

Paper n = 0 row: body 2.7531, pitch 61.2658, front wheel 1.0414, rear wheel 8.7759
with garbled unit headers ("x10^2 m^2", "-", "x10^3 m^2", "x10^2 m^2").  Because the
scales are unknown, the primary test is scale free: for a candidate computation
(c_body, c_pitch, c_fw, c_rw) define the mismatch vector

    f_k = frac( log10(c_k / paper_k) - log10(c_fw / paper_fw) ),  folded to [-0.5, 0.5)

for k = body, pitch, rw.  f = 0 means every column matches the paper up to one
common factor (one-/two-sided PSD, 2*pi for Hz, ...) and a separate power of ten
per column (the garbled headers).  A real reproduction of 5-digit numbers gives
|f| < ~2e-5; random numbers give |f| ~ U(0, 0.5).

Sub-commands
------------
  natural   the four values and the mismatch for "natural" readings (bands, methods,
            displacement/velocity/acceleration, independent/delayed/identical
            front-rear input, literal non-symmetric eq. (8) algorithm)
  scan      free search over the band [lo, hi] (lo 0.01..300, hi 1..1e4 rad/s) for
            every variant x readout; prints the best hits (then refine with
            --refine); this is a look-elsewhere-dominated fishing expedition, used
            only to show that nothing matches to the printed precision
  mc        Monte Carlo (10000 samples, normal, nu = 0.1) of the correct model for
            every Table 3 row; compares scale-free row patterns
            (mean(row)/mean(n=0) and std(row)/std(all)) with the paper

Usage:
  python3 tools/reference/table3_investigation.py natural
  python3 tools/reference/table3_investigation.py scan [--step 0.01] [--refine 3]
  python3 tools/reference/table3_investigation.py mc [--band LO HI] [--method exact|modal]
"""
from __future__ import annotations

import argparse
import itertools
import math
import os
import sys

import numpy as np
import scipy.linalg as sl
import scipy.optimize as so

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import halfcar_ref as hr  # noqa: E402
import table2_montecarlo as t2  # noqa: E402

PAPER_N0 = np.array([2.7531, 61.2658, 1.0414, 8.7759])   # body, pitch, fw, rw
COLS = ["body", "pitch", "fw", "rw"]

PAPER3 = {
    "n=0": ([2.7531, 61.2658, 1.0414, 8.7759], [0, 0, 0, 0]),
    "ms": ([2.7873, 61.7905, 1.0245, 8.7487], [73.6973, 4.9045, 133.1999, 112.4368]),
    "Is": ([2.7309, 61.8825, 1.0242, 8.7191], [41.9330, 2.8877, 126.1182, 55.0714]),
    "mu1": ([2.7508, 61.2414, 1.0405, 8.7733], [7.4168, 2.2477, 16.5686, 5.3070]),
    "mu2": ([2.7454, 61.2085, 1.0371, 8.7515], [18.4273, 4.9764, 46.5648, 29.8518]),
    "cs1": ([2.7531, 61.2657, 1.0414, 8.7758], [0.1774, 0.0353, 1.4590, 1.5383]),
    "cs2": ([2.7542, 61.2821, 1.0430, 8.7874], [4.4651, 0.9915, 34.9298, 28.9713]),
    "ks1": ([2.7830, 60.3418, 1.0294, 8.7456], [21.5635, 6.6719, 98.9414, 16.8911]),
    "ks2": ([2.7690, 61.5951, 1.0403, 8.7749], [10.0367, 1.4093, 19.9863, 26.9630]),
    "kt1": ([2.7814, 61.8612, 1.0606, 8.8048], [10.8305, 1.0039, 146.0841, 78.4056]),
    "kt2": ([2.7536, 61.2539, 1.0405, 8.8639], [19.7375, 5.6703, 86.6988, 89.0602]),
    "l1": ([2.6483, 61.6481, 1.0239, 8.6768], [23.2473, 11.0713, 160.8900, 62.6106]),
    "l2": ([2.9052, 62.7997, 1.0301, 8.8633], [84.4541, 10.5128, 105.0050, 42.9070]),
    "all": ([3.1133, 55.4829, 1.0395, 8.8847], [237.3606, 36.7227, 940.1963, 516.9753]),
}

P = hr.params_with()
L1, L2 = P["l1"], P["l2"]
L = L1 + L2
TAU = L / hr.V               # front-to-rear delay of a single road track, s
G = np.array([[1, L1, 0, 0], [0, 0, 1, 0], [1, -L2, 0, 0], [0, 0, 0, 1.0]])  # z -> x8


def mismatch(c):
    r = np.log10(np.asarray(c, float) / PAPER_N0)
    f = (r - r[2]) % 1.0
    return np.where(f >= 0.5, f - 1.0, f)


# ----------------------------------------------------------------------------
# transfer functions X(w): (n, 4, 2) responses of x8 = [x_s1, x_u1, x_s2, x_u2]
# per unit road displacement x_r1, x_r2
# ----------------------------------------------------------------------------
def mats8(p):
    """The non-symmetric matrices of the paper's eq. (8), coordinates x8."""
    ms, Is, mu1, mu2, l1, l2 = (p[k] for k in ("ms", "Is", "mu1", "mu2", "l1", "l2"))
    ks1, ks2, cs1, cs2, kt1, kt2 = (p[k] for k in ("ks1", "ks2", "cs1", "cs2", "kt1", "kt2"))
    l = l1 + l2
    M = np.array([[l2 * ms / l, 0, l1 * ms / l, 0], [Is / l, 0, -Is / l, 0], [0, mu1, 0, 0], [0, 0, 0, mu2]])
    C = np.array([[cs1, -cs1, cs2, -cs2], [l1 * cs1, -l1 * cs1, -l2 * cs2, l2 * cs2],
                  [-cs1, cs1, 0, 0], [0, 0, -cs2, cs2]])
    K = np.array([[ks1, -ks1, ks2, -ks2], [l1 * ks1, -l1 * ks1, -l2 * ks2, l2 * ks2],
                  [-ks1, ks1 + kt1, 0, 0], [0, 0, -ks2, ks2 + kt2]])
    return M, C, K


M8, C8, K8 = mats8(P)
_lam, V8 = sl.eig(K8, M8)
_o = np.argsort(_lam.real)
LAM8 = _lam[_o].real
V8 = V8[:, _o].real                          # right eigenvectors, unit 2-norm
W8 = np.sqrt(LAM8)
MJ8 = np.einsum("ij,ik,kj->j", V8, M8, V8)   # phi^T M8 phi (one is negative)
Z14 = np.einsum("ij,ik,kj->j", V8, C8, V8) / (2 * W8 * MJ8)   # eq. (14) literally
_laml, _W = sl.eig(K8.T, M8.T)
_W = _W[:, np.argsort(_laml.real)].real
ZLEFT = np.einsum("ij,ik,kj->j", _W, C8, V8) / (2 * W8 * np.einsum("ij,ik,kj->j", _W, M8, V8))


def X_correct(w, method):
    Z = hr.receptance(P, w, method) @ hr.matrices(P)[3]
    return np.einsum("ij,njr->nir", G, Z)


def X_nonsym(w, norm, zeta, pidx):
    """Paper's eqs. (13)-(17) applied literally to the non-symmetric eq. (8):
    u = Phi H Phi^T P with right eigenvectors only (wrong without left vectors).
    norm: 'unit' (2-norm 1), 'maxabs' (LAPACK/MATLAB style), 'mass' (phi/sqrt|m_j|),
    'msigned' (phi phi^T / m_j with the sign of m_j, i.e. complex sqrt).
    pidx: rows of x8 where the tyre forces are put ((2,3) as printed in eq. 8/10,
    or (1,3) = the wheel coordinates)."""
    Phi = V8.copy()
    d = 1.0 / (W8**2 - w[:, None] ** 2 + 2j * zeta * W8 * w[:, None])
    if norm == "mass":
        Phi = Phi / np.sqrt(np.abs(MJ8))
    elif norm == "maxabs":
        Phi = Phi / np.abs(Phi).max(axis=0)
    elif norm == "msigned":
        d = d / MJ8
    H = np.einsum("ij,nj,kj->nik", Phi, d, Phi)
    F = np.zeros((4, 2))
    F[pidx[0], 0] = P["kt1"]
    F[pidx[1], 1] = P["kt2"]
    return H @ F


def variant(w, name):
    """One variant by name: 'exact', 'modal' or 'ns_<norm>_<zeta>_P<i><j>'."""
    if name in ("exact", "modal"):
        return X_correct(w, name)
    _, norm, zn, pp = name.split("_")
    z = {"z14": Z14, "absz14": np.abs(Z14), "zleft": ZLEFT}[zn]
    return X_nonsym(w, norm, z, (int(pp[1]), int(pp[2])))


def variants(w):
    out = {"exact": X_correct(w, "exact"), "modal": X_correct(w, "modal")}
    for norm in ("unit", "maxabs", "mass", "msigned"):
        for zn, z in (("z14", Z14), ("absz14", np.abs(Z14)), ("zleft", ZLEFT)):
            for pidx in ((2, 3), (1, 3)):
                out[f"ns_{norm}_{zn}_P{pidx[0]}{pidx[1]}"] = X_nonsym(w, norm, z, pidx)
    return out


def densities(X, w, power, inp, bodyform):
    """Integrand per d(ln w) of the four outputs; rows body, pitch, fw, rw."""
    X = X * ((1j * w) ** power)[:, None, None]
    body = (L2 * X[:, 0] + L1 * X[:, 2]) / L if bodyform == "eq20" else X[:, 0]
    pitch = (X[:, 0] - X[:, 2]) / L
    S = hr.A_B * hr.V / w**2
    res = []
    for T in (body, pitch, X[:, 1], X[:, 3]):
        if inp == "indep":
            a = np.sum(np.abs(T) ** 2, axis=1)
        elif inp == "delay":       # one track: x_r2(t) = x_r1(t - l/v)
            a = np.abs(T[:, 0] + T[:, 1] * np.exp(-1j * w * TAU)) ** 2
        else:                      # identical inputs
            a = np.abs(T[:, 0] + T[:, 1]) ** 2
        res.append(2 * a * S * w)
    return np.array(res)


def band_values(vname, power, inp, bodyform, lo, hi, h=0.002, n=8):
    x, wt = np.polynomial.legendre.leggauss(n)
    a, b = math.log(lo), math.log(hi)
    m = max(1, int(math.ceil((b - a) / h)))
    e = np.linspace(a, b, m + 1)
    mid, half = 0.5 * (e[:-1] + e[1:]), 0.5 * (e[1:] - e[:-1])
    u = (mid[:, None] + half[:, None] * x).ravel()
    W = (half[:, None] * wt).ravel()
    w = np.exp(u)
    X = variant(w, vname)
    return densities(X, w, power, inp, bodyform) @ W


# ----------------------------------------------------------------------------
def cmd_natural(_):
    bands = {"0.1-1000 rad/s": (0.1, 1000), "0.5-1000 rad/s": (0.5, 1000), "1-1000 rad/s": (1, 1000),
             "0.01-1000 rad/s": (0.01, 1000), "0.1-100 rad/s": (0.1, 100),
             "0.5-80 Hz": (math.pi, 160 * math.pi), "1-80 Hz": (2 * math.pi, 160 * math.pi),
             "0.1-100 Hz": (0.2 * math.pi, 200 * math.pi), "0.5-100 Hz": (math.pi, 200 * math.pi)}
    print("paper n=0 :", PAPER_N0, " (mismatch is scale free; 0 = reproduction)")
    print(f"{'band':16s} {'method':22s} {'qty':4s} {'input':6s} {'body':>11s} {'pitch':>11s} {'fw':>11s} {'rw':>11s}"
          f"   mismatch(body,pitch,rw)   fw/body  rw/body  pitch/body")
    best = []
    for (bn, (lo, hi)), vn, pw, inp in itertools.product(
            bands.items(), ("exact", "modal", "ns_msigned_z14_P23", "ns_unit_z14_P23"), (0, 1), ("indep", "delay")):
        c = band_values(vn, pw, inp, "eq20", lo, hi)
        f = mismatch(c)
        best.append((np.max(np.abs(f[[0, 1, 3]])), bn, vn, pw, inp))
        print(f"{bn:16s} {vn:22s} {'disp' if pw == 0 else 'vel':4s} {inp:6s} "
              + " ".join(f"{x:11.4e}" for x in c)
              + f"   {f[0]:+.3f} {f[1]:+.3f} {f[3]:+.3f}    {c[2]/c[0]:7.4f}  {c[3]/c[0]:7.4f}  {c[1]/c[0]:7.4f}")
    print("paper (headers as printed: body e-2, fw e-3, rw e-2): fw/body = %.4f  rw/body = %.4f ;"
          " mantissas: fw/body %.4f rw/body %.4f pitch/body %.4f"
          % (1.0414e-3 / 2.7531e-2, 8.7759e-2 / 2.7531e-2, 1.0414 / 2.7531, 8.7759 / 2.7531, 6.12658 / 2.7531))
    best.sort()
    print("smallest max|mismatch| among natural readings:", best[0])


def cmd_scan(a):
    du = 0.001
    u = np.arange(math.log(1e-3), math.log(1e4), du)
    w = np.exp(u)
    iu = np.arange(u.size)
    los = np.exp(np.arange(math.log(0.01), math.log(300), a.step))
    his = np.exp(np.arange(math.log(1), math.log(9999), a.step))
    Vs = variants(w)
    best = []
    for (vn, X), pw, inp, bf in itertools.product(Vs.items(), (0, 1, 2), ("indep", "delay", "same"), ("eq20", "x1")):
        d = densities(X, w, pw, inp, bf)
        c = np.concatenate([np.zeros((4, 1)), np.cumsum(0.5 * (d[:, 1:] + d[:, :-1]) * du, axis=1)], axis=1)
        CL = np.array([np.interp(np.interp(np.log(los), u, iu), iu, cc) for cc in c])
        CH = np.array([np.interp(np.interp(np.log(his), u, iu), iu, cc) for cc in c])
        Y0 = CH[:, None, :] - CL[:, :, None]
        ok = his[None, :] > 1.5 * los[:, None]
        for ro, pu in itertools.product(("ms", "rms"), ("rad", "deg")):
            Y = Y0.copy()
            if pu == "deg":
                Y[1] *= (180 / math.pi) ** 2
            if ro == "rms":
                Y = np.sqrt(np.abs(Y))
            with np.errstate(all="ignore"):
                r = np.log10(np.abs(Y) / PAPER_N0[:, None, None])
                f = (r - r[2]) % 1
                f = np.where(f >= 0.5, f - 1, f)
                m = np.nan_to_num(np.max(np.abs(f), axis=0), nan=9.0)
            m[~ok] = 9.0
            k = np.unravel_index(np.argmin(m), m.shape)
            best.append((float(m[k]), vn, pw, inp, bf, ro, pu, float(los[k[0]]), float(his[k[1]])))
    best.sort(key=lambda b: b[0])
    print(f"{len(Vs)} algorithm variants x 3 quantities x 3 input models x 2 body formulas x 4 readouts,"
          f" {los.size} x {his.size} bands each")
    for b in best[:15]:
        print("%.5f  %-22s pow%d %-5s %-4s %-3s %-3s lo=%.4g hi=%.5g" % b)
    for b in best[:a.refine]:
        vn, pw, inp, bf, ro, pu, lo, hi = b[1:]

        def fun(x):
            c = band_values(vn, pw, inp, bf, math.exp(x[0]), math.exp(x[1]))
            if pu == "deg":
                c[1] *= (180 / math.pi) ** 2
            if ro == "rms":
                c = np.sqrt(c)
            return float(np.max(np.abs(mismatch(c))))
        r = so.minimize(fun, [math.log(lo), math.log(hi)], method="Nelder-Mead",
                        options=dict(xatol=1e-8, fatol=1e-10, maxiter=400))
        print(f"refined {b[1:7]}: lo={math.exp(r.x[0]):.6g} hi={math.exp(r.x[1]):.6g} "
              f"max|mismatch|={r.fun:.2e}")


def batch_mean_squares(Pp, w, S, method):
    """Mean squares (N, 4) of x_s, theta, x_u1, x_u2 for a batch of parameter sets;
    S = quadrature weights already multiplied by 2*A_b*v/w^2."""
    N = Pp["ms"].size
    mm, K = t2.batch_MK(Pp)
    a1 = np.stack([np.ones(N), Pp["l1"], -np.ones(N), np.zeros(N)], 1)
    a2 = np.stack([np.ones(N), -Pp["l2"], np.zeros(N), -np.ones(N)], 1)
    C = Pp["cs1"][:, None, None] * a1[:, :, None] * a1[:, None, :] \
        + Pp["cs2"][:, None, None] * a2[:, :, None] * a2[:, None, :]
    F = np.zeros((N, 4, 2))
    F[:, 2, 0] = Pp["kt1"]
    F[:, 3, 1] = Pp["kt2"]
    if method == "modal":
        s = 1 / np.sqrt(mm)
        lam, Q = np.linalg.eigh(K * s[:, :, None] * s[:, None, :])
        Phi = Q * s[:, :, None]
        wj = np.sqrt(lam)
        zj = np.einsum("nij,nik,nkj->nj", Phi, C, Phi) / (2 * wj)
    out = np.zeros((N, 4))
    for c0 in range(0, w.size, 64):
        ww = w[c0:c0 + 64]
        if method == "exact":
            Z = K[:, None] - (ww**2)[None, :, None, None] * (mm[:, None, :, None] * np.eye(4)) \
                + 1j * ww[None, :, None, None] * C[:, None]
            X = np.linalg.solve(Z, np.repeat(F[:, None], ww.size, 1))
        else:
            d = 1 / (wj[:, None, :] ** 2 - ww[None, :, None] ** 2
                     + 2j * (zj * wj)[:, None, :] * ww[None, :, None])
            H = np.einsum("nij,nwj,nkj->nwik", Phi, d, Phi)
            X = H @ F[:, None]
        # outputs in z coords: body x_s, pitch theta, x_u1, x_u2
        out += np.einsum("nwk,w->nk", np.sum(np.abs(X) ** 2, axis=3), S[c0:c0 + 64])
    return out



def cmd_mc(a):
    lo, hi = a.band
    x, wt = np.polynomial.legendre.leggauss(8)
    ua, ub = math.log(lo), math.log(hi)
    m = int(math.ceil((ub - ua) / 0.04))
    e = np.linspace(ua, ub, m + 1)
    mid, half = 0.5 * (e[:-1] + e[1:]), 0.5 * (e[1:] - e[:-1])
    w = np.exp((mid[:, None] + half[:, None] * x).ravel())
    W = (half[:, None] * wt).ravel() * w
    S = 2 * hr.A_B * hr.V / w**2 * W

    def batch(Pp):
        return batch_mean_squares(Pp, w, S, a.method)

    base = batch({k: np.array([v]) for k, v in hr.TABLE1.items()})[0]
    print(f"band [{lo:.6g}, {hi:.6g}] rad/s, method {a.method}; n=0 values {base}")
    rng = np.random.default_rng(a.seed)
    res = {}
    rows = [r for r in PAPER3 if r != "n=0"]
    for row in rows:
        Y = batch(t2.sample_params(row, a.n, 0.1, rng))
        res[row] = (Y.mean(0), Y.std(0, ddof=1))
    print("\n100*(mean(row)/mean(n=0) - 1): MC ± SE  vs paper")
    for row in rows:
        mu, sd = res[row]
        pm = 100 * (np.array(PAPER3[row][0]) / np.array(PAPER3["n=0"][0]) - 1)
        print(f"{row:4s} " + "  ".join(f"{c} {100*(mu[k]/base[k]-1):+6.2f}±{100*sd[k]/base[k]/math.sqrt(a.n):.2f} vs {pm[k]:+6.2f}"
                                      for k, c in enumerate(COLS)))
    print("\nstd(row)/std(all): MC vs paper")
    for row in rows:
        s = res[row][1] / res["all"][1]
        ps = np.array(PAPER3[row][1]) / np.array(PAPER3["all"][1])
        print(f"{row:4s} " + "  ".join(f"{c} {s[k]:.4f} vs {ps[k]:.4f}" for k, c in enumerate(COLS)))
    print("\nMC coefficient of variation of each mean square (%)")
    for row in rows:
        mu, sd = res[row]
        print(f"{row:4s} " + "  ".join(f"{c} {100*sd[k]/mu[k]:7.3f}" for k, c in enumerate(COLS)))


def main(argv=None):
    ap = argparse.ArgumentParser()
    sub = ap.add_subparsers(dest="cmd", required=True)
    sub.add_parser("natural")
    s = sub.add_parser("scan")
    s.add_argument("--step", type=float, default=0.01, help="grid step in ln(lo), ln(hi)")
    s.add_argument("--refine", type=int, default=3)
    m = sub.add_parser("mc")
    m.add_argument("--band", nargs=2, type=float, default=[math.pi, 160 * math.pi])
    m.add_argument("--method", choices=["exact", "modal"], default="exact")
    m.add_argument("--n", type=int, default=10000)
    m.add_argument("--seed", type=int, default=1)
    a = ap.parse_args(argv)
    {"natural": cmd_natural, "scan": cmd_scan, "mc": cmd_mc}[a.cmd](a)
    return 0


if __name__ == "__main__":
    sys.exit(main())
