"""Independent high-accuracy solution of the rocking bridge (not run by CI).

scipy 1.17 solve_ivp (DOP853, rtol 1e-11) with its own event handling, written apart
from the Rust code from the equations of the crate docs (Eqs. (1)-(4), rigid impact
rule, damping zeta sin(alpha) while rocking, re-contact at 1e-4 f_r alpha). Pulses are
evaluated analytically. Writes crates/dynamics/tests/data/scipy_rocking.json.
"""
import json, os
import numpy as np
from scipy.integrate import solve_ivp

G = 9.80665
HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..")

def run(wn, zeta, alpha, R, shape, ap, wp, tail=30.0):
    he, b = R * np.cos(alpha), R * np.sin(alpha)
    zr = zeta * np.sin(alpha)
    fr = np.sqrt(G / R)
    tp = 2 * np.pi / wp
    def ag(t):
        if t < 0 or t > tp:
            return 0.0
        return ap * (np.cos(wp * t) if shape == "cosine" else np.sin(wp * t))
    def lift(u, ud, s):
        base = -G * (b - s * u)
        return min(s * he * (wn**2 * u + 2 * zeta * wn * ud) + base, s * he * (wn**2 * u + 2 * zr * wn * ud) + base)
    t, y = 0.0, np.zeros(4)  # theta, u, thetad, ud
    pivot = 0
    umax = thmax = 0.0
    cls = "full_contact"
    impacts = 0
    tend = tp + tail
    contact_since = 0.0
    while t < tend - 1e-12:
        if pivot == 0:
            # Already past the uplift condition at a re-contact: lift at once.
            now = [s for s in (1, -1) if lift(y[1], y[3], s) > 0]
            if now and t > 0:
                pivot = now[0]; y[0] = 0.0; y[2] = 0.0
                continue
            def f(tt, z):
                return [z[1], -ag(tt) - 2 * zeta * wn * z[1] - wn**2 * z[0]]
            evs = []
            for s in (1, -1):
                ev = lambda tt, z, s=s: lift(z[0], z[1], s)
                ev.terminal = True; ev.direction = 1
                evs.append(ev)
            # stop at the pulse end to respect the kink, and at the settle time
            t_stop = tp if t < tp else tend
            settle_at = max(contact_since, tp) + 1.5 * 2 * np.pi / wn
            if t >= tp:
                t_stop = min(tend, settle_at)
            sol = solve_ivp(f, (t, t_stop), [y[1], y[3]], method="DOP853", rtol=1e-11, atol=1e-13, events=evs, dense_output=True)
            tt = np.linspace(t, sol.t[-1], 2000)
            umax = max(umax, np.max(np.abs(sol.sol(tt)[0])))
            y[1], y[3] = sol.y[0, -1], sol.y[1, -1]
            t = sol.t[-1]
            fired = [i for i, e in enumerate(sol.t_events) if len(e)]
            if fired:
                pivot = 1 if fired[0] == 0 else -1
                y[0] = 0.0; y[2] = 0.0
                cls = "rocking"
                # step a hair past the root so theta'' has the right sign
                t += 1e-12
            elif t >= tp and t >= settle_at - 1e-9:
                break
        else:
            s = pivot
            def f(tt, z):
                th, u, thd, ud = z
                r = u - s * b
                sn, cs = np.sin(th), np.cos(th)
                a = ag(tt)
                f1 = -2 * r * ud * thd + G * (he * sn + r * cs) - a * (he * cs - r * sn)
                f2 = thd**2 * r + G * sn - wn**2 * u - 2 * zr * wn * ud - a * cs
                thdd = (f1 - he * f2) / r**2
                return [thd, ud, thdd, f2 - he * thdd]
            def imp(tt, z):
                return s * z[0]
            imp.terminal = True; imp.direction = -1
            def over(tt, z):
                return he * np.sin(s * z[0]) - (b - s * z[1]) * np.cos(z[0])
            over.terminal = True; over.direction = 1
            t_stop = tp if t < tp else tend
            sol = solve_ivp(f, (t, t_stop), y, method="DOP853", rtol=1e-11, atol=1e-13, events=[imp, over], dense_output=True)
            tt = np.linspace(t, sol.t[-1], max(200, int((sol.t[-1] - t) * 2000)))
            z = sol.sol(tt)
            umax = max(umax, np.max(np.abs(z[1]))); thmax = max(thmax, np.max(np.abs(z[0])))
            y = sol.y[:, -1].copy()
            t = sol.t[-1]
            if len(sol.t_events[1]):
                cls = "overturned"
                break
            if len(sol.t_events[0]):
                # the start of the segment is at theta = 0 exactly: ignore a root at the start
                y[0] = 0.0
                if abs(y[2]) < 1e-4 * fr * alpha:
                    pivot = 0; y[2] = 0.0; contact_since = t
                else:
                    u, ud, thd = y[1], y[3], y[2]
                    L = (he**2 + u**2 - b**2) * thd + he * ud
                    thp = L / (he**2 + (u + s * b) ** 2)
                    impacts += 1
                    y[3] = 0.0
                    if abs(thp) < 1e-4 * fr * alpha or thp * (-s) <= 0:
                        pivot = 0; y[2] = 0.0; contact_since = t
                    else:
                        pivot = -s; y[2] = thp
                t += 1e-12
    return {"class": cls, "u_max_m": umax, "theta_max_rad": thmax, "impacts": impacts}

cases = []
for (wn, zeta, alpha, R, shape, ap_g, wp) in [
    (12.8, 0.05, np.pi / 9, 6.0, "cosine", 0.6, 8.0),
    (12.8, 0.05, np.pi / 9, 6.0, "cosine", 0.3, 4.0),
    (10.0, 0.045, np.pi / 15, 8.1, "sine", 0.3, 3.0),
    (10.0, 0.045, np.pi / 15, 8.1, "cosine", 0.25, 2.0),
    (15.0, 0.04, np.pi / 12, 7.0, "sine", 0.5, 6.0),
    (12.8, 0.05, np.pi / 9, 6.0, "cosine", 1.0, 1.0),
]:
    r = run(wn, zeta, alpha, R, shape, ap_g * G, wp)
    r.update({"omega_n_rad_s": wn, "zeta": zeta, "alpha_rad": alpha, "r_m": R, "pulse": shape, "ap_m_s2": ap_g * G, "wp_rad_s": wp})
    print(r)
    cases.append(r)
json.dump({"tool": "scipy 1.17.1 solve_ivp DOP853 rtol 1e-11", "cases": cases},
          open(os.path.join(ROOT, "crates/dynamics/tests/data/scipy_rocking.json"), "w"), indent=1)
