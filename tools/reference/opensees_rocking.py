"""The rocking bridge with a yielding column in OpenSees (openseespy 3.7.1.2), up to the
first impact: the independent check of issue 44's hysteretic rocking column.

Not run by CI. Writes crates/dynamics/tests/data/opensees_rocking.json, which
tests/integration/hysteretic_rocking.rs compares with rockfrag's rocking bridge.

The model (per unit deck mass, 2D, ndf 3):
- a footing of mass mu, rotary inertia J about its centroid (h_f / 2 above the base)
  and half-width b, carried at its two base corners by zeroLength contact springs:
  vertical ENT (compression only, 1e6 1/s^2: a static penetration of 1e-5 m), horizontal
  elastic (no sliding);
- the footing rigid (corotational elasticBeamColumn links from its corners to its
  centroid and to a hinge on its axis at the pivots' level);
- the column: a rigid corotational bar from that hinge up to the deck (unit mass) at
  H_e, the hinge a zeroLength rotational spring of Steel01 (M_y = H_e w^2 u_y, E_0 =
  w^2 H_e^2, b) and a Viscous damper 2 zeta w H_e^2 (zeta small, so that rockfrag's
  switch from zeta to zeta sin(alpha) at uplift does not matter): the lateral column
  of rockfrag's model, u = H_e sin(phi), with the deck's weight on the rotated geometry
  giving both the column's P-Delta P / (m H_e) and the weight's lever arm b - u about
  the pivot of Eqs. (1)-(3);
- gravity first (load control), then the record by UniformExcitation, Newmark average
  acceleration at 2e-4 s (the record linearly interpolated).

The quantities, up to the first impact (the contact springs are elastic, so the impacts
are not Housner's and the histories part there): the uplift time (the first step at
which a corner's contact force is zero), the largest footing rotation |theta| (the
difference of the corners' vertical displacements over 2b) and the largest column drift
|u| before the lifted corner is back in contact.

Install (a fresh virtual environment; tools/reference/check_installs.sh runs this line):

    python3 -m venv .venv && .venv/bin/pip install numpy==2.4.6 openseespy==3.7.1.2   # OpenSees 3.7.1; needs libblas3 liblapack3
"""
import json, math, os
import numpy as np
from at2 import read_at2
import openseespy.opensees as ops

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..")
G = 9.80665
KV = 1e6  # contact stiffness per unit deck mass, 1/s^2
BIG = 1e12


def run(acc, dt, p, h=2e-4):
    he, b, hf, mu, jf = p["he_m"], p["b_m"], p["footing_height_m"], p["mass_ratio"], p["inertia_ratio_m2"]
    w, zeta, uy, bh = p["omega_n_rad_s"], p["zeta"], p["uy_m"], p["post_yield_ratio"]
    ops.wipe(); ops.model("basic", "-ndm", 2, "-ndf", 3)
    ops.node(1, -b, 0.0); ops.node(2, b, 0.0)
    ops.fix(1, 1, 1, 1); ops.fix(2, 1, 1, 1)
    ops.node(11, -b, 0.0); ops.node(12, b, 0.0)
    ops.node(10, 0.0, hf / 2); ops.mass(10, mu, mu, jf)
    # The column: a rigid bar from a hinge at the pivots' level on the footing's axis
    # (node 5 on the footing, node 6 on the bar) up to the deck at H_e.
    ops.node(5, 0.0, 0.0); ops.node(6, 0.0, 0.0)
    ops.node(3, 0.0, he); ops.mass(3, 1.0, 1.0, 0.0)
    for n in (11, 12, 5, 6):
        ops.mass(n, 1e-9, 1e-9, 1e-9)
    ops.geomTransf("Corotational", 1)
    for t, (i, j) in enumerate([(11, 10), (12, 10), (11, 12), (5, 10), (6, 3)]):
        ops.element("elasticBeamColumn", 100 + t, i, j, 1.0, BIG, 1.0, 1)
    ops.uniaxialMaterial("ENT", 1, KV)
    ops.uniaxialMaterial("Elastic", 2, KV)
    for t, (i, j) in enumerate([(1, 11), (2, 12)]):
        ops.element("zeroLength", 200 + t, i, j, "-mat", 2, 1, "-dir", 1, 2)
    # The hinge's moment per unit mass is H_e times the column force: Steel01 of
    # M_y = H_e w^2 u_y and E_0 = w^2 H_e^2, a rotational damper 2 zeta w H_e^2.
    ops.uniaxialMaterial("Steel01", 10, he * w * w * uy, w * w * he * he, bh)
    ops.uniaxialMaterial("Viscous", 12, 2 * zeta * w * he * he, 1.0)
    ops.uniaxialMaterial("Parallel", 13, 10, 12)
    ops.element("zeroLength", 300, 5, 6, "-mat", 13, "-dir", 3)
    ops.equalDOF(5, 6, 1, 2)
    # Gravity.
    ops.timeSeries("Linear", 1)
    ops.pattern("Plain", 1, 1)
    ops.load(3, 0.0, -G, 0.0); ops.load(10, 0.0, -mu * G, 0.0)
    ops.constraints("Transformation"); ops.numberer("RCM"); ops.system("FullGeneral")
    ops.test("NormDispIncr", 1e-12, 50); ops.algorithm("Newton")
    ops.integrator("LoadControl", 0.1); ops.analysis("Static")
    assert ops.analyze(10) == 0
    ops.loadConst("-time", 0.0)
    ops.wipeAnalysis()
    ops.timeSeries("Path", 2, "-dt", dt, "-values", *acc.tolist())
    ops.pattern("UniformExcitation", 2, 1, "-accel", 2)
    ops.constraints("Transformation"); ops.numberer("RCM"); ops.system("FullGeneral")
    ops.test("NormDispIncr", 1e-10, 100); ops.algorithm("Newton")
    ops.integrator("Newmark", 0.5, 0.25); ops.analysis("Transient")
    v0 = (ops.nodeDisp(11, 2), ops.nodeDisp(12, 2))
    t, t_up, th_max, u_max, u_up = 0.0, None, 0.0, 0.0, None
    t_end = (len(acc) - 1) * dt
    while t < t_end:
        assert ops.analyze(1, h) == 0, t
        t += h
        dl, dr = ops.nodeDisp(11, 2) - v0[0], ops.nodeDisp(12, 2) - v0[1]
        th = (dr - dl) / (2 * b)
        u = -he * math.sin(ops.nodeDisp(6, 3) - ops.nodeDisp(5, 3))  # counterclockwise moves the deck to -x
        lifted = ops.nodeDisp(11, 2) > 0.0 or ops.nodeDisp(12, 2) > 0.0
        if t_up is None:
            u_max = max(u_max, abs(u))
            if lifted:
                t_up, u_up = t, u
            continue
        if not lifted:
            break  # the first impact: the lifted corner is back in contact
        th_max = max(th_max, abs(th))
        u_max = max(u_max, abs(u))
    return {"uplift_time_s": t_up, "u_at_uplift_m": u_up, "theta_max_rad": th_max, "u_max_m": u_max, "impact_time_s": t}


if __name__ == "__main__":
    # The Fig. 21 geometry at pi/15 with its footing block, a column that yields before
    # it uplifts (u_y 15 mm against g tan(alpha) / w^2 = 21 mm; hardening 20 %).
    he = G / 1.1 ** 2 * math.cos(math.pi / 15)
    base = {"he_m": he, "b_m": he * math.tan(math.pi / 15), "footing_height_m": 1.0, "mass_ratio": 0.263966,
            "inertia_ratio_m2": 0.263966 * ((2 * he * math.tan(math.pi / 15)) ** 2 + 1.0) / 12.0,
            "omega_n_rad_s": 10.0, "zeta": 0.002, "uy_m": 0.015, "post_yield_ratio": 0.2}
    cases = []
    for name, scale in [("NIS090.AT2", 1.5), ("IELC180.AT2", 2.0), ("RSN95_MANAGUA_A-ESO090.AT2", 2.0)]:
        acc, dt = read_at2(os.path.join(ROOT, "crates/motions/tests/data/at2-samples", name))
        r = run(acc * scale, dt, base)
        cases.append({"record": name, "scale": scale, **r})
        print(cases[-1])
    out = {"tool": "openseespy 3.7.1.2", "contact_stiffness_1_s2": KV, "bridge": base, "cases": cases}
    json.dump(out, open(os.path.join(ROOT, "crates/dynamics/tests/data/opensees_rocking.json"), "w"), indent=1)
