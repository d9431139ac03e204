"""Reference intensity measures from independent tools (not run by CI).

Generates crates/motions/tests/data/reference_ims.json with values from
eqsig 1.2.17 (peaks, CAV, Arias, spectra by its own Nigam-Jennings implementation),
pyrotd 0.6.1 (Sa by frequency-domain response; an independent algorithm) and numpy
trapezoidal integration. Usage: python3 ims_reference.py

Install (a fresh virtual environment; tools/reference/check_installs.sh runs this line):

    python3 -m venv .venv && .venv/bin/pip install numpy==2.4.6 eqsig==1.2.17 pyrotd==0.6.1
"""
import json, os, sys
import numpy as np
from at2 import read_at2
import eqsig, pyrotd

G = 9.80665
HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..")
SAMPLES = os.path.join(ROOT, "crates/motions/tests/data/at2-samples")


def refine(acc, dt, k=100):
    t = np.arange(len(acc)) * dt
    tf = np.arange((len(acc) - 1) * k + 1) * dt / k
    return np.interp(tf, t, acc), dt / k

def cav2_refined(acc, dt, thr):
    af, h = refine(acc, dt)
    a = np.abs(af)
    m = (a > thr).astype(float)
    return float(np.trapezoid(a * m, dx=h))

def texceed_refined(acc, dt, thr):
    af, h = refine(acc, dt)
    return float(np.count_nonzero(np.abs(af) > thr) * h)

out = {"tools": {"eqsig": eqsig.__version__ if hasattr(eqsig, "__version__") else "1.2.17", "pyrotd": "0.6.1", "numpy": np.__version__}, "records": {}}
for name in ["NIS090.AT2", "IELC180.AT2", "RSN8883_14383980_13849090.AT2", "RSN95_MANAGUA_A-ESO090.AT2", "elCentro_Peknold.AT2"]:
    acc, dt = read_at2(os.path.join(SAMPLES, name))
    sig = eqsig.AccSignal(acc, dt)
    vel = np.concatenate([[0], np.cumsum(0.5 * dt * (acc[1:] + acc[:-1]))])
    disp = np.concatenate([[0], np.cumsum(0.5 * dt * (vel[1:] + vel[:-1]))])
    periods = np.array([0.2, 1.0])
    # eqsig's Nigam-Jennings spectra
    resp_u, resp_v, resp_a = eqsig.sdof.response_series(acc, dt, periods, xi=0.05)
    sd_eq = np.max(np.abs(resp_u), axis=1)
    # pyrotd: frequency-domain oscillator response (pseudo-spectral acceleration)
    osc = pyrotd.calc_spec_accels(dt, acc / G, 1.0 / periods, 0.05)
    grid = np.exp(np.linspace(np.log(0.05), np.log(5.0), 200))
    ru, _, _ = eqsig.sdof.response_series(acc, dt, grid, xi=0.05)
    sd = np.max(np.abs(ru), axis=1)
    w = 2 * np.pi / grid
    # The same spectrum on the record refined 10 times by linear interpolation: eqsig
    # reads peaks off samples, so on the refined record it sees the peaks between the
    # original samples that rockfrag locates (an independent check of omega_p, omega_v).
    af, hf = refine(acc, dt, 10)
    ruf, _, _ = eqsig.sdof.response_series(af, hf, grid, xi=0.05)
    sdf = np.max(np.abs(ruf), axis=1)
    thr = 0.1 * G
    rec = {
        "pga_g": float(np.max(np.abs(acc)) / G),
        "pgv_m_s": float(np.max(np.abs(vel))),
        "pgd_m": float(np.max(np.abs(disp))),
        "cav_m_s": float(eqsig.im.calc_cav(sig)[-1]) if np.ndim(eqsig.im.calc_cav(sig)) else float(eqsig.im.calc_cav(sig)),
        "cad_m": float(np.trapezoid(np.abs(vel), dx=dt)),
        "arias_m_s": float(eqsig.im.calc_arias_intensity(sig)[-1]),
        "iv_m2_s": float(np.trapezoid(vel ** 2, dx=dt)),
        "sa_0p2_g_eqsig": float(sd_eq[0] * (2 * np.pi / 0.2) ** 2 / G),
        "sa_1p0_g_eqsig": float(sd_eq[1] * (2 * np.pi) ** 2 / G),
        "sa_0p2_g_pyrotd": float(osc["spec_accel"][0]),
        "sa_1p0_g_pyrotd": float(osc["spec_accel"][1]),
        "omega_p_rad_s": float(w[np.argmax(sd * w * w)]),
        "omega_v_rad_s": float(w[np.argmax(sd * w)]),
        "psa_refined_g": [float(x) for x in sdf * w * w / G],
        "psv_refined_m_s": [float(x) for x in sdf * w],
        "omega_p_refined_rad_s": float(w[np.argmax(sdf * w * w)]),
        "omega_v_refined_rad_s": float(w[np.argmax(sdf * w)]),
        "cav2_0p1g_samples_m_s": float(np.sum(np.where(np.abs(acc) > thr, np.abs(acc), 0.0)) * dt),
        # The record refined 100 times by linear interpolation, then the sample sum: the
        # integral over the piecewise-linear record to O(dt/100).
        "cav2_0p1g_refined_m_s": cav2_refined(acc, dt, thr),
        "t_exceed_0p1g_refined_s": texceed_refined(acc, dt, thr),
    }
    out["records"][name] = rec
json.dump(out, open(os.path.join(ROOT, "crates/motions/tests/data/reference_ims.json"), "w"), indent=1)
print(json.dumps(out, indent=1))
