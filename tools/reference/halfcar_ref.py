#!/usr/bin/env python3
"""Independent NumPy/SciPy reference implementation of the stochastic half-car model.

Paper: /work/shared/paper/stochastic-half-car.md ("A half-car model for dynamic
analysis of vehicles with random parameters").  This file does NOT share code or
algorithms with the Rust implementation in src/; it exists to produce reference
values for tests and to investigate the paper's Tables 2 and 3.

Model (symmetric form)
----------------------
Coordinates z = [x_s, theta, x_u1, x_u2]: body bounce at the CG (m), pitch (rad),
front and rear wheel displacements (m).  Body points at the suspensions:
x_s1 = x_s + l1*theta (front), x_s2 = x_s - l2*theta (rear).

    M = diag(ms, Is, mu1, mu2)
    K = ks1 a1 a1^T + ks2 a2 a2^T + diag(0, 0, kt1, kt2)
    C = cs1 a1 a1^T + cs2 a2 a2^T                     (no tyre damping)
    a1 = [1,  l1, -1,  0]   (a1.z = x_s1 - x_u1, front suspension deflection)
    a2 = [1, -l2,  0, -1]   (a2.z = x_s2 - x_u2, rear suspension deflection)

    M z'' + C z' + K z = F x_r,   F = [kt1 e3, kt2 e4],  x_r = [x_r1, x_r2].

Road: x_r1 and x_r2 are independent, each with the two-sided displacement PSD
S(w) = A_b v / w^2 (paper eq. 9), A_b = 1.4e-5 m, v = 50 m/s.  Equivalently the
road *velocity* is white with two-sided PSD A_b v (intensity 2 pi A_b v).

Receptances
-----------
* "exact": H(w) = (K - w^2 M + i w C)^-1.
* "modal" (paper eqs. 12-18): mass-normalised undamped modes phi_j (phi^T M phi = I),
  zeta_j = phi_j^T C phi_j / (2 w_j) (eq. 14), H(w) = sum_j phi_j phi_j^T /
  (w_j^2 - w^2 + 2 i zeta_j w_j w): off-diagonal modal damping is dropped.  This is
  exactly the exact receptance of the same M, K with the *modal* damping matrix
  C_m = M Phi diag(2 zeta_j w_j) Phi^T M (used for the Lyapunov check).

Mean square over a band [lo, hi] (rad/s) of an output y with transfer T_i(w) from
road input i:
    E[y^2]_band = 2 * int_lo^hi sum_i |T_i(w)|^2 S(w) dw          (both +-band)

Quadrature (independent of any closed form / partial fractions)
----------------------------------------------------------------
Substitute w = exp(u): dw S(w) = A_b v / w du, so resonances have width ~zeta in u.
* "gl": composite Gauss-Legendre, uniform panels in u (a graded grid in w) of width
  <= h, n nodes per panel, with the natural frequencies as panel breakpoints.
* "quad": scipy.integrate.quad in u with points= at ln(w_j), epsrel = 1e-12.
Both are run by --check-convergence; they agree to ~1e-13 relative.

Full band (0..inf) via Lyapunov
-------------------------------
Outputs that stay finite as lo->0, hi->inf (suspension deflection, tyre deflection,
tyre load, body/pitch acceleration, and all velocities) are also computed from a
state-space model whose states are relative displacements plus absolute
velocities,
    x = [s1, s2, d1, d2, v_s, v_theta, v_u1, v_u2],
    s_k = a_k.z (suspension deflections), d_i = x_ui - x_ri (tyre deflections),
    s_k' = a_k.v,  d_i' = v_ui - w_i  (w_i = road velocity, white),
    M v' = -D v - ks1 a1 s1 - ks2 a2 s2 - kt1 e3 d1 - kt2 e4 d2,
(D = C for "exact", D = C_m for "modal").  The two road-displacement integrators
never appear, so A is Hurwitz:  A P + P A^T + B (2 pi A_b v I) B^T = 0 and
E[y^2] = c P c^T.

CLI
---
    python3 tools/reference/halfcar_ref.py --band LO HI --method exact|modal
    python3 tools/reference/halfcar_ref.py --hz --band 0.5 80          # band in Hz
    python3 tools/reference/halfcar_ref.py --params '{"ms": 1900}'      # override
    python3 tools/reference/halfcar_ref.py --lyapunov --method exact
    python3 tools/reference/halfcar_ref.py --check-convergence
    python3 tools/reference/halfcar_ref.py --write-json tools/reference/reference_values.json
"""
from __future__ import annotations

import argparse
import json
import math
import sys

import numpy as np
import scipy.integrate as si
import scipy.linalg as sl

A_B = 1.4e-5  # road roughness coefficient, m
V = 50.0      # speed, m/s

#: Table 1 of the paper (mean values).
TABLE1 = {
    "ms": 1794.4, "Is": 3443.05, "mu1": 87.15, "mu2": 140.4,
    "l1": 1.271, "l2": 1.716,
    "ks1": 66824.4, "ks2": 18615.0, "cs1": 1190.0, "cs2": 1000.0,
    "kt1": 101115.0, "kt2": 101115.0,
}
PARAM_ORDER = list(TABLE1)

#: The outputs requested by the project (mean squares).
MAIN_OUTPUTS = [
    "body_disp",          # x_s, m^2
    "pitch",              # theta, rad^2
    "front_wheel",        # x_u1, m^2
    "rear_wheel",         # x_u2, m^2
    "front_susp_defl",    # x_s1 - x_u1, m^2
    "rear_susp_defl",     # x_s2 - x_u2, m^2
    "front_tyre_defl",    # x_u1 - x_r1, m^2
    "rear_tyre_defl",     # x_u2 - x_r2, m^2
    "front_tyre_load",    # kt1 (x_u1 - x_r1), N^2
    "rear_tyre_load",     # kt2 (x_u2 - x_r2), N^2
    "body_acc",           # x_s'', (m/s^2)^2
    "pitch_acc",          # theta'', (rad/s^2)^2
]
#: Extra outputs used by the investigation (not part of the requested set).
EXTRA_OUTPUTS = [
    "front_body_disp",    # x_s1 = x_s + l1 theta, m^2 (paper's u1)
    "rear_body_disp",     # x_s2 = x_s - l2 theta, m^2 (paper's u3)
    "body_vel", "pitch_rate", "front_wheel_vel", "rear_wheel_vel",
]
ALL_OUTPUTS = MAIN_OUTPUTS + EXTRA_OUTPUTS
#: Outputs whose full-band (0..inf) mean square is finite.
FULL_BAND_OUTPUTS = [
    "front_susp_defl", "rear_susp_defl", "front_tyre_defl", "rear_tyre_defl",
    "front_tyre_load", "rear_tyre_load", "body_acc", "pitch_acc",
    "body_vel", "pitch_rate", "front_wheel_vel", "rear_wheel_vel",
]


# ----------------------------------------------------------------------------
# model
# ----------------------------------------------------------------------------
def params_with(overrides: dict | None = None) -> dict:
    p = dict(TABLE1)
    if overrides:
        unknown = set(overrides) - set(p)
        if unknown:
            raise KeyError(f"unknown parameter(s): {sorted(unknown)}")
        p.update({k: float(v) for k, v in overrides.items()})
    return p


def _a_vectors(p):
    a1 = np.array([1.0, p["l1"], -1.0, 0.0])
    a2 = np.array([1.0, -p["l2"], 0.0, -1.0])
    return a1, a2


def matrices(p: dict):
    """Symmetric M, C, K (4x4) and the road input matrix F (4x2)."""
    a1, a2 = _a_vectors(p)
    M = np.diag([p["ms"], p["Is"], p["mu1"], p["mu2"]])
    C = p["cs1"] * np.outer(a1, a1) + p["cs2"] * np.outer(a2, a2)
    K = p["ks1"] * np.outer(a1, a1) + p["ks2"] * np.outer(a2, a2)
    K[2, 2] += p["kt1"]
    K[3, 3] += p["kt2"]
    F = np.zeros((4, 2))
    F[2, 0] = p["kt1"]
    F[3, 1] = p["kt2"]
    return M, C, K, F


def modes(p: dict):
    """Natural frequencies (rad/s, ascending), mass-normalised modes, zeta (eq. 14)."""
    M, C, K, _ = matrices(p)
    lam, Phi = sl.eigh(K, M)          # Phi^T M Phi = I
    w = np.sqrt(lam)
    zeta = np.einsum("ij,ik,kj->j", Phi, C, Phi) / (2.0 * w)
    return w, Phi, zeta


def modal_damping_matrix(p: dict):
    """C_m = M Phi diag(2 zeta w) Phi^T M: the damping the modal method really uses."""
    M, _, _, _ = matrices(p)
    w, Phi, zeta = modes(p)
    return M @ Phi @ np.diag(2.0 * zeta * w) @ Phi.T @ M


def receptance(p: dict, w: np.ndarray, method: str) -> np.ndarray:
    """H(w), shape (n, 4, 4) complex, for the 'exact' or 'modal' method."""
    w = np.asarray(w, dtype=float)
    M, C, K, _ = matrices(p)
    if method == "exact":
        Z = K[None] - (w**2)[:, None, None] * M[None] + 1j * w[:, None, None] * C[None]
        return np.linalg.inv(Z)
    if method == "modal":
        wj, Phi, zeta = modes(p)
        d = 1.0 / (wj[None, :] ** 2 - w[:, None] ** 2 + 2j * zeta[None, :] * wj[None, :] * w[:, None])
        return np.einsum("ij,nj,kj->nik", Phi, d, Phi)
    raise ValueError(f"unknown method {method!r}")


def output_map(p: dict):
    """For every output: (cz (4,), cr (2,), power of i*w).

    y(w) = (i w)^power * (cz . z(w) + cr . x_r(w)).  A tyre load is stored with its
    stiffness folded into cz/cr.
    """
    a1, a2 = _a_vectors(p)
    e = np.eye(4)
    z2 = np.zeros(2)
    out = {
        "body_disp": (e[0], z2, 0),
        "pitch": (e[1], z2, 0),
        "front_wheel": (e[2], z2, 0),
        "rear_wheel": (e[3], z2, 0),
        "front_susp_defl": (a1, z2, 0),
        "rear_susp_defl": (a2, z2, 0),
        "front_tyre_defl": (e[2], np.array([-1.0, 0.0]), 0),
        "rear_tyre_defl": (e[3], np.array([0.0, -1.0]), 0),
        "front_tyre_load": (p["kt1"] * e[2], np.array([-p["kt1"], 0.0]), 0),
        "rear_tyre_load": (p["kt2"] * e[3], np.array([0.0, -p["kt2"]]), 0),
        "body_acc": (e[0], z2, 2),
        "pitch_acc": (e[1], z2, 2),
        "front_body_disp": (np.array([1.0, p["l1"], 0, 0]), z2, 0),
        "rear_body_disp": (np.array([1.0, -p["l2"], 0, 0]), z2, 0),
        "body_vel": (e[0], z2, 1),
        "pitch_rate": (e[1], z2, 1),
        "front_wheel_vel": (e[2], z2, 1),
        "rear_wheel_vel": (e[3], z2, 1),
    }
    return out


def integrand_w(p: dict, w: np.ndarray, method: str, outputs=ALL_OUTPUTS, psd_scale=1.0):
    """2 * sum_i |T_i(w)|^2 S(w), shape (len(outputs), n): the one-sided-in-w density."""
    w = np.asarray(w, dtype=float)
    _, _, _, F = matrices(p)
    H = receptance(p, w, method)
    Z = H @ F                                   # (n, 4, 2): z per unit x_ri
    omap = output_map(p)
    S = psd_scale * A_B * V / w**2
    res = np.empty((len(outputs), w.size))
    for k, name in enumerate(outputs):
        cz, cr, pw = omap[name]
        T = np.einsum("j,njr->nr", cz, Z) + cr[None, :]
        T = T * ((1j * w) ** pw)[:, None]
        res[k] = 2.0 * np.sum(np.abs(T) ** 2, axis=1) * S
    return res


# ----------------------------------------------------------------------------
# quadrature
# ----------------------------------------------------------------------------
_GL_CACHE: dict = {}


def _gl(n):
    if n not in _GL_CACHE:
        _GL_CACHE[n] = np.polynomial.legendre.leggauss(n)
    return _GL_CACHE[n]


def mean_squares_gl(p, lo, hi, method, outputs=ALL_OUTPUTS, h=0.004, n=16, psd_scale=1.0):
    """Composite Gauss-Legendre in u = ln w; panels of width <= h, n nodes each."""
    if not (0 < lo < hi):
        raise ValueError("need 0 < lo < hi")
    ulo, uhi = math.log(lo), math.log(hi)
    wj = modes(p)[0]
    brk = [ulo, uhi] + [math.log(x) for x in wj if lo < x < hi]
    brk = np.array(sorted(brk))
    x, wt = _gl(n)
    total = np.zeros(len(outputs))
    for a, b in zip(brk[:-1], brk[1:]):
        m = max(1, int(math.ceil((b - a) / h)))
        edges = np.linspace(a, b, m + 1)
        mid = 0.5 * (edges[:-1] + edges[1:])
        half = 0.5 * (edges[1:] - edges[:-1])
        u = (mid[:, None] + half[:, None] * x[None, :]).ravel()
        wts = (half[:, None] * wt[None, :]).ravel()
        # process in chunks to bound memory
        for s in range(0, u.size, 200000):
            uu = u[s:s + 200000]
            ww = np.exp(uu)
            f = integrand_w(p, ww, method, outputs, psd_scale) * ww[None, :]   # dw = w du
            total += f @ wts[s:s + 200000]
    return dict(zip(outputs, total))


def mean_squares_quad(p, lo, hi, method, outputs=ALL_OUTPUTS, epsrel=1e-12, psd_scale=1.0):
    """scipy.integrate.quad (QAGS/QAGP) in u = ln w with the resonances as points."""
    ulo, uhi = math.log(lo), math.log(hi)
    wj = modes(p)[0]
    pts = [math.log(x) for x in wj if lo < x < hi]
    res = {}
    for name in outputs:
        def f(u, name=name):
            w = math.exp(u)
            return float(integrand_w(p, np.array([w]), method, [name], psd_scale)[0, 0] * w)
        val, err = si.quad(f, ulo, uhi, points=pts or None, epsabs=0.0, epsrel=epsrel, limit=4000)
        res[name] = val
    return res


# ----------------------------------------------------------------------------
# Lyapunov (full band 0..inf)
# ----------------------------------------------------------------------------
def state_space(p: dict, method: str):
    """A (8x8), B (8x2, input = road velocities), output rows for FULL_BAND_OUTPUTS."""
    M, C, K, _ = matrices(p)
    D = C if method == "exact" else modal_damping_matrix(p)
    a1, a2 = _a_vectors(p)
    Minv = np.linalg.inv(M)
    e = np.eye(4)
    # x = [s1, s2, d1, d2, v(4)]
    A = np.zeros((8, 8))
    A[0, 4:] = a1
    A[1, 4:] = a2
    A[2, 4:] = e[2]
    A[3, 4:] = e[3]
    stiff = np.column_stack([p["ks1"] * a1, p["ks2"] * a2, p["kt1"] * e[2], p["kt2"] * e[3]])
    A[4:, :4] = -Minv @ stiff
    A[4:, 4:] = -Minv @ D
    B = np.zeros((8, 2))
    B[2, 0] = -1.0
    B[3, 1] = -1.0
    rows = {
        "front_susp_defl": np.eye(8)[0], "rear_susp_defl": np.eye(8)[1],
        "front_tyre_defl": np.eye(8)[2], "rear_tyre_defl": np.eye(8)[3],
        "front_tyre_load": p["kt1"] * np.eye(8)[2], "rear_tyre_load": p["kt2"] * np.eye(8)[3],
        "body_acc": A[4], "pitch_acc": A[5],
        "body_vel": np.eye(8)[4], "pitch_rate": np.eye(8)[5],
        "front_wheel_vel": np.eye(8)[6], "rear_wheel_vel": np.eye(8)[7],
    }
    return A, B, rows


def mean_squares_lyapunov(p: dict, method: str):
    A, B, rows = state_space(p, method)
    if np.max(np.linalg.eigvals(A).real) >= 0:
        raise RuntimeError("state matrix not Hurwitz")
    Q = 2.0 * math.pi * A_B * V * (B @ B.T)       # two-sided PSD A_b v -> intensity 2 pi A_b v
    P = sl.solve_continuous_lyapunov(A, -Q)
    P = 0.5 * (P + P.T)
    return {k: float(c @ P @ c) for k, c in rows.items()}


# ----------------------------------------------------------------------------
# reports
# ----------------------------------------------------------------------------
def report(p, lo, hi, method, integrator="gl"):
    w, Phi, zeta = modes(p)
    if integrator == "gl":
        ms = mean_squares_gl(p, lo, hi, method)
    else:
        ms = mean_squares_quad(p, lo, hi, method)
    return {
        "method": method, "band_rad_s": [lo, hi], "integrator": integrator,
        "A_b": A_B, "v": V, "params": p,
        "natural_frequencies_rad_s": w.tolist(),
        "modal_zeta": zeta.tolist(),
        "mean_squares": {k: ms[k] for k in MAIN_OUTPUTS},
        "extra_mean_squares": {k: ms[k] for k in EXTRA_OUTPUTS},
    }


def convergence_check(p, lo, hi, method, verbose=True):
    """Compare GL(h=0.004,n=16), GL(h=0.001,n=24) and quad(epsrel=1e-12).

    A deliberately crude GL(h=0.25,n=4) is printed too, to show that the agreement
    of the two fine rules is convergence and not coincidence.
    """
    g0 = mean_squares_gl(p, lo, hi, method, h=0.25, n=4)
    g1 = mean_squares_gl(p, lo, hi, method, h=0.004, n=16)
    g2 = mean_squares_gl(p, lo, hi, method, h=0.001, n=24)
    q = mean_squares_quad(p, lo, hi, method)
    worst = 0.0
    rows = {}
    for k in ALL_OUTPUTS:
        r12 = abs(g1[k] - g2[k]) / abs(g2[k])
        rq = abs(q[k] - g2[k]) / abs(g2[k])
        worst = max(worst, r12, rq)
        rows[k] = {"gl_coarse": g1[k], "gl_fine": g2[k], "quad": q[k],
                   "rel_coarse_vs_fine": r12, "rel_quad_vs_fine": rq,
                   "rel_crude_vs_fine": abs(g0[k] - g2[k]) / abs(g2[k])}
    if verbose:
        print(f"# band [{lo}, {hi}] rad/s, method {method}: worst relative difference {worst:.2e}")
        for k, r in rows.items():
            print(f"  {k:18s} {r['gl_fine']:.16e}  coarse {r['rel_coarse_vs_fine']:.1e}  quad {r['rel_quad_vs_fine']:.1e}"
                  f"  (crude h=0.25,n=4: {r['rel_crude_vs_fine']:.1e})")
    return worst, rows


#: "Very wide" band for the Lyapunov comparison.  Truncation errors: velocities lose
#: ~2 A_b v lo at the bottom, tyre deflections ~2 A_b v / hi at the top (~1e-19 here).
WIDE_BAND = (1e-16, 1e16)


def lyapunov_check(p, method, verbose=True):
    """Full-band Lyapunov vs GL quadrature over a very wide band and vs quad."""
    lyap = mean_squares_lyapunov(p, method)
    g = mean_squares_gl(p, *WIDE_BAND, method, outputs=FULL_BAND_OUTPUTS, h=0.004, n=16)
    # finiteness: the band integral must saturate as lo -> 0 and hi -> inf
    g_narrow = mean_squares_gl(p, 1e-4, 1e8, method, outputs=FULL_BAND_OUTPUTS, h=0.004, n=16)
    rows, worst = {}, 0.0
    for k in FULL_BAND_OUTPUTS:
        r = abs(g[k] - lyap[k]) / lyap[k]
        worst = max(worst, r)
        rows[k] = {"lyapunov": lyap[k], "quad_wide": g[k], "rel_diff": r,
                   "quad_1e-4_1e8": g_narrow[k]}
    if verbose:
        print("# finiteness: band integrals as lo -> 0 (hi = 1e16) and hi -> inf (lo = 1e-16)")
        los, his = (1e-1, 1e-2, 1e-4, 1e-8), (1e3, 1e4, 1e6, 1e8)
        print(f"  {'output':18s} " + " ".join(f"lo={x:<9.0e}" for x in los) + " | "
              + " ".join(f"hi={x:<9.0e}" for x in his))
        for k in ALL_OUTPUTS:
            a = [mean_squares_gl(p, x, WIDE_BAND[1], method, outputs=[k], h=0.02, n=12)[k] for x in los]
            b = [mean_squares_gl(p, WIDE_BAND[0], x, method, outputs=[k], h=0.02, n=12)[k] for x in his]
            tag = "finite" if k in FULL_BAND_OUTPUTS else "diverges ~1/lo"
            print(f"  {k:18s} " + " ".join(f"{x:.6e}" for x in a) + " | " + " ".join(f"{x:.6e}" for x in b)
                  + f"  [{tag}]")
        print(f"# Lyapunov (0..inf) vs GL over [{WIDE_BAND[0]:g}, {WIDE_BAND[1]:g}] rad/s, method {method}: worst {worst:.2e}")
        for k, r in rows.items():
            print(f"  {k:18s} lyap {r['lyapunov']:.16e}  quad {r['quad_wide']:.16e}  rel {r['rel_diff']:.1e}"
                  f"  [1e-4,1e8]: {r['quad_1e-4_1e8']:.10e}")
    return worst, rows


#: Three fixed, randomly perturbed parameter sets (each Table 1 value times
#: U(0.75, 1.25), numpy default_rng(20240601), rounded to 6 significant digits).
PERTURBED_SETS = [
    {"ms": 2056.22, "Is": 3582.27, "mu1": 83.4401, "mu2": 171.782, "l1": 1.04396, "l2": 1.6852,
     "ks1": 70123.5, "ks2": 18993.6, "cs1": 1363.11, "cs2": 1115.98, "kt1": 94090.0, "kt2": 83325.8},
    {"ms": 2017.01, "Is": 4258.44, "mu1": 106.917, "mu2": 160.909, "l1": 0.983485, "l2": 1.44952,
     "ks1": 70093.0, "ks2": 14036.0, "cs1": 1313.87, "cs2": 927.475, "kt1": 77898.5, "kt2": 83575.5},
    {"ms": 1561.52, "Is": 2621.39, "mu1": 87.198, "mu2": 149.275, "l1": 1.01332, "l2": 1.41861,
     "ks1": 81006.3, "ks2": 20230.7, "cs1": 993.5, "cs2": 874.498, "kt1": 75999.6, "kt2": 118724.0},
]

REFERENCE_BANDS = {
    "0.5Hz-80Hz": (0.5 * 2 * math.pi, 80 * 2 * math.pi),
    "0.1-1000rad/s": (0.1, 1000.0),
    "0.1Hz-100Hz": (0.1 * 2 * math.pi, 100 * 2 * math.pi),
}


def _vehicle_block(p):
    w, _, zeta = modes(p)
    blk = {"params": p, "natural_frequencies_rad_s": w.tolist(), "modal_zeta": zeta.tolist(),
           "bands": {}, "full_band_lyapunov": {}}
    worst_conv, worst_lyap = 0.0, 0.0
    for bname, (lo, hi) in REFERENCE_BANDS.items():
        blk["bands"][bname] = {"band_rad_s": [lo, hi]}
        for m in ("exact", "modal"):
            fine = mean_squares_gl(p, lo, hi, m, h=0.001, n=24)
            q = mean_squares_quad(p, lo, hi, m)
            worst_conv = max(worst_conv, max(abs(q[k] - fine[k]) / abs(fine[k]) for k in fine))
            blk["bands"][bname][m] = {k: fine[k] for k in MAIN_OUTPUTS}
            blk["bands"][bname][m + "_extra"] = {k: fine[k] for k in EXTRA_OUTPUTS}
    for m in ("exact", "modal"):
        wl, rows = lyapunov_check(p, m, verbose=False)
        worst_lyap = max(worst_lyap, wl)
        blk["full_band_lyapunov"][m] = {k: rows[k]["lyapunov"] for k in FULL_BAND_OUTPUTS}
    blk["checks"] = {"max_rel_diff_quad_vs_gl_all_bands": worst_conv,
                     "max_rel_diff_lyapunov_vs_wide_band_quadrature": worst_lyap}
    return blk


def write_reference(path):
    out = {
        "description": ("Independent NumPy/SciPy reference values for the halfcar model "
                        "(tools/reference/halfcar_ref.py). Mean squares = 2*int_lo^hi "
                        "sum_i |T_i(w)|^2 A_b v / w^2 dw, road inputs independent, "
                        "band in rad/s. Values from composite Gauss-Legendre in ln(w) "
                        "(h=0.001, 24 nodes), cross-checked against scipy quad "
                        "(epsrel 1e-12); full-band values from a Lyapunov equation."),
        "regenerate": "python3 tools/reference/halfcar_ref.py --write-json tools/reference/reference_values.json",
        "versions": {"numpy": np.__version__, "scipy": __import__("scipy").__version__,
                     "python": sys.version.split()[0]},
        "A_b": A_B, "v": V,
        "units": {"body_disp": "m^2", "pitch": "rad^2", "front_wheel": "m^2", "rear_wheel": "m^2",
                  "front_susp_defl": "m^2", "rear_susp_defl": "m^2", "front_tyre_defl": "m^2",
                  "rear_tyre_defl": "m^2", "front_tyre_load": "N^2", "rear_tyre_load": "N^2",
                  "body_acc": "(m/s^2)^2", "pitch_acc": "(rad/s^2)^2",
                  "front_body_disp": "m^2", "rear_body_disp": "m^2", "body_vel": "(m/s)^2",
                  "pitch_rate": "(rad/s)^2", "front_wheel_vel": "(m/s)^2", "rear_wheel_vel": "(m/s)^2"},
        "output_definitions": {
            "body_disp": "x_s", "pitch": "theta", "front_wheel": "x_u1", "rear_wheel": "x_u2",
            "front_susp_defl": "x_s+l1*theta-x_u1", "rear_susp_defl": "x_s-l2*theta-x_u2",
            "front_tyre_defl": "x_u1-x_r1", "rear_tyre_defl": "x_u2-x_r2",
            "front_tyre_load": "kt1*(x_u1-x_r1)", "rear_tyre_load": "kt2*(x_u2-x_r2)",
            "body_acc": "x_s''", "pitch_acc": "theta''",
            "front_body_disp": "x_s+l1*theta", "rear_body_disp": "x_s-l2*theta",
            "body_vel": "x_s'", "pitch_rate": "theta'", "front_wheel_vel": "x_u1'", "rear_wheel_vel": "x_u2'"},
        "vehicles": {"table1": _vehicle_block(params_with())},
    }
    for i, ps in enumerate(PERTURBED_SETS, 1):
        out["vehicles"][f"perturbed_{i}"] = _vehicle_block(params_with(ps))
    with open(path, "w") as fh:
        json.dump(out, fh, indent=2)
        fh.write("\n")
    print(f"wrote {path}")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--band", nargs=2, type=float, metavar=("LO", "HI"),
                    default=[0.5 * 2 * math.pi, 80 * 2 * math.pi],
                    help="integration band in rad/s (default 0.5..80 Hz)")
    ap.add_argument("--hz", action="store_true", help="interpret --band in Hz")
    ap.add_argument("--method", choices=["exact", "modal"], default="exact")
    ap.add_argument("--integrator", choices=["gl", "quad"], default="gl")
    ap.add_argument("--params", type=str, default=None,
                    help="JSON object overriding Table 1 parameters, e.g. '{\"ms\": 1900}'")
    ap.add_argument("--lyapunov", action="store_true", help="full-band Lyapunov check")
    ap.add_argument("--check-convergence", action="store_true")
    ap.add_argument("--write-json", metavar="PATH", help="regenerate reference_values.json")
    a = ap.parse_args(argv)
    p = params_with(json.loads(a.params) if a.params else None)
    lo, hi = a.band
    if a.hz:
        lo, hi = 2 * math.pi * lo, 2 * math.pi * hi
    if a.write_json:
        write_reference(a.write_json)
        return 0
    if a.check_convergence:
        worst = 0.0
        for m in ("exact", "modal"):
            worst = max(worst, convergence_check(p, lo, hi, m)[0])
        print(f"# overall worst {worst:.2e}")
        return 0 if worst < 1e-9 else 1
    if a.lyapunov:
        worst, rows = lyapunov_check(p, a.method)
        print(json.dumps({"method": a.method, "full_band": rows}, indent=2))
        return 0 if worst < 1e-9 else 1
    print(json.dumps(report(p, lo, hi, a.method, a.integrator), indent=2))
    return 0


if __name__ == "__main__":
    sys.path.insert(0, __import__("os").path.dirname(__file__))
    sys.exit(main())
