//! The rocking column's sensitivity rows (issue 44, `column_sensitivity` of the
//! configuration): the study's cloud, learning and direct check again with each other
//! rocking column (`Hysteretic`, `FibreInitial`, `Caltrans`), so that the report can
//! set the classes, the population's T_n, the full-contact drift ratio and both answers
//! (direct simulation of the Fig. 21 bridge, and the paper-form surrogates at it) of
//! every choice beside the paper's.
//!
//! A row's study is the main study's configuration with only the rocking column
//! changed, and with what a row does not report left out: no held-out validation, no
//! decision cases, one impact rule, the bootstrap at its minimum (2 replicates; the
//! bands are not reported) and the direct check without its bootstrap. The population,
//! the motion set (read from the main study's store), the design and the as-built
//! model are the main study's, so the rows differ by the rocking column alone. Each
//! row's cases are in `rocking_columns/<column>/cases.csv`.

use crate::analysis::Analysis;
use crate::analysis::summary::{AlphaRange, Spread};
use crate::config::{RockingColumn, StudyConfig};
use crate::{Context, Inputs, Result};
use std::path::Path;

pub use crate::analysis::summary::ColumnRow;

/// The row of a finished analysis `a` of the study `cfg` on the inputs `inp`, with the
/// direct check's admissible range and deck mass (`direct`: None without one).
pub fn row_of(
    cfg: &StudyConfig,
    inp: &Inputs,
    a: &Analysis,
    direct: Option<&crate::assess::direct::DirectSummary>,
    main: bool,
) -> ColumnRow {
    let s = &a.results.summary;
    let tn: Vec<f64> = inp.bridges.iter().map(|b| b.props.tn_s).collect();
    let range = |r: [f64; 2]| AlphaRange { from_rad: r[0], to_rad: r[1] };
    ColumnRow {
        rocking_column: cfg.rocking_column.as_str().into(),
        main,
        classes: s.classes,
        tn_s: Spread::of(rockfrag_sampling::quantiles_5_50_95(&tn)),
        full_contact_drift_ratio: s.full_contact_drift_ratio.map(Spread::of),
        full_contact_drift_ratio_sdof: s.full_contact_drift_ratio_sdof.map(Spread::of),
        direct_admissible: direct
            .and_then(|d| d.admissible.as_ref())
            .map(|r| AlphaRange { from_rad: r.from_rad, to_rad: r.to_rad }),
        surrogate_admissible: s
            .design_answer
            .0
            .iter()
            .find(|(k, _)| *k == crate::analysis::paper_form_label(None))
            .and_then(|(_, d)| d.admissible)
            .map(range),
        fig21_deck_mass_t: direct.map(|d| d.deck_mass_kg / 1e3),
    }
}

/// The configuration of the row of rocking column `column` (module docs).
pub fn row_config(cfg: &StudyConfig, column: RockingColumn) -> StudyConfig {
    let mut c = cfg.clone();
    c.rocking_column = column;
    c.column_sensitivity = Vec::new();
    c.validation = None;
    c.decision_cases = None;
    c.compare_impact_rules = false;
    c.bootstrap = 2;
    c.bootstrap_reselect = false;
    if let Some(d) = &mut c.direct {
        d.bootstrap = 0;
    }
    c
}

/// Every row of `cfg.column_sensitivity` other than the study's own column, each
/// study in `out/rocking_columns/<column>/` (its motion set read from `out`'s store).
pub fn column_rows(cfg: &StudyConfig, out: &Path, progress: &dyn crate::Progress) -> Result<Vec<ColumnRow>> {
    let mut rows = Vec::new();
    for &column in cfg.column_sensitivity.iter().filter(|&&c| c != cfg.rocking_column) {
        let rc = row_config(cfg, column);
        let what = || format!("the rocking column's sensitivity row `{}`", column.as_str());
        let dir = out.join("rocking_columns").join(column.as_str());
        std::fs::create_dir_all(&dir).with_context(|| format!("{}: creating {}", what(), dir.display()))?;
        let inp = crate::run::prepare_in(&rc, Some(out)).with_context(what)?;
        let prefix = format!("rocking column {}: ", column.as_str());
        let p = crate::progress::Prefixed(&prefix, progress);
        let csv = dir.join("cases.csv");
        let failures = crate::run::run_cases(&rc, &inp, &csv, crate::run::Shard::ALL, Default::default(), &p)
            .with_context(what)?;
        let table = crate::table::Table::read_for_analysis(&csv)?;
        let (a, _) = crate::analysis::analyse(&rc, &inp, table, None, failures).with_context(what)?;
        let direct = crate::assess::direct::direct_check(&rc, &inp, &a.learned.paper_form, &p).with_context(what)?;
        rows.push(row_of(&rc, &inp, &a, direct.as_ref().map(|d| &d.1), false));
    }
    Ok(rows)
}
