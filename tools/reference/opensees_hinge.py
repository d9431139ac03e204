"""Reference pushovers of the fibre column with plastic-hinge integration from OpenSees
(openseespy 3.7.1; not run by CI): `forceBeamColumn` with `beamIntegration HingeRadau`
(Scott and Fenves 2006) with the hinge at the base, lp_I = l_p and lp_J = 0, the same
fibre section as the interior section, on the fibres rockfrag builds from the section
files (`rockfrag pushover --fibres`); the rest as tools/reference/opensees_column.py
(PDelta, gravity in 10 steps, DisplacementControl in 4 increments per reported step).

Writes crates/sampling/tests/data/opensees_hinge.json, read by
crates/sampling/tests/hinge.rs.

Usage: tools/reference/opensees_hinge.py [path/to/rockfrag]   (needs numpy, openseespy)

Install (a fresh virtual environment; tools/reference/check_installs.sh runs this line):

    python3 -m venv .venv && .venv/bin/pip install numpy==2.4.6 openseespy==3.7.1.2   # OpenSees 3.7.1; needs libblas3 liblapack3 (3.8.0.0, the same core, needs Python >= 3.12)
"""
import json, os, sys
import opensees_column as oc

MODELS = [
    # section file, height m, axial load kN, hinge length m (Priestley et al. 1996 Eq. 5.31)
    ("examples/sections/circular_1p2m_light.ron", 8.0, 3393.0, 0.08 * 8.0 + 0.022 * 414.0 * 0.0358),
    ("examples/sections/circular_1p5m.ron", 8.0, 6000.0, 0.08 * 8.0 + 0.022 * 455.0 * 0.0358),
]


if __name__ == "__main__":
    if len(sys.argv) > 1:
        oc.ROCKFRAG = sys.argv[1]
    out = {"tool": "openseespy 3.7.1, beamIntegration HingeRadau (lpJ = 0)", "pushovers": []}
    for sec, h, p, lp in MODELS:
        pts = oc.pushover(sec, h, p, 0.08, 80, True, ("HingeRadau", 1, 1, lp, 1, 0.0, 1))
        out["pushovers"].append({"section": sec, "height_m": h, "axial_load_kn": p, "hinge_length_m": lp, "points": pts})
        print(sec, len(pts), pts[9], pts[-1])
    json.dump(out, open(os.path.join(oc.ROOT, "crates/sampling/tests/data/opensees_hinge.json"), "w"), indent=1)
