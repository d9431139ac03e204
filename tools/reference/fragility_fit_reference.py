"""Reference for rockfrag's maximum-likelihood fragility fit
(crates/learn/tests/fragility_fit.rs): binary outcomes of a multiple-stripe-like data
set, the lognormal fragility Phi(ln(im / theta) / beta) fitted by
scipy.optimize.minimize (negative log-likelihood in ln theta, ln beta; Nelder-Mead to
1e-12), and statsmodels 0.15 GLM-binomial with the probit link for the standard errors
of the coefficients of a + b ln im.

    .venv/bin/python tools/reference/fragility_fit_reference.py > crates/learn/tests/data/fragility_fit_reference.json

Install (a fresh virtual environment; tools/reference/check_installs.sh runs this line):

    python3 -m venv .venv && .venv/bin/pip install numpy==2.4.6 scipy==1.17.1 statsmodels==0.15.0
"""
import json

import numpy as np
import scipy
import statsmodels
import statsmodels.api as sm
from scipy.optimize import minimize
from scipy.stats import norm

rng = np.random.default_rng(17)
levels = np.array([0.1, 0.2, 0.3, 0.45, 0.6, 0.8, 1.0, 1.3, 1.7, 2.2])
im = np.repeat(levels, 25) * np.exp(rng.normal(0, 0.05, 250))
im = np.round(im, 6)
p_true = norm.cdf(np.log(im / 0.7) / 0.45)
y = (rng.uniform(size=250) < p_true).astype(float)


def nll(t):
    th, b = np.exp(t)
    p = np.clip(norm.cdf(np.log(im / th) / b), 1e-300, 1 - 1e-16)
    return -np.sum(y * np.log(p) + (1 - y) * np.log(1 - p))


r = minimize(nll, [np.log(0.5), np.log(0.5)], method="Nelder-Mead", options={"xatol": 1e-12, "fatol": 1e-14, "maxiter": 20000})
th, b = np.exp(r.x)
X = sm.add_constant(np.log(im))
g = sm.GLM(y, X, family=sm.families.Binomial(link=sm.families.links.Probit())).fit(tol=1e-14)
out = {
    "scipy": scipy.__version__,
    "statsmodels": statsmodels.__version__,
    "im": im.tolist(),
    "failed": y.tolist(),
    "median": float(th),
    "beta": float(b),
    "log_likelihood": float(-r.fun),
    "coefficients": g.params.tolist(),
    "std_errors": g.bse.tolist(),
}
print(json.dumps(out, indent=1))
