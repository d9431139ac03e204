"""Reference peaks of a bilinear (Steel01) SDOF from OpenSees (openseespy 3.7.1.2).

Not run by CI. Writes crates/dynamics/tests/data/opensees_steel01.json.
Model: unit mass on a zeroLength element with Steel01(Fy = w^2 uy, E0 = w^2, b), damping
c = 2 zeta w through `rayleigh 0 0 betaKinit 0` (betaKinit = 2 zeta / w), ground motion
by UniformExcitation, Newmark average acceleration at dt/20 with the record linearly
interpolated (OpenSees Path -dt interpolates linearly).

Install (a fresh virtual environment; tools/reference/check_installs.sh runs this line):

    python3 -m venv .venv && .venv/bin/pip install numpy==2.4.6 openseespy==3.7.1.2   # OpenSees 3.7.1; needs libblas3 liblapack3 (3.8.0.0, the same core, needs Python >= 3.12)
"""
import json, os
import numpy as np
from at2 import read_at2
import openseespy.opensees as ops

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..")
G = 9.80665


def build(acc, dt, w, zeta, uy, b):
    """The model: unit mass on a zeroLength Steel01 spring under the record (m/s^2),
    ready for a transient analysis."""
    ops.wipe(); ops.model("basic", "-ndm", 1, "-ndf", 1)
    ops.node(1, 0.0); ops.node(2, 0.0); ops.fix(1, 1); ops.mass(2, 1.0)
    ops.uniaxialMaterial("Steel01", 1, w * w * uy, w * w, b)
    ops.element("zeroLength", 1, 1, 2, "-mat", 1, "-dir", 1, "-doRayleigh", 1)
    ops.timeSeries("Path", 1, "-dt", dt, "-values", *acc.tolist())
    ops.pattern("UniformExcitation", 1, 1, "-accel", 1)
    ops.rayleigh(0.0, 0.0, 2 * zeta / w, 0.0)
    ops.constraints("Plain"); ops.numberer("Plain"); ops.system("FullGeneral")
    ops.test("NormDispIncr", 1e-12, 50); ops.algorithm("Newton")
    ops.integrator("Newmark", 0.5, 0.25); ops.analysis("Transient")


def run(acc, dt, w, zeta, uy, b, sub=20):
    build(acc, dt, w, zeta, uy, b)
    h = dt / sub
    umax = 0.0
    for _ in range((len(acc) - 1) * sub):
        assert ops.analyze(1, h) == 0
        umax = max(umax, abs(ops.nodeDisp(2, 1)))
    return umax

if __name__ == "__main__":
    cases = []
    for name, scale, w, zeta, uy, b in [
        ("NIS090.AT2", 1.0, 10.0, 0.045, 0.03, 0.05),
        ("NIS090.AT2", 2.0, 6.0, 0.05, 0.05, 0.02),
        ("IELC180.AT2", 1.5, 12.0, 0.03, 0.015, 0.1),
        ("RSN95_MANAGUA_A-ESO090.AT2", 1.0, 8.0, 0.045, 0.04, 0.0),
    ]:
        acc, dt = read_at2(os.path.join(ROOT, "crates/motions/tests/data/at2-samples", name))
        acc = acc * scale
        cases.append({"record": name, "scale": scale, "omega_n_rad_s": w, "zeta": zeta, "uy_m": uy, "post_yield_ratio": b,
                      "u_max_m": run(acc, dt, w, zeta, uy, b)})
        print(cases[-1])
    json.dump({"tool": "openseespy 3.7.1.2", "cases": cases}, open(os.path.join(ROOT, "crates/dynamics/tests/data/opensees_steel01.json"), "w"), indent=1)
