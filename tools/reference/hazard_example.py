"""The example PGV hazard curve shipped with rockfrag (crates/fragility/data/hazard_example_pgv.csv).

A probabilistic seismic hazard analysis for a stated, hypothetical site; not a real
location and not a design hazard:

* site: V_s30 = 400 m/s;
* source 1: a vertical strike-slip fault 10 km away (R_rup = R_jb = 10 km), characteristic
  M 7.0 every 300 years on average (annual rate 1/300);
* source 2: background seismicity 25 km away, truncated Gutenberg-Richter with b = 1.0
  between M 5.0 and 6.5 and 0.02 events a year of M >= 5.0 (20 magnitude bins);
* ground motion: BSSA14 (Boore, Stewart, Seyhan and Atkinson 2014; pygmm 0.8.0) PGV,
  RotD50, lognormal with its total standard deviation, untruncated.

lambda(PGV > x) = sum over sources and magnitudes of rate * P(PGV > x | M, R).

    .venv/bin/python tools/reference/hazard_example.py > crates/fragility/data/hazard_example_pgv.csv

Install (a fresh virtual environment; tools/reference/check_installs.sh runs this line):

    python3 -m venv .venv && .venv/bin/pip install numpy==2.4.6 scipy==1.17.1 pygmm==0.8.0
"""
import numpy as np
import pygmm
from scipy.stats import norm

levels = np.geomspace(0.005, 3.0, 40)  # m/s
sources = [(7.0, 10.0, 1.0 / 300.0)]
mags = np.linspace(5.0, 6.5, 21)
mid = 0.5 * (mags[:-1] + mags[1:])
b, rate5 = 1.0, 0.02
cdf = lambda m: (1 - 10 ** (-b * (m - 5.0))) / (1 - 10 ** (-b * 1.5))
for lo, hi, m in zip(mags[:-1], mags[1:], mid):
    sources.append((m, 25.0, rate5 * (cdf(hi) - cdf(lo))))
lam = np.zeros_like(levels)
for m, r, rate in sources:
    s = pygmm.Scenario(mag=m, dist_rup=r, dist_jb=r, dist_x=r, v_s30=400.0, mechanism="SS", depth_tor=0.0, dip=90.0)
    g = pygmm.BooreStewartSeyhanAtkinson2014(s)
    mu, sd = np.log(g.pgv / 100.0), g.ln_std_pgv
    lam += rate * norm.sf((np.log(levels) - mu) / sd)
print("im,annual_rate")
for x, l in zip(levels, lam):
    print(f"{x:.6g},{l:.6e}")
