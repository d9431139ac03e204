"""OpenSees against rockfrag on the same fibre column and the same 40 s motion, timed in
the same run (issue 18's benchmark; not run by CI).

The motion is the benchmark motion of crates/sampling/benches/fibre_column.rs (40 s at
dt = 0.005 s, a sum of decaying sines scaled to the PGA), written as an AT2 file so that
both programs read the same samples. OpenSees: the model of opensees_column.py (the
fibres rockfrag prints, forceBeamColumn, 5 Lobatto points, PDelta, Newmark, NormDispIncr
1e-10). rockfrag: `rockfrag simulate --fixed-base --column fibre --tail 0` (the process,
record reading included). Each is timed as the median of 3 runs.

Usage: tools/reference/bench_opensees_column.py [path/to/rockfrag]

Install (a fresh virtual environment; tools/reference/check_installs.sh runs this line):

    python3 -m venv .venv && .venv/bin/pip install numpy==2.4.6 openseespy==3.7.1.2   # OpenSees 3.7.1; needs libblas3 liblapack3
"""
import json, math, os, statistics, subprocess, sys, tempfile, time
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import opensees_column as oc  # noqa: E402  (the model builder; importing runs nothing heavy)

G = 9.80665


def motion(pga_g):
    dt, n = 0.005, 8001
    t = np.arange(n) * dt
    env = np.minimum(t / 3.0, 1.0) * np.exp(-np.maximum(t - 10.0, 0.0) / 8.0)
    a = env * (np.sin(7.3 * t) + 0.6 * np.sin(13.1 * t + 0.4) + 0.8 * np.sin(3.1 * t + 1.0) + 0.3 * np.sin(29.0 * t))
    return a * pga_g / np.abs(a).max(), dt


def write_at2(path, acc_g, dt):
    with open(path, "w") as f:
        f.write("BENCHMARK MOTION\nrockfrag fibre column benchmark\nACCELERATION TIME SERIES IN UNITS OF G\n")
        f.write(f"NPTS= {len(acc_g)}, DT= {dt:.4f} SEC\n")
        for i in range(0, len(acc_g), 5):
            f.write("".join(f"{x:16.7E}" for x in acc_g[i:i + 5]) + "\n")


def median_time(fn, reps=3):
    ts, out = [], None
    for _ in range(reps):
        t0 = time.perf_counter()
        out = fn()
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts), out


rows = []
with tempfile.TemporaryDirectory() as d:
    for sec, h, p in oc.MODELS:
        for pga in (0.2, 0.5):
            acc, dt = motion(pga)
            rec = os.path.join(d, "bench.AT2")
            write_at2(rec, acc, dt)
            m = p * 1e3 / G
            t_os, r_os = median_time(lambda: oc.record_peak(sec, h, p, 0.05, acc * G, dt))
            cmd = [oc.ROCKFRAG, "simulate", "--fixed-base", "--column", "fibre", "--section", os.path.join(oc.ROOT, sec),
                   "--height-m", str(h), "--mass-kg", str(m), "--zeta", "0.05", "--record", rec, "--tail", "0", "--json"]
            t_rf, out = median_time(lambda: subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)
            r_rf = json.loads(out)
            rows.append((sec, pga, t_os, r_os["drift_ratio"], t_rf, r_rf["drift_ratio"]))
            print(f"{os.path.basename(sec)} PGA {pga} g: OpenSees {t_os:.2f} s (drift {r_os['drift_ratio']:.4f}), "
                  f"rockfrag {1e3 * t_rf:.0f} ms (drift {r_rf['drift_ratio']:.4f}), {t_os / t_rf:.0f}x")
