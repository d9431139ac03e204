//! The commands as their inputs (shared by the CLI): `portfolio fragility` and
//! `portfolio optimise`. Every input is read and checked, and the work done, before
//! the output directory is claimed (`rockfrag_outdir`: another run's directory is
//! refused unless `overwrite`), so bad input writes nothing.

use crate::design::{DesignOptions, NetworkDesign, design_network};
use crate::error::{Result, invalid};
use crate::known::{ClassRule, HazusClass, parse_hazus, read_hazus};
use crate::optimise::output::{self, OptimiseAnswer};
use crate::optimise::{CostModel, Objective, OptimiseInputs, optimise, read_designs};
use crate::surrogate::ColumnRoute;
use rockfrag_motions::gmm::Gmm;
use rockfrag_portfolio::correlation::SpatialModel;
use rockfrag_portfolio::{FragilitySet, Inventory, InventoryDefaults, ScenarioOptions};
use std::path::{Path, PathBuf};

/// The HAZUS table of the Bay Area example, embedded (the default of `--hazus`).
pub const HAZUS_TABLE: &str = include_str!("../data/hazus_bridge_classes.csv");

/// `portfolio fragility`'s inputs.
#[derive(Debug, Clone)]
pub struct FragilityRequest {
    /// The inventory.
    pub inventory: PathBuf,
    /// A HAZUS table (None: the embedded one).
    pub hazus: Option<PathBuf>,
    /// Rated ruptures for each bridge's hazard curve (None: the study's example curve).
    pub ruptures: Option<PathBuf>,
    /// Ground-motion model of the hazard curves.
    pub gmm: String,
    /// Samples per bridge.
    pub samples: usize,
    /// Seed.
    pub seed: u64,
    /// The alpha sweep, rad.
    pub alphas: Vec<f64>,
    /// A built-in model set or a RON file.
    pub models: String,
    /// `scaled` or `calibrated`.
    pub column: String,
    /// Built before this year.
    pub before_year: i32,
    /// Decision tolerance.
    pub tolerance: f64,
    /// V_s30 for an inventory without the column, m/s.
    pub vs30_m_s: Option<f64>,
}

impl FragilityRequest {
    /// Reads and checks every input and runs the design (nothing written).
    pub fn run(&self) -> Result<NetworkDesign> {
        if self.samples == 0 {
            return Err(invalid!("--samples 0: every in-class bridge needs at least one sample (M >= 1)"));
        }
        let defaults = InventoryDefaults { vs30_m_s: self.vs30_m_s, taxonomy: Some("unassigned".into()) };
        let inv = Inventory::read(&self.inventory, &defaults)?;
        let hazus: Vec<HazusClass> = match &self.hazus {
            Some(p) => read_hazus(p)?,
            None => parse_hazus(HAZUS_TABLE, "the embedded HAZUS table")?,
        };
        let column = match self.column.as_str() {
            "scaled" => ColumnRoute::Scaled,
            "calibrated" => ColumnRoute::Calibrated,
            c => return Err(invalid!("--column {c:?}: expected scaled or calibrated")),
        };
        let gmm: Gmm = self.gmm.parse().map_err(|e| invalid!("--gmm {}: {e}", self.gmm))?;
        let population = rockfrag_sampling::PopulationConfig::study_default();
        let rup = match &self.ruptures {
            Some(p) => Some(crate::design::read_rated(p)?),
            None => None,
        };
        let options = DesignOptions {
            samples: self.samples,
            seed: self.seed,
            alphas: self.alphas.clone(),
            models: rockfrag_assess::spec::load_models(&self.models)?,
            column,
            class: ClassRule { before_year: self.before_year, ..ClassRule::study(&population) },
            tolerance: self.tolerance,
            gmm,
            population,
            ruptures_file: self.ruptures.as_ref().map(|p| std::fs::canonicalize(p).unwrap_or_else(|_| p.clone())),
        };
        design_network(inv, &hazus, rup.as_ref().map(|(l, r)| (l.as_slice(), r.as_slice())), options)
    }

    /// The options as JSON (the output directory's key).
    pub fn key(&self) -> serde_json::Value {
        serde_json::json!({
            "inventory": self.inventory, "hazus": self.hazus, "ruptures": self.ruptures, "gmm": self.gmm,
            "samples": self.samples, "seed": self.seed, "alphas": self.alphas, "models": self.models,
            "column": self.column, "before_year": self.before_year, "tolerance": self.tolerance, "vs30": self.vs30_m_s,
        })
    }

    /// Runs and writes into `out` (claimed first, after the work); returns the design and the files.
    pub fn run_into(&self, out: &Path, overwrite: bool) -> Result<(NetworkDesign, Vec<String>)> {
        let t0 = std::time::Instant::now();
        let d = self.run()?;
        rockfrag_outdir::claim(out, "portfolio fragility", &self.key(), overwrite)?;
        let files = crate::export::write_all(&d, out, t0.elapsed().as_secs_f64())?;
        rockfrag_outdir::complete(out)?;
        Ok((d, files))
    }
}

/// `portfolio optimise`'s inputs.
#[derive(Debug, Clone)]
pub struct OptimiseRequest {
    /// The inventory with its taxonomies (`inventory.csv` of `portfolio fragility`).
    pub inventory: PathBuf,
    /// Fragility files.
    pub fragility: Vec<PathBuf>,
    /// `designs.csv`.
    pub designs: PathBuf,
    /// Rated ruptures.
    pub ruptures: PathBuf,
    /// Budgets.
    pub budgets: Vec<f64>,
    /// `eal`, `ds3_mean` or `ds3_q90`.
    pub objective: String,
    /// `column`, `deck:X` or `footing:X`.
    pub cost_model: String,
    /// Fields per rupture.
    pub fields: usize,
    /// Seed.
    pub seed: u64,
    /// GMM.
    pub gmm: String,
    /// OpenQuake BCR interest rate.
    pub interest_rate: f64,
    /// OpenQuake BCR asset life, years.
    pub asset_life_years: f64,
    /// An earlier run's directory whose choice this one is compared with (e.g. before
    /// `portfolio assess --merge` replaced surrogate curves by direct ones).
    pub compare: Option<PathBuf>,
}

/// (budget, kept, added, removed): see [`choice_moved`].
pub type Moved = (f64, usize, usize, usize);

/// How the choice moved from an earlier run's `chosen.csv`, per budget of this run
/// that the earlier one also has: (budget, kept, added, removed).
pub fn choice_moved(earlier: &Path, a: &OptimiseAnswer, ids: &[String]) -> Result<Vec<Moved>> {
    let f = earlier.join("chosen.csv");
    let text = crate::error::read_text(&f)?;
    let mut rdr = csv::ReaderBuilder::new().from_reader(text.as_bytes());
    let mut before: std::collections::BTreeMap<u64, std::collections::BTreeSet<String>> = Default::default();
    for (k, rec) in rdr.records().enumerate() {
        let rec = rec.map_err(|e| crate::error::parse_err(&f.display().to_string(), k + 2, e.to_string()))?;
        let b: f64 = rec.get(0).and_then(|v| v.parse().ok()).unwrap_or(f64::NAN);
        before.entry(b.to_bits()).or_default().insert(rec.get(1).unwrap_or("").to_string());
    }
    Ok(a.budgets
        .iter()
        .filter_map(|b| {
            let old = before.get(&b.budget.to_bits())?;
            let new: std::collections::BTreeSet<String> =
                b.choices[0].iter().enumerate().filter(|(_, o)| **o > 0).map(|(i, _)| ids[i].clone()).collect();
            Some((b.budget, old.intersection(&new).count(), new.difference(old).count(), old.difference(&new).count()))
        })
        .collect())
}

impl OptimiseRequest {
    /// Reads and checks every input (nothing computed, nothing written).
    pub fn inputs(&self) -> Result<OptimiseInputs> {
        let objective: Objective = self.objective.parse()?;
        crate::optimise::check_budgets(&self.budgets)?;
        let cost_model: CostModel = self.cost_model.parse()?;
        if self.fields == 0 {
            return Err(invalid!("--fields 0: the optimiser needs at least one field per rupture"));
        }
        if !(self.interest_rate > 0.0 && self.asset_life_years > 0.0) {
            return Err(invalid!("--interest-rate and --asset-life must be positive"));
        }
        let gmm: Gmm = self.gmm.parse().map_err(|e| invalid!("--gmm {}: {e}", self.gmm))?;
        let inventory = Inventory::read(&self.inventory, &InventoryDefaults::default())?;
        if !inventory.has_costs() {
            return Err(invalid!("{}: the losses need a replacement_cost column", inventory.source));
        }
        let mut fragility = FragilitySet::default();
        for f in &self.fragility {
            fragility.add_file(f)?;
        }
        let list = rockfrag_portfolio::risk::read_ruptures(&self.ruptures)?;
        let surfaces = rockfrag_portfolio::risk::read_rupture_files(&list)?;
        Ok(OptimiseInputs {
            inventory,
            fragility,
            designs: read_designs(&self.designs)?,
            designs_src: self.designs.display().to_string(),
            ruptures: list.into_iter().zip(surfaces).collect(),
            budgets: self.budgets.clone(),
            objective,
            cost_model,
            scenario: ScenarioOptions {
                gmm,
                correlation: SpatialModel::Jb2009 { vs30_clustering: false },
                fields: self.fields,
                seed: self.seed,
                ..ScenarioOptions::default()
            },
            interest_rate: self.interest_rate,
            asset_life_years: self.asset_life_years,
        })
    }

    /// The options as JSON (the output directory's key).
    pub fn key(&self) -> serde_json::Value {
        serde_json::json!({
            "inventory": self.inventory, "fragility": self.fragility, "designs": self.designs, "ruptures": self.ruptures,
            "budgets": self.budgets, "objective": self.objective, "cost_model": self.cost_model, "fields": self.fields,
            "seed": self.seed, "gmm": self.gmm, "interest_rate": self.interest_rate, "asset_life_years": self.asset_life_years,
            "compare": self.compare,
        })
    }

    /// Runs and writes into `out`; returns the answer, the files, and with `compare`
    /// how the choice moved ([`choice_moved`]).
    pub fn run_into(&self, out: &Path, overwrite: bool) -> Result<(OptimiseAnswer, Vec<String>, Vec<Moved>)> {
        let t0 = std::time::Instant::now();
        let inp = self.inputs()?;
        let (a, ev) = optimise(&inp)?;
        let seconds = t0.elapsed().as_secs_f64();
        rockfrag_outdir::claim(out, "portfolio optimise", &self.key(), overwrite)?;
        let ids: Vec<String> = inp.inventory.bridges.iter().map(|b| b.id.clone()).collect();
        let mid = &a.budgets[a.budgets.len() / 2];
        let map = crate::map::chosen_map(&inp.inventory, &ev, &mid.choices[0], mid.budget);
        let svg = output::frontier_svg(&a);
        let mut notes = vec![
            format!("Retrofit cost: {}.", a.cost_model),
            format!(
                "The optimum of {} is exact (a multiple-choice knapsack by dynamic programming) for costs rounded up to {} (a slot of the largest budget over {} slots).",
                if a.objective == Objective::Eal { "the expected annual loss" } else { "the mean number at ds3 or worse" },
                output::short(a.knapsack_unit),
                (a.budgets.iter().map(|b| b.budget).fold(0.0, f64::max) / a.knapsack_unit).round()
            ),
            "EAL reduction per dollar is per dollar of the budget (frontier.csv also gives it per dollar spent).".into(),
            "Baselines retrofit each bridge at its cost-optimal alpha, in rank order, every bridge that still fits: year built (oldest first), OpenQuake's benefit-cost ratio, hazard x vulnerability.".into(),
            "The fragility functions are those of the fragility files: the study's surrogates unless `rockfrag portfolio assess --merge` replaced them by direct simulation.".into(),
            format!("{} fields per rupture, the same for every choice; {:.1} s.", a.fields, seconds),
        ];
        let moved = match &self.compare {
            Some(dir) => choice_moved(dir, &a, &ids)?,
            None => Vec::new(),
        };
        for (b, kept, added, removed) in &moved {
            notes.insert(
                0,
                format!(
                    "Against the choice of {}: with {}, {kept} bridges stay, {added} are added and {removed} dropped.",
                    self.compare.as_ref().map(|p| p.display().to_string()).unwrap_or_default(),
                    output::short(*b)
                ),
            );
        }
        let html = output::report_html(
            &a,
            (&ev, &ids),
            &[("Budget against risk", svg.clone()), ("The optimum's bridges at the middle budget", map.clone())],
            &notes,
        );
        let summary = serde_json::json!({
            "answer": a.budgets.iter().map(|b| output::headline(&a, b)).collect::<Vec<_>>(),
            "result": a,
            "choice_moved": moved.iter().map(|m| serde_json::json!({"budget": m.0, "kept": m.1, "added": m.2, "removed": m.3})).collect::<Vec<_>>(),
            "seconds": seconds,
            "notes": notes,
        });
        let files = output::write_files(
            out,
            &[
                ("frontier.csv", output::frontier_csv(&a)),
                ("frontier.svg", svg),
                ("chosen.csv", output::chosen_csv(&a, &ev, &ids)),
                ("chosen_map.svg", map),
                ("report.html", html),
                ("summary.json", serde_json::to_string_pretty(&summary).unwrap_or_default() + "\n"),
            ],
        )?;
        rockfrag_outdir::complete(out)?;
        Ok((a, files, moved))
    }
}
