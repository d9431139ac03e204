"""Reference pushovers of the fibre column with plastic-hinge integration from OpenSees
(openseespy 3.7.1; not run by CI): `forceBeamColumn` with `beamIntegration HingeRadau`
(Scott and Fenves 2006) with the hinge at the base, lp_I = l_p and lp_J = 0, the same
fibre section as the interior section, on the fibres rockfrag builds from the section
files (`rockfrag pushover --fibres`); the rest as tools/reference/opensees_column.py
(PDelta, gravity in 10 steps, DisplacementControl in 4 increments per reported step).

Writes crates/sampling/tests/data/opensees_hinge.json, read by
crates/sampling/tests/hinge.rs.

Usage: tools/reference/opensees_hinge.py [path/to/rockfrag]   (needs numpy, openseespy)
"""
import json, os, sys
import openseespy.opensees as ops
import opensees_column as oc

MODELS = [
    # section file, height m, axial load kN, hinge length m (Priestley et al. 1996 Eq. 5.31)
    ("examples/sections/circular_1p2m_light.ron", 8.0, 3393.0, 0.08 * 8.0 + 0.022 * 414.0 * 0.0358),
    ("examples/sections/circular_1p5m.ron", 8.0, 6000.0, 0.08 * 8.0 + 0.022 * 455.0 * 0.0358),
]


def build(section, h, p_n, lp):
    ops.wipe(); ops.model("basic", "-ndm", 2, "-ndf", 3)
    ops.node(1, 0.0, 0.0); ops.node(2, 0.0, h); ops.fix(1, 1, 1, 1)
    ops.section("Fiber", 1)
    tag = 1
    for f in oc.fibres(section):
        tag += 1
        ops.uniaxialMaterial(f["material"], tag, *f["parameters"])
        ops.fiber(f["y_m"], 0.0, f["area_m2"], tag)
    ops.geomTransf("PDelta", 1)
    ops.beamIntegration("HingeRadau", 1, 1, lp, 1, 0.0, 1)
    ops.element("forceBeamColumn", 1, 1, 2, 1, 1, "-iter", 20, 1e-10)
    ops.timeSeries("Linear", 1); ops.pattern("Plain", 1, 1); ops.load(2, 0.0, -p_n, 0.0)
    ops.constraints("Plain"); ops.numberer("Plain"); ops.system("FullGeneral")
    ops.test("NormDispIncr", 1e-10, 100); ops.algorithm("Newton")
    ops.integrator("LoadControl", 0.1); ops.analysis("Static")
    assert ops.analyze(10) == 0
    ops.loadConst("-time", 0.0)


def pushover(section, h, p_kn, lp, drift_to=0.08, steps=80):
    build(section, h, p_kn * 1e3, lp)
    ops.timeSeries("Linear", 2); ops.pattern("Plain", 2, 2); ops.load(2, 1.0, 0.0, 0.0)
    ops.wipeAnalysis(); ops.constraints("Plain"); ops.numberer("Plain"); ops.system("FullGeneral")
    ops.test("NormDispIncr", 1e-10, 100); ops.algorithm("Newton")
    sub = 4
    ops.integrator("DisplacementControl", 2, 1, drift_to * h / steps / sub); ops.analysis("Static")
    pts = []
    for _ in range(steps):
        for _ in range(sub):
            if ops.analyze(1) != 0:
                return pts
        ops.reactions()
        pts.append([ops.nodeDisp(2, 1) / h, -ops.nodeReaction(1, 1)])
    return pts


if __name__ == "__main__":
    if len(sys.argv) > 1:
        oc.ROCKFRAG = sys.argv[1]
    out = {"tool": "openseespy 3.7.1, beamIntegration HingeRadau (lpJ = 0)", "pushovers": []}
    for sec, h, p, lp in MODELS:
        pts = pushover(sec, h, p, lp)
        out["pushovers"].append({"section": sec, "height_m": h, "axial_load_kn": p, "hinge_length_m": lp, "points": pts})
        print(sec, len(pts), pts[9], pts[-1])
    json.dump(out, open(os.path.join(oc.ROOT, "crates/sampling/tests/data/opensees_hinge.json"), "w"), indent=1)
