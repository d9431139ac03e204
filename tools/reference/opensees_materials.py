"""Reference stress histories of OpenSees' uniaxial Steel02 (openseespy 3.8.0.0,
OpenSees 3.7.1) under cyclic strain histories. Not run by CI.

Writes crates/dynamics/tests/data/opensees_steel02.json: for each case the material
parameters, the strain history and OpenSees' stress and tangent at every strain
(testUniaxialMaterial / setStrain / getStress / getTangent, one commit per strain).

    python3 -m venv .venv && .venv/bin/pip install numpy==2.4.6 openseespy==3.7.1.2   # OpenSees 3.7.1; needs libblas3 liblapack3 (3.8.0.0, the same core, needs Python >= 3.12)
    .venv/bin/python tools/reference/opensees_materials.py
"""
import json, os
import numpy as np
import openseespy.opensees as ops

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "..", "..", "crates", "dynamics", "tests", "data", "opensees_steel02.json")


def history(amplitudes, steps_per_leg=40):
    """Piecewise-linear strain history through 0 and the given peaks."""
    pts = [0.0] + list(amplitudes)
    eps = []
    for a, b in zip(pts[:-1], pts[1:]):
        eps.extend(np.linspace(a, b, steps_per_leg, endpoint=False)[1:].tolist() + [b])
    return eps


def run(material, eps):
    """Stress and tangent of uniaxialMaterial `material` (type and arguments) along eps."""
    ops.wipe()
    ops.uniaxialMaterial(material[0], 1, *material[1:])
    ops.testUniaxialMaterial(1)
    sig, tan = [], []
    for e in eps:
        ops.setStrain(e)
        sig.append(ops.getStress())
        tan.append(ops.getTangent())
    return sig, tan


cases = []
for name, (fy, e0, b), amps in [
    ("grade 60, growing cycles", (420e6, 200e9, 0.01), [0.004, -0.004, 0.01, -0.01, 0.03, -0.02, 0.05, 0.0]),
    ("mild steel, partial reversals", (275e6, 200e9, 0.02), [0.003, 0.001, 0.006, -0.002, 0.002, -0.008, 0.01]),
    ("no hardening, small cycles", (460e6, 195e9, 0.0), [0.0015, -0.0015, 0.003, -0.001, 0.0025]),
]:
    eps = history(amps)
    sig, tan = run(("Steel02", fy, e0, b, 18.0, 0.925, 0.15, 0.0, 1.0, 0.0, 1.0), eps)
    cases.append({"name": name, "fy_pa": fy, "e0_pa": e0, "b": b, "r0": 18.0, "cr1": 0.925, "cr2": 0.15,
                  "strain": eps, "stress_pa": sig, "tangent_pa": tan})
with open(OUT, "w") as f:
    json.dump({"tool": "openseespy 3.8.0.0 (OpenSees 3.7.1), uniaxialMaterial Steel02", "cases": cases}, f)
print("wrote", OUT, sum(len(c["strain"]) for c in cases), "points")


# Concrete04 (compression negative): confined-like and unconfined, with and without
# tension, through partial unloading, reloading, tension excursions and crushing.
ccases = []
for name, args, amps in [
    ("unconfined, no tension", (-30e6, -0.002, -0.005, 27e9),
     [-0.001, -0.0005, -0.0025, 0.0005, -0.003, -0.0045, -0.001, -0.006]),
    ("confined, no tension", (-45e6, -0.005, -0.02, 30e9),
     [-0.003, 0.0, -0.008, -0.004, -0.012, 0.001, -0.016, -0.021]),
    ("unconfined, with tension", (-30e6, -0.002, -0.005, 27e9, 3e6, 0.001, 0.1),
     [0.00005, 0.0002, -0.001, 0.0001, -0.002, 0.0006, 0.0003, -0.003]),
]:
    eps = history(amps)
    sig, tan = run(("Concrete04",) + args, eps)
    ccases.append({"name": name, "args": list(args), "strain": eps, "stress_pa": sig, "tangent_pa": tan})
OUT2 = os.path.join(HERE, "..", "..", "crates", "dynamics", "tests", "data", "opensees_concrete04.json")
with open(OUT2, "w") as f:
    json.dump({"tool": "openseespy 3.8.0.0 (OpenSees 3.7.1), uniaxialMaterial Concrete04", "cases": ccases}, f)
print("wrote", OUT2, sum(len(c["strain"]) for c in ccases), "points")
