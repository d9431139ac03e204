"""Benchmark of issue 20: `ims` of the 100 embedded FEMA P695 records called from Python
against `rockfrag ims --csv` on the same records (the binary of the same profile).

    python crates/python/bench/bench_ims.py target/python/rockfrag [REPEATS]

Prints the median wall time of each over REPEATS runs (default 7) and their ratio
(target: Python at most 1.2 times the binary). The Python side counts what a user
pays: decoding the suite (`embedded_suite()`) and the 100 `ims` calls.
"""
import statistics
import subprocess
import sys
import time

import rockfrag

exe = sys.argv[1]
repeats = int(sys.argv[2]) if len(sys.argv) > 2 else 7


def python_run():
    t = time.perf_counter()
    rows = [rockfrag.ims(r) for r in rockfrag.embedded_suite()]
    dt = time.perf_counter() - t
    assert len(rows) == 100
    return dt


def cli_run():
    t = time.perf_counter()
    subprocess.run([exe, "ims", "--csv"], check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - t


python_run(), cli_run()  # warm the page cache and the module
py = [python_run() for _ in range(repeats)]
cli = [cli_run() for _ in range(repeats)]
mp, mc = statistics.median(py), statistics.median(cli)
print(f"python rockfrag.ims x100 (embedded_suite + calls): median {mp * 1e3:.0f} ms over {repeats}")
print(f"rockfrag ims --csv (whole process):                median {mc * 1e3:.0f} ms over {repeats}")
print(f"ratio python / binary: {mp / mc:.2f}")
