"""Independent high-accuracy solution of the rocking bridge (not run by CI).

scipy 1.17 solve_ivp (DOP853) with its own event handling, written apart from the Rust
code from the equations of the crate docs (Eqs. (1)-(4), rigid impact rule or, with the
argument `contact`, the contact rule of the massless footing (a flat landing: u'+ = u'- +
H_e theta'-, theta' = 0, full contact, then Eq. (3) at once), damping
zeta sin(alpha) while rocking, re-contact at 1e-4 f_r alpha, immediate lift when the
uplift condition already holds at a re-contact). Writes
crates/dynamics/tests/data/scipy_rocking.json (analytic one-cycle pulses, rtol 1e-11) and
scipy_rocking_records.json (real records linearly interpolated, rtol 1e-10,
max_step dt/2 so every kink of the interpolant is resolved); with `contact`,
scipy_rocking_contact.json and scipy_rocking_records_contact.json; with `udot` (u'+ =
u'-, the angular momentum about the new corner conserved), scipy_rocking_udot.json
(pulses only).

Install (a fresh virtual environment; tools/reference/check_installs.sh runs this line):

    python3 -m venv .venv && .venv/bin/pip install numpy==2.4.6 scipy==1.17.1
"""
import json, os, sys
import numpy as np
from scipy.integrate import solve_ivp
from at2 import G, read_at2

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..")
DATA = os.path.join(ROOT, "crates/dynamics/tests/data")


RULE = "contact" if "contact" in sys.argv[1:] else "udot" if "udot" in sys.argv[1:] else "rigid"
SUFFIX = {"rigid": "", "contact": "_contact", "udot": "_udot"}[RULE]


def run(ag, t_motion, wn, zeta, alpha, R, tail, rtol, max_step=np.inf):
    """Class and peaks under the ground acceleration `ag(t)` (zero after t_motion)."""
    he, b = R * np.cos(alpha), R * np.sin(alpha)
    zr = zeta * np.sin(alpha)
    thr = 1e-4 * np.sqrt(G / R) * alpha
    opts = dict(method="DOP853", rtol=rtol, atol=rtol * 1e-2, dense_output=True, max_step=max_step)

    def lift(u, ud, s):
        base = -G * (b - s * u)
        return min(s * he * (wn**2 * u + 2 * zeta * wn * ud) + base, s * he * (wn**2 * u + 2 * zr * wn * ud) + base)

    t, y, pivot = 0.0, np.zeros(4), 0  # y = theta, u, theta', u'
    umax = thmax = 0.0
    cls, impacts, contact_since = "full_contact", 0, 0.0
    tend = t_motion + tail
    while t < tend - 1e-12:
        # Integrate to the end of the motion first: the excitation has a kink there.
        t_stop = t_motion if t < t_motion else tend
        if pivot == 0:
            now = [s for s in (1, -1) if lift(y[1], y[3], s) > 0]
            if now and t > 0:
                pivot = now[0]; y[0] = 0.0; y[2] = 0.0
                continue
            evs = []
            for s in (1, -1):
                ev = lambda tt, z, s=s: lift(z[0], z[1], s)
                ev.terminal = True; ev.direction = 1
                evs.append(ev)
            settle = max(contact_since, t_motion) + 1.5 * 2 * np.pi / wn
            if t >= t_motion:
                t_stop = min(tend, settle)
            f = lambda tt, z: [z[1], -ag(tt) - 2 * zeta * wn * z[1] - wn**2 * z[0]]
            sol = solve_ivp(f, (t, t_stop), [y[1], y[3]], events=evs, **opts)
            tt = np.linspace(t, sol.t[-1], max(2000, int((sol.t[-1] - t) * 2000)))
            umax = max(umax, np.max(np.abs(sol.sol(tt)[0])))
            y[1], y[3] = sol.y[0, -1], sol.y[1, -1]
            t = sol.t[-1]
            fired = [i for i, e in enumerate(sol.t_events) if len(e)]
            if fired:
                pivot = 1 if fired[0] == 0 else -1
                y[0] = 0.0; y[2] = 0.0
                cls = "rocking"
                t += 1e-12
            elif t >= t_motion and t >= settle - 1e-9:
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
            sol = solve_ivp(f, (t, t_stop), y, events=[imp, over], **opts)
            tt = np.linspace(t, sol.t[-1], max(200, int((sol.t[-1] - t) * 2000)))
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
                elif RULE == "contact":
                    # Massless footing: lands flat, the deck keeps its horizontal velocity.
                    impacts += 1
                    y[3] = y[3] + he * y[2]
                    pivot = 0; y[2] = 0.0; contact_since = t
                else:
                    # Angular momentum of the deck about the new corner -s b conserved,
                    # with u'+ = 0 (rigid) or u'+ = u'- (udot).
                    u, ud, thd = y[1], y[3], y[2]
                    L = (he**2 + u**2 - b**2) * thd + he * ud
                    ud_plus = ud if RULE == "udot" else 0.0
                    thp = (L - he * ud_plus) / (he**2 + (u + s * b) ** 2)
                    impacts += 1
                    y[3] = ud_plus
                    if abs(thp) < thr or thp * (-s) <= 0:
                        pivot = 0; y[2] = 0.0; contact_since = t
                    else:
                        pivot = -s; y[2] = thp
                t += 1e-12
    return {"class": cls, "u_max_m": float(umax), "theta_max_rad": float(thmax), "impacts": impacts}


def pulse(shape, ap, wp):
    tp = 2 * np.pi / wp
    trig = np.cos if shape == "cosine" else np.sin
    return (lambda t: ap * trig(wp * t) if 0 <= t <= tp else 0.0), tp


cases = []
for (wn, zeta, alpha, R, shape, ap_g, wp) in [
    (12.8, 0.05, np.pi / 9, 6.0, "cosine", 0.6, 8.0),
    (12.8, 0.05, np.pi / 9, 6.0, "cosine", 0.3, 4.0),
    (10.0, 0.045, np.pi / 15, 8.1, "sine", 0.3, 3.0),
    (10.0, 0.045, np.pi / 15, 8.1, "cosine", 0.25, 2.0),
    (15.0, 0.04, np.pi / 12, 7.0, "sine", 0.5, 6.0),
    (12.8, 0.05, np.pi / 9, 6.0, "cosine", 1.0, 1.0),
    # Rocking without overturning (theta_max then measures the dynamics, not alpha).
    (12.8, 0.05, np.pi / 9, 6.0, "sine", 0.45, 5.0),
    (10.0, 0.045, np.pi / 15, 8.1, "cosine", 0.2, 5.0),
    (8.0, 0.04, np.pi / 10, 9.0, "sine", 0.35, 4.0),
]:
    ag, tp = pulse(shape, ap_g * G, wp)
    r = run(ag, tp, wn, zeta, alpha, R, tail=30.0, rtol=1e-11)
    r.update({"omega_n_rad_s": wn, "zeta": zeta, "alpha_rad": alpha, "r_m": R, "pulse": shape, "ap_m_s2": ap_g * G, "wp_rad_s": wp})
    print(r, flush=True)
    cases.append(r)
json.dump({"tool": "scipy 1.17.1 solve_ivp DOP853 rtol 1e-11", "rule": RULE, "cases": cases}, open(os.path.join(DATA, f"scipy_rocking{SUFFIX}.json"), "w"), indent=1)

if RULE == "udot":
    # udot's long chattering sequences on records are chaotic (crate docs): pulses only.
    sys.exit(0)
cases = []
samples = os.path.join(ROOT, "crates/motions/tests/data/at2-samples")
for (name, scale, wn, zeta, alpha, R) in [
    ("NIS090.AT2", 1.0, 10.0, 0.045, np.pi / 15, 8.1),
    ("IELC180.AT2", 1.5, 12.0, 0.05, np.pi / 12, 7.0),
    ("RSN95_MANAGUA_A-ESO090.AT2", 1.2, 8.0, 0.04, np.pi / 10, 9.0),
]:
    acc, dt = read_at2(os.path.join(samples, name))
    acc = acc * scale
    tgrid = np.arange(len(acc)) * dt
    ag = lambda t, tgrid=tgrid, acc=acc: float(np.interp(t, tgrid, acc, right=0.0))
    r = run(ag, tgrid[-1], wn, zeta, alpha, R, tail=10.0, rtol=1e-10, max_step=dt / 2)
    r.update({"record": name, "scale": scale, "omega_n_rad_s": wn, "zeta": zeta, "alpha_rad": alpha, "r_m": R, "tail_s": 10.0})
    print(r, flush=True)
    cases.append(r)
json.dump({"tool": "scipy 1.17.1 solve_ivp DOP853 rtol 1e-10, max_step dt/2", "rule": RULE, "cases": cases},
          open(os.path.join(DATA, f"scipy_rocking_records{SUFFIX}.json"), "w"), indent=1)
