//! The motion set made once: a simulated (paper-like) set is stored in the study
//! directory and reused by a re-run, a resume, `--motions-only`, every shard and the
//! merge, with byte-identical cases tables; a changed motion configuration or a corrupt
//! file is rebuilt. "Not rebuilt" is checked by the file's modification time and inode
//! (a rebuild writes a new file and renames it over the old one).
use rockfrag_sampling::ScaleGroup;
use rockfrag_study::StudyConfig;
use rockfrag_study::motion_set::MotionSource;
use rockfrag_study::run::motion_store::{STORE_FILE, decode, motion_hash};
use std::os::unix::fs::MetadataExt;
use std::path::{Path, PathBuf};
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_rockfrag");

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rockfrag-store-{}-{name}", std::process::id()));
    std::fs::remove_dir_all(&d).ok();
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn config(seed: u64) -> StudyConfig {
    let mut c = StudyConfig::default_study();
    c.n_bridges = 12;
    c.direct = None;
    c.decision_cases = None;
    c.scale_groups = vec![ScaleGroup { count: 18, low: 0.8, high: 1.2 }, ScaleGroup { count: 6, low: 1.25, high: 2.5 }];
    c.compare_impact_rules = false;
    c.motions = MotionSource::PaperLike { near_fault: 40, far_field: 40, embedded: true, seed };
    c
}

fn write_config(dir: &Path, c: &StudyConfig, name: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, rockfrag_study::config_ron(c).unwrap()).unwrap();
    p
}

/// Runs the binary with the motion-set cache off (these tests are about the directory's
/// own file), or in `cache` with [`run_cached`].
fn run(args: &[&str]) -> String {
    run_cached(args, Path::new(""))
}

fn run_cached(args: &[&str], cache: &Path) -> String {
    let o =
        Command::new(BIN).args(args).env("RAYON_NUM_THREADS", "2").env("ROCKFRAG_CACHE_DIR", cache).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr).to_string();
    assert!(o.status.success(), "rockfrag {args:?}: {err}");
    assert!(!err.contains("panicked"), "{err}");
    err
}

/// (modification time in ns, inode) of the stored set.
fn stamp(dir: &Path) -> (i128, u64) {
    let m = std::fs::metadata(dir.join(STORE_FILE)).unwrap();
    (m.mtime() as i128 * 1_000_000_000 + m.mtime_nsec() as i128, m.ino())
}

fn stored_hash(dir: &Path) -> String {
    decode(&std::fs::read(dir.join(STORE_FILE)).unwrap()).unwrap().0
}

#[test]
fn the_motion_set_is_built_once_and_reused() {
    let d = tmp("once");
    let c = config(20201215);
    let cfg = write_config(&d, &c, "c.ron");
    let cs = cfg.to_str().unwrap();
    let (a, b) = (d.join("a"), d.join("b"));
    let (as_, bs) = (a.to_str().unwrap(), b.to_str().unwrap());
    let n_motions = c.n_bridges * c.motions_per_bridge;
    let want_hash = motion_hash(&c.motions, c.scale_groups[0].count, n_motions).unwrap();

    // First run: built and stored under this configuration's motion hash.
    let e = run(&["study", "--cases-only", "--config", cs, "--out", as_]);
    assert!(e.contains("motion set built and stored"), "{e}");
    assert_eq!(stored_hash(&a), want_hash);
    let cases = std::fs::read(a.join("cases.csv")).unwrap();
    let motions = std::fs::read(a.join("motions.csv")).unwrap();
    let s0 = stamp(&a);

    // A re-run and a resume read it: same bytes, file untouched.
    let e = run(&["study", "--cases-only", "--config", cs, "--out", as_]);
    assert!(e.contains("motion set read from"), "{e}");
    assert_eq!(std::fs::read(a.join("cases.csv")).unwrap(), cases);
    assert_eq!(std::fs::read(a.join("motions.csv")).unwrap(), motions);
    std::fs::rename(a.join("cases.csv"), a.join("cases.partial.csv")).unwrap();
    let mut partial = std::fs::read_to_string(a.join("cases.partial.csv")).unwrap();
    partial.truncate(partial.len() / 2);
    std::fs::write(a.join("cases.partial.csv"), partial).unwrap();
    let e = run(&["study", "--cases-only", "--resume", "--config", cs, "--out", as_]);
    assert!(e.contains("motion set read from"), "{e}");
    assert_eq!(std::fs::read(a.join("cases.csv")).unwrap(), cases, "a resumed run");
    assert_eq!(stamp(&a), s0, "the stored set was rewritten");

    // A 4-shard study: the set built once by --motions-only, read by every shard and
    // the merge; the merged table equals the unsharded one.
    let e = run(&["study", "--motions-only", "--config", cs, "--out", bs]);
    assert!(e.contains("motion set built and stored"), "{e}");
    let s1 = stamp(&b);
    for k in 0..4 {
        run(&["study", "--quiet", "--config", cs, "--out", bs, "--shard", &format!("{k}/4")]);
    }
    run(&["merge", "--quiet", "--cases-only", bs]);
    assert_eq!(stamp(&b), s1, "a shard or the merge rebuilt the set");
    assert_eq!(std::fs::read(b.join("cases.csv")).unwrap(), cases, "the merged table");
    assert_eq!(std::fs::read(b.join("motions.csv")).unwrap(), motions);
    assert_eq!(std::fs::read(b.join(STORE_FILE)).unwrap(), std::fs::read(a.join(STORE_FILE)).unwrap());

    // A changed motion configuration (another pool seed) is detected and rebuilt (the
    // directory's study replaced on purpose: --overwrite).
    let c2 = config(7);
    let cfg2 = write_config(&d, &c2, "c2.ron");
    let e = run(&["study", "--cases-only", "--overwrite", "--config", cfg2.to_str().unwrap(), "--out", as_]);
    assert!(e.contains("motion set rebuilt") && e.contains("another motion configuration"), "{e}");
    assert_eq!(stored_hash(&a), motion_hash(&c2.motions, 18, n_motions).unwrap());
    assert_ne!(std::fs::read(a.join("cases.csv")).unwrap(), cases);

    // A change outside the motion part (the design seed) keeps the set.
    let mut c3 = config(7);
    c3.design_seed += 1;
    let cfg3 = write_config(&d, &c3, "c3.ron");
    let s2 = stamp(&a);
    let e = run(&["study", "--cases-only", "--overwrite", "--config", cfg3.to_str().unwrap(), "--out", as_]);
    assert!(e.contains("motion set read from"), "{e}");
    assert_eq!(stamp(&a), s2);

    // A corrupt (truncated) file is rebuilt, with the file named, and the study is the
    // original one again.
    let bytes = std::fs::read(b.join(STORE_FILE)).unwrap();
    std::fs::write(b.join(STORE_FILE), &bytes[..bytes.len() / 3]).unwrap();
    let e = run(&["study", "--cases-only", "--config", cs, "--out", bs]);
    assert!(e.contains("motion set rebuilt") && e.contains("unreadable") && e.contains(STORE_FILE), "{e}");
    assert_eq!(std::fs::read(b.join(STORE_FILE)).unwrap(), bytes);
    assert_eq!(std::fs::read(b.join("cases.csv")).unwrap(), cases);
    // No temporary file is left behind.
    for dir in [&a, &b] {
        let names: Vec<String> =
            std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
        assert!(!names.iter().any(|n| n.contains(".tmp")), "{names:?}");
    }
    std::fs::remove_dir_all(&d).ok();
}

/// Recorded motion sets are not stored (their files exist already).
#[test]
fn recorded_sets_are_not_stored() {
    let d = tmp("recorded");
    let mut c = config(1);
    c.motions = MotionSource::FemaP695;
    let cfg = write_config(&d, &c, "c.ron");
    let o = d.join("o");
    let e = run(&["study", "--cases-only", "--config", cfg.to_str().unwrap(), "--out", o.to_str().unwrap()]);
    assert!(e.contains("recorded motions are not stored"), "{e}");
    assert!(!o.join(STORE_FILE).exists());
    std::fs::remove_dir_all(&d).ok();
}

/// The motion-set cache: a set built in one directory is put in the cache, and a study
/// in a new directory copies it from there (the same bytes, the same cases) instead of
/// simulating it; a corrupt cached file is rebuilt and replaced; a stale directory file
/// is rebuilt, not taken from the cache.
#[test]
fn the_cache_serves_a_new_directory_with_the_same_bytes() {
    let d = tmp("cache");
    let cache = d.join("cache");
    let c = config(424242);
    let cfg = write_config(&d, &c, "c.ron");
    let cs = cfg.to_str().unwrap();
    let n_motions = c.n_bridges * c.motions_per_bridge;
    let hash = motion_hash(&c.motions, c.scale_groups[0].count, n_motions).unwrap();
    let cached = cache.join("motion-sets").join(format!("{hash}.bin.gz"));
    let (a, b) = (d.join("a"), d.join("b"));
    let e = run_cached(&["study", "--cases-only", "--config", cs, "--out", a.to_str().unwrap()], &cache);
    assert!(e.contains("motion set built and stored"), "{e}");
    assert_eq!(std::fs::read(&cached).unwrap(), std::fs::read(a.join(STORE_FILE)).unwrap());
    let e = run_cached(&["study", "--cases-only", "--config", cs, "--out", b.to_str().unwrap()], &cache);
    assert!(e.contains("motion set read from the cache") && e.contains(&hash), "{e}");
    assert_eq!(std::fs::read(b.join(STORE_FILE)).unwrap(), std::fs::read(a.join(STORE_FILE)).unwrap());
    assert_eq!(std::fs::read(b.join("cases.csv")).unwrap(), std::fs::read(a.join("cases.csv")).unwrap());
    // A corrupt cached file is not used: the set is rebuilt and the cache mended.
    let good = std::fs::read(&cached).unwrap();
    std::fs::write(&cached, &good[..good.len() / 2]).unwrap();
    let c2 = d.join("c2");
    let e = run_cached(&["study", "--cases-only", "--config", cs, "--out", c2.to_str().unwrap()], &cache);
    assert!(e.contains("motion set built and stored"), "{e}");
    assert_eq!(std::fs::read(&cached).unwrap(), good);
    std::fs::remove_dir_all(&d).ok();
}
