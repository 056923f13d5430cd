#!/usr/bin/env python3
"""Design of the vehicle presets (docs/presets.md): from a vehicle's mass, weight
split, wheelbase, radius of gyration, unsprung masses, tyre rates, and target ride
frequencies and damping ratios, the twelve parameter means of the pitch-plane half car.

Each axle's corner pair is lumped (the half car is a "bicycle" model of the whole
vehicle, as the paper's Table 1 is): m_ui is the axle's unsprung mass, k_si the
axle's two springs in parallel (the wheel rate ×2), k_ti the axle's tyres in parallel.
Per axle, with the axle's static sprung load m_i = m_s·l_j/L (j the other axle):
  ride rate     k_ride,i = m_i (2π f_i)²          (f_i the target ride frequency)
  spring        k_si = k_ride,i k_ti / (k_ti − k_ride,i)   (spring and tyre in series)
  damper        c_si = 2 ζ_i √(k_ride,i m_i)        (ζ_i the target damping ratio)
  pitch inertia I_s = m_s r_y²,  r_y² = DI · l_1 l_2 (DI the dynamic index)
Run: python3 presets/design.py   (prints the means; the JSON files hold them rounded)
"""
import math

VEHICLES = {
    # key: ms, front share of the sprung weight, L, DI, mu1, mu2, kt1, kt2, f1, f2, zeta1, zeta2
    "compact": dict(ms=1100, front=0.60, L=2.60, DI=1.0, mu1=85, mu2=75, kt1=4.0e5, kt2=4.0e5, f1=1.20, f2=1.40, z1=0.30, z2=0.30),
    "suv": dict(ms=1950, front=0.55, L=2.85, DI=1.0, mu1=110, mu2=105, kt1=5.0e5, kt2=5.0e5, f1=1.10, f2=1.30, z1=0.30, z2=0.30),
    "bus": dict(ms=12000, front=0.35, L=5.90, DI=1.45, mu1=700, mu2=1100, kt1=1.8e6, kt2=3.6e6, f1=1.10, f2=1.10, z1=0.325, z2=0.325),
    "race": dict(ms=1000, front=0.48, L=2.60, DI=0.9, mu1=70, mu2=75, kt1=6.5e5, kt2=6.5e5, f1=2.80, f2=3.00, z1=0.75, z2=0.75),
}

for key, v in VEHICLES.items():
    L = v["L"]
    l2 = v["front"] * L  # front share = l2 / L
    l1 = L - l2
    m1 = v["ms"] * l2 / L
    m2 = v["ms"] * l1 / L
    out = {"ms": v["ms"], "Is": v["DI"] * v["ms"] * l1 * l2, "mu1": v["mu1"], "mu2": v["mu2"], "l1": l1, "l2": l2,
           "kt1": v["kt1"], "kt2": v["kt2"]}
    for i, (m, f, z, kt) in enumerate([(m1, v["f1"], v["z1"], v["kt1"]), (m2, v["f2"], v["z2"], v["kt2"])], 1):
        kr = m * (2 * math.pi * f) ** 2
        out[f"ks{i}"] = kr * kt / (kt - kr)
        out[f"cs{i}"] = 2 * z * math.sqrt(kr * m)
        hop = math.sqrt((out[f"ks{i}"] + kt) / v[f"mu{i}"]) / (2 * math.pi)
        out[f"hop{i}_hz"] = hop
    print(key, {k: round(x, 4) for k, x in out.items()})
