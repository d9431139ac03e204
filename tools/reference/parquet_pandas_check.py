"""Checks that a study's cases.parquet reads back in pandas (pyarrow engine) equal to
its cases.csv, cell for cell (the claim of BENCHMARKS.md's large-study section; not run
by CI, which tests the Parquet writer's schema in Rust).

    cargo test --workspace --no-run   # the one build (issue 43); Parquet is a default feature
    target/debug/rockfrag study --config SMALL.ron --out DIR --format parquet --cases-only
    python3 -m venv .venv && .venv/bin/pip install pandas==3.1.2 pyarrow==26.0.1
    .venv/bin/python tools/reference/parquet_pandas_check.py DIR

Numbers must be equal exactly (the CSV read with float_precision="round_trip" on
pandas < 3; exact by default on pandas 3), empty CSV cells must be nulls, integers and
strings equal; prints the columns and rows compared.
"""
import sys

import numpy as np
import pandas as pd

d = sys.argv[1]
kw = {"keep_default_na": False, "na_values": [""]}
if int(pd.__version__.split(".")[0]) < 3:
    kw["float_precision"] = "round_trip"
c = pd.read_csv(f"{d}/cases.csv", **kw)
p = pd.read_parquet(f"{d}/cases.parquet", engine="pyarrow")
assert list(c.columns) == list(p.columns), (list(c.columns), list(p.columns))
assert len(c) == len(p), (len(c), len(p))
for col in c.columns:
    a, b = c[col], p[col]
    na, nb = a.isna().to_numpy(), b.isna().to_numpy()
    assert (na == nb).all(), f"{col}: nulls differ at rows {np.flatnonzero(na != nb)[:5]}"
    if pd.api.types.is_numeric_dtype(a) and pd.api.types.is_numeric_dtype(b):
        x, y = a[~na].to_numpy(dtype=float), b[~nb].to_numpy(dtype=float)
        bad = np.flatnonzero(x != y)
        assert bad.size == 0, f"{col}: {x[bad[0]]!r} (csv) vs {y[bad[0]]!r} (parquet) at row {bad[0]}"
    else:
        x, y = a[~na].astype(str).to_numpy(), b[~nb].astype(str).to_numpy()
        bad = np.flatnonzero(x != y)
        assert bad.size == 0, f"{col}: {x[bad[0]]!r} vs {y[bad[0]]!r} at row {bad[0]}"
print(f"cases.parquet equals cases.csv: {len(c)} rows x {len(c.columns)} columns, "
      f"{int(c.isna().sum().sum())} empty cells as nulls (pandas {pd.__version__}, pyarrow "
      f"{__import__('pyarrow').__version__})")
