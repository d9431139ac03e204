"""References for rockfrag's logistic fits (crates/learn/tests/logistic.rs):

1. A nearly separable data set whose maximum-likelihood estimate exists (a few
   overlapping cases: coefficients near 40, standard errors near 16), fitted by
   statsmodels 0.15 GLM-binomial (coefficients, standard errors, Wald p-values).
2. An independent implementation of Firth's modified score (Firth 1993; Heinze and
   Schemper 2002), written from the papers: Newton on U*(b) = X'(w (y - p) + h (1/2 - p))
   with h the diagonal of the weighted hat matrix, on a completely separated set,
   unweighted and with minority weight 3 (frequency weights as R's logistf).

    python3 -m venv .venv && .venv/bin/pip install numpy==2.4.6 scipy==1.17.1 statsmodels==0.15.0
    .venv/bin/python tools/reference/logistic_reference.py > crates/learn/tests/data/logistic_reference.json
"""
import json

import numpy as np
import statsmodels
import statsmodels.api as sm


def near_separable():
    # x from 0 to 2, y = 1 above 0.5, except three overlapping cases near the boundary;
    # the linear predictor reaches about 44 at x = 2, where a rule that calls |eta| > 30
    # separation would refuse a data set whose MLE exists.
    x = np.linspace(0.0, 2.0, 81)
    y = (x > 0.5).astype(float)
    y[19] = 1.0  # x = 0.475
    y[21] = 0.0  # x = 0.525
    y[22] = 0.0  # x = 0.55
    return x, y


def firth(X, y, w, iters=200):
    b = np.zeros(X.shape[1])
    def pen(b):
        p = 1.0 / (1.0 + np.exp(-X @ b))
        W = w * p * (1 - p)
        info = X.T @ (W[:, None] * X)
        ll = np.sum(w * (y * np.log(p) + (1 - y) * np.log(1 - p)))
        return ll + 0.5 * np.linalg.slogdet(info)[1], p, W, info
    lp, p, W, info = pen(b)
    for _ in range(iters):
        inv = np.linalg.inv(info)
        A = np.sqrt(W)[:, None] * X
        h = np.einsum("ij,jk,ik->i", A, inv, A)
        u = X.T @ (w * (y - p) + h * (0.5 - p))
        step = inv @ u
        t = 1.0
        while True:
            nb = b + t * step
            nl, npp, nW, ninfo = pen(nb)
            if nl >= lp - 1e-12 * max(abs(lp), 1.0) or t < 1e-10:
                break
            t *= 0.5
        done = np.max(np.abs(nb - b)) < 1e-12
        b, lp, p, W, info = nb, nl, npp, nW, ninfo
        if done:
            break
    se = np.sqrt(np.diag(np.linalg.inv(info)))
    return b, se, lp


x, y = near_separable()
X = sm.add_constant(x)
res = sm.GLM(y, X, family=sm.families.Binomial()).fit(tol=1e-14, maxiter=500)
out = {
    "statsmodels": statsmodels.__version__,
    "near_separable": {
        "x": x.tolist(),
        "y": y.tolist(),
        "coefficients": res.params.tolist(),
        "std_errors": res.bse.tolist(),
        "p_values": res.pvalues.tolist(),
        "log_likelihood": float(res.llf),
    },
}
# Firth on a completely separated set with two predictors.
rng = np.random.default_rng(3)
x1 = np.round(rng.uniform(-1, 1, 30), 3)
x2 = np.round(rng.normal(0, 1, 30), 3)
yy = (x1 + 0.2 * x2 > 0.1).astype(float)
XX = np.column_stack([np.ones(30), x1, x2])
fits = {}
for name, w in [("unweighted", np.ones(30)), ("minority_weight_3", np.where(yy == 1.0, 3.0, 1.0))]:
    b, se, lp = firth(XX, yy, w)
    fits[name] = {"coefficients": b.tolist(), "std_errors": se.tolist(), "penalized_log_likelihood": float(lp)}
# Profile penalised-likelihood 95 % interval of the x1 coefficient (unweighted):
# l*(b) maximised over the other coefficients by scipy.optimize.minimize (BFGS, then
# Nelder-Mead),
# the crossing of 2 (l*max - l*(b)) = chi2_1(0.95) found by brentq.
from scipy.optimize import brentq, minimize
from scipy.stats import chi2

def pen_ll(b, w):
    eta = XX @ b
    p = 1.0 / (1.0 + np.exp(-eta))
    info = XX.T @ ((w * p * (1 - p))[:, None] * XX)
    return np.sum(w * (yy * eta - np.logaddexp(0.0, eta))) + 0.5 * np.linalg.slogdet(info)[1]

w1 = np.ones(30)
bhat = np.array(fits["unweighted"]["coefficients"])
lmax = pen_ll(bhat, w1)
def prof(b1):
    f = lambda z: -pen_ll(np.array([z[0], b1, z[1]]), w1)
    r = minimize(f, [bhat[0], bhat[2]], method="BFGS", options={"gtol": 1e-10})
    # Polish: far out the profile is flat and BFGS can stop short of the maximum.
    r = minimize(f, r.x, method="Nelder-Mead", options={"xatol": 1e-11, "fatol": 1e-14, "maxiter": 20000})
    return 2 * (lmax + r.fun) - chi2.ppf(0.95, 1)
lo = brentq(prof, bhat[1] - 40, bhat[1], xtol=1e-10)
hi = brentq(prof, bhat[1], bhat[1] + 60, xtol=1e-10)
fits["unweighted"]["ci_x1"] = [lo, hi]
def prof2(b2):
    f = lambda z: -pen_ll(np.array([z[0], z[1], b2]), w1)
    r = minimize(f, [bhat[0], bhat[1]], method="BFGS", options={"gtol": 1e-10})
    r = minimize(f, r.x, method="Nelder-Mead", options={"xatol": 1e-11, "fatol": 1e-14, "maxiter": 20000})
    return 2 * (lmax + r.fun) - chi2.ppf(0.95, 1)
fits["unweighted"]["ci_x2"] = [brentq(prof2, bhat[2] - 40, bhat[2], xtol=1e-10), brentq(prof2, bhat[2], bhat[2] + 40, xtol=1e-10)]
out["firth_separated"] = {"x1": x1.tolist(), "x2": x2.tolist(), "y": yy.tolist(), **fits}
print(json.dumps(out, indent=1))
