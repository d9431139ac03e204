"""Minimal PEER AT2 reader shared by the reference scripts (values in m/s^2; .gz read too).

Install (a fresh virtual environment; tools/reference/check_installs.sh runs this line):

    python3 -m venv .venv && .venv/bin/pip install numpy==2.4.6
"""
import gzip
import numpy as np

G = 9.80665


def read_at2(path):
    op = gzip.open if str(path).endswith(".gz") else open
    lines = op(path, "rt", errors="replace").read().split("\n")
    for i, l in enumerate(lines[:12]):
        if "NPTS" in l.upper():
            break
    l = lines[i]
    if "NPTS=" in l:
        npts = int(l.split("NPTS=")[1].split(",")[0].split()[0])
        dt = float(l.split("DT=")[1].split()[0].rstrip(","))
    else:
        t = l.split(); npts = int(t[0]); dt = float(t[1])
    vals = np.array([float(x) for x in " ".join(lines[i + 1:]).split()])
    assert len(vals) == npts
    return vals * G, dt
