"""Reference fits from statsmodels 0.15.0 (not run by CI).

Writes crates/learn/tests/data/: longley.csv, spector.csv, stepwise_ols.csv,
stepwise_logit.csv and reference.json with statsmodels' coefficients, standard errors,
p-values, R^2, log-likelihoods, and a forward-backward p-value stepwise selection
(implemented here on top of statsmodels fits, thresholds 0.05 in / 0.10 out).

Install (a fresh virtual environment; tools/reference/check_installs.sh runs this line):

    python3 -m venv .venv && .venv/bin/pip install numpy==2.4.6 pandas==3.1.2 statsmodels==0.15.0
"""
import json, os
import numpy as np
import pandas as pd
import statsmodels.api as sm

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "..", "..", "crates/learn/tests/data")
ref = {"tool": "statsmodels " + sm.__version__ if hasattr(sm, "__version__") else "statsmodels 0.15.0"}

def ols_summary(y, X):
    r = sm.OLS(y, sm.add_constant(X, has_constant="add")).fit()
    return {"params": r.params.tolist(), "bse": r.bse.tolist(), "pvalues": r.pvalues.tolist(), "rsquared": r.rsquared,
            "rsquared_adj": r.rsquared_adj, "scale": r.scale, "llf": r.llf, "aic": r.aic, "bic": r.bic}

def logit_summary(y, X, w=None):
    X1 = sm.add_constant(X, has_constant="add")
    r = sm.GLM(y, X1, family=sm.families.Binomial(), freq_weights=w).fit(tol=1e-14)
    p = r.predict(X1)
    pred = (p > 0.5).astype(int)
    return {"params": r.params.tolist(), "bse": r.bse.tolist(), "pvalues": r.pvalues.tolist(), "llf": r.llf,
            "accuracy": float(np.mean(pred == y)), "recall": float(np.sum((pred == 1) & (y == 1)) / np.sum(y == 1))}

longley = sm.datasets.longley.load_pandas().data
longley.to_csv(os.path.join(OUT, "longley.csv"), index=False)
ref["longley"] = ols_summary(longley["TOTEMP"], longley[["GNPDEFL", "GNP", "UNEMP", "ARMED", "POP", "YEAR"]])

spector = sm.datasets.spector.load_pandas().data
spector.to_csv(os.path.join(OUT, "spector.csv"), index=False)
ref["spector"] = logit_summary(spector["GRADE"], spector[["GPA", "TUCE", "PSI"]])
w = np.where(spector["GRADE"] == 1, 1.7, 1.0)
ref["spector_weighted"] = logit_summary(spector["GRADE"], spector[["GPA", "TUCE", "PSI"]], w)

def stepwise(y, df, fit, p_in=0.05, p_out=0.10):
    model, order, seen = [], [], set()
    while True:
        changed = False
        best, best_p = None, 1.0
        for c in df.columns:
            if c in model:
                continue
            try:
                p = fit(y, df[model + [c]])["pvalues"][-1]
            except Exception:
                continue
            if p < best_p:
                best, best_p = c, p
        if best is not None and best_p < p_in:
            model.append(best); order.append(best); changed = True
        if model:
            pv = fit(y, df[model])["pvalues"][1:]
            worst = int(np.argmax(pv))
            if pv[worst] > p_out:
                model.pop(worst); changed = True
        key = tuple(sorted(model))
        if not changed or key in seen:
            break
        seen.add(key)
    return model, order

rng = np.random.default_rng(2024)
n = 240
X = pd.DataFrame({f"x{i}": rng.normal(size=n) for i in range(1, 9)})
X["x5"] = 0.8 * X["x1"] + 0.6 * X["x5"]
X["x7"] = 0.5 * X["x3"] + 0.9 * X["x7"]
y = 1.0 + 2.0 * X["x1"] - 0.5 * X["x3"] + 0.25 * X["x6"] + rng.normal(scale=1.0, size=n)
d = X.copy(); d["y"] = y
d.to_csv(os.path.join(OUT, "stepwise_ols.csv"), index=False)
model, order = stepwise(y, X, ols_summary)
ref["stepwise_ols"] = {"final": model, "order": order, "fit": ols_summary(y, X[model])}

eta = -1.5 + 1.2 * X["x2"] - 0.8 * X["x4"] + 0.4 * X["x8"]
yl = (rng.uniform(size=n) < 1 / (1 + np.exp(-eta))).astype(int)
d = X.copy(); d["y"] = yl
d.to_csv(os.path.join(OUT, "stepwise_logit.csv"), index=False)
model, order = stepwise(yl, X, logit_summary)
ref["stepwise_logit"] = {"final": model, "order": order, "fit": logit_summary(yl, X[model])}
wl = np.where(yl == 1, 2.5, 1.0)
ref["weighted_logit_x2_x4"] = logit_summary(yl, X[["x2", "x4"]], wl)

# Tiny p-values: a strong OLS fit on the stepwise data (t of about 30).
ref["strong_ols_x1"] = ols_summary(y, X[["x1"]])

json.dump(ref, open(os.path.join(OUT, "reference.json"), "w"), indent=1)
print(json.dumps({k: (v if k == "tool" else list(v.keys())) for k, v in ref.items()}, indent=1))
print(ref["stepwise_ols"]["order"], ref["stepwise_logit"]["order"], ref["strong_ols_x1"]["pvalues"])
