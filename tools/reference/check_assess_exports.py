"""Loads the exports of `rockfrag assess` in the tools they are for and checks their
numbers (issue 30; the committed result is crates/study/tests/data/assess_exports_check.json,
read by crates/study/tests/assess_exports.rs):

- OpenQuake engine 3.26.2: `fragility.xml` read by OpenQuake's own NRML reader and risk
  converters (`nrml.to_python` with `openquake.risklib.read_nrml`), which validates the
  schema, the IDs and the limit states; each continuous `logncdf` function evaluated by
  OpenQuake (`FragilityFunctionContinuous`) at PGV 5-150 cm/s against
  Phi(ln(x / theta) / beta) with theta (m/s) and beta from `fragility_pelicun.csv`.
- pelicun 3.10: `fragility_pelicun.csv` loaded as a damage model
  (`Assessment.damage.load_model_parameters`), its parsed Theta_0 and Theta_1 read back.

    .venv/bin/python tools/reference/check_assess_exports.py target/debug/rockfrag > crates/study/tests/data/assess_exports_check.json

Install (a fresh virtual environment; tools/reference/check_installs.sh runs this line):

    python3 -m venv .venv && .venv/bin/pip install "scipy<1.16" "pandas<3" pelicun==3.10.0 \
        fiona geopandas h5py "django<5,>=4.2" psutil requests pyzmq h3 "decorator~=5.1.1" pillow \
        toml "numba==0.61.2" alpha_shapes "docutils~=0.19.0" django_cors_headers "pyproj~=3.7.2" shapely
    .venv/bin/pip install --no-deps openquake-engine==3.26.2

(pelicun 3.10.0 needs scipy < 1.16 and pandas < 3; OpenQuake's dependencies as in
openquake_portfolio.py, numba 0.61.2 choosing its numpy.)
"""
import json, os, subprocess, sys, tempfile

import numpy as np
import pandas as pd
from scipy.stats import norm

import openquake.baselib
from openquake.hazardlib import nrml
import openquake.risklib.read_nrml  # noqa: F401 (registers the fragility converters)
from openquake.risklib import scientific
import pelicun
from pelicun.assessment import Assessment

rockfrag = sys.argv[1]
out = tempfile.mkdtemp()
args = [rockfrag, "assess", "--bridge", "fig21", "--motions", "fema-p695", "--records", "30",
        "--stripes", "pgv:0.1:2.0:8", "--asbuilt", "sdof", "--bootstrap", "0",
        "--export", "nrml,pelicun", "--quiet", "--out", out]
subprocess.run(args, check=True)

pel = pd.read_csv(os.path.join(out, "fragility_pelicun.csv"))
model = nrml.to_python(os.path.join(out, "fragility.xml"))
imls = np.array([5.0, 20.0, 50.0, 100.0, 150.0])
worst_oq = 0.0
functions = []
for (imt, fid), ffl in model.items():
    row = pel[pel.ID == fid].iloc[0]
    for k, ls in enumerate(model.limitStates):
        mean, sd = ffl.array[k]
        f = scientific.FragilityFunctionContinuous(ls, mean, sd, ffl.minIML, ffl.maxIML, ffl.nodamage)
        p_oq = f(imls)
        theta, beta = row[f"LS{k + 1}-Theta_0"], row[f"LS{k + 1}-Theta_1"]
        p_rf = norm.cdf(np.log(imls / 100.0 / theta) / beta)
        worst_oq = max(worst_oq, float(np.max(np.abs(p_oq - p_rf))))
    functions.append(fid)

asmnt = Assessment({"PrintLog": False, "Verbose": False})
asmnt.damage.load_model_parameters([os.path.join(out, "fragility_pelicun.csv")], set(pel.ID))
params = asmnt.damage.ds_model.damage_params
worst_pel = 0.0
for fid in pel.ID:
    for k in range(1, 5):
        for t in ("Theta_0", "Theta_1"):
            got = float(params.loc[fid, (f"LS{k}", t)])
            want = float(pel[pel.ID == fid].iloc[0][f"LS{k}-{t}"])
            worst_pel = max(worst_pel, abs(got - want) / abs(want))
    assert params.loc[fid, ("Demand", "Type")] == "Peak Ground Velocity"

print(json.dumps({
    "openquake": openquake.baselib.__version__,
    "pelicun": pelicun.__version__,
    "functions": functions,
    "limit_states": list(model.limitStates),
    "imt": sorted({imt for imt, _ in model.keys()}),
    "max_abs_probability_difference_openquake": worst_oq,
    "max_rel_parameter_difference_pelicun": worst_pel,
}, indent=1))
