//! Portfolio scale (issue 31's targets, release build, 2 cores):
//! - the Bay Area inventory (2000 bridges, examples/portfolio) x 10,000 fields of the
//!   Hayward-like M 7, JB2009, as built (and with the pre-1971 retrofit);
//! - 10^4 bridges (the Bay Area positions, each with four neighbours 150-600 m away)
//!   x 10^4 fields, the exact factor;
//! - the grid approximation's error against the exact correlation (1, 2 and 4 km cells).
//!
//! Prints each stage's wall time, the median of `ROCKFRAG_BENCH_REPEATS` (default 3)
//! for the 2000-bridge case, and the peak resident memory (VmHWM) after the 10^4 case.
//! `ROCKFRAG_BENCH_ONLY=2000` or `=10000` runs one case.
use rockfrag_portfolio::request::ScenarioRequest;
use rockfrag_portfolio::{Inventory, InventoryDefaults, Scenario};
use std::path::PathBuf;
use std::time::Instant;

fn peak_rss_mib() -> f64 {
    let s = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    s.lines()
        .find(|l| l.starts_with("VmHWM:"))
        .and_then(|l| l.split_whitespace().nth(1))
        .and_then(|v| v.parse::<f64>().ok())
        .map(|kb| kb / 1024.0)
        .unwrap_or(f64::NAN)
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn request(retrofit: bool) -> ScenarioRequest {
    let ex = root().join("examples/portfolio");
    ScenarioRequest {
        inventory: ex.join("bayarea_caltrans_state_bridges.csv"),
        rupture: ex.join("hayward_m7.xml"),
        fragility: vec![ex.join("fig21_fragility.xml")],
        vs30_m_s: Some(360.0),
        taxonomy: Some("asbuilt".into()),
        retrofit: retrofit.then(|| ex.join("retrofit_pre1971.csv")),
        fields: 10_000,
        ..Default::default()
    }
}

fn time<T>(f: impl FnOnce() -> T) -> (T, f64) {
    let t = Instant::now();
    let x = f();
    (x, t.elapsed().as_secs_f64())
}

fn main() {
    let only = std::env::var("ROCKFRAG_BENCH_ONLY").unwrap_or_default();
    let repeats: usize = std::env::var("ROCKFRAG_BENCH_REPEATS").ok().and_then(|v| v.parse().ok()).unwrap_or(3);
    println!("threads: {}", rayon::current_num_threads());
    if only.is_empty() || only == "2000" {
        for retrofit in [false, true] {
            let req = request(retrofit);
            let mut walls = Vec::new();
            for _ in 0..repeats {
                let (r, total) = time(|| {
                    let (s, prep) = time(|| req.prepare().unwrap());
                    let (p, run) = time(|| s.run().unwrap());
                    (prep, run, p.events.len())
                });
                println!(
                    "2000 bridges x {} fields{}: prepare (distances, model, factor) {:.2} s, fields and damage {:.2} s, total {total:.2} s",
                    r.2,
                    if retrofit { " + retrofit" } else { "" },
                    r.0,
                    r.1
                );
                walls.push(total);
            }
            walls.sort_by(f64::total_cmp);
            println!("  median {:.2} s", walls[walls.len() / 2]);
        }
    }
    if only.is_empty() || only == "10000" {
        let base = request(false);
        let inv = Inventory::read(
            &base.inventory,
            &InventoryDefaults { vs30_m_s: Some(360.0), taxonomy: Some("asbuilt".into()) },
        )
        .unwrap();
        let mut text = String::from("id,lon,lat,vs30_m_s,taxonomy\n");
        let offsets = [(0.0, 0.0), (0.0017, 0.0), (0.0, 0.0031), (-0.0054, 0.0), (0.0, -0.0046)];
        for b in &inv.bridges {
            for (k, (dx, dy)) in offsets.iter().enumerate() {
                text += &format!("{}_{k},{},{},360,asbuilt\n", b.id, b.lon_deg + dx, b.lat_deg + dy);
            }
        }
        let dir = std::env::temp_dir().join("rockfrag-bench-portfolio");
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("inventory_10k.csv");
        std::fs::write(&path, text).unwrap();
        let req = ScenarioRequest { inventory: path, taxonomy: None, vs30_m_s: None, ..base };
        let (s, prep): (Scenario, f64) = time(|| req.prepare().unwrap());
        println!("10^4 bridges: {} correlation nodes; prepare (factor) {prep:.1} s", s.nodes.len());
        let (p, run) = time(|| s.run().unwrap());
        println!(
            "10^4 bridges x {} fields: fields and damage {run:.1} s, total {:.1} s, peak memory {:.0} MiB",
            p.events.len(),
            prep + run,
            peak_rss_mib()
        );
        let ll: Vec<[f64; 2]> = s.inventory.bridges.iter().map(|b| [b.lon_deg, b.lat_deg]).collect();
        for cell in [1.0, 2.0, 4.0] {
            let e = rockfrag_portfolio::correlation::grid_error(&ll[..4000], cell, 1.0, false);
            let g = rockfrag_portfolio::correlation::Nodes::grid(&ll, cell);
            println!(
                "grid {cell} km: {} nodes for 10^4 sites; on 4000 of them max |d rho| {:.3}, rms {:.4}, Var(mean residual) ratio {:.4}",
                g.len(),
                e.max_abs,
                e.rms,
                e.mean_variance_ratio
            );
        }
    }
}
