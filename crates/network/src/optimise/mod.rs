//! `rockfrag portfolio optimise`: which bridges to retrofit for a budget (issue 40
//! part 2).
//!
//! **Choices.** Each in-class bridge of `designs.csv` with an admissible alpha may be
//! retrofitted at any of its admissible alphas (its cost-optimal one among them), at a
//! cost from a stated model ([`CostModel`]); the others stay as built.
//!
//! **One set of fields for every choice** ([`evaluate`]): the fields of each rated
//! rupture are drawn once (`rockfrag_portfolio::Scenario`, JB2009, seed stream r of
//! the user's seed), and every bridge's damage under every option is computed on the
//! same fields, so two choices differ by their bridges only, never by sampling noise.
//!
//! **Objectives** (each reported for every choice):
//! - `eal`: expected annual loss, sum over ruptures of rate x mean over fields of sum
//!   over bridges of replacement cost x HAZUS repair-cost ratio of the damage state
//!   (the portfolio's losses);
//! - `ds3_mean`: the mean number of bridges at ds3 or worse in an earthquake of the
//!   rated set (ruptures weighted by their rates; the sum over bridges of P(>= ds3)
//!   given the field);
//! - `ds3_q90`: that number's 90 % quantile over the same weighted fields, where the
//!   spatial correlation matters.
//!
//! **Solvers** ([`solve`]): the additive objectives exactly, as a multiple-choice 0/1
//! knapsack by dynamic programming over the budget in at most 2^18 slots (costs rounded
//! up to a slot, so a choice never exceeds its budget, and exact when costs are whole
//! slots; hand-written: no crate does a multiple-choice knapsack, and an ILP solver
//! crate would bring a C library for a problem the DP solves in a second); the tail
//! objective by a lazy greedy on gain per dollar (Minoux's accelerated greedy; the
//! quantile is not submodular, so the greedy is a heuristic), kept only where it beats
//! the `ds3_mean` optimum evaluated on the tail. Its gap to the exhaustive optimum is
//! measured on 12-16 bridges (tests).
//!
//! **Baselines**, each retrofitting at the bridge's cost-optimal alpha, in rank order,
//! every bridge that still fits: by year built (oldest first); by OpenQuake's benefit-
//! cost ratio (`classical_bcr`: (EAL_orig - EAL_retro) (1 - e^(-r T)) / (r cost), r =
//! `interest_rate`, T = `asset_life_years`); by a hazard x vulnerability score (rate x
//! as-built P(>= ds3) at the median ground motion of each rupture, summed).
//!
//! **"EAL reduction per dollar"** is per dollar of the budget: the optimum maximises the
//! reduction within the budget, so its reduction per budget dollar is never below a
//! baseline's at the same budget (per dollar spent, a baseline that spends less can be
//! higher; both are in `frontier.csv`).

mod evaluate;
pub mod output;
mod run;
pub mod solve;

pub use evaluate::{Evaluation, Option_, evaluate};
pub use run::{OptimiseInputs, optimise};

use crate::error::{Result, invalid, parse_err, read_text};
use std::collections::HashMap;
use std::path::Path;

/// The objective to optimise.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum Objective {
    /// Expected annual loss.
    Eal,
    /// Mean number of bridges at ds3 or worse.
    Ds3Mean,
    /// 90 % quantile of that number.
    Ds3Q90,
}

impl std::str::FromStr for Objective {
    type Err = crate::NetworkError;
    fn from_str(s: &str) -> Result<Objective> {
        match s {
            "eal" => Ok(Objective::Eal),
            "ds3_mean" => Ok(Objective::Ds3Mean),
            "ds3_q90" => Ok(Objective::Ds3Q90),
            _ => Err(invalid!("--objective {s:?}: expected eal, ds3_mean or ds3_q90")),
        }
    }
}

impl Objective {
    /// The name as the command line spells it.
    pub fn name(&self) -> &'static str {
        match self {
            Objective::Eal => "eal",
            Objective::Ds3Mean => "ds3_mean",
            Objective::Ds3Q90 => "ds3_q90",
        }
    }
}

/// The retrofit cost model.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub enum CostModel {
    /// The inventory's `retrofit_cost` column.
    Column,
    /// Per m^2 of deck (deck length x width of `designs.csv`).
    Deck {
        /// Cost per m^2.
        per_m2: f64,
    },
    /// Per m^3 of footing concrete at the alpha (every bent's block).
    Footing {
        /// Cost per m^3.
        per_m3: f64,
    },
}

impl std::str::FromStr for CostModel {
    type Err = crate::NetworkError;
    fn from_str(s: &str) -> Result<CostModel> {
        let bad = || {
            invalid!("--cost-model {s:?}: expected column, deck:COST_PER_M2 or footing:COST_PER_M3 (a positive number)")
        };
        let rate = |v: &str| v.parse::<f64>().ok().filter(|x| x.is_finite() && *x > 0.0).ok_or_else(bad);
        match s.split_once(':') {
            None if s == "column" => Ok(CostModel::Column),
            Some(("deck", v)) => Ok(CostModel::Deck { per_m2: rate(v)? }),
            Some(("footing", v)) => Ok(CostModel::Footing { per_m3: rate(v)? }),
            _ => Err(bad()),
        }
    }
}

impl CostModel {
    /// What the model is, for the outputs.
    pub fn describe(&self) -> String {
        match self {
            CostModel::Column => "the inventory's retrofit_cost column".into(),
            CostModel::Deck { per_m2 } => format!("{per_m2} per m^2 of deck (deck length x width)"),
            CostModel::Footing { per_m3 } => {
                format!("{per_m3} per m^3 of rocking-footing concrete (every bent's block at the alpha)")
            }
        }
    }
}

/// One row of `designs.csv` as the optimiser reads it.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignRow {
    /// Bridge id.
    pub id: String,
    /// The admissible alphas, rad.
    pub alphas: Vec<f64>,
    /// The cost-optimal alpha, rad.
    pub cost_optimal: Option<f64>,
    /// Deck area, m^2.
    pub deck_area_m2: Option<f64>,
    /// Footing volume at each admissible alpha, m^3.
    pub footing_volumes_m3: Vec<f64>,
    /// The line in the file.
    pub line: usize,
}

/// Reads `designs.csv` (rows of in-class bridges; the others are skipped).
pub fn read_designs(path: &Path) -> Result<Vec<DesignRow>> {
    let src = path.display().to_string();
    let text = read_text(path)?;
    let mut rdr = csv::ReaderBuilder::new().trim(csv::Trim::All).from_reader(text.as_bytes());
    let h = rdr.headers().map_err(|e| parse_err(&src, 1, e.to_string()))?.clone();
    let col = |n: &str| {
        h.iter().position(|c| c == n).ok_or_else(|| parse_err(&src, 1, format!("designs.csv needs the column {n}")))
    };
    let (ii, ic, ia, io, id, iv) = (
        col("id")?,
        col("in_class")?,
        col("admissible_alphas")?,
        col("cost_optimal_alpha")?,
        col("deck_area_m2")?,
        col("footing_volumes_m3")?,
    );
    let mut out = Vec::new();
    for (k, rec) in rdr.records().enumerate() {
        let line = k + 2;
        let rec = rec.map_err(|e| parse_err(&src, line, e.to_string()))?;
        if rec.get(ic) != Some("true") {
            continue;
        }
        let list = |i: usize, what: &str| -> Result<Vec<f64>> {
            let s = rec.get(i).unwrap_or("");
            s.split(';')
                .filter(|x| !x.is_empty())
                .map(|x| {
                    x.parse::<f64>()
                        .ok()
                        .filter(|v| v.is_finite() && *v > 0.0)
                        .ok_or_else(|| parse_err(&src, line, format!("{what} {x:?} is not a positive number")))
                })
                .collect()
        };
        let one = |i: usize, what: &str| -> Result<Option<f64>> { Ok(list(i, what)?.first().copied()) };
        let row = DesignRow {
            id: rec.get(ii).unwrap_or("").to_string(),
            alphas: list(ia, "admissible_alphas")?,
            cost_optimal: one(io, "cost_optimal_alpha")?,
            deck_area_m2: one(id, "deck_area_m2")?,
            footing_volumes_m3: list(iv, "footing_volumes_m3")?,
            line,
        };
        if row.footing_volumes_m3.len() != row.alphas.len() {
            return Err(parse_err(
                &src,
                line,
                format!(
                    "bridge {}: {} footing volumes for {} admissible alphas",
                    row.id,
                    row.footing_volumes_m3.len(),
                    row.alphas.len()
                ),
            ));
        }
        out.push(row);
    }
    Ok(out)
}

/// The options of every bridge of `inv` (index 0 as built), costed by `model`, from
/// the design rows. A design row whose bridge is not in the inventory, or a cost that
/// is not positive, is an error naming it.
pub fn options_of(
    inv: &rockfrag_portfolio::Inventory,
    rows: &[DesignRow],
    model: CostModel,
    designs_src: &str,
) -> Result<Vec<Vec<Option_>>> {
    let index: HashMap<&str, usize> = inv.bridges.iter().enumerate().map(|(i, b)| (b.id.as_str(), i)).collect();
    let cost_col = inv.extra_columns.iter().position(|c| c == "retrofit_cost");
    let mut out: Vec<Vec<Option_>> = inv.bridges.iter().map(|b| vec![Option_::as_built(&b.taxonomy)]).collect();
    for r in rows {
        let Some(&i) = index.get(r.id.as_str()) else {
            return Err(parse_err(
                designs_src,
                r.line,
                format!("bridge {:?} is not in the inventory {}", r.id, inv.source),
            ));
        };
        let b = &inv.bridges[i];
        for (k, &alpha) in r.alphas.iter().enumerate() {
            let cost = match model {
                CostModel::Column => {
                    let cell = cost_col.and_then(|c| inv.extra_values[i].get(c)).map(String::as_str).unwrap_or("");
                    cell.parse::<f64>().map_err(|_| {
                        parse_err(
                            &inv.source,
                            b.line,
                            format!("bridge {}: retrofit_cost {cell:?} is not a number (--cost-model column)", b.id),
                        )
                    })?
                }
                CostModel::Deck { per_m2 } => {
                    per_m2
                        * r.deck_area_m2.ok_or_else(|| {
                            parse_err(
                                designs_src,
                                r.line,
                                format!("bridge {}: no deck_area_m2 for --cost-model deck", r.id),
                            )
                        })?
                }
                CostModel::Footing { per_m3 } => per_m3 * r.footing_volumes_m3[k],
            };
            if !(cost.is_finite() && cost > 0.0) {
                return Err(invalid!(
                    "bridge {} (line {}): retrofit cost {cost} at alpha {alpha} is not positive",
                    b.id,
                    b.line
                ));
            }
            out[i].push(Option_ {
                alpha_rad: Some(alpha),
                taxonomy: crate::design::rocking_taxonomy(&r.id, alpha),
                cost,
                cost_optimal: r.cost_optimal == Some(alpha),
            });
        }
    }
    Ok(out)
}

/// Checks the budgets: each positive and finite.
pub fn check_budgets(budgets: &[f64]) -> Result<()> {
    if budgets.is_empty() {
        return Err(invalid!("--budget: give at least one budget"));
    }
    if let Some(b) = budgets.iter().find(|b| !(b.is_finite() && **b > 0.0)) {
        return Err(invalid!("--budget {b}: a budget must be a positive amount"));
    }
    Ok(())
}
