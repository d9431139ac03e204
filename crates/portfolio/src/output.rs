//! The files of a scenario run (in the output directory):
//! - `damage_by_bridge.csv`: `id,taxonomy,lon,lat,no_damage,<states...>` and the
//!   inventory's extra columns: the mean over fields of the probability of each state
//!   (OpenQuake's `avg_damages`), the state names from the fragility file;
//! - `damage_by_event.csv`: `event_id,<states...>[,loss]`, the expected number of bridges
//!   in each state in each field (OpenQuake's `risk_by_event`), and the loss;
//! - `summary.json`: the inputs, and for each state the mean, standard deviation and
//!   50 / 90 / 99 % quantiles over fields of the number of bridges at or beyond it
//!   (and of the loss, with costs);
//! - `sites.csv`: each bridge's distances (R_rup, R_JB, R_x, R_y0) and the model's
//!   median, tau and phi of each IMT;
//! - `map.svg` and `distribution.svg` (see [`crate::svg`]), and `report.html`, the
//!   page with the answer first ([`crate::html`]);
//! - with a retrofit, the same files for the retrofitted inventory in `retrofit/` and
//!   `comparison.csv` side by side.
//!
//! Every file is written whole to a temporary name and renamed, so a failed run leaves
//! no half-written output.

use crate::error::{PortfolioError, Result};
use crate::results::{ScenarioResult, SystemResult};
use crate::scenario::Scenario;
pub use crate::text::{num, write_atomic};
use serde_json::json;
use std::path::Path;

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) { format!("\"{}\"", s.replace('"', "\"\"")) } else { s.to_string() }
}

/// `damage_by_bridge.csv` of one system.
pub fn damage_by_bridge(s: &Scenario, r: &ScenarioResult, k: usize) -> String {
    let inv = &s.inventory;
    let mut h = vec!["id".to_string(), "taxonomy".into(), "lon".into(), "lat".into(), "no_damage".into()];
    h.extend(r.limit_states.iter().cloned());
    h.extend(inv.extra_columns.iter().cloned());
    let mut out = h.iter().map(|x| csv_field(x)).collect::<Vec<_>>().join(",") + "\n";
    let sys = &r.systems[k];
    for (i, b) in inv.bridges.iter().enumerate() {
        let tax = match (k, &s.retrofit_taxonomies) {
            (1, Some(t)) => t[i].as_str(),
            _ => b.taxonomy.as_str(),
        };
        let p = &sys.exceedance[i];
        let mut cells = vec![csv_field(&b.id), csv_field(tax), num(b.lon_deg), num(b.lat_deg), num(1.0 - p[0])];
        for l in 0..p.len() {
            cells.push(num(p[l] - p.get(l + 1).copied().unwrap_or(0.0)));
        }
        cells.extend(inv.extra_values[i].iter().map(|v| csv_field(v)));
        out += &cells.join(",");
        out.push('\n');
    }
    out
}

/// `sites.csv`: each bridge's distances and the model's median and sigmas of each IMT.
pub fn sites(s: &Scenario) -> String {
    let imts = s.imts();
    let mut out = String::from("id,lon,lat,vs30_m_s,rrup_km,rjb_km,rx_km,ry0_km");
    for m in &imts {
        let n = m.name();
        out += &format!(",median_{n}_{},tau_{n},phi_{n}", m.unit().replace('/', "_"));
    }
    out.push('\n');
    for (i, b) in s.inventory.bridges.iter().enumerate() {
        let d = &s.distances[i];
        out += &format!(
            "{},{},{},{},{},{},{},{}",
            csv_field(&b.id),
            num(b.lon_deg),
            num(b.lat_deg),
            num(b.vs30_m_s),
            num(d.rrup_km),
            num(d.rjb_km),
            num(d.rx_km),
            num(d.ry0_km)
        );
        for m in 0..imts.len() {
            let (mu, tau, phi) = s.site_model(m, i);
            out += &format!(",{},{},{}", num(mu.exp()), num(tau), num(phi));
        }
        out.push('\n');
    }
    out
}

/// `damage_by_event.csv` of one system.
pub fn damage_by_event(s: &Scenario, r: &ScenarioResult, k: usize) -> String {
    let mut out = String::from("event_id,");
    out += &r.limit_states.join(",");
    if s.has_losses() {
        out += ",loss";
    }
    out.push('\n');
    let sys = &r.systems[k];
    for (e, at) in sys.at_or_beyond.iter().enumerate() {
        let mut cells = vec![e.to_string()];
        for l in 0..at.len() {
            cells.push(num(at[l] - at.get(l + 1).copied().unwrap_or(0.0)));
        }
        if s.has_losses() {
            cells.push(num(sys.loss[e]));
        }
        out += &cells.join(",");
        out.push('\n');
    }
    out
}

fn system_json(sys: &SystemResult) -> serde_json::Value {
    let mut by = serde_json::Map::new();
    for m in &sys.bridges_at_or_beyond {
        by.insert(m.limit_state.clone(), serde_json::to_value(m.moments).unwrap_or_default());
    }
    json!({
        "bridges_at_or_beyond": by,
        "loss": sys.loss_moments,
        "exposed_value": sys.exposed_value,
    })
}

/// `summary.json`; `files` are every file the run writes (relative to its directory).
pub fn summary(s: &Scenario, r: &ScenarioResult, files: &[String]) -> serde_json::Value {
    let g = s.rupture.geometry();
    let o = &s.options;
    let mut v = json!({
        "rockfrag_version": env!("CARGO_PKG_VERSION"),
        "assumptions": crate::notes::assumptions(s),
        "inputs": {
            "inventory": s.inventory.source,
            "rupture": s.rupture.source,
            "fragility": s.fragility_files,
            "retrofit": s.inventory.retrofit.as_ref().map(|r| r.0.clone()),
        },
        "damage_states": {
            "limit_states": r.limit_states,
            "definitions": s.fragility_stated.iter().map(|(f, t)| json!({"file": f, "text": t})).collect::<Vec<_>>(),
        },
        "field": crate::notes::FIELD_DEFINITION,
        "currency": crate::notes::CURRENCY_NOTE,
        "files": files,
        "inventory": {
            "file": s.inventory.source,
            "bridges": s.inventory.bridges.len(),
            "assumed": s.inventory.assumed,
        },
        "rupture": {
            "file": s.rupture.source,
            "magnitude": s.rupture.magnitude,
            "rake_deg": s.rupture.rake_deg,
            "mechanism": crate::rupture::mechanism_name(s.rupture.mechanism()),
            "strike_deg": s.rupture.strike_deg,
            "dip_deg": s.rupture.dip_deg,
            "ztor_km": s.rupture.ztor_km(),
            "length_km": g.length_km(),
            "width_km": g.width_km(),
        },
        "gmm": o.gmm.name(),
        "correlation": match o.correlation {
            crate::correlation::SpatialModel::Jb2009 { vs30_clustering } =>
                json!({"model": "JB2009", "vs30_clustering": vs30_clustering}),
            crate::correlation::SpatialModel::None => json!({"model": "none"}),
        },
        "correlation_nodes": {
            "nodes": s.nodes.len(),
            "grid_cell_km": s.nodes.cell_km,
            "regularised_pivots": s.regularised_pivots(),
        },
        "truncation": o.truncation,
        "fields": o.fields,
        "seed": o.seed,
        "imts": s.imts().iter().map(|m| format!("{} ({})", m.name(), m.unit())).collect::<Vec<_>>(),
        "limit_states": r.limit_states,
        "cost_ratios": if s.has_losses() {
            json!(o.cost_ratios.clone().unwrap_or_else(|| crate::scenario::HAZUS_BRIDGE_COST_RATIOS.to_vec()))
        } else { serde_json::Value::Null },
        "fingerprint": s.fingerprint,
        "as_built": system_json(&r.systems[0]),
    });
    if r.systems.len() > 1 {
        let h = r.headline_state();
        let (a, b) = (&r.systems[0], &r.systems[1]);
        let diff: Vec<f64> = a.at_or_beyond.iter().zip(&b.at_or_beyond).map(|(x, y)| x[h] - y[h]).collect();
        v["retrofit"] = system_json(b);
        v["retrofit"]["retrofitted_bridges"] = json!(s.retrofitted);
        v["retrofit"]["cost"] = json!(s.inventory.retrofit.as_ref().and_then(|r| r.1));
        v["retrofit_reduction"] = json!({
            "limit_state": r.limit_states[h],
            "bridges_avoided": crate::stats::Moments::of(&diff),
            "loss_avoided": s.has_losses().then(|| crate::stats::Moments::of(
                &a.loss.iter().zip(&b.loss).map(|(x, y)| x - y).collect::<Vec<_>>())),
        });
    }
    v
}

/// `comparison.csv`: as built against retrofitted, one row per quantity.
pub fn comparison(r: &ScenarioResult) -> String {
    let mut out = String::from("quantity,as_built,retrofit,difference\n");
    let (a, b) = (&r.systems[0], &r.systems[1]);
    for (ma, mb) in a.bridges_at_or_beyond.iter().zip(&b.bridges_at_or_beyond) {
        for (what, x, y) in [
            ("mean", ma.moments.mean, mb.moments.mean),
            ("p90", ma.moments.p90, mb.moments.p90),
            ("p99", ma.moments.p99, mb.moments.p99),
        ] {
            out += &format!("bridges_at_or_beyond_{}_{what},{},{},{}\n", ma.limit_state, num(x), num(y), num(x - y));
        }
    }
    if let (Some(x), Some(y)) = (a.loss_moments, b.loss_moments) {
        for (what, p, q) in [("mean", x.mean, y.mean), ("p90", x.p90, y.p90), ("p99", x.p99, y.p99)] {
            out += &format!("loss_{what},{},{},{}\n", num(p), num(q), num(p - q));
        }
    }
    out
}

/// Writes every output of a run into `out`; returns the files written.
pub fn write_all(s: &Scenario, r: &ScenarioResult, out: &Path) -> Result<Vec<String>> {
    let mut files = Vec::new();
    let mut put = |name: &str, text: String| -> Result<()> {
        write_atomic(&out.join(name), &text)?;
        files.push(name.to_string());
        Ok(())
    };
    let mut figures = Vec::new();
    let ls = &r.limit_states[r.headline_state()];
    for k in 0..r.systems.len() {
        let dir = if k == 0 { "" } else { "retrofit/" };
        put(&format!("{dir}damage_by_bridge.csv"), damage_by_bridge(s, r, k))?;
        put(&format!("{dir}damage_by_event.csv"), damage_by_event(s, r, k))?;
        let map = crate::svg::map(s, r, k);
        put(&format!("{dir}map.svg"), map.clone())?;
        let sys = if k == 0 { "as built" } else { "retrofitted" };
        figures.push((
            format!("{dir}map.svg: each bridge's probability of {ls} or worse, {sys} (the mean over the fields)"),
            map,
        ));
    }
    let dist = crate::svg::distribution(r);
    put("distribution.svg", dist.clone())?;
    figures.push((format!("distribution.svg: the number of bridges at or beyond {ls} over the fields"), dist));
    put("sites.csv", sites(s))?;
    if r.systems.len() > 1 {
        put("comparison.csv", comparison(r))?;
    }
    let mut all = files.clone();
    all.extend(["summary.json".to_string(), "report.html".to_string()]);
    let text =
        serde_json::to_string_pretty(&summary(s, r, &all)).map_err(|e| PortfolioError::Invalid(e.to_string()))? + "\n";
    write_atomic(&out.join("summary.json"), &text)?;
    write_atomic(&out.join("report.html"), &crate::html::report_html(s, r, &figures, &all))?;
    Ok(all)
}
