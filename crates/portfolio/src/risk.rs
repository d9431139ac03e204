//! Annual risk over a set of ruptures with annual rates (an event set, as OpenQuake's
//! `event_based_damage` over a stochastic event set, here with the rates given).
//!
//! Each rupture r with annual rate nu_r is run as a scenario with F fields (its own seed,
//! `stream_seed(seed, 1_000_003 + r)`: an index no scenario run's block takes, so a risk
//! run's fields are not those of `scenario --seed` on the same rupture). Then
//! - the expected annual number of bridges at or beyond each state is
//!   sum_r nu_r mean_e N_r(e), and the expected annual loss sum_r nu_r mean_e L_r(e);
//! - the annual rate of the network loss (or number of bridges at or beyond the
//!   headline state) exceeding x is sum_r nu_r (1/F) #{e : L_r(e) > x}: the fields
//!   stand for the ground-motion variability of each rupture, as in OpenQuake's
//!   event-based calculators with `ses_per_logic_tree_path` replaced by rates.
//!
//! A retrofit runs on the same fields (common random numbers).

use crate::error::{Result, invalid, parse_err};
use crate::results::ScenarioResult;
use crate::rupture::Rupture;
use crate::scenario::Scenario;
use serde::Serialize;
use std::path::{Path, PathBuf};

/// One row of a ruptures file.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RatedRupture {
    /// A name (the `name` column, else the file's stem).
    pub name: String,
    /// The rupture file (relative paths are relative to the ruptures file).
    pub path: PathBuf,
    /// Annual rate of occurrence, 1/yr.
    pub annual_rate: f64,
}

/// Reads `ruptures.csv`: `rupture,annual_rate[,name]`.
pub fn read_ruptures(path: &Path) -> Result<Vec<RatedRupture>> {
    let text = crate::error::read_text(path)?;
    let src = path.display().to_string();
    let dir = path.parent().unwrap_or(Path::new("."));
    let mut rdr = csv::ReaderBuilder::new().trim(csv::Trim::All).from_reader(text.as_bytes());
    let h = rdr.headers().map_err(|e| parse_err(&src, 1, e.to_string()))?.clone();
    let col = |n: &str| h.iter().position(|c| c == n);
    let (Some(ir), Some(ia)) = (col("rupture"), col("annual_rate")) else {
        return Err(parse_err(&src, 1, "a ruptures file needs the columns rupture,annual_rate (and optionally name)"));
    };
    let iname = col("name");
    let mut out = Vec::new();
    for (k, rec) in rdr.records().enumerate() {
        let line = k + 2;
        let rec = rec.map_err(|e| parse_err(&src, line, e.to_string()))?;
        let file = rec.get(ir).unwrap_or("");
        if file.is_empty() {
            return Err(parse_err(&src, line, "empty rupture file"));
        }
        let rate_s = rec.get(ia).unwrap_or("");
        let rate: f64 =
            rate_s.parse().map_err(|_| parse_err(&src, line, format!("annual_rate {rate_s:?} is not a number")))?;
        if !(rate.is_finite() && rate >= 0.0) {
            return Err(parse_err(&src, line, format!("annual_rate {rate} must be a non-negative rate per year")));
        }
        let p = dir.join(file);
        let name = iname
            .and_then(|i| rec.get(i))
            .filter(|s| !s.is_empty())
            .map(String::from)
            .unwrap_or_else(|| p.file_stem().map(|s| s.to_string_lossy().to_string()).unwrap_or_default());
        out.push(RatedRupture { name, path: p, annual_rate: rate });
    }
    if out.is_empty() {
        return Err(parse_err(&src, 0, "no ruptures"));
    }
    let mut names: Vec<&str> = out.iter().map(|r| r.name.as_str()).collect();
    names.sort();
    if let Some(w) = names.windows(2).find(|w| w[0] == w[1]) {
        return Err(invalid!("{src}: two ruptures are named {:?} (give a name column)", w[0]));
    }
    Ok(out)
}

/// Reads every rupture file of a list (all checked before any run).
pub fn read_rupture_files(list: &[RatedRupture]) -> Result<Vec<Rupture>> {
    list.iter().map(|r| Rupture::read(&r.path)).collect()
}

/// One rupture's contribution.
#[derive(Debug, Clone, Serialize)]
pub struct RuptureContribution {
    /// The rupture.
    pub rupture: RatedRupture,
    /// Its magnitude.
    pub magnitude: f64,
    /// Per system, mean over fields of the number of bridges at or beyond each state.
    pub mean_at_or_beyond: Vec<Vec<f64>>,
    /// Per system, mean loss (None without costs).
    pub mean_loss: Vec<Option<f64>>,
}

/// The result of a risk run.
#[derive(Debug, Clone, Serialize)]
pub struct RiskResult {
    /// Limit states.
    pub limit_states: Vec<String>,
    /// System names ("as_built", "retrofit").
    pub systems: Vec<String>,
    /// Per rupture.
    pub ruptures: Vec<RuptureContribution>,
    /// Per system and state: expected annual number of bridges at or beyond it.
    pub annual_bridges_at_or_beyond: Vec<Vec<f64>>,
    /// Per system: expected annual loss (None without costs).
    pub expected_annual_loss: Vec<Option<f64>>,
    /// Per system: (level, annual rate of exceedance) of the number of bridges at or
    /// beyond the headline state.
    pub bridges_curve: Vec<Vec<(f64, f64)>>,
    /// Per system: (level, annual rate of exceedance) of the network loss.
    pub loss_curve: Vec<Vec<(f64, f64)>>,
    /// Index of the headline state.
    pub headline_state: usize,
}

fn levels(values: impl Iterator<Item = f64>) -> Vec<f64> {
    let v: Vec<f64> = values.filter(|x| *x > 0.0).collect();
    let (lo, hi) = v.iter().fold((f64::INFINITY, 0.0f64), |(a, b), x| (a.min(*x), b.max(*x)));
    if v.is_empty() || hi <= 0.0 {
        return Vec::new();
    }
    let lo = lo.max(hi * 1e-4);
    let n = 60;
    (0..n).map(|k| lo * (hi / lo).powf(k as f64 / (n - 1) as f64)).collect()
}

fn curve(levels: &[f64], runs: &[(f64, Vec<f64>)]) -> Vec<(f64, f64)> {
    levels
        .iter()
        .map(|&x| {
            let rate =
                runs.iter()
                    .map(|(nu, v)| {
                        if v.is_empty() {
                            0.0
                        } else {
                            nu * v.iter().filter(|y| **y > x).count() as f64 / v.len() as f64
                        }
                    })
                    .sum();
            (x, rate)
        })
        .collect()
}

impl RiskResult {
    /// Combines the scenario results of the ruptures (same order as `list`).
    pub fn new(list: &[RatedRupture], scenarios: &[Scenario], results: &[ScenarioResult]) -> RiskResult {
        let r0 = &results[0];
        let nl = r0.limit_states.len();
        let ns = r0.systems.len();
        let h = r0.headline_state();
        let ruptures: Vec<RuptureContribution> = list
            .iter()
            .zip(scenarios)
            .zip(results)
            .map(|((l, s), r)| RuptureContribution {
                rupture: l.clone(),
                magnitude: s.rupture.magnitude,
                mean_at_or_beyond: r
                    .systems
                    .iter()
                    .map(|y| y.bridges_at_or_beyond.iter().map(|m| m.moments.mean).collect())
                    .collect(),
                mean_loss: r.systems.iter().map(|y| y.loss_moments.map(|m| m.mean)).collect(),
            })
            .collect();
        let annual_bridges_at_or_beyond = (0..ns)
            .map(|k| {
                (0..nl)
                    .map(|l| ruptures.iter().map(|c| c.rupture.annual_rate * c.mean_at_or_beyond[k][l]).sum())
                    .collect()
            })
            .collect();
        let expected_annual_loss = (0..ns)
            .map(|k| ruptures.iter().map(|c| c.mean_loss[k].map(|m| c.rupture.annual_rate * m)).sum::<Option<f64>>())
            .collect();
        let count_runs: Vec<Vec<(f64, Vec<f64>)>> = (0..ns)
            .map(|k| {
                list.iter()
                    .zip(results)
                    .map(|(l, r)| (l.annual_rate, r.systems[k].at_or_beyond.iter().map(|e| e[h]).collect()))
                    .collect()
            })
            .collect();
        let loss_runs: Vec<Vec<(f64, Vec<f64>)>> = (0..ns)
            .map(|k| list.iter().zip(results).map(|(l, r)| (l.annual_rate, r.systems[k].loss.clone())).collect())
            .collect();
        let cl = levels(count_runs.iter().flatten().flat_map(|(_, v)| v.iter().copied()));
        let ll = levels(loss_runs.iter().flatten().flat_map(|(_, v)| v.iter().copied()));
        RiskResult {
            limit_states: r0.limit_states.clone(),
            systems: r0.systems.iter().map(|s| s.name.clone()).collect(),
            annual_bridges_at_or_beyond,
            expected_annual_loss,
            bridges_curve: count_runs.iter().map(|r| curve(&cl, r)).collect(),
            loss_curve: loss_runs.iter().map(|r| curve(&ll, r)).collect(),
            ruptures,
            headline_state: h,
        }
    }

    /// Writes `risk_summary.json`, `bridges_exceedance.csv/.svg` and, with costs,
    /// `loss_exceedance.csv/.svg` into `out`; returns the files.
    pub fn write(&self, out: &Path) -> Result<Vec<String>> {
        use crate::text::{num, write_atomic};
        let mut files = Vec::new();
        let ls = &self.limit_states[self.headline_state];
        let mut put = |name: &str, text: String| -> Result<()> {
            write_atomic(&out.join(name), &text)?;
            files.push(name.to_string());
            Ok(())
        };
        let table = |curves: &[Vec<(f64, f64)>], what: &str| -> String {
            let mut s = format!(
                "{what},{}\n",
                self.systems.iter().map(|n| format!("annual_rate_{n}")).collect::<Vec<_>>().join(",")
            );
            for i in 0..curves[0].len() {
                s += &num(curves[0][i].0);
                for c in curves {
                    s += &format!(",{}", num(c[i].1));
                }
                s.push('\n');
            }
            s
        };
        let label = |k: usize| if k == 0 { "as built".to_string() } else { "retrofitted".to_string() };
        put("bridges_exceedance.csv", table(&self.bridges_curve, &format!("bridges_at_or_beyond_{ls}")))?;
        let series: Vec<(String, Vec<(f64, f64)>)> =
            self.bridges_curve.iter().enumerate().map(|(k, c)| (label(k), c.clone())).collect();
        let refs: Vec<(&str, Vec<(f64, f64)>)> = series.iter().map(|(n, c)| (n.as_str(), c.clone())).collect();
        put(
            "bridges_exceedance.svg",
            crate::svg::exceedance(
                &format!("Annual rate of more than N bridges at or beyond {ls}"),
                &format!("N, expected number of bridges at or beyond {ls} in an event"),
                &refs,
            ),
        )?;
        if self.expected_annual_loss.iter().all(Option::is_some) {
            put("loss_exceedance.csv", table(&self.loss_curve, "loss"))?;
            let series: Vec<(&str, Vec<(f64, f64)>)> = self
                .loss_curve
                .iter()
                .enumerate()
                .map(|(k, c)| (if k == 0 { "as built" } else { "retrofitted" }, c.clone()))
                .collect();
            put(
                "loss_exceedance.svg",
                crate::svg::exceedance(
                    "Annual rate of exceeding a network loss",
                    "network repair cost in an event (the unit of the inventory's replacement_cost)",
                    &series,
                ),
            )?;
        }
        let text = serde_json::to_string_pretty(&serde_json::json!({
            "rockfrag_version": env!("CARGO_PKG_VERSION"),
            "limit_states": self.limit_states,
            "systems": self.systems,
            "annual_bridges_at_or_beyond": self.annual_bridges_at_or_beyond.iter().map(|v| {
                self.limit_states.iter().cloned().zip(v.iter().map(|x| serde_json::json!(x))).collect::<serde_json::Map<String, serde_json::Value>>()
            }).collect::<Vec<_>>(),
            "expected_annual_loss": self.expected_annual_loss,
            "ruptures": self.ruptures,
        }))
        .map_err(|e| crate::error::PortfolioError::Invalid(e.to_string()))?
            + "\n";
        put("risk_summary.json", text)?;
        Ok(files)
    }
}
