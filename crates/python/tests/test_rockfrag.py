"""The `rockfrag` Python package against what it did not compute itself: the `rockfrag`
binary on the same inputs (the same numbers, exactly: both call the same library code,
so any difference is a defect of the binding), numpy reading the same AT2 file, and
pyrotd (0.6.1, frequency-domain oscillator) for the response spectrum."""
import io
import json
import math
import pathlib
import re
import subprocess
import sys
import warnings

import numpy as np
import pandas as pd
import pytest

import rockfrag
from conftest import REPO, SAMPLES, SECTIONS, SUITE

RECORD = SAMPLES / "RSN15_KERN_TAF021.AT2"  # NGA-West2 header, dt 0.01 s, 54 s
NIS = SAMPLES / "NIS090.AT2"  # old PEER header


def read_at2_numpy(path):
    """An AT2 file read with numpy alone: accelerations in g and dt (s)."""
    lines = pathlib.Path(path).read_text(errors="replace").splitlines()
    for i, line in enumerate(lines[:12]):
        m = re.search(r"NPTS\s*=\s*(\d+)\s*,\s*DT\s*=\s*([0-9.Ee+-]+)", line, re.I)
        if m:
            npts, dt = int(m.group(1)), float(m.group(2))
            break
        t = line.split()
        if len(t) >= 2 and t[0].isdigit() and re.fullmatch(r"[0-9.Ee+-]+", t[1]):
            npts, dt = int(t[0]), float(t[1])
            break
    vals = np.array(" ".join(lines[i + 1 :]).split(), dtype=np.float64)
    assert len(vals) == npts
    return vals, dt


def cli_csv(text):
    """The binary's CSV output as pandas reads it: empty cells missing, floats exact."""
    kw = {"keep_default_na": False, "na_values": [""]}
    if int(pd.__version__.split(".")[0]) < 3:
        kw["float_precision"] = "round_trip"
    return pd.read_csv(io.StringIO(text), **kw)


def cell(x):
    return None if x == "" else float(x)


# --------------------------------------------------------------------------- records


def test_read_record_matches_numpy_reading_of_the_file():
    acc_g, dt = read_at2_numpy(RECORD)
    r = rockfrag.read_record(RECORD)
    assert r.npts == len(acc_g) and r.dt == dt and len(r) == r.npts
    # g -> m/s^2 -> g: within one rounding of the file's values.
    np.testing.assert_allclose(r.acc_g, acc_g, rtol=4e-16, atol=0)
    np.testing.assert_array_equal(r.acc_m_s2, acc_g * 9.80665)
    assert r.header["unit"] == "g"
    assert r.name == RECORD.name


def test_ims_of_an_array_equal_ims_of_the_record_read_by_rockfrag():
    for path in (RECORD, NIS):
        acc_g, dt = read_at2_numpy(path)
        a = rockfrag.ims(acc_g, dt)
        b = rockfrag.ims(rockfrag.read_record(path))
        assert a == b, path


def test_record_from_array_round_trips_and_writes_at2(tmp_path):
    acc_g, dt = read_at2_numpy(RECORD)
    r = rockfrag.Record.from_array(acc_g, dt, name="taft")
    assert r.name == "taft" and r.dt == dt
    r.write_at2(tmp_path / "taft.AT2")
    back = rockfrag.read_record(tmp_path / "taft.AT2")
    np.testing.assert_allclose(back.acc_g, acc_g, rtol=5e-10, atol=1e-15)
    assert rockfrag.ims(r.scaled(2.0))["pga_g"] == pytest.approx(2 * rockfrag.ims(r)["pga_g"], rel=1e-15)


def test_embedded_suite_is_the_shipped_files_with_their_metadata():
    suite = rockfrag.embedded_suite()
    assert len(suite) == 100
    sets = {r.header["set"] for r in suite}
    assert sets == {"far-field", "near-field-pulse", "near-field-no-pulse"}
    first = suite[0]
    on_disk = rockfrag.read_record(SUITE / (first.name + ".gz"))
    np.testing.assert_array_equal(first.acc_m_s2, on_disk.acc_m_s2)
    assert first.header["magnitude"] > 5


# --------------------------------------------------------------------------- IMs


def test_ims_of_the_embedded_suite_equal_rockfrag_ims_csv(cli):
    table = cli_csv(cli("ims", "--csv"))
    suite = rockfrag.embedded_suite()
    assert list(table["file"]) == [r.name for r in suite]
    for r, (_, row) in zip(suite, table.iterrows()):
        got = rockfrag.ims(r)
        assert list(got) == list(table.columns[1:])
        for k, v in got.items():
            ref = row[k]
            if v is None:
                assert pd.isna(ref), (r.name, k)
            else:
                assert v == ref, (r.name, k, v, ref)
        assert isinstance(got["npts"], int)


def test_ims_of_files_and_threshold_equal_the_binary(cli):
    text = cli("ims", "--json", "--threshold-g", "0.05", RECORD, NIS)
    ref = json.loads(text)
    for path, obj in zip((RECORD, NIS), ref):
        got = rockfrag.ims(rockfrag.read_record(path), threshold_g=0.05)
        assert obj.pop("file") == str(path)
        assert got == obj


# --------------------------------------------------------------------------- spectra


def test_spectrum_equals_rockfrag_spectrum(cli):
    ref = cli_csv(cli("spectrum", RECORD, "--csv"))
    got = rockfrag.spectrum(rockfrag.read_record(RECORD))
    for k in ("period_s", "sd_m", "psv_m_s", "psa_g"):
        np.testing.assert_array_equal(got[k], ref[k].to_numpy(), err_msg=k)


def test_spectrum_against_pyrotd_within_half_a_percent():
    """pyrotd 0.6.1 (frequency domain, Kottke) on the same record followed by 60 s of
    zeros (its FFT is circular; rockfrag's Nigam-Jennings steps end with the record).
    From 0.3 s to 5 s the two methods agree within 0.2 %; below 0.3 s, at dt = 0.01 s,
    they differ by up to 1 % because pyrotd interpolates the record band-limited and
    Nigam-Jennings piecewise-linearly (resampling the record finer closes the gap),
    so the 0.5 % check starts at 0.3 s."""
    pyrotd = pytest.importorskip("pyrotd")
    periods = np.array([0.3, 0.5, 0.75, 1.0, 1.5, 2.0, 3.0, 4.0, 5.0])
    for path in (RECORD, NIS):
        acc_g, dt = read_at2_numpy(path)
        x = np.concatenate([acc_g, np.zeros(int(60 / dt))])
        got = rockfrag.spectrum(x, dt, periods=periods, zeta=0.05)["psa_g"]
        ref = pyrotd.calc_spec_accels(dt, x, 1 / periods, 0.05)["spec_accel"]
        np.testing.assert_allclose(got, ref, rtol=5e-3, err_msg=str(path))


def test_spectrum_closed_form_of_a_harmonic():
    """Undamped SDOF at rest under a_g = A sin(w t): u(t) = -A / (w_n^2 - w^2)
    (sin(w t) - (w / w_n) sin(w_n t)) (Chopra, Eq. 3.1.6 with zero damping). T_n = 1 s,
    forcing period 2.5 s, 10 s; the peak against the formula on the same grid."""
    dt, w = 0.001, 2 * math.pi / 2.5
    t = np.arange(0, 10.0 + dt / 2, dt)
    acc_g = 0.1 * np.sin(w * t)
    wn = 2 * math.pi / 1.0
    A = 0.1 * 9.80665
    u = -A / (wn**2 - w**2) * (np.sin(w * t) - (w / wn) * np.sin(wn * t))
    got = rockfrag.spectrum(acc_g, dt, periods=[1.0], zeta=0.0)
    assert got["sd_m"][0] == pytest.approx(np.abs(u).max(), rel=2e-4)


# --------------------------------------------------------------------------- synth


def test_synth_equals_rockfrag_synth(cli, tmp_path):
    out = tmp_path / "ff"
    cli("synth", "--model", "far-field", "--magnitude", 6.8, "--rrup-km", 25, "--vs30", 760, "--n", 4,
        "--seed", 3, "--out", out)
    records, table = rockfrag.synth("far-field", 6.8, 25.0, 760.0, n=4, seed=3)
    ref = cli_csv((out / "motions.csv").read_text())
    pd.testing.assert_frame_equal(table, ref, check_exact=True)
    for r, label in zip(records, table["scenario"]):
        r.write_at2(tmp_path / r.name, f"rockfrag synth, {label}")
        assert (tmp_path / r.name).read_bytes() == (out / r.name).read_bytes(), r.name


def test_synth_near_fault_pulse_equals_the_binary(cli, tmp_path):
    out = tmp_path / "nf"
    cli("synth", "--model", "near-fault", "--magnitude", 7.0, "--rrup-km", 8, "--vs30", 400, "--n", 3,
        "--pulse", "yes", "--seed", 9, "--out", out)
    records, table = rockfrag.synth("near-fault", 7.0, 8.0, 400.0, n=3, seed=9, pulse="yes")
    pd.testing.assert_frame_equal(table, cli_csv((out / "motions.csv").read_text()), check_exact=True)
    assert (table["pulse"] == 1).all()


# --------------------------------------------------------------------------- dynamics


@pytest.mark.parametrize("rule", ["contact", "rigid", "udot"])
def test_simulate_rocking_equals_rockfrag_simulate(cli, tmp_path, rule):
    hist = tmp_path / "h.csv"
    ref = json.loads(cli("simulate", "--record", RECORD, "--scale", 2.5, "--omega-n", 9.0, "--zeta", 0.045,
                         "--he", 7.2, "--b", 0.9, "--impact-rule", rule, "--history", hist, "--json"))
    got = rockfrag.simulate_rocking(rockfrag.read_record(RECORD), omega_n=9.0, zeta=0.045, he=7.2, b=0.9,
                                    impact_rule=rule, scale=2.5, history=True)
    h = got.pop("history")
    assert got == ref
    pd.testing.assert_frame_equal(h, cli_csv(hist.read_text()), check_exact=True, check_dtype=False)


def test_simulate_rocking_of_a_numpy_array_equals_the_record(cli):
    acc_g, dt = read_at2_numpy(NIS)
    ref = json.loads(cli("simulate", "--record", NIS, "--omega-n", 12.0, "--zeta", 0.05, "--alpha", 0.12,
                         "--size-r", 8.0, "--json"))
    got = rockfrag.simulate_rocking(acc_g, dt, 12.0, 0.05, alpha=0.12, size_r=8.0)
    assert got == ref
    assert got["class"] in ("full_contact", "rocking", "overturning")


def test_simulate_rocking_with_a_footing_equals_the_binary(cli):
    ref = json.loads(cli("simulate", "--record", RECORD, "--scale", 3, "--omega-n", 8.0, "--zeta", 0.04,
                         "--he", 6.0, "--b", 1.1, "--footing-mass-ratio", 0.3, "--footing-height", 1.2, "--json"))
    got = rockfrag.simulate_rocking(rockfrag.read_record(RECORD), omega_n=8.0, zeta=0.04, he=6.0, b=1.1,
                                    scale=3.0, footing_mass_ratio=0.3, footing_height=1.2)
    assert got == ref


def test_simulate_fixed_base_sdof_equals_the_binary(cli):
    for hyst in ("bilinear", "degrading"):
        ref = json.loads(cli("simulate", "--fixed-base", "--record", RECORD, "--scale", 2, "--omega-n", 7.0,
                             "--zeta", 0.05, "--he", 7.0, "--uy", 0.04, "--post-yield", 0.03,
                             "--hysteresis", hyst, "--json"))
        got = rockfrag.simulate_fixed_base(rockfrag.read_record(RECORD), omega_n=7.0, zeta=0.05, he=7.0,
                                           uy=0.04, post_yield=0.03, hysteresis=hyst, scale=2.0)
        assert got == ref, hyst


def test_simulate_fixed_base_fibre_equals_the_binary(cli):
    section = SECTIONS / "circular_1p5m.ron"
    ref = json.loads(cli("simulate", "--fixed-base", "--column", "fibre", "--section", section, "--height-m", 7.0,
                         "--mass-kg", 4.0e5, "--zeta", 0.05, "--record", NIS, "--scale", 1.5, "--json"))
    got = rockfrag.simulate_fixed_base(rockfrag.read_record(NIS), zeta=0.05, column="fibre", section=section,
                                       height_m=7.0, mass_kg=4.0e5, scale=1.5)
    assert got == ref
    assert got["column"] == "fibre" and got["p_delta"] is True


# --------------------------------------------------------------------------- population, fragility


def test_sample_population_equals_rockfrag_sample(cli):
    ref = cli_csv(cli("sample", "--n", 30, "--seed", 5, "--csv", "--quiet"))
    got = rockfrag.sample_population(n=30, seed=5)
    pd.testing.assert_frame_equal(got, ref, check_exact=True)
    assert len(got) == 30 and list(got.columns[:3]) == ["bridge_id", "fc_mpa", "fy_mpa"]


def test_fragility_equals_rockfrag_fragility(cli):
    ref = cli_csv(cli("fragility", "--csv", "--alpha", 0.2, "--fr", 1.3, "--omega-n", 12, "--cav2", 2.0,
                      "--pgv", "0.05:1.5:20"))
    got = rockfrag.fragility(alpha=0.2, pgv="0.05:1.5:20", fr=1.3, omega_n=12.0, cav2=2.0)
    pd.testing.assert_frame_equal(got, ref, check_exact=True)
    levels = got["pgv_m_s"].to_numpy()
    pd.testing.assert_frame_equal(rockfrag.fragility(alpha=0.2, pgv=levels, fr=1.3, omega_n=12.0, cav2=2.0), got,
                                  check_exact=True)


def test_fragility_defaults_and_monte_carlo_equal_the_binary(cli):
    pd.testing.assert_frame_equal(rockfrag.fragility(), cli_csv(cli("fragility", "--csv")), check_exact=True)
    ref = cli_csv(cli("fragility", "--csv", "--models", "paper_corrected", "--method", "monte-carlo",
                      "--samples", 20000, "--seed", 4, "--pgv", "0.1:1:5"))
    got = rockfrag.fragility("paper_corrected", pgv="0.1:1:5", method="monte-carlo", samples=20000, seed=4)
    pd.testing.assert_frame_equal(got, ref, check_exact=True)


# --------------------------------------------------------------------------- ground-motion models


def test_gmm_equals_rockfrag_gmm_and_pygmm(cli):
    for model in ("bssa14", "ask14"):
        ref = cli_csv(cli("gmm", "--model", model, "--magnitude", 7.5, "--rrup-km", 5, "--rjb-km", 2, "--rx-km", 8,
                          "--vs30", 250, "--ztor-km", 2, "--dip-deg", 45, "--fault", "reverse", "--csv"))
        got = rockfrag.gmm(model, 7.5, 5.0, 250.0, rjb_km=2.0, rx_km=8.0, ztor_km=2.0, dip_deg=45.0, fault="reverse")
        pd.testing.assert_frame_equal(got, ref, check_exact=True)
        assert list(got["im"][:2]) == ["pga", "pgv"] and len(got) == 24
    # pygmm 0.8.0's value (tests/data/gmm_pygmm.json, scenario 4, ASK14 PGV, hanging wall).
    ref = json.loads((REPO / "tests" / "data" / "gmm_pygmm.json").read_text())["scenarios"][3]["models"]["ASK14"]
    got = rockfrag.gmm("ask14", 7.5, 5.0, 250.0, [], rjb_km=2.0, rx_km=8.0, ztor_km=2.0, dip_deg=45.0, fault="reverse")
    assert got["median"][1] == pytest.approx(ref["pgv_m_s"], rel=1e-9)
    assert got["ln_std"][1] == pytest.approx(ref["ln_std_pgv"], rel=1e-9)


def test_conditional_spectrum_equals_the_reference():
    ref = json.loads((REPO / "tests" / "data" / "cms_reference.json").read_text())
    got = rockfrag.conditional_spectrum("bssa14", 7.0, 15.0, 600.0, 1.0, 1.5, ref["periods_s"])
    assert list(got.columns) == ["period_s", "mean_ln_sa_g", "sd_ln_sa"]
    np.testing.assert_allclose(got["mean_ln_sa_g"], ref["mean_ln_sa_g"], rtol=0, atol=1e-12)
    np.testing.assert_allclose(got["sd_ln_sa"], ref["sd_ln_sa"], rtol=0, atol=1e-12)


def test_calibrated_synth_equals_the_binary(cli, tmp_path):
    out = tmp_path / "cal"
    cli("synth", "--model", "far-field", "--magnitude", 7.5, "--rrup-km", 30, "--vs30", 750, "--n", 3, "--seed", 5,
        "--calibrate", "bssa14", "--out", out)
    ref = cli_csv((out / "motions.csv").read_text())
    records, got = rockfrag.synth("far-field", 7.5, 30.0, 750.0, n=3, seed=5, calibrate="bssa14")
    pd.testing.assert_frame_equal(got, ref, check_exact=True)
    assert (got["arias_calibration"] > 1.5).all()
    with pytest.raises(ValueError, match="far-field model only"):
        rockfrag.synth("near-fault", 7.0, 10.0, 400.0, n=1, calibrate="bssa14")


def test_gmm_bad_input_raises_value_error():
    with pytest.raises(ValueError, match="known are bssa14, ask14"):
        rockfrag.gmm("cb14", 7.0, 20.0, 760.0)
    with pytest.raises(ValueError, match="180-1000"):
        rockfrag.gmm("ask14", 7.0, 20.0, 1200.0)
    with pytest.raises(ValueError, match="outside BSSA14's table"):
        rockfrag.gmm("bssa14", 7.0, 20.0, 760.0, [20.0])
    with pytest.raises(ValueError, match="unknown fault"):
        rockfrag.conditional_spectrum("bssa14", 7.0, 20.0, 760.0, 1.0, fault="thrust")


# --------------------------------------------------------------------------- whole studies


SMALL_STUDY = {
    "n_bridges": 30,
    "motions": "FemaP695",
    "scale_groups": [{"count": 44, "low": 0.8, "high": 1.2}, {"count": 16, "low": 1.25, "high": 2.5}],
    "compare_impact_rules": False,
    "asbuilt": "Sdof",
    "compare_asbuilt": False,
    "bootstrap": 20,
    "weight_factors": [0.5, 1.0, 2.0],
    "direct": None,
}


def test_study_equals_rockfrag_study(cli, tmp_path):
    study = rockfrag.Study(SMALL_STUDY)
    assert study.config["n_bridges"] == 30
    cfg = tmp_path / "small.ron"
    cfg.write_text(study.to_ron())
    cli("study", "--config", cfg, "--out", tmp_path / "cli", "--quiet")
    res = study.run(tmp_path / "py", progress=False)
    for name in ("cases.csv", "motions.csv", "summary.json", "report.md", "models.ron", "fragility.csv"):
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    assert len(res.cases) == 60 and res.failures == 0
    assert res.summary == json.loads((tmp_path / "cli" / "summary.json").read_text())
    assert pathlib.Path(res.report_path).name == "report.md"
    assert len(res.motions) > 0
    pd.testing.assert_frame_equal(rockfrag.read_cases(tmp_path / "cli" / "cases.csv"), res.cases, check_exact=True)
    # A RON file gives the same study as the dict.
    assert rockfrag.Study(cfg).to_ron() == study.to_ron()
    # cases_only stops at the table.
    only = study.run(tmp_path / "only", progress=False, cases_only=True)
    assert only.summary is None and only.report_path is None
    assert (tmp_path / "only" / "cases.csv").read_bytes() == (tmp_path / "cli" / "cases.csv").read_bytes()


ASSESS = ["--bridge", "fig21", "--motions", "fema-p695", "--records", "4", "--stripes", "pgv:0.2:1.5:3",
          "--alphas", "pi/20:pi/10:2", "--asbuilt", "sdof", "--bootstrap", "10", "--export", "nrml", "--quiet"]


def test_assess_equals_rockfrag_assess(cli, tmp_path):
    d = rockfrag.assess(tmp_path / "py", records=4, stripes="pgv:0.2:1.5:3", alphas="pi/20:pi/10:2",
                        asbuilt="sdof", bootstrap=10, export=["nrml"])
    cli("assess", *ASSESS, "--out", tmp_path / "cli")
    for name in ("assess.csv", "curves.csv", "decision.json", "fragility.xml", "report.md"):
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    assert d["bridge"] == "fig21"
    assert set(d["design_answer"]) == {"admissible", "paper_reading", "risk_optimal_alpha"}
    assert len(d["binding"]) == 2
    with pytest.raises(ValueError, match="outside \\(0, pi/4\\)"):
        rockfrag.assess(tmp_path / "bad", alphas="0.1:1.0:3")
    assert not (tmp_path / "bad").exists()


EXAMPLES = pathlib.Path(REPO) / "examples" / "portfolio"


def test_assess_site_equals_rockfrag_assess_site(cli, tmp_path):
    args = dict(site="-122.1859,37.7165", rupture=str(EXAMPLES / "hayward_m7.xml"), stripes="pgv:0.3:1.0:2",
                per_stripe=6, alphas="pi/12:pi/8:2", asbuilt="sdof", bootstrap=10, site_compare="none")
    d = rockfrag.assess(tmp_path / "py", **args)
    cli("assess", "--site=" + args["site"], "--rupture", args["rupture"], "--stripes", args["stripes"],
        "--per-stripe", "6", "--alphas", args["alphas"], "--asbuilt", "sdof", "--bootstrap", "10",
        "--site-compare", "none", "--quiet", "--out", tmp_path / "cli")
    for name in ("stripes.csv", "targets.csv", "decision.json", "site.md"):
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    site = json.loads((tmp_path / "py" / "site.json").read_text())["site"]
    assert len(site["selections"]) == 2 and all(len(s["picks"]) == 6 for s in site["selections"])
    assert set(d["design_answer"]) == {"admissible", "paper_reading", "risk_optimal_alpha"}
    with pytest.raises(ValueError, match="--rupture FILE"):
        rockfrag.assess(tmp_path / "bad", site="-122.2,37.7")
    assert not (tmp_path / "bad").exists()


def test_portfolio_scenario_equals_rockfrag_portfolio(cli, tmp_path):
    args = dict(inventory=EXAMPLES / "bayarea_inventory.csv", rupture=EXAMPLES / "hayward_m7.xml",
                fragility=[EXAMPLES / "fig21_fragility.xml"], retrofit=EXAMPLES / "retrofit_pre1971.csv",
                fields=256)
    s = rockfrag.portfolio_scenario(tmp_path / "py", **args)
    cli("portfolio", "scenario", "--inventory", args["inventory"], "--rupture", args["rupture"],
        "--fragility", args["fragility"][0], "--retrofit", args["retrofit"], "--fields", "256",
        "--quiet", "--out", tmp_path / "cli")
    for name in ("damage_by_bridge.csv", "damage_by_event.csv", "retrofit/damage_by_event.csv", "map.svg"):
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    assert s["limit_states"] == ["ds1", "ds2", "ds3", "ds4"]
    assert s["retrofit"]["bridges_at_or_beyond"]["ds3"]["mean"] < s["as_built"]["bridges_at_or_beyond"]["ds3"]["mean"]
    with pytest.raises(ValueError, match="--fields 0"):
        rockfrag.portfolio_scenario(tmp_path / "bad", **{**args, "fields": 0})
    assert not (tmp_path / "bad").exists()
    r = rockfrag.portfolio_risk(tmp_path / "risk", EXAMPLES / "ruptures.csv", args["inventory"],
                                args["fragility"], fields=128)
    assert r["expected_annual_loss"][0] > 0


def test_read_cases_refuses_a_malformed_cell(tmp_path):
    res = rockfrag.Study(SMALL_STUDY).run(tmp_path / "s", progress=False, cases_only=True)
    text = (tmp_path / "s" / "cases.csv").read_text().splitlines()
    header = text[0].split(",")
    row = text[3].split(",")
    row[header.index("pgv_m_s")] = "fast"
    text[3] = ",".join(row)
    bad = tmp_path / "bad.csv"
    bad.write_text("\n".join(text) + "\n")
    with pytest.raises(ValueError, match="pgv_m_s"):
        rockfrag.read_cases(bad)
    assert res.failures == 0


# --------------------------------------------------------------------------- bad input


@pytest.mark.parametrize(
    "call, exc, words",
    [
        (lambda: rockfrag.ims(np.array([0.0, np.nan, 0.1]), 0.01), ValueError, "sample 1 is not finite"),
        (lambda: rockfrag.ims(np.zeros(100), -0.01), ValueError, "dt_s = -0.01"),
        (lambda: rockfrag.ims(np.zeros(100), 0.0), ValueError, "dt_s = 0"),
        (lambda: rockfrag.ims(np.zeros((10, 3)), 0.01), ValueError, "one-dimensional, got shape (10, 3)"),
        (lambda: rockfrag.ims(np.array(["a", "b"]), 0.01), TypeError, "real numbers"),
        (lambda: rockfrag.ims(np.zeros(10, dtype=complex), 0.01), TypeError, "complex128"),
        (lambda: rockfrag.ims(np.zeros(10)), TypeError, "give its time step dt"),
        (lambda: rockfrag.ims(np.zeros(1), 0.01), ValueError, "at least 2 samples"),
        (lambda: rockfrag.spectrum(np.zeros(10), 0.01, periods=[1.0, -1.0]), ValueError, "period"),
        (lambda: rockfrag.spectrum(np.zeros(10), 0.01, zeta=1.5), ValueError, "damping"),
        (lambda: rockfrag.read_record("/no/such/file.AT2"), FileNotFoundError, "/no/such/file.AT2"),
        (lambda: rockfrag.read_record(SAMPLES / "SOURCES.md"), ValueError, "SOURCES.md"),
        (lambda: rockfrag.synth("mid-field", 7.0, 20.0, 760.0), ValueError, "far-field or near-fault"),
        (lambda: rockfrag.synth("far-field", 9.5, 20.0, 760.0), ValueError, "magnitude"),
        (lambda: rockfrag.synth("far-field", 7.0, 20.0, 760.0, n=0), ValueError, "at least 1"),
        (lambda: rockfrag.synth("far-field", 7.0, 20.0, 760.0, fault="normal"), ValueError, "strike-slip"),
        (lambda: rockfrag.simulate_rocking(np.zeros(100), 0.01, 10.0, 0.05, 7.0, 1.0, impact_rule="soft"),
         ValueError, "impact_rule"),
        (lambda: rockfrag.simulate_rocking(np.zeros(100), 0.01, 10.0, 0.05, 7.0, -1.0), ValueError, "b"),
        (lambda: rockfrag.simulate_rocking(np.zeros(100), 0.01, 10.0, 0.05), TypeError, "he and b"),
        (lambda: rockfrag.simulate_rocking(np.zeros(100), 0.01, zeta=0.05, he=7.0, b=1.0), TypeError, "omega_n"),
        (lambda: rockfrag.simulate_fixed_base(np.zeros(100), 0.01, 10.0, 0.05, 7.0, 0.05, 0.05, column="truss"),
         ValueError, "sdof or fibre"),
        (lambda: rockfrag.simulate_fixed_base(np.zeros(100), 0.01, zeta=0.05, column="fibre",
                                              section="/no/section.ron", height_m=7.0, mass_kg=1e5),
         FileNotFoundError, "/no/section.ron"),
        (lambda: rockfrag.sample_population(n=0), ValueError, "n"),
        (lambda: rockfrag.fragility(models="nope"), ValueError, "paper-corrected"),
        (lambda: rockfrag.fragility(pgv="0.1:1"), ValueError, "FROM:TO:N"),
        (lambda: rockfrag.fragility(method="exact"), ValueError, "monte-carlo"),
        (lambda: rockfrag.Study({"n_bridge": 3}), ValueError, "unknown configuration key \"n_bridge\""),
        (lambda: rockfrag.Study({"n_bridges": 0}), ValueError, "n_bridges"),
        (lambda: rockfrag.Study({"motions": "Everything"}), ValueError, "Everything"),
        (lambda: rockfrag.Study("/no/study.ron"), FileNotFoundError, "/no/study.ron"),
        (lambda: rockfrag.Study(42), TypeError, "RON file or a dict"),
        (lambda: rockfrag.read_cases("/no/cases.csv"), FileNotFoundError, "/no/cases.csv"),
    ],
)
def test_bad_input_raises_the_right_exception_with_a_clear_message(call, exc, words):
    with pytest.raises(exc) as e:
        call()
    assert words in str(e.value), str(e.value)


def test_a_panic_becomes_runtime_error():
    with pytest.raises(RuntimeError, match="internal error.*boom"):
        rockfrag._panic("boom")


def test_lists_and_integer_arrays_are_accepted_as_arrays():
    acc = [0.0, 0.1, -0.2, 0.05, 0.0] * 40
    a = rockfrag.ims(acc, 0.01)
    b = rockfrag.ims(np.array(acc), 0.01)
    assert a == b
    ints = rockfrag.spectrum(np.arange(200) % 3 - 1, 0.01, periods=[0.5])
    floats = rockfrag.spectrum((np.arange(200) % 3 - 1).astype(float), 0.01, periods=[0.5])
    assert ints["sd_m"][0] == floats["sd_m"][0]
    # A strided view is converted, not misread.
    x = np.repeat(np.array(acc), 2)[::2]
    assert rockfrag.ims(x, 0.01) == a


def test_coarse_sampling_warns():
    t = np.arange(0, 10, 0.05)
    acc = 0.3 * np.sin(2 * np.pi * t)
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        out = rockfrag.simulate_rocking(acc, 0.05, 40.0, 0.05, 7.0, 1.0)
    assert out["coarse_sampling"] is True
    assert any("coarser than T_n / 10" in str(x.message) for x in w)


def test_the_worked_example_runs(tmp_path):
    """docs/python_example.py, as a user would run it (matplotlib, Agg backend)."""
    pytest.importorskip("matplotlib")
    script = REPO / "docs" / "python_example.py"
    p = subprocess.run([sys.executable, str(script), str(tmp_path)], capture_output=True, text=True,
                       env={"MPLBACKEND": "Agg", "PATH": "/usr/bin:/bin"})
    assert p.returncode == 0, p.stderr
    png = tmp_path / "python_example.png"
    assert png.exists() and png.stat().st_size > 20_000
    assert "overturning" in p.stdout


def test_long_calls_release_the_gil():
    """A spectrum of 1000 periods on a 100 000-sample record (about 0.4 s) in a
    thread: with the GIL released the main thread keeps running Python meanwhile; held,
    it could not run one bytecode until the call returned."""
    import threading

    rng = np.random.default_rng(1)
    acc = rng.normal(0, 0.1, 100_000)
    periods = np.geomspace(0.05, 5.0, 1000)
    done = threading.Event()

    def work():
        rockfrag.spectrum(acc, 0.005, periods=periods)
        done.set()

    t = threading.Thread(target=work)
    t.start()
    spins = 0
    while not done.is_set():
        spins += 1
    t.join()
    assert spins > 10_000, spins
