//! Stage 3: one case analysed, its row of the cases table: the IMs of the scaled motion,
//! the rocking bridge under the main impact rule and the others, and the as-built
//! column (fibre or SDOF).

use super::inputs::Inputs;
use crate::config::{AsBuiltModel, FootingModel, StudyConfig};
use crate::table::{AltAsBuiltCells, AsBuiltCells, CaseRow, OtherRuleCells, RockingCells, RowStatus};
use crate::{Context, Result, bail};
use rockfrag_dynamics::{Footing, GroundMotion, RockingBridge, RockingOptions, simulate_fixed_base, simulate_rocking};
use rockfrag_sampling::Case;

/// The full header of `cases.csv` for `cfg` ([`CaseRow::header`]).
pub fn header(cfg: &StudyConfig) -> Vec<String> {
    CaseRow::header(cfg)
}

pub use rockfrag_assess::ims::case_ims;

/// The rocking bridge of a sampled bridge: the paper's massless footing, or the
/// bridge's own footing per unit deck mass (`FootingModel::Sampled`); with the
/// bridge's calibrated SDOF column `inp.sdof[b]` when the rocking column is
/// `Hysteretic` (issue 44), linear at `props.omega_n_rad_s` otherwise.
pub fn rocking_bridge(cfg: &StudyConfig, inp: &Inputs, b: &rockfrag_sampling::Bridge) -> Result<RockingBridge> {
    let p = &b.props;
    let mut bridge = RockingBridge::from_he_b(p.omega_n_rad_s, b.sample.zeta, p.he_m, p.b_m)?;
    if cfg.rocking_column == crate::config::RockingColumn::Hysteretic {
        let id = b.sample.bridge_id;
        let col = inp
            .sdof
            .get(id)
            .and_then(|c| c.as_ref().ok())
            .with_context(|| format!("bridge {id}: no calibrated SDOF column for the hysteretic rocking column"))?;
        bridge = bridge.with_column(*col)?;
    }
    Ok(match cfg.footing {
        FootingModel::Massless => bridge,
        FootingModel::Sampled => bridge.with_footing(Footing::new(
            p.footing_mass_kg / p.mass_kg,
            p.footing_inertia_kg_m2 / p.mass_kg,
            p.footing_height_m,
        )?)?,
    })
}

/// Runs one case: its row, with the bridge, the IMs of its scaled motion and every
/// response (an out-of-range stripe case keeps the bridge and IMs, with no response).
pub(crate) fn run_case(cfg: &StudyConfig, inp: &Inputs, c: &Case) -> Result<CaseRow> {
    let b = &inp.bridges[c.bridge_id];
    let p = &b.props;
    let rec = &inp.records[c.record_index];
    let ims = case_ims(&inp.base_ims[c.record_index], rec, c.scale_factor, p.alpha_rad);
    let stripe = cfg.stripes.as_ref().map(|st| {
        let li = inp.case_stripe[c.case_id] as usize;
        (li, st.levels[li])
    });
    let mut row = CaseRow {
        case_id: c.case_id,
        bridge_id: c.bridge_id,
        record: c.record.clone(),
        scale_factor: c.scale_factor,
        bridge: b.csv_values().into_iter().skip(1).collect(),
        ims: Some(ims),
        rocking: None,
        asbuilt: None,
        asbuilt_alt: None,
        other_rules: Vec::new(),
        stripe,
        status: RowStatus::Ok,
    };
    if let Some(st) = &cfg.stripes
        && !(st.scale_min..=st.scale_max).contains(&c.scale_factor)
    {
        // Counted per stripe, never analysed, never dropped: the row keeps the bridge
        // and the IMs the scaled motion would have, with empty responses.
        row.status = RowStatus::OutOfRange(format!(
            "scale factor {} outside [{}, {}]",
            c.scale_factor, st.scale_min, st.scale_max
        ));
        return Ok(row);
    }
    let scaled = rec.scaled(c.scale_factor)?;
    let motion = GroundMotion::new(scaled.dt_s(), scaled.accel_m_s2().to_vec())?;
    let bridge = rocking_bridge(cfg, inp, b).with_context(|| format!("case {}: bridge {}", c.case_id, c.bridge_id))?;
    let opts = rocking_options(cfg);
    let r =
        simulate_rocking(&bridge, &motion, &opts).with_context(|| format!("case {}: rocking analysis", c.case_id))?;
    let main = asbuilt(cfg, inp, c, &motion, cfg.asbuilt)?;
    row.asbuilt_alt = asbuilt_alt(cfg, inp, c, &motion)?;
    for rule in cfg.other_rules() {
        let a = simulate_rocking(&bridge, &motion, &RockingOptions { impact_rule: rule, ..opts })
            .with_context(|| format!("case {}: rocking analysis (impact rule {})", c.case_id, rule.as_str()))?;
        row.other_rules.push((
            rule,
            Some(OtherRuleCells {
                class: a.class,
                drift_ratio: a.drift_ratio,
                theta_ratio: a.theta_ratio,
                impacts: a.impacts,
                energy_gain_impacts: a.energy_gain_impacts,
                truncated_sequences: a.truncated_sequences,
            }),
        ));
    }
    row.rocking = Some(rocking_cells(&r));
    row.asbuilt = Some(main);
    Ok(row)
}

/// The rocking analyses' options of the study's main impact rule.
pub(crate) fn rocking_options(cfg: &StudyConfig) -> RockingOptions {
    RockingOptions {
        impact_rule: cfg.impact_rule,
        tail_s: cfg.rocking_tail_s,
        omega_h: cfg.rocking_omega_h,
        ..Default::default()
    }
}

/// The other as-built model's cells of case `c` (None unless `compare_asbuilt`).
pub(crate) fn asbuilt_alt(
    cfg: &StudyConfig,
    inp: &Inputs,
    c: &Case,
    motion: &GroundMotion,
) -> Result<Option<AltAsBuiltCells>> {
    if !cfg.compare_asbuilt {
        return Ok(None);
    }
    let a = asbuilt(cfg, inp, c, motion, cfg.asbuilt.other())?;
    Ok(Some(AltAsBuiltCells { drift_ratio: a.drift_ratio, collapsed: a.collapsed }))
}

/// The main rule's cells of a rocking response.
pub(crate) fn rocking_cells(r: &rockfrag_dynamics::RockingResponse) -> RockingCells {
    RockingCells {
        class: r.class,
        drift_ratio: r.drift_ratio,
        u_max_m: r.u_max_m,
        theta_ratio: r.theta_ratio,
        theta_max_rad: r.theta_max_rad,
        impacts: r.impacts,
        impacts_1pct: r.impacts_1pct,
        uplift_time_s: r.uplift_time_s,
        overturn_time_s: r.overturn_time_s,
        energy_gain_impacts: r.energy_gain_impacts,
        landings_flat: r.landings_flat,
        landings_corner: r.landings_corner,
        truncated_sequences: r.truncated_sequences,
        coarse_sampling: r.coarse_sampling,
    }
}

/// The as-built column of case `c` under `motion`: the SDOF column of the bridge's
/// idealised section, or the fibre beam-column of its section (height H_e, where the
/// deck mass sits; the deck segment from H to H_e taken as column adds 0.1 % to the
/// flexibility of a rigid segment, see `cantilever_stiffness_n_m`), with P-Delta, the
/// deck weight as axial load and the bridge's damping ratio.
pub(crate) fn asbuilt(
    cfg: &StudyConfig,
    inp: &Inputs,
    c: &Case,
    motion: &GroundMotion,
    model: AsBuiltModel,
) -> Result<AsBuiltCells> {
    let b = &inp.bridges[c.bridge_id];
    let p = &b.props;
    match model {
        AsBuiltModel::Sdof => {
            let col = match inp.sdof.get(c.bridge_id) {
                Some(Ok(col)) => *col,
                Some(Err(e)) => bail!("case {}: bridge {}: SDOF calibration: {e}", c.case_id, c.bridge_id),
                None => bail!("case {}: the SDOF columns were not calibrated", c.case_id),
            };
            let fb = simulate_fixed_base(&col, motion, cfg.fixed_base_tail_s)
                .with_context(|| format!("case {}: as-built analysis", c.case_id))?;
            let drift =
                if fb.collapsed { fb.drift_ratio.max(rockfrag_dynamics::COLLAPSE_DRIFT) } else { fb.drift_ratio };
            Ok(AsBuiltCells {
                drift_ratio: drift,
                ductility: fb.ductility,
                residual_m: fb.residual_m,
                collapsed: fb.collapsed,
            })
        }
        AsBuiltModel::Fibre => {
            let opts = cfg.fibre_integration.options(&inp.columns[c.bridge_id], p.he_m);
            let fs = inp.columns[c.bridge_id]
                .fibre_section(rockfrag_sampling::FIBRE_LAYERS)
                .with_context(|| format!("case {}: bridge {}: fibre section", c.case_id, c.bridge_id))?;
            let r = rockfrag_dynamics::simulate_fibre_column(
                &fs,
                p.he_m,
                p.mass_kg,
                p.axial_load_n,
                b.sample.zeta,
                motion,
                cfg.fixed_base_tail_s,
                opts,
            )
            .with_context(|| format!("case {}: fibre as-built analysis", c.case_id))?;
            let drift = if r.collapsed { r.drift_ratio.max(opts.collapse_drift) } else { r.drift_ratio };
            Ok(AsBuiltCells {
                drift_ratio: drift,
                ductility: drift * p.he_m / p.uy_m,
                residual_m: r.residual_m,
                collapsed: r.collapsed,
            })
        }
    }
}

/// The row of a failed case: the case's own cells and the error.
pub(crate) fn failed_row(c: &Case, msg: &str) -> CaseRow {
    CaseRow {
        case_id: c.case_id,
        bridge_id: c.bridge_id,
        record: c.record.clone(),
        scale_factor: c.scale_factor,
        bridge: Vec::new(),
        ims: None,
        rocking: None,
        asbuilt: None,
        asbuilt_alt: None,
        other_rules: Vec::new(),
        stripe: None,
        status: RowStatus::Failed(msg.to_string()),
    }
}
