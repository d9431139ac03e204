#!/usr/bin/env python3
"""A 4-shard rockfrag study on a local HyperQueue cluster (issue 13), run by .ci/run.

1. The unsharded study of a small configuration (300 cases on the FEMA P695 records).
2. `rockfrag study --plan hyperqueue --shards 4` writes the plan; its hq_submit.py runs
   the shards on a LocalCluster of two workers (the `hyperqueue` package from PyPI,
   whose workers run inside the script's process) and merges them.
3. While the shards run, this test kills the process of one shard (SIGKILL) once its
   partial table holds some of its cases, which is what a lost node looks like to the
   shard; the plan resubmits it with --resume, which continues from those rows.
4. cases.csv, summary.json and report.md must equal the unsharded run's byte for byte.
5. Issue 31: `rockfrag portfolio scenario --plan hyperqueue --shards 3` on the Bay Area
   example (512 fields, with the retrofit), run by its hq_submit.py on a LocalCluster;
   the merged outputs must equal one process's byte for byte.
6. Issue 40: `rockfrag portfolio assess --plan hyperqueue` of 3 bridges of the Bay Area
   example (reduced records and stripes) on a LocalCluster, merged into the design's
   fragility file and designs; one task rerun by hand gives the same bytes, and the
   optimiser reruns on the merged files against the surrogate run's choice.

The cluster, its server directory and every file are removed on every exit path.
Usage: test_hq.py PATH/TO/rockfrag
"""
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time

EXE = os.path.abspath(sys.argv[1])


def config_text():
    text = subprocess.run([EXE, "study", "--print-default-config"], check=True, capture_output=True, text=True).stdout
    for a, b in [
        ("n_bridges: 320", "n_bridges: 150"),
        (
            "scale_groups: [(count: 456, low: 0.8, high: 1.2), (count: 184, low: 1.25, high: 2.5)]",
            "scale_groups: [(count: 100, low: 0.8, high: 1.2), (count: 200, low: 1.25, high: 2.5)]",
        ),
        ("motions: PaperLike(near_fault: 600, far_field: 600, embedded: true, seed: 20201215)", "motions: FemaP695"),
        ("bootstrap: 500", "bootstrap: 20"),
        ("mc_samples: 1000000", "mc_samples: 10000"),
        # The direct check of the Fig. 21 bridge is no part of sharding (it runs once, in
        # the merge's analysis) and takes minutes in a debug build.
        (
            'direct: Some(DirectCheck(records: 100, stripes: "pgv:0.1:2.0:10", alphas: "pi/30:pi/8:8", bootstrap: 200, seed: 21))',
            "direct: None",
        ),
        # The rocking column's sensitivity rows are no part of sharding either.
        ("column_sensitivity: [FibreInitial, Caltrans]", "column_sensitivity: []"),
    ]:
        assert a in text, a
        text = text.replace(a, b)
    return text


def killer(stop, killed, partial):
    """Kills the first running `--shard 1/4` process once its partial table holds at
    least one case (so that the resubmitted shard resumes from rows on disk)."""
    while not stop.is_set() and not killed:
        try:
            with open(partial) as f:
                rows = sum(1 for _ in f) - 1
        except FileNotFoundError:
            rows = 0
        if rows >= 1:
            out = subprocess.run(["pgrep", "-f", "--", "--shard 1/4"], capture_output=True, text=True).stdout.split()
            for pid in out:
                if int(pid) != os.getpid():
                    try:
                        os.kill(int(pid), signal.SIGKILL)
                        killed.append((int(pid), rows))
                    except ProcessLookupError:
                        pass
                    break
        time.sleep(0.005)


def main():
    root = tempfile.mkdtemp(prefix="rockfrag-hq-")
    try:
        cfg = os.path.join(root, "c.ron")
        with open(cfg, "w") as f:
            f.write(config_text())
        full = os.path.join(root, "full")
        subprocess.run([EXE, "study", "--quiet", "--config", cfg, "--out", full], check=True)
        hq = os.path.join(root, "hq")
        subprocess.run([EXE, "study", "--config", cfg, "--out", hq, "--plan", "hyperqueue", "--shards", "4"], check=True)
        stop, killed = threading.Event(), []
        partial = os.path.join(hq, "shards", "1-of-4.partial.csv")
        t = threading.Thread(target=killer, args=(stop, killed, partial), daemon=True)
        t.start()
        env = dict(os.environ, TMPDIR=root)
        r = subprocess.run(
            [sys.executable, os.path.join(hq, "plan", "hq_submit.py"), "--workers", "2", "--retries", "2"],
            env=env,
            capture_output=True,
            text=True,
            timeout=900,
        )
        stop.set()
        t.join()
        sys.stderr.write(r.stderr[-3000:])
        assert r.returncode == 0, f"the plan failed ({r.returncode})"
        assert killed, "shard 1 was never seen running with cases on disk, so nothing was killed"
        pid, rows = killed[0]
        assert 1 <= rows < 75, f"shard 1 was killed with {rows} of its 75 cases on disk"
        assert "resubmitting" in r.stderr, "the killed shard was not resubmitted"
        for name in ["cases.csv", "summary.json", "report.md", "motions.csv"]:
            a = open(os.path.join(full, name), "rb").read()
            b = open(os.path.join(hq, name), "rb").read()
            assert a == b, f"{name} of the HyperQueue run differs from the unsharded run's"
        n = sum(1 for _ in open(os.path.join(hq, "cases.csv"))) - 1
        print(f"hyperqueue: 4 shards, {n} cases, shard 1 killed (pid {pid}) with {rows} cases on disk, resumed; merge byte-identical")
        portfolio(root)
        network(root)
    finally:
        shutil.rmtree(root, ignore_errors=True)


def portfolio(root):
    ex = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "examples", "portfolio")
    args = ["portfolio", "scenario", "--quiet", "--inventory", os.path.join(ex, "bayarea_inventory.csv"),
            "--rupture", os.path.join(ex, "hayward_m7.xml"), "--fragility", os.path.join(ex, "fig21_fragility.xml"),
            "--retrofit", os.path.join(ex, "retrofit_pre1971.csv"), "--fields", "512"]
    one = os.path.join(root, "pf-one")
    subprocess.run([EXE, *args, "--out", one], check=True, stdout=subprocess.DEVNULL)
    hq = os.path.join(root, "pf-hq")
    subprocess.run([EXE, *args, "--out", hq, "--plan", "hyperqueue", "--shards", "3"], check=True)
    r = subprocess.run([sys.executable, os.path.join(hq, "plan", "hq_submit.py"), "--workers", "2"],
                       env=dict(os.environ, TMPDIR=root), capture_output=True, text=True, timeout=600)
    sys.stderr.write(r.stderr[-2000:])
    assert r.returncode == 0, f"the portfolio plan failed ({r.returncode})"
    assert len([f for f in os.listdir(os.path.join(hq, "shards")) if f.endswith(".json")]) == 3
    for name in ["damage_by_bridge.csv", "damage_by_event.csv", "summary.json", "comparison.csv",
                 "retrofit/damage_by_bridge.csv", "map.svg"]:
        a = open(os.path.join(one, name), "rb").read()
        b = open(os.path.join(hq, name), "rb").read()
        assert a == b, f"portfolio {name} of the HyperQueue run differs from one process's"
    print("hyperqueue: portfolio, 3 shards of 512 fields merged; byte-identical to one process")


def network(root):
    ex = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "examples", "portfolio")
    lines = open(os.path.join(ex, "bayarea_inventory.csv")).read().splitlines()
    keep = [l for l in lines if l.startswith("#")] + [l for l in lines if not l.startswith("#")][:201]
    inv = os.path.join(root, "inv200.csv")
    open(inv, "w").write("\n".join(keep) + "\n")
    rup = os.path.join(ex, "ruptures.csv")
    design = os.path.join(root, "net")
    subprocess.run([EXE, "portfolio", "fragility", "--inventory", inv, "--ruptures", rup, "--samples", "4", "--out", design],
                   check=True, stdout=subprocess.DEVNULL)
    rows = [l.split(",") for l in open(os.path.join(design, "designs.csv")).read().splitlines()[1:]]
    ids = [r[0] for r in rows if r[1] == "true" and r[6]][:3]
    ids += [r[0] for r in rows if r[1] == "true" and r[0] not in ids][: 3 - len(ids)]
    assert len(ids) == 3, ids
    chosen = os.path.join(root, "chosen.csv")
    open(chosen, "w").write("id\n" + "\n".join(ids) + "\n")
    plan = os.path.join(root, "net-hq")
    args = ["--records", "6", "--stripes", "pgv:0.3:1.2:2", "--bootstrap", "0"]
    subprocess.run([EXE, "portfolio", "assess", "--design", design, "--bridges", chosen, "--plan", "hyperqueue",
                    "--out", plan, "--"] + args, check=True)
    r = subprocess.run([sys.executable, os.path.join(plan, "plan", "hq_submit.py"), "--workers", "2"],
                       env=dict(os.environ, TMPDIR=root), capture_output=True, text=True, timeout=600)
    sys.stderr.write(r.stderr[-2000:])
    assert r.returncode == 0, f"the network assess plan failed ({r.returncode})"
    merged = open(os.path.join(plan, "merged.csv")).read().splitlines()[1:]
    assert {m.split(",")[0] for m in merged} == set(ids), merged[:3]
    designs = open(os.path.join(plan, "designs.csv")).read()
    assert designs.count("direct simulation (rockfrag portfolio assess)") == 3
    # One task again by hand: the same bytes.
    again = os.path.join(root, "again")
    subprocess.run([EXE, "assess", "--quiet", "--bridge", os.path.join(plan, "bridges", ids[0] + ".ron"), "--hazard",
                    os.path.join(plan, "bridges", ids[0] + "_hazard.csv"), "--export", "nrml", "--out", again] + args,
                   check=True, capture_output=True)
    a = open(os.path.join(again, "fragility.xml"), "rb").read()
    b = open(os.path.join(plan, "runs", ids[0], "fragility.xml"), "rb").read()
    assert a == b, "the HyperQueue task's assessment differs from the same assessment run by hand"
    common = ["portfolio", "optimise", "--inventory", os.path.join(design, "inventory.csv"), "--ruptures", rup,
              "--budget", "2e6,5e6", "--fields", "256"]
    s1 = os.path.join(root, "opt-s")
    subprocess.run([EXE] + common + ["--fragility", os.path.join(design, "fragility.xml"), "--designs",
                   os.path.join(design, "designs.csv"), "--out", s1], check=True, stdout=subprocess.DEVNULL)
    out = subprocess.run([EXE] + common + ["--fragility", os.path.join(plan, "fragility.xml"), "--designs",
                         os.path.join(plan, "designs.csv"), "--out", os.path.join(root, "opt-d"), "--compare", s1],
                         check=True, capture_output=True, text=True).stdout
    assert "against the earlier choice" in out, out
    print(f"hyperqueue: portfolio assess of {len(ids)} bridges merged ({len(merged)} state medians); rerun by hand byte-identical; optimiser rerun")


if __name__ == "__main__":
    main()
