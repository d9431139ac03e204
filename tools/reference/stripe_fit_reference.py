"""Reference for rockfrag's multiple-stripe fragility fit (crates/learn/src/stripe_fit.rs,
test crates/learn/tests/stripe_fit.rs): statsmodels GLM-binomial with the probit link on
stripe proportions z_j / n_j with var_weights n_j (Baker 2015's likelihood; fractional
z_j as rockfrag assess convolves capacities), giving a + b ln x; theta = exp(-a / b),
beta = 1 / b, and the log-likelihood sum z ln P + (n - z) ln(1 - P).

    .venv/bin/python tools/reference/stripe_fit_reference.py > crates/learn/tests/data/stripe_fit_reference.json

Install (a fresh virtual environment; tools/reference/check_installs.sh runs this line):

    python3 -m venv .venv && .venv/bin/pip install numpy==2.4.6 scipy==1.17.1 statsmodels==0.15.0
"""
import json

import numpy as np
import statsmodels
import statsmodels.api as sm
from scipy.stats import norm

cases = {
    # Integer counts (Baker 2015's example shape: 10 stripes of 40 records).
    "integer": (
        [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0],
        [40] * 10,
        [0, 1, 4, 9, 14, 20, 27, 30, 33, 36],
    ),
    # Fractional expected counts with an uneven number of analyses per stripe.
    "fractional": (
        [0.1, 0.18, 0.32, 0.57, 1.0, 1.8],
        [100, 100, 98, 95, 90, 71],
        [0.31, 2.77, 11.9, 38.42, 61.05, 66.2],
    ),
}
out = {"statsmodels": statsmodels.__version__}
for name, (x, n, z) in cases.items():
    x, n, z = np.array(x, float), np.array(n, float), np.array(z, float)
    X = sm.add_constant(np.log(x))
    m = sm.GLM(z / n, X, family=sm.families.Binomial(link=sm.families.links.Probit()), var_weights=n)
    r = m.fit(tol=1e-14, maxiter=200)
    a, b = r.params
    p = norm.cdf(a + b * np.log(x))
    ll = float(np.sum(z * np.log(p) + (n - z) * np.log1p(-p)))
    out[name] = {
        "levels": x.tolist(), "trials": n.tolist(), "events": z.tolist(),
        "median": float(np.exp(-a / b)), "beta": float(1 / b), "log_likelihood": ll,
        "se_a": float(r.bse[0]), "se_b": float(r.bse[1]),
    }
print(json.dumps(out, indent=1))
