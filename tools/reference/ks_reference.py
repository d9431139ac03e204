"""Exact critical values of the one-sample Kolmogorov-Smirnov statistic (scipy's kstwo,
the exact distribution of D_n by Simard and L'Ecuyer 2011) at the 5 % level for
n = 1..500, for the selection tests (tests/integration/select.rs).

    python3 -m venv .venv && .venv/bin/pip install scipy==1.17.1
    .venv/bin/python tools/reference/ks_reference.py > tests/data/ks_critical.json
"""
import json

import scipy
from scipy.stats import kstwo

print(json.dumps({"scipy": scipy.__version__, "alpha": 0.05,
                  "critical_d": [float(kstwo.ppf(0.95, n)) for n in range(1, 501)]}, indent=0))
