"""Reference medians and standard deviations of BSSA14 and ASK14 from pygmm 0.8.0 for
rockfrag's own implementation (crates/motions/src/gmm, tests/integration/gmm.rs).

Every tabulated PSA period of each model, PGA, PGV (cm/s in pygmm, stored in m/s) and a
few periods between table rows (pygmm interpolates ln Sa and sigma linearly in ln T),
for scenarios that exercise each term: magnitude branches, near and far distances,
linear and nonlinear site response, strike-slip, normal and reverse faults, a buried
rupture, and hanging-wall and footwall sites (pygmm's ASK14 applies its hanging-wall
term only with on_hanging_wall=True; rockfrag applies it for R_x >= 0 of a dipping
fault, so the flag is set that way here).

    python3 -m venv .venv && .venv/bin/pip install pygmm==0.8.0
    .venv/bin/python tools/reference/gmm_pygmm_check.py > tests/data/gmm_pygmm.json
"""
import json

import numpy as np
import pygmm

# (magnitude, R_rup, R_JB, R_x, V_s30, Z_tor, dip, mechanism)
SCENARIOS = [
    (5.5, 30.0, 30.0, 30.0, 400.0, 0.0, 90.0, "SS"),
    (6.5, 10.0, 10.0, 10.0, 760.0, 0.0, 90.0, "SS"),
    (7.0, 50.0, 50.0, 50.0, 300.0, 0.0, 90.0, "SS"),
    (7.5, 5.0, 2.0, 8.0, 250.0, 2.0, 45.0, "RS"),
    (6.0, 80.0, 78.0, -20.0, 600.0, 5.0, 60.0, "NS"),
    (8.0, 150.0, 150.0, 150.0, 1000.0, 0.0, 90.0, "SS"),
    (4.5, 20.0, 20.0, 20.0, 200.0, 0.0, 90.0, "SS"),
    (7.8, 2.0, 2.0, 2.0, 450.0, 0.0, 90.0, "SS"),
]
BETWEEN = [0.015, 0.12, 0.35, 0.6, 1.25, 2.5, 3.5, 8.0]

out = {"pygmm": pygmm.__version__, "scenarios": []}
for mag, rrup, rjb, rx, vs, ztor, dip, mech in SCENARIOS:
    entry = {
        "magnitude": mag, "rrup_km": rrup, "rjb_km": rjb, "rx_km": rx, "vs30_m_s": vs,
        "ztor_km": ztor, "dip_deg": dip, "mechanism": mech, "models": {},
    }
    for cls in (pygmm.BooreStewartSeyhanAtkinson2014, pygmm.AbrahamsonSilvaKamai2014):
        s = pygmm.Scenario(
            mag=mag, dist_rup=rrup, dist_jb=rjb, dist_x=rx, v_s30=vs, mechanism=mech,
            depth_tor=ztor, dip=dip, on_hanging_wall=(rx >= 0 and dip < 90),
        )
        m = cls(s)
        per = np.concatenate([m.periods, BETWEEN])
        entry["models"][cls.ABBREV] = {
            "periods_s": [float(p) for p in per],
            "psa_g": [float(v) for v in m.interp_spec_accels(per)],
            "ln_std_psa": [float(v) for v in m.interp_ln_stds(per)],
            "pga_g": float(m.pga),
            "ln_std_pga": float(m.ln_std_pga),
            "pgv_m_s": float(m.pgv) / 100.0,
            "ln_std_pgv": float(m.ln_std_pgv),
        }
    out["scenarios"].append(entry)
print(json.dumps(out, indent=1))
