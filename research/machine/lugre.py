"""LuGre dynamic friction (Canudas de Wit, Olsson, Astrom, Lischinsky, IEEE TAC 40(3), 1995),
standalone prototype to port into npmdm_cli/friction.py + plant.py (state z appended to x).

    dz/dt = v - sigma0 |v| z / g(v)
    F_r   = sigma0 z + sigma1 dz/dt + sigma2 v
    g(v)  = F_c + (F_s - F_c) exp(-|v/v_s|^delta)        (Stribeck curve of thesis Eq. 3)

Steady sliding gives F_r = g(v) sign(v) + sigma2 v, which is thesis Eq. (3) with sigma = sigma2.
For |x| << F_c/sigma0 (pre-sliding) F_r ~ sigma0 x + sigma1 v, a spring and a damper.
Stiffness: the z equation has eigenvalue -sigma0 |v|/g(v), and the mechanical part gets a
spring sigma0 (natural frequency sqrt(sigma0/m): 2e6 N/m, 1.7 kg -> 172 Hz), so RK4 at Ts/1
is fine for sigma0 <= 1e7. Use a few substeps with sigma1 large (damping term sigma1/m).
Suggested values from the linear fit to Table 7 (a7_fit100nm.py): sigma0 = 2e6..4.5e6 N/m,
sigma1 = 2 sqrt(sigma0 m) * zeta (zeta ~ 0.1..1 -> 370..3700 N s/m; damps the 170 Hz
pre-sliding mode but is rejected by the DOB like any stage force), F_c = 2.5 N, F_s = 5 N.
"""

from __future__ import annotations

import math

import numpy as np


def g_stribeck(v, fc, fs, vs, delta):
    return fc + (fs - fc) * math.exp(-abs(v / vs) ** delta)


def lugre_deriv(xs, u, p):
    """xs = [x, v, z]; p: dict m, c, d, g (k_m k_r), fc, fs, vs, delta, s0, s1, s2."""
    x, v, z = xs
    gv = g_stribeck(v, p["fc"], p["fs"], p["vs"], p["delta"])
    zd = v - p["s0"] * abs(v) * z / gv
    fr = p["s0"] * z + p["s1"] * zd + p["s2"] * v
    a = (p["g"] * u - p["c"] * x - p["d"] * v - fr) / p["m"]
    return np.array([v, a, zd]), fr


def rk4_hold(xs, u, p, dt, n):
    h = dt / n
    for _ in range(n):
        k1, _ = lugre_deriv(xs, u, p)
        k2, _ = lugre_deriv(xs + 0.5 * h * k1, u, p)
        k3, _ = lugre_deriv(xs + 0.5 * h * k2, u, p)
        k4, _ = lugre_deriv(xs + h * k3, u, p)
        xs = xs + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return xs


if __name__ == "__main__":
    # open-loop check: hysteresis loop of F_r vs x for a slow +-100 nm and +-10 um motion
    p = dict(m=1.7, c=350.0, d=15.0, g=9.0, fc=2.5, fs=5.0, vs=0.2, delta=0.2,
             s0=2e6, s1=1e3, s2=1.0)
    for amp in (1e-7, 1e-5):
        xs = np.zeros(3)
        z = 0.0
        fmax = 0.0
        t = np.arange(0, 2.0, 1e-4)
        for tk in t:  # impose the motion kinematically to read F_r(x)
            x = amp * math.sin(2 * math.pi * tk)
            v = amp * 2 * math.pi * math.cos(2 * math.pi * tk)
            gv = g_stribeck(v, p["fc"], p["fs"], p["vs"], p["delta"])
            zd = v - p["s0"] * abs(v) * z / gv
            z += 1e-4 * zd
            fmax = max(fmax, abs(p["s0"] * z + p["s1"] * zd))
        print(f"amplitude {amp:g} m: peak friction {fmax:.3f} N "
              f"(linear spring would give {p['s0'] * amp:.3f} N)")
