"""Linear sampled-data model of the NPMDM loop (mirrors npmdm_cli/kernel.py, linear parts only).

One controller sample is written as a python function ``step(x, w) -> (x_next, out)`` that
mirrors the kernel's order of operations; since every element is linear, the discrete
state space (A, B, C, D) is obtained exactly by unit perturbations. Frequency responses
of r -> e follow from (zI - A)^-1 with z = exp(j w Ts).

Inputs w = [r, r_dot, r_ddot, noise, F_dist]  (F_dist: force on the stage, N)
Outputs   = [e = r - y_meas, u, u_n, u_dob, u_ad, e_true = r - x1, y_ctrl]

Options (dict ``opt``), all defaulting to the package's Chapter-5 set-up:
  plant: PlantParameters of the true plant (linear: m, c, d, k_m k_r, + viscous sigma,
         + extra viscous 'fr_slope' = linearised friction slope, N s/m)
  nominal_design / nominal_dob / nominal_ff: parameter sets for LQR, DOB P_n and FF K_f
  dob: 'classical' | 'none';  wc: DOB cutoff rad/s;  dob_gain: 'kmkr' | 'km'
  dv_cut_hz: differentiator cutoff (Hz);  derivs: 'analytic' | 'filter'
  ff: True/False; ff_acc: include r_ddot term
  law: None | 'mrac' | 'dfmrac';  g3: Gamma_3 (or K2_3); omega: Omega_1
  fr_gain: quasi-linear friction-feature gain G*beta^2 added to the bias channel
  act_tau: first-order actuator lag (s);  act_delay: samples of input delay
  ydelay: samples of sensor latency
  two_mass: dict(m2, k12, d12) body 2 (measured) coupled to body 1 (actuated)
  kx: extra position-dependent stiffness on the stage (N/m)
  ref_filter: extra filter on the reference the controller receives (callable ss)
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import expm

from npmdm_cli.design import design_controller
from npmdm_cli.estimators import classical_dob_ss, differentiator_ss, discretise, tau_from_cutoff_hz
from npmdm_cli.parameters import TABLE1, TABLE10, TABLE11_Q_LQR, TABLE11_R_LQR, PlantParameters
from npmdm_cli.simulation import sampled_reference_model

TS = 1e-4
NW = 5
OUT_NAMES = ("e", "u", "u_n", "u_dob", "u_ad", "e_true", "y_ctrl")


def plant_ct(opt):
    """Continuous plant: states, A, B_u, B_F, C_meas, C_x1 (position of the measured body)."""
    p: PlantParameters = opt.get("plant", TABLE10)
    m, c, d = p.mass_kg, p.stiffness_N_per_m, p.damping_N_s_per_m
    g = p.motor_constant_N_per_A * p.resistance_coefficient * opt.get("gain_factor", 1.0)
    dv = d + p.friction.viscous_N_s_per_m * opt.get("viscous", 1.0) + opt.get("fr_slope", 0.0)
    c = c + opt.get("kx", 0.0)
    tm = opt.get("two_mass")
    tau_a = opt.get("act_tau", 0.0)
    if tm is None:
        a = np.array([[0, 1], [-c / m, -dv / m]], float)
        bu = np.array([0, g / m], float)
        bf = np.array([0, 1 / m], float)
        cm = np.array([1, 0], float)
    else:
        # body 1 (actuated, mass m1 = m - m2, spring/damper/friction to ground), body 2
        # (measured mirror/cage, m2) coupled by k12, d12.  x = [z1, v1, z2, v2]
        m2, k12, d12 = tm["m2"], tm["k12"], tm["d12"]
        m1 = m - m2
        a = np.array(
            [
                [0, 1, 0, 0],
                [-(c + k12) / m1, -(dv + d12) / m1, k12 / m1, d12 / m1],
                [0, 0, 0, 1],
                [k12 / m2, d12 / m2, -k12 / m2, -d12 / m2],
            ],
            float,
        )
        bu = np.array([0, g / m1, 0, 0], float)
        bf = np.array([0, 1 / m1, 0, 0], float)
        cm = np.array([0, 0, 1, 0], float) if tm.get("measure", 2) == 2 else np.array([1, 0, 0, 0.0])
    if tau_a > 0:  # current lag: F = g * i, i' = (u - i)/tau ; state appended
        n = a.shape[0]
        a2 = np.zeros((n + 1, n + 1))
        a2[:n, :n] = a
        a2[:n, n] = bu
        a2[n, n] = -1 / tau_a
        bu2 = np.zeros(n + 1)
        bu2[n] = 1 / tau_a
        bf2 = np.append(bf, 0.0)
        cm2 = np.append(cm, 0.0)
        a, bu, bf, cm = a2, bu2, bf2, cm2
    return a, bu, bf, cm


def zoh(a, b, ts):
    n, mm = a.shape[0], b.shape[1]
    blk = np.zeros((n + mm, n + mm))
    blk[:n, :n] = a
    blk[:n, n:] = b
    e = expm(blk * ts)
    return e[:n, :n], e[:n, n:]


class Loop:
    def __init__(self, **opt):
        self.opt = opt
        nd = opt.get("nominal_design", TABLE1)
        self.des = design_controller(nd, np.array(TABLE11_Q_LQR), TABLE11_R_LQR, np.eye(3))
        nff = opt.get("nominal_ff", nd)
        g = nff.motor_constant_N_per_A * nff.resistance_coefficient
        kf = np.array([nff.stiffness_N_per_m, nff.damping_N_s_per_m, nff.mass_kg]) / g
        if not opt.get("ff_acc", True):
            kf[2] = 0.0
        if not opt.get("ff_vel", True):
            kf[1] = 0.0
        self.kf_tilde = np.array([self.des.k_p, 0, 0]) + np.array([*self.des.k[:2], 0]) + kf
        # velocity-channel mismatch (u s/m): extra term dv_mis * r_dot in the feed-forward
        self.kf_tilde[1] += opt.get("dv_mis", 0.0)
        if not opt.get("ff", True):
            self.kf_tilde = np.array([self.des.k_p, 0, 0])
        self.dv = discretise(differentiator_ss(tau_from_cutoff_hz(opt.get("dv_cut_hz", 1000.0))), TS, "bilinear")
        ndob = opt.get("nominal_dob", nd)
        if opt.get("dob_gain", "kmkr") == "km":
            ndob = ndob.model_copy(update={"resistance_coefficient": 1.0})
        if "dob_scale" in opt:  # scale P_n^-1 terms: dict(m=, d=, c=)
            sc = opt["dob_scale"]
            ndob = ndob.model_copy(
                update={
                    "mass_kg": ndob.mass_kg * sc.get("m", 1),
                    "damping_N_s_per_m": ndob.damping_N_s_per_m * sc.get("d", 1),
                    "stiffness_N_per_m": ndob.stiffness_N_per_m * sc.get("c", 1),
                }
            )
        self.use_dob = opt.get("dob", "classical") == "classical"
        self.dob = discretise(classical_dob_ss(ndob, opt.get("wc", 1000.0)), TS, "bilinear")
        self.am, self.bm = sampled_reference_model(self.des, nd, TS, True)
        a, bu, bf, cm = plant_ct(opt)
        self.pa, pb = zoh(a, np.column_stack([bu, bf]), TS)
        self.pbu, self.pbf = pb[:, 0], pb[:, 1]
        self.pc = cm
        self.np_ = a.shape[0]
        self.nud = int(opt.get("act_delay", 0))
        self.nyd = int(opt.get("ydelay", 0))
        # state layout
        sizes = [
            ("x", self.np_),
            ("zv", 2),
            ("zr", 2),
            ("zd", 2),
            ("xi", 1),
            ("xm", 3),
            ("w3", 1),
            ("ubuf", max(self.nud, 1)),
            ("ybuf", max(self.nyd, 1)),
            ("uprev", 1),
        ]
        self.sl = {}
        i = 0
        for name, n in sizes:
            self.sl[name] = slice(i, i + n)
            i += n
        self.n = i
        self._build()

    def step(self, s, w):
        o = self.opt
        sl = self.sl
        x = s[sl["x"]]
        zv, zr, zd = s[sl["zv"]], s[sl["zr"]], s[sl["zd"]]
        xi = s[sl["xi"]][0]
        xm = s[sl["xm"]]
        w3 = s[sl["w3"]][0]
        ubuf, ybuf = s[sl["ubuf"]], s[sl["ybuf"]]
        r, rd, rdd, nz, fd = w
        xpos = self.pc @ x
        if self.nyd > 0:
            y = ybuf[0] + nz
        else:
            y = xpos + nz
        ym = y
        dv = self.dv
        v = dv.C[0] @ zv + dv.D[0, 0] * y
        if o.get("derivs", "analytic") == "filter":
            rdk = dv.C[0] @ zr + dv.D[0, 0] * r
            rddk = dv.C[1] @ zr + dv.D[1, 0] * r
        else:
            rdk, rddk = rd, rdd
        kt = self.des.k_tilde
        e_k = r - y
        un = -(kt[0] * y + kt[1] * v + kt[2] * xi) + self.kf_tilde @ np.array([r, rdk, rddk])
        law = o.get("law")
        pbv = np.asarray(o.get("pb", self.des.PB))
        sgn = (y - xm[0]) * pbv[0] + (v - xm[1]) * pbv[1] + (xi - xm[2]) * pbv[2]
        uad = 0.0
        w3n = 0.0 * w3
        if law == "mrac":
            uad = w3
            w3n = w3 + TS * o.get("g3", 1e6) * sgn
        elif law == "dfmrac":
            w3n = o.get("omega", 0.8) * w3 + o.get("g3", 1e3) * sgn
            uad = w3n
        udob = 0.0
        du = 0.0
        if self.use_dob:
            udob = self.dob.C[0] @ zd + self.dob.D[0, 0] * ym
            du = self.dob.D[0, 1]
        u = (un - uad - udob) / (1 + du)
        udob = udob + du * u
        out = np.array([r - ym, u, un, udob, uad, r - xpos, y])
        # updates
        sn = np.zeros_like(s)
        sn[sl["zv"]] = dv.A @ zv + dv.B[:, 0] * y
        if o.get("derivs", "analytic") == "filter":
            sn[sl["zr"]] = dv.A @ zr + dv.B[:, 0] * r
        if self.use_dob:
            sn[sl["zd"]] = self.dob.A @ zd + self.dob.B[:, 0] * ym + self.dob.B[:, 1] * u
        sn[sl["xm"]] = self.am @ xm + self.bm @ np.array([r, rdk, rddk])
        sn[sl["xi"]] = xi + TS * e_k
        sn[sl["w3"]] = w3n
        if self.nud > 0:
            uact = ubuf[0]
            nb = np.append(ubuf[1:], u)
            sn[sl["ubuf"]] = nb
        else:
            uact = u
        if self.nyd > 0:
            sn[sl["ybuf"]] = np.append(ybuf[1:], xpos)
        sn[sl["x"]] = self.pa @ x + self.pbu * uact + self.pbf * fd
        return sn, out

    def _build(self):
        n = self.n
        z = np.zeros(n)
        w0 = np.zeros(NW)
        s0, o0 = self.step(z, w0)
        A = np.zeros((n, n))
        C = np.zeros((len(o0), n))
        for i in range(n):
            ei = np.zeros(n)
            ei[i] = 1.0
            s1, o1 = self.step(ei, w0)
            A[:, i] = s1
            C[:, i] = o1
        B = np.zeros((n, NW))
        D = np.zeros((len(o0), NW))
        for j in range(NW):
            wj = np.zeros(NW)
            wj[j] = 1.0
            s1, o1 = self.step(z, wj)
            B[:, j] = s1
            D[:, j] = o1
        self.A, self.B, self.C, self.D = A, B, C, D

    def stable(self):
        return float(np.max(np.abs(np.linalg.eigvals(self.A))))

    def fresp(self, f_hz, win, out="e"):
        """Complex response of output ``out`` to input combination ``win(w)`` (vector)."""
        k = OUT_NAMES.index(out)
        res = []
        for f in np.atleast_1d(f_hz):
            w = 2 * np.pi * f
            zz = np.exp(1j * w * TS)
            bw = self.B @ win(w)
            x = np.linalg.solve(zz * np.eye(self.n) - self.A, bw)
            res.append(self.C[k] @ x + self.D[k] @ win(w))
        return np.array(res)

    def sine_error(self, f_hz, amp, out="e"):
        """Complex amplitude of ``out`` for r = amp sin(2 pi f t) with analytic derivatives."""
        return self.fresp(f_hz, lambda w: amp * np.array([1, 1j * w, -(w**2), 0, 0]), out)

    def noise_rms(self, sigma, out="e", nf=4000):
        """RMS of ``out`` for white measurement noise sigma (discrete spectrum integral)."""
        k = OUT_NAMES.index(out)
        ws = np.linspace(1e-3, np.pi / TS, nf)
        g2 = []
        for w in ws:
            zz = np.exp(1j * w * TS)
            x = np.linalg.solve(zz * np.eye(self.n) - self.A, self.B[:, 3])
            g2.append(abs(self.C[k] @ x + self.D[k, 3]) ** 2)
        return sigma * np.sqrt(np.trapezoid(g2, ws) / (np.pi / TS))


FREQS9 = np.array([0.25, 0.5, 0.75, 1, 1.25, 1.5, 1.75, 2.0])


def c_coef(loop, f=FREQS9, amp=1e-3, out="e"):
    """|E|/(amp w^2): the acceleration law coefficient (s^2) at each f."""
    e = loop.sine_error(f, amp, out)
    return np.abs(e) / (amp * (2 * np.pi * f) ** 2)
