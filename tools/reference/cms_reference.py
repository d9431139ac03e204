"""Conditional mean spectrum and conditional covariance for one scenario, computed
independently of rockfrag: pygmm 0.8.0's BSSA14 medians and sigmas and its
baker_jayaram_2008.calc_cond_mean_spectrum (Baker 2011, Eqs. 1-3 and 6), and the
conditional covariance sigma_i sigma_j (rho_ij - rho_i* rho_j*) (Jayaram, Lin and Baker
2011) in numpy from pygmm's Baker-Jayaram (2008) correlations.

    .venv/bin/python tools/reference/cms_reference.py > tests/data/cms_reference.json

Install (a fresh virtual environment; tools/reference/check_installs.sh runs this line):

    python3 -m venv .venv && .venv/bin/pip install numpy==2.4.6 pygmm==0.8.0
"""
import json

import numpy as np
import pygmm
from pygmm import baker_jayaram_2008 as bj

MAG, RRUP, VS30 = 7.0, 15.0, 600.0
T_STAR, EPSILON = 1.0, 1.5
PERIODS = np.array([0.05, 0.1, 0.2, 0.3, 0.5, 0.75, 1.0, 1.5, 2.0, 3.0, 4.0])

s = pygmm.Scenario(mag=MAG, dist_rup=RRUP, dist_jb=RRUP, dist_x=RRUP, v_s30=VS30, mechanism="SS", depth_tor=0.0, dip=90.0)
m = pygmm.BooreStewartSeyhanAtkinson2014(s)
ln_psa = np.log(m.interp_spec_accels(PERIODS))
ln_std = m.interp_ln_stds(PERIODS)
k = int(np.argmin(abs(PERIODS - T_STAR)))
ln_psa_cond = ln_psa[k] + EPSILON * ln_std[k]
mean, sd = bj.calc_cond_mean_spectrum(PERIODS, ln_psa, ln_std, T_STAR, ln_psa_cond)
rho_star = bj.calc_correls(PERIODS, T_STAR)
rho = np.array([bj.calc_correls(PERIODS, t) for t in PERIODS])
cov = np.outer(ln_std, ln_std) * (rho - np.outer(rho_star, rho_star))
print(json.dumps({
    "pygmm": pygmm.__version__, "numpy": np.__version__,
    "magnitude": MAG, "rrup_km": RRUP, "vs30_m_s": VS30, "t_star_s": T_STAR, "epsilon": EPSILON,
    "periods_s": PERIODS.tolist(), "mean_ln_sa_g": mean.tolist(), "sd_ln_sa": sd.tolist(),
    "cond_cov": cov.tolist(),
}, indent=1))
