"""Reference pushovers and record peaks of the fibre as-built column from OpenSees
(openseespy 3.7.1; not run by CI).

Writes crates/sampling/tests/data/opensees_column.json, read by
crates/sampling/tests/fibre_column.rs.

The model is OpenSees' own: node 1 fixed at the base, node 2 at the top (height h),
`geomTransf PDelta` (or `Linear` without P-Delta), one `forceBeamColumn` with
`beamIntegration Lobatto` 5 points (maxIters 20, tol 1e-10), a `section Fiber` of
`Concrete04` (core and cover, no tension) and `Steel02` fibres. The fibres (height, area,
material parameters) are the ones rockfrag builds from the section file, printed by
`rockfrag pushover --section FILE --fibres`, so both programs integrate the same section
and the comparison isolates the element, the transformation and the solvers.

- Gravity: the axial load at node 2 in 10 load-control steps, then `loadConst -time 0`.
- Pushover: `DisplacementControl` of node 2 in x, 4 increments per reported step,
  base shear = -(reaction of node 1 in x).
- Records: mass M on x of node 2 only, `rayleigh 0 0 (2 zeta / w_n) 0` (initial
  stiffness) with w_n from `eigen -fullGenLapack` after gravity, `UniformExcitation` of a
  `Path` series (linear between samples), Newmark average acceleration at the record's dt,
  a step that fails retried in 2, 4, ... 64 substeps; peak |u_x| of node 2 over h.

Usage: tools/reference/opensees_column.py [path/to/rockfrag]   (needs numpy, openseespy)

Install (a fresh virtual environment; tools/reference/check_installs.sh runs this line):

    python3 -m venv .venv && .venv/bin/pip install numpy==2.4.6 openseespy==3.7.1.2   # OpenSees 3.7.1; needs libblas3 liblapack3 (3.8.0.0, the same core, needs Python >= 3.12)
"""
import json, os, subprocess, sys, time
import numpy as np
import openseespy.opensees as ops
from at2 import read_at2

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
ROCKFRAG = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "target", "release", "rockfrag")
G = 9.80665

MODELS = [
    # section file, height m, axial load kN
    ("examples/sections/circular_1p5m.ron", 8.0, 6000.0),
    ("examples/sections/rectangular_1p2x1p8m.ron", 6.0, 5000.0),
    ("examples/sections/oblong_2p4x1p2m.ron", 12.0, 9000.0),
]

RECORDS = [
    # model index, record, scale, zeta: nine peaks from 0.3 % to 6 % drift, three beyond
    (0, "FF07b_RSN1111_KOBE_NIS090.AT2.gz", 0.3, 0.05),
    (0, "FF13a_RSN752_LOMAP_CAP000.AT2.gz", 1.0, 0.05),
    (0, "NF02a_RSN182_IMPVALL_H-E07_233.AT2.gz", 1.0, 0.05),
    (0, "NF02a_RSN182_IMPVALL_H-E07_233.AT2.gz", 2.0, 0.05),
    (1, "FF01a_RSN953_NORTHR_MUL009.AT2.gz", 0.5, 0.05),
    (1, "FF05a_RSN169_IMPVALL_H-DLT262.AT2.gz", 1.5, 0.04),
    (1, "NF01a_RSN181_IMPVALL_H-E06_233.AT2.gz", 1.5, 0.05),
    (1, "NF01a_RSN181_IMPVALL_H-E06_233.AT2.gz", 3.0, 0.05),
    (2, "FF11a_RSN900_LANDERS_YER270.AT2.gz", 0.7, 0.05),
    (2, "FF20a_RSN1485_CHICHI_TCU045-E.AT2.gz", 3.0, 0.05),
    (2, "NF03a_RSN292_ITALY_A-STU_223.AT2.gz", 2.5, 0.05),
    (2, "NF03a_RSN292_ITALY_A-STU_223.AT2.gz", 5.0, 0.05),
]


def fibres(section):
    out = subprocess.run([ROCKFRAG, "pushover", "--section", os.path.join(ROOT, section), "--height-m", "1",
                          "--axial-load-kn", "0", "--fibres"], check=True, capture_output=True, text=True).stdout
    return json.loads(out)["fibres"]


def build(section, h, p_n, p_delta=True, integration=("Lobatto", 1, 1, 5)):
    ops.wipe(); ops.model("basic", "-ndm", 2, "-ndf", 3)
    ops.node(1, 0.0, 0.0); ops.node(2, 0.0, h); ops.fix(1, 1, 1, 1)
    ops.section("Fiber", 1)
    tag = 1
    for f in fibres(section):
        tag += 1
        if f["material"] == "Steel02":
            ops.uniaxialMaterial("Steel02", tag, *f["parameters"])
        else:
            ops.uniaxialMaterial("Concrete04", tag, *f["parameters"])
        ops.fiber(f["y_m"], 0.0, f["area_m2"], tag)
    ops.geomTransf("PDelta" if p_delta else "Linear", 1)
    ops.beamIntegration(*integration)
    ops.element("forceBeamColumn", 1, 1, 2, 1, 1, "-iter", 20, 1e-10)
    ops.timeSeries("Linear", 1); ops.pattern("Plain", 1, 1); ops.load(2, 0.0, -p_n, 0.0)
    ops.constraints("Plain"); ops.numberer("Plain"); ops.system("FullGeneral")
    ops.test("NormDispIncr", 1e-10, 100); ops.algorithm("Newton")
    ops.integrator("LoadControl", 0.1); ops.analysis("Static")
    assert ops.analyze(10) == 0
    ops.loadConst("-time", 0.0)


def pushover(section, h, p_kn, drift_to=0.06, steps=60, p_delta=True, integration=("Lobatto", 1, 1, 5)):
    build(section, h, p_kn * 1e3, p_delta, integration)
    ops.timeSeries("Linear", 2); ops.pattern("Plain", 2, 2); ops.load(2, 1.0, 0.0, 0.0)
    ops.wipeAnalysis(); ops.constraints("Plain"); ops.numberer("Plain"); ops.system("FullGeneral")
    ops.test("NormDispIncr", 1e-10, 100); ops.algorithm("Newton")
    sub = 4
    ops.integrator("DisplacementControl", 2, 1, drift_to * h / steps / sub); ops.analysis("Static")
    pts = []
    for i in range(steps):
        for _ in range(sub):
            if ops.analyze(1) != 0:
                return pts
        ops.reactions()
        pts.append([ops.nodeDisp(2, 1) / h, -ops.nodeReaction(1, 1)])
    return pts


def record_peak(section, h, p_kn, zeta, acc, dt):
    build(section, h, p_kn * 1e3)
    m = p_kn * 1e3 / G
    ops.mass(2, m, 0.0, 0.0)
    w = ops.eigen("-fullGenLapack", 1)[0] ** 0.5
    ops.rayleigh(0.0, 0.0, 2 * zeta / w, 0.0)
    ops.timeSeries("Path", 3, "-dt", dt, "-values", *acc.tolist())
    ops.pattern("UniformExcitation", 3, 1, "-accel", 3)
    ops.wipeAnalysis(); ops.constraints("Plain"); ops.numberer("Plain"); ops.system("FullGeneral")
    ops.test("NormDispIncr", 1e-10, 25); ops.algorithm("Newton")
    ops.integrator("Newmark", 0.5, 0.25); ops.analysis("Transient")
    umax, collapsed = 0.0, False
    t0 = time.time()
    for _ in range(len(acc) - 1):
        parts, ok = 1, False
        while parts <= 64:
            if ops.analyze(parts, dt / parts) == 0:
                ok = True
                break
            parts *= 2
        if not ok:
            collapsed = True
            break
        umax = max(umax, abs(ops.nodeDisp(2, 1)))
        if umax > 0.15 * h:
            collapsed = True
            break
    return {"omega_n_rad_s": w, "drift_ratio": umax / h, "collapsed": collapsed, "seconds": time.time() - t0,
            "steps": len(acc) - 1}


if __name__ == "__main__":
    out = {"tool": "openseespy " + ops.version() if hasattr(ops, "version") else "openseespy 3.7.1", "pushovers": [], "records": []}
    for sec, h, p in MODELS:
        for pd in (True, False):
            pts = pushover(sec, h, p, p_delta=pd)
            out["pushovers"].append({"section": sec, "height_m": h, "axial_load_kn": p, "p_delta": pd, "points": pts})
            print(sec, pd, len(pts), pts[9], pts[-1])
    for mi, rec, scale, zeta in RECORDS:
        sec, h, p = MODELS[mi]
        acc, dt = read_at2(os.path.join(ROOT, "crates/motions/data/fema-p695", rec))
        r = record_peak(sec, h, p, zeta, acc * scale, dt)
        r.update({"section": sec, "height_m": h, "axial_load_kn": p, "record": rec, "scale": scale, "zeta": zeta})
        out["records"].append(r)
        print(r)
    json.dump(out, open(os.path.join(ROOT, "crates/sampling/tests/data/opensees_column.json"), "w"), indent=1)
