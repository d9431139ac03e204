"""Timings of the reference tools that BENCHMARKS.md compares rockfrag with (not run by
CI), on the inputs of rockfrag's own benchmarks:

1. eqsig 1.2.17 `sdof.response_series`: the 5 % spectrum at 200 periods (log-spaced
   0.05-5 s) of the first embedded FEMA P695 record with at least 8000 samples, cut to
   8000 samples (crates/motions/benches/motions.rs).
2. OpenSees (openseespy) Steel01 SDOF: the bilinear fixed-base column of
   opensees_sdof.py (unit mass, zeroLength, Newmark, NormDispIncr 1e-12) with the column
   and motion of rockfrag's `fixed base, bilinear` benchmark (crates/dynamics/benches:
   w_n 10 rad/s, zeta 4.5 %, u_y 0.03 m, b 0.05; 40 s at dt = 0.005 s, PGA 0.5 g), at
   the record's step and at dt/20 (opensees_sdof.py's reference step), in one `analyze`
   call with an EnvelopeNode recorder.

Each is the median of 7 runs in this process. Usage:
    python3 -m venv .venv && .venv/bin/pip install eqsig==1.2.17 openseespy==3.7.1.2 numpy==2.4.6   # OpenSees 3.7.1; needs libblas3 liblapack3
    .venv/bin/python tools/reference/bench_reference_tools.py
"""
import csv
import os
import statistics
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..")
SUITE = os.path.join(ROOT, "crates", "motions", "data", "fema-p695")
G = 9.80665


def first_long_record(n=8000):
    from at2 import read_at2

    names = sorted(f for f in os.listdir(SUITE) if f.endswith(".AT2.gz"))
    # The suite's order is records.csv's (the embedded order), not the file names'.
    meta = os.path.join(SUITE, "records.csv")
    if os.path.exists(meta):
        with open(meta) as f:
            names = [r["file"] + ".gz" for r in csv.DictReader(f)]
    for name in names:
        acc, dt = read_at2(os.path.join(SUITE, name))
        if len(acc) >= n:
            return name, acc[:n], dt
    raise SystemExit("no record of 8000 samples")


def median_ms(f, runs=7):
    f()
    ts = []
    for _ in range(runs):
        t = time.perf_counter()
        f()
        ts.append(time.perf_counter() - t)
    return statistics.median(ts) * 1e3


name, acc, dt = first_long_record()
print(f"record {name}: {len(acc)} samples at dt = {dt} s")

import eqsig  # noqa: E402

periods = np.exp(np.linspace(np.log(0.05), np.log(5.0), 200))
ms = median_ms(lambda: eqsig.sdof.response_series(acc, dt, periods, xi=0.05))
print(f"eqsig {getattr(eqsig, '__version__', '?')} spectrum, 8000 samples x 200 periods: median {ms:.1f} ms")

try:
    import opensees_sdof
    import openseespy.opensees as ops  # noqa: F401
except Exception as e:  # openseespy needs Debian's libblas3 and liblapack3
    print(f"OpenSees SDOF: skipped ({e})")
else:
    import tempfile

    def one_call(acc, dt, w, zeta, uy, b, sub=20):
        """opensees_sdof.run's model, analysed in one `analyze` call with the peak kept
        by an EnvelopeNode recorder (no Python work per step)."""
        opensees_sdof.build(acc, dt, w, zeta, uy, b)
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "env.out")
            ops.recorder("EnvelopeNode", "-file", path, "-precision", 16, "-node", 2, "-dof", 1, "disp")
            assert ops.analyze((len(acc) - 1) * sub, dt / sub) == 0
            ops.wipe()
            return float(np.abs(np.loadtxt(path)).max())

    # The benchmark motion of crates/dynamics/benches/dynamics.rs, m/s^2.
    dtb = 0.005
    t = np.arange(8001) * dtb
    env = np.minimum(t / 3.0, 1.0) * np.exp(-np.maximum(t - 10.0, 0.0) / 8.0)
    mb = env * (np.sin(7.3 * t) + 0.6 * np.sin(13.1 * t + 0.4) + 0.8 * np.sin(3.1 * t + 1.0) + 0.3 * np.sin(29.0 * t))
    mb = mb * 0.5 * G / np.abs(mb).max()
    col = (10.0, 0.045, 0.03, 0.05)
    a = one_call(mb, dtb, *col, sub=2)
    b = opensees_sdof.run(mb, dtb, *col, sub=2)
    assert abs(a / b - 1) < 1e-9, (a, b)
    for sub in (1, 20):
        ms = median_ms(lambda: one_call(mb, dtb, *col, sub=sub))
        print(f"OpenSees (openseespy) Steel01 SDOF, 40 s at 0.005 s, Newmark at dt/{sub}: median {ms:.1f} ms")
