"""Record cases for the independent scipy rocking solver (not run by CI).

Same solver as rocking_scipy.py (DOP853, rtol 1e-10), driven by real records linearly
interpolated between samples (max_step = dt / 2 so that every kink of the interpolant
is resolved). Writes crates/dynamics/tests/data/scipy_rocking_records.json.
"""
import json, os
import numpy as np
from scipy.integrate import solve_ivp

G = 9.80665
HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..")

def read_at2(path):
    lines = open(path, errors="replace").read().split("\n")
    for i, l in enumerate(lines[:12]):
        if "NPTS" in l.upper():
            break
    l = lines[i]
    if "NPTS=" in l:
        npts = int(l.split("NPTS=")[1].split(",")[0].split()[0]); dt = float(l.split("DT=")[1].split()[0].rstrip(","))
    else:
        t = l.split(); npts = int(t[0]); dt = float(t[1])
    return np.array([float(x) for x in " ".join(lines[i+1:]).split()]) * G, dt

def run(acc, dt, wn, zeta, alpha, R, tail=10.0):
    he, b = R * np.cos(alpha), R * np.sin(alpha)
    zr = zeta * np.sin(alpha)
    fr = np.sqrt(G / R)
    tmot = (len(acc) - 1) * dt
    tgrid = np.arange(len(acc)) * dt
    def ag(t):
        return float(np.interp(t, tgrid, acc, right=0.0))
    def lift(u, ud, s):
        base = -G * (b - s * u)
        return min(s * he * (wn**2 * u + 2 * zeta * wn * ud) + base, s * he * (wn**2 * u + 2 * zr * wn * ud) + base)
    t, y, pivot = 0.0, np.zeros(4), 0
    umax = thmax = 0.0
    cls, impacts = "full_contact", 0
    tend = tmot + tail
    contact_since = 0.0
    thr = 1e-4 * fr * alpha
    while t < tend - 1e-12:
        if pivot == 0:
            now = [s for s in (1, -1) if lift(y[1], y[3], s) > 0]
            if now and t > 0:
                pivot = now[0]; y[0] = 0.0; y[2] = 0.0
                continue
            f = lambda tt, z: [z[1], -ag(tt) - 2 * zeta * wn * z[1] - wn**2 * z[0]]
            evs = []
            for s in (1, -1):
                ev = lambda tt, z, s=s: lift(z[0], z[1], s)
                ev.terminal = True; ev.direction = 1
                evs.append(ev)
            settle = max(contact_since, tmot) + 1.5 * 2 * np.pi / wn
            t_stop = tend if t < tmot else min(tend, settle)
            sol = solve_ivp(f, (t, t_stop), [y[1], y[3]], method="DOP853", rtol=1e-10, atol=1e-12, events=evs, dense_output=True, max_step=dt / 2)
            tt = np.linspace(t, sol.t[-1], max(10, int((sol.t[-1] - t) / dt * 8)))
            umax = max(umax, np.max(np.abs(sol.sol(tt)[0])))
            y[1], y[3] = sol.y[0, -1], sol.y[1, -1]
            t = sol.t[-1]
            fired = [i for i, e in enumerate(sol.t_events) if len(e)]
            if fired:
                pivot = 1 if fired[0] == 0 else -1
                y[0] = 0.0; y[2] = 0.0
                cls = "rocking"
                t += 1e-12
            elif t >= tmot and t >= settle - 1e-9:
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
            imp = lambda tt, z: s * z[0]
            imp.terminal = True; imp.direction = -1
            over = lambda tt, z: he * np.sin(s * z[0]) - (b - s * z[1]) * np.cos(z[0])
            over.terminal = True; over.direction = 1
            sol = solve_ivp(f, (t, tend), y, method="DOP853", rtol=1e-10, atol=1e-12, events=[imp, over], dense_output=True, max_step=dt / 2)
            tt = np.linspace(t, sol.t[-1], max(10, int((sol.t[-1] - t) / dt * 8)))
            z = sol.sol(tt)
            umax = max(umax, np.max(np.abs(z[1]))); thmax = max(thmax, np.max(np.abs(z[0])))
            y = sol.y[:, -1].copy()
            t = sol.t[-1]
            if len(sol.t_events[1]):
                cls = "overturned"
                break
            if len(sol.t_events[0]):
                y[0] = 0.0
                if abs(y[2]) < thr:
                    pivot = 0; y[2] = 0.0; contact_since = t
                else:
                    u, ud, thd = y[1], y[3], y[2]
                    L = (he**2 + u**2 - b**2) * thd + he * ud
                    thp = L / (he**2 + (u + s * b) ** 2)
                    impacts += 1
                    y[3] = 0.0
                    if abs(thp) < thr or thp * (-s) <= 0:
                        pivot = 0; y[2] = 0.0; contact_since = t
                    else:
                        pivot = -s; y[2] = thp
                t += 1e-12
    return {"class": cls, "u_max_m": umax, "theta_max_rad": thmax, "impacts": impacts}

cases = []
samples = os.path.join(ROOT, "crates/motions/tests/data/at2-samples")
for (name, scale, wn, zeta, alpha, R) in [
    ("NIS090.AT2", 1.0, 10.0, 0.045, np.pi / 15, 8.1),
    ("IELC180.AT2", 1.5, 12.0, 0.05, np.pi / 12, 7.0),
    ("RSN95_MANAGUA_A-ESO090.AT2", 1.2, 8.0, 0.04, np.pi / 10, 9.0),
]:
    acc, dt = read_at2(os.path.join(samples, name))
    r = run(acc * scale, dt, wn, zeta, alpha, R)
    r.update({"record": name, "scale": scale, "omega_n_rad_s": wn, "zeta": zeta, "alpha_rad": alpha, "r_m": R, "tail_s": 10.0})
    print(r, flush=True)
    cases.append(r)
json.dump({"tool": "scipy 1.17.1 solve_ivp DOP853 rtol 1e-10, max_step dt/2", "cases": cases},
          open(os.path.join(ROOT, "crates/dynamics/tests/data/scipy_rocking_records.json"), "w"), indent=1)
