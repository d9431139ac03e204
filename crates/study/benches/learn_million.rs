//! Learning a 10^6-case table (issue 17's target: within 1 GiB).
//!
//! Runs the default study's cases on the FEMA P695 records once (640 cases, impact
//! rules compared), then streams a cases table of N rows (default 10^6; env
//! `ROCKFRAG_BENCH_CASES`) built by cycling those rows with fresh case ids, reads it
//! into the typed table and learns every model of the main rule and of the other
//! rules (stepwise, CV, weight sensitivity; `ROCKFRAG_BENCH_RULES=main` stops after the
//! main rule, `ROCKFRAG_BENCH_RULES=others` learns only the other rules). Prints the time of each stage and the
//! process's peak resident memory (VmHWM of /proc/self/status), the figure
//! BENCHMARKS.md records.
use rockfrag_study::analysis::learning::{Rule, learn};
use rockfrag_study::run::{self, RunOptions, Shard};
use rockfrag_study::table::Table;
use rockfrag_study::{NoProgress, StudyConfig, motion_set::MotionSource};
use std::io::Read;
use std::time::Instant;

/// A reader that yields the header and then `n` rows cycled from `rows`, each with
/// its own case id.
struct Cycle {
    rows: Vec<String>,
    n: usize,
    next: usize,
    buf: Vec<u8>,
    pos: usize,
}

impl Read for Cycle {
    fn read(&mut self, out: &mut [u8]) -> std::io::Result<usize> {
        while self.pos == self.buf.len() {
            if self.next == self.n {
                return Ok(0);
            }
            let r = &self.rows[self.next % self.rows.len()];
            let rest = r.split_once(',').map(|x| x.1).unwrap_or("");
            self.buf = format!("{},{rest}\n", self.next).into_bytes();
            self.pos = 0;
            self.next += 1;
        }
        let k = out.len().min(self.buf.len() - self.pos);
        out[..k].copy_from_slice(&self.buf[self.pos..self.pos + k]);
        self.pos += k;
        Ok(k)
    }
}

fn peak_rss_mib() -> f64 {
    let s = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    s.lines()
        .find(|l| l.starts_with("VmHWM:"))
        .and_then(|l| l.split_whitespace().nth(1))
        .and_then(|v| v.parse::<f64>().ok())
        .map(|kb| kb / 1024.0)
        .unwrap_or(f64::NAN)
}

fn main() {
    let n: usize = std::env::var("ROCKFRAG_BENCH_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(1_000_000);
    let mut cfg = StudyConfig::default_study();
    cfg.motions = MotionSource::FemaP695;
    let dir = std::env::temp_dir().join(format!("rockfrag-bench-learn-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let t = Instant::now();
    let inp = run::prepare(&cfg).unwrap();
    let csv = dir.join("cases.csv");
    run::run_cases(&cfg, &inp, &csv, Shard::ALL, RunOptions::default(), &NoProgress).unwrap();
    println!("640 template cases in {:.1} s; peak RSS {:.0} MiB", t.elapsed().as_secs_f64(), peak_rss_mib());
    let text = std::fs::read_to_string(&csv).unwrap();
    std::fs::remove_dir_all(&dir).ok();
    let mut lines = text.lines();
    let header = format!("{}\n", lines.next().unwrap());
    let rows: Vec<String> = lines.map(String::from).collect();
    let bytes: usize = rows.iter().map(|r| r.len() + 1).sum::<usize>() * n / rows.len();
    let reader = std::io::Cursor::new(header.into_bytes()).chain(Cycle { rows, n, next: 0, buf: Vec::new(), pos: 0 });
    let t = Instant::now();
    let table =
        Table::from_reader_with(reader, "the synthetic table", &rockfrag_study::table::analysis_column).unwrap();
    println!(
        "read {} cases (~{:.0} MB of CSV) in {:.1} s; peak RSS {:.0} MiB",
        table.n,
        bytes as f64 / 1e6,
        t.elapsed().as_secs_f64(),
        peak_rss_mib()
    );
    let rules = std::env::var("ROCKFRAG_BENCH_RULES").unwrap_or_default();
    if rules != "others" {
        let t = Instant::now();
        let l = learn(&cfg, &table, None, Rule::Main).unwrap();
        println!(
            "learned the main rule ({} / {} / {} cases) in {:.1} s; peak RSS {:.0} MiB",
            l.classes.0,
            l.classes.1,
            l.classes.2,
            t.elapsed().as_secs_f64(),
            peak_rss_mib()
        );
    }
    if rules == "main" {
        return;
    }
    let t = Instant::now();
    for r in cfg.other_rules() {
        learn(&cfg, &table, None, Rule::Other(r)).unwrap();
    }
    println!("learned the other rules in {:.1} s; peak RSS {:.0} MiB", t.elapsed().as_secs_f64(), peak_rss_mib());
}
