#!/usr/bin/env python3
"""OpenQuake engine 3.26.2 scenario_damage on a rockfrag portfolio's inputs: the
reference of `rockfrag portfolio scenario` (crates/portfolio/tests/openquake.rs) and the
speed comparison of BENCHMARKS.md ("portfolio").

Install (a virtual environment; the engine's pinned GDAL build needs headers, so fiona
comes from its own wheel and the engine without its dependencies). pandas stays below 3:
pandas 3's copy-on-write hands the engine read-only arrays, on which its numba kernels
fail with "No matching definition for argument type(s) readonly array(uint32, 1d, C)"
(2.3.3 and numba 0.61.2 run; tools/reference/check_installs.sh checks every install line
of this folder in a fresh environment):

    python3 -m venv /tmp/oqvenv && . /tmp/oqvenv/bin/activate
    pip install fiona geopandas numpy scipy "pandas<3" h5py "django<5,>=4.2" psutil requests \
        pyzmq h3 "decorator~=5.1.1" pillow toml "numba==0.61.2" alpha_shapes \
        "docutils~=0.19.0" django_cors_headers "pyproj~=3.7.2" shapely
    pip install --no-deps openquake-engine==3.26.2

Usage:

    python3 tools/reference/openquake_portfolio.py reference \
        --out crates/portfolio/tests/data/openquake_reference.json
    python3 tools/reference/openquake_portfolio.py time --inventory FILE --vs30 360 \
        --taxonomy asbuilt --fields 2000 [--rockfrag target/debug/rockfrag]

`reference` runs the committed small case (crates/portfolio/tests/data: 286 Bay Area
bridges with varied V_s30, two taxonomies, the Hayward-like rupture, BSSA14,
truncation 3, 2000 fields) with JB2009 and without correlation, and writes per-bridge
mean state probabilities, the moments over fields of the number of bridges at or
beyond each state, and OpenQuake's distances (R_rup, R_JB, R_x, R_y0) at the sites.
`time` runs OpenQuake and rockfrag on the same inputs and prints both wall times.
"""
import argparse
import csv
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
DATA = os.path.join(ROOT, "crates", "portfolio", "tests", "data")


def read_inventory(path, vs30=None, taxonomy=None):
    # rockfrag inventories may open with "# assumption: ..." comment lines.
    rows = list(csv.DictReader(line for line in open(path) if not line.startswith("#")))
    out = []
    for r in rows:
        out.append(dict(
            id=r["id"], lon=float(r["lon"]), lat=float(r["lat"]),
            vs30=float(r.get("vs30_m_s") or vs30),
            taxonomy=r.get("taxonomy") or taxonomy,
            cost=float(r.get("replacement_cost") or 1.0)))
    return out


def limit_states(fragility):
    import xml.etree.ElementTree as ET
    root = ET.parse(fragility).getroot()
    ns = {"n": "http://openquake.org/xmlns/nrml/0.5"}
    ls = root.find(".//n:limitStates", ns).text.split()
    imts = sorted({e.get("imt") for e in root.iter("{http://openquake.org/xmlns/nrml/0.5}imls")})
    return ls, imts


def write_inputs(d, bridges, rupture, fragility, fields, truncation, correlation, seed, gsim):
    with open(os.path.join(d, "exposure.xml"), "w") as f:
        f.write('<?xml version="1.0" encoding="UTF-8"?>\n<nrml xmlns="http://openquake.org/xmlns/nrml/0.5">\n')
        f.write('<exposureModel id="bridges" category="buildings" taxonomySource="rockfrag">\n')
        f.write('<description>rockfrag portfolio</description>\n<conversions><costTypes>'
                '<costType name="structural" type="aggregated" unit="USD"/></costTypes></conversions>\n<assets>\n')
        for b in bridges:
            f.write(f'<asset id="{b["id"]}" number="1" taxonomy="{b["taxonomy"]}"><location lon="{b["lon"]!r}" '
                    f'lat="{b["lat"]!r}"/><costs><cost type="structural" value="{b["cost"]!r}"/></costs></asset>\n')
        f.write("</assets>\n</exposureModel>\n</nrml>\n")
    with open(os.path.join(d, "site_model.csv"), "w") as f:
        f.write("lon,lat,vs30,vs30measured,z1pt0,z2pt5\n")
        seen = set()
        for b in bridges:
            key = (b["lon"], b["lat"])
            if key in seen:
                continue
            seen.add(key)
            f.write(f'{b["lon"]!r},{b["lat"]!r},{b["vs30"]!r},1,-999,-999\n')
    shutil.copy(rupture, os.path.join(d, "rupture.xml"))
    shutil.copy(fragility, os.path.join(d, "fragility.xml"))
    _, imts = limit_states(fragility)
    corr = ("ground_motion_correlation_model = JB2009\n"
            "ground_motion_correlation_params = {\"vs30_clustering\": False}\n") if correlation == "jb2009" else ""
    with open(os.path.join(d, "job.ini"), "w") as f:
        f.write(f"""[general]
description = rockfrag portfolio reference
calculation_mode = scenario_damage
random_seed = {seed}
ses_seed = {seed}

[exposure]
exposure_file = exposure.xml

[site_params]
site_model_file = site_model.csv

[erf]
rupture_model_file = rupture.xml
rupture_mesh_spacing = 1.0

[hazard]
gsim = {gsim}
{corr}truncation_level = {truncation}
number_of_ground_motion_fields = {fields}
maximum_distance = 400
intensity_measure_types = {", ".join(imts)}

[fragility]
structural_fragility_file = fragility.xml
""")


def run_oq(d):
    """Runs the job in this process; returns the datastore and the wall time."""
    from openquake.commonlib import logs
    from openquake.calculators import base
    t0 = time.time()
    with logs.init(os.path.join(d, "job.ini")) as log:
        calc = base.calculators(log.get_oqparam(), log.calc_id)
        calc.run()
    return calc.datastore, time.time() - t0


def results(ds, bridges, ls):
    """Per-bridge mean state fractions (asset order of the exposure) and the per-event
    numbers of bridges at or beyond each limit state."""
    assetcol = ds["assetcol"]
    ids = [x.decode() if isinstance(x, bytes) else str(x) for x in assetcol["id"]]
    dmg = ds["damages-rlzs"][:]  # (A, R) records: structural-no_damage, -ds1, ... (fractions)
    names = dmg.dtype.names
    per = {ids[a]: [float(dmg[a, 0][n]) for n in names] for a in range(len(ids))}
    df = ds.read_df("risk_by_event")
    K = int(df.agg_id.max())  # the total aggregation
    df = df[df.agg_id == K]
    cols = [c for c in df.columns if c.startswith("dmg_")]
    n_events = int(ds["events"].shape[0])
    counts = np.zeros((n_events, len(cols)))
    ev = df.event_id.to_numpy()
    for j, c in enumerate(cols):
        counts[ev, j] = df[c].to_numpy()
    at_or_beyond = np.cumsum(counts[:, ::-1], axis=1)[:, ::-1]
    moments = {}
    for j, name in enumerate(ls):
        x = at_or_beyond[:, j]
        moments[name] = dict(mean=float(x.mean()), std=float(x.std(ddof=1)),
                             p50=float(np.quantile(x, 0.5)), p90=float(np.quantile(x, 0.9)))
    return dict(bridges=[per[b["id"]] for b in bridges], at_or_beyond=moments, events=n_events)


def distances(rupture, bridges):
    import xml.etree.ElementTree as ET
    from openquake.hazardlib.geo import Point, Mesh
    from openquake.hazardlib.geo.surface.planar import PlanarSurface
    ns = "{http://openquake.org/xmlns/nrml/0.5}"
    ps = ET.parse(rupture).getroot().find(f".//{ns}planarSurface")
    pt = lambda t: Point(float(ps.find(ns + t).get("lon")), float(ps.find(ns + t).get("lat")), float(ps.find(ns + t).get("depth")))
    surf = PlanarSurface.from_corner_points(pt("topLeft"), pt("topRight"), pt("bottomRight"), pt("bottomLeft"))
    pick = bridges[::29]
    mesh = Mesh(np.array([b["lon"] for b in pick]), np.array([b["lat"] for b in pick]), None)
    return dict(ids=[b["id"] for b in pick],
                rrup_km=surf.get_min_distance(mesh).tolist(),
                rjb_km=surf.get_joyner_boore_distance(mesh).tolist(),
                rx_km=surf.get_rx_distance(mesh).tolist(),
                ry0_km=surf.get_ry0_distance(mesh).tolist())


def reference(args):
    import openquake.engine
    inv = os.path.join(DATA, "oq_inventory.csv")
    rup = os.path.join(DATA, "hayward_m7.xml")
    frag = os.path.join(DATA, "fig21_fragility.xml")
    bridges = read_inventory(inv)
    ls, _ = limit_states(frag)
    out = dict(openquake=openquake.engine.__version__, gsim="BooreEtAl2014", fields=args.fields,
               truncation=3.0, inventory="oq_inventory.csv", rupture="hayward_m7.xml",
               fragility="fig21_fragility.xml", seed=args.seed, limit_states=ls, ids=[b["id"] for b in bridges])
    for corr in ["jb2009", "none"]:
        d = tempfile.mkdtemp(prefix=f"oqref-{corr}-")
        write_inputs(d, bridges, rup, frag, args.fields, 3.0, corr, args.seed, "BooreEtAl2014")
        ds, dt = run_oq(d)
        out[corr] = results(ds, bridges, ls)
        out[corr]["wall_s"] = dt
        print(f"{corr}: {dt:.1f} s", file=sys.stderr)
    out["distances"] = distances(rup, bridges)
    json.dump(out, open(args.out, "w"), indent=1)
    print("wrote", args.out)


def timing(args):
    bridges = read_inventory(args.inventory, args.vs30, args.taxonomy)
    d = tempfile.mkdtemp(prefix="oqtime-")
    write_inputs(d, bridges, args.rupture, args.fragility, args.fields, 3.0, "jb2009", 42, "BooreEtAl2014")
    try:
        _, dt = run_oq(d)
        oq = f"{dt:.1f} s"
    except Exception as e:  # report, do not hide
        dt, oq = None, f"failed: {type(e).__name__}: {e}"
    cmd = [args.rockfrag, "portfolio", "scenario", "--inventory", args.inventory, "--rupture", args.rupture,
           "--fragility", args.fragility, "--fields", str(args.fields), "--truncation", "3", "--quiet",
           "--out", os.path.join(d, "rockfrag")]
    if args.vs30:
        cmd += ["--vs30", str(args.vs30)]
    if args.taxonomy:
        cmd += ["--taxonomy", args.taxonomy]
    t0 = time.time()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    rf = time.time() - t0
    print(json.dumps(dict(bridges=len(bridges), fields=args.fields, openquake=oq, rockfrag_s=round(rf, 2),
                          speedup=round(dt / rf, 1) if dt else None)))


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("reference")
    r.add_argument("--out", default=os.path.join(DATA, "openquake_reference.json"))
    r.add_argument("--fields", type=int, default=2000)
    r.add_argument("--seed", type=int, default=42)
    t = sub.add_parser("time")
    t.add_argument("--inventory", required=True)
    t.add_argument("--rupture", default=os.path.join(ROOT, "examples", "portfolio", "hayward_m7.xml"))
    t.add_argument("--fragility", default=os.path.join(ROOT, "examples", "portfolio", "fig21_fragility.xml"))
    t.add_argument("--vs30", type=float)
    t.add_argument("--taxonomy")
    t.add_argument("--fields", type=int, default=2000)
    t.add_argument("--rockfrag", default=os.path.join(ROOT, "target", "release", "rockfrag"))
    a = p.parse_args()
    reference(a) if a.cmd == "reference" else timing(a)


if __name__ == "__main__":
    main()
