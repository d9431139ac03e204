"""The conditional spectrum given PGV at one site and the Shahi-Baker (2014) pulse
probability at three distances, computed independently of rockfrag:

- pygmm 0.8.0's BSSA14 medians and sigmas of PGV and PSA (Kottke's implementation);
- the Bradley (2012) correlation of PGV with PSA, typed here from the paper (Earthquake
  Spectra 28(1), 17-35, Eq. (2) and Table 1), since pygmm has no model of it;
- pygmm's Baker-Jayaram (2008) correlations between periods;
- CS given PGV = x: mu_i + rho_i eps sigma_i, sigma_i sqrt(1 - rho_i^2), and the
  conditional covariance sigma_i sigma_j (rho_ij - rho_i rho_j) (Baker 2011; Bradley
  2010's GCIM with PGV as the conditioning IM);
- Shahi and Baker (2014), BSSA 104(5), the strike-slip pulse probability
  1 / (1 + exp(0.457 + 0.126 R - 0.244 sqrt(s) + 0.013 theta)).

    .venv/bin/python tools/reference/site_cs_reference.py > crates/site/tests/data/site_cs_reference.json

Install (tools/reference/check_installs.sh runs this line):

    python3 -m venv .venv && .venv/bin/pip install numpy==2.4.6 pygmm==0.8.0
"""
import json
import math

import numpy as np
import pygmm
from pygmm import baker_jayaram_2008 as bj

MAG, RRUP, VS30 = 7.0, 5.3, 360.0
LEVELS = [0.2, 0.5, 1.5]  # PGV, m/s
PERIODS = np.array([0.13, 0.2, 0.3, 0.5, 0.75, 1.0, 1.5, 2.0, 3.0])

# Bradley (2012) Table 1: a_n, b_n, c_n, d_n, e_n for n = 1..4.
TABLE = [(0.73, 0.54, 0.045, 1.8, 0.1), (0.54, 0.81, 0.28, 1.5, 0.75), (0.80, 0.76, 1.1, 3.0, 2.5), (0.76, 0.70, 5.0, 3.2, 10.0)]


def bradley_2012(t):
    for a, b, c, d, e in TABLE:
        if t < e:
            break
    return (a + b) / 2 - (a - b) / 2 * math.tanh(d * math.log(t / c))


s = pygmm.Scenario(mag=MAG, dist_rup=RRUP, dist_jb=RRUP, dist_x=RRUP, v_s30=VS30, mechanism="SS", depth_tor=0.0, dip=90.0)
m = pygmm.BooreStewartSeyhanAtkinson2014(s)
ln_psa = np.log(m.interp_spec_accels(PERIODS))
ln_std = m.interp_ln_stds(PERIODS)
ln_pgv, sd_pgv = math.log(m.pgv / 100.0), float(m.ln_std_pgv)  # pygmm's PGV is in cm/s
rho_p = np.array([bradley_2012(t) for t in PERIODS])
rho = np.array([bj.calc_correls(PERIODS, t) for t in PERIODS])
stripes = []
for x in LEVELS:
    eps = (math.log(x) - ln_pgv) / sd_pgv
    stripes.append({
        "pgv_m_s": x,
        "epsilon": eps,
        "mean_ln_sa_g": (ln_psa + rho_p * eps * ln_std).tolist(),
        "sd_ln_sa": (ln_std * np.sqrt(1 - rho_p**2)).tolist(),
        "cond_cov": (np.outer(ln_std, ln_std) * (rho - np.outer(rho_p, rho_p))).tolist(),
    })
pulse = []
for r, s_km, theta in [(2.0, 20.0, 10.0), (10.0, 30.0, 30.0), (30.0, 5.0, 60.0)]:
    pulse.append({"rrup_km": r, "s_km": s_km, "theta_deg": theta,
                  "p": 1 / (1 + math.exp(0.457 + 0.126 * r - 0.244 * math.sqrt(s_km) + 0.013 * theta))})
print(json.dumps({
    "pygmm": pygmm.__version__, "numpy": np.__version__,
    "magnitude": MAG, "rrup_km": RRUP, "vs30_m_s": VS30, "periods_s": PERIODS.tolist(),
    "pgv_median_m_s": math.exp(ln_pgv), "pgv_ln_std": sd_pgv,
    "stripes": stripes, "pulse": pulse,
}, indent=1))
