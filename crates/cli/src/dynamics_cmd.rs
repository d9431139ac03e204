//! `rockfrag simulate`: one rocking or fixed-base analysis.
use anyhow::{Context, Result, bail};
use rockfrag_dynamics::{
    ColumnModel, ColumnOptions, FixedBaseColumn, Footing, GroundMotion, Hysteresis, ImpactRule, PulseShape,
    RockingBridge, RockingOptions, STANDARD_GRAVITY_M_S2, simulate_fibre_column, simulate_fixed_base, simulate_rocking,
};
use rockfrag_sampling::FIBRE_LAYERS;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `rockfrag simulate`.
#[derive(Debug, clap::Args)]
pub struct SimulateArgs {
    /// Column circular frequency w_n, rad/s (not with --column fibre, whose w_n follows
    /// from the section after gravity).
    #[arg(long)]
    pub(crate) omega_n: Option<f64>,
    /// Column damping ratio zeta_n.
    #[arg(long)]
    pub(crate) zeta: f64,
    /// Effective height H_e, m (with --b for a rocking analysis).
    #[arg(long, conflicts_with_all = ["alpha", "size_r"])]
    he: Option<f64>,
    /// Footing half-width b, m (with --he).
    #[arg(long, requires = "he")]
    b: Option<f64>,
    /// Slenderness alpha, rad (with --size-r).
    #[arg(long, requires = "size_r")]
    alpha: Option<f64>,
    /// Size R = sqrt(H_e^2 + b^2), m (with --alpha).
    #[arg(long, requires = "alpha")]
    size_r: Option<f64>,
    /// Ground-motion record (AT2, optionally .gz).
    #[arg(long, conflicts_with = "pulse")]
    pub(crate) record: Option<PathBuf>,
    /// Amplitude scale factor of the record.
    #[arg(long, default_value_t = 1.0)]
    pub(crate) scale: f64,
    /// One-cycle pulse instead of a record: cosine or sine.
    #[arg(long, requires_all = ["ap", "wp"], value_parser = parse_pulse)]
    pulse: Option<PulseShape>,
    /// Pulse amplitude a_p, m/s^2.
    #[arg(long)]
    ap: Option<f64>,
    /// Pulse circular frequency w_p, rad/s.
    #[arg(long)]
    wp: Option<f64>,
    /// Impact rule: contact (default; unilateral contact at both footing corners), rigid
    /// (u'+ = 0) or udot (u'+ = u'-).
    #[arg(long, default_value = "contact")]
    impact_rule: ImpactRule,
    /// Column model. Rocking: flexible (default, the paper's) or rigid (one rigid body,
    /// Housner). Fixed base (--fixed-base): sdof (default; --uy, --post-yield) or fibre
    /// (the fibre beam-column with P-Delta; --section, --height-m, --mass-kg).
    #[arg(long, value_parser = ["flexible", "rigid", "sdof", "fibre"])]
    column: Option<String>,
    /// Fibre column: the section, a RON `ColumnSection` file.
    #[arg(long)]
    pub(crate) section: Option<PathBuf>,
    /// Fibre column: height h, m (the deck mass at the top).
    #[arg(long, allow_hyphen_values = true, value_parser = crate::output::positive)]
    pub(crate) height_m: Option<f64>,
    /// Fibre column: deck mass, kg.
    #[arg(long, allow_hyphen_values = true, value_parser = crate::output::positive)]
    pub(crate) mass_kg: Option<f64>,
    /// Fibre column: axial load, kN (compression; default: the deck weight M g).
    #[arg(long, allow_hyphen_values = true, value_parser = crate::output::non_negative)]
    pub(crate) axial_load_kn: Option<f64>,
    /// Fibre column: without P-Delta.
    #[arg(long)]
    pub(crate) no_p_delta: bool,
    /// Footing mass over deck mass m_f / m (default 0: the paper's massless footing).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    footing_mass_ratio: f64,
    /// Footing rotary inertia about its centroid over deck mass I_f / m, m^2 (default:
    /// a uniform block 2b x h_f, m_f ((2b)^2 + h_f^2) / 12).
    #[arg(long, requires = "footing_height", allow_hyphen_values = true)]
    footing_inertia_ratio: Option<f64>,
    /// Footing height h_f, m (needed with a footing mass).
    #[arg(long, allow_hyphen_values = true)]
    footing_height: Option<f64>,
    /// Write the time history to this CSV file.
    #[arg(long)]
    pub(crate) history: Option<PathBuf>,
    /// Free-vibration tail after the motion, s.
    #[arg(long, default_value_t = 30.0)]
    pub(crate) tail: f64,
    /// Analyse the as-built fixed-base nonlinear column instead.
    #[arg(long)]
    fixed_base: bool,
    /// Yield displacement u_y, m (fixed base).
    #[arg(long)]
    uy: Option<f64>,
    /// Post-yield stiffness ratio (fixed base).
    #[arg(long)]
    post_yield: Option<f64>,
    /// Hysteresis: bilinear (Steel01-like) or degrading (modified Clough).
    #[arg(long, default_value = "bilinear")]
    hysteresis: Hysteresis,
    /// Print JSON (the only format).
    #[arg(long)]
    json: bool,
}

fn parse_pulse(s: &str) -> Result<PulseShape, String> {
    match s {
        "cosine" => Ok(PulseShape::Cosine),
        "sine" => Ok(PulseShape::Sine),
        other => Err(format!("unknown pulse {other:?} (cosine or sine)")),
    }
}

pub fn simulate(a: SimulateArgs) -> Result<ExitCode> {
    let motion = match (&a.record, &a.pulse) {
        (Some(path), None) => {
            let rec = rockfrag_motions::read_record(path)?.scaled(a.scale)?;
            GroundMotion::new(rec.dt_s(), rec.accel_m_s2().to_vec())?
        }
        (None, Some(shape)) => {
            GroundMotion::pulse(*shape, a.ap.context("--ap is required")?, a.wp.context("--wp is required")?)?
        }
        _ => bail!("give either --record FILE or --pulse cosine|sine --ap A --wp W"),
    };
    let column = a.column.as_deref();
    if a.fixed_base && column == Some("fibre") {
        return simulate_fibre(&a, &motion);
    }
    if !a.fixed_base && matches!(column, Some("fibre") | Some("sdof")) {
        bail!("--column {} is an as-built column: add --fixed-base", column.unwrap_or_default());
    }
    let omega_n = a.omega_n.context("--omega-n is required (rad/s)")?;
    if a.fixed_base {
        if let Some(c) = column
            && c != "sdof"
        {
            bail!("unknown as-built column {c:?} (sdof or fibre)");
        }
        // The as-built column needs only its height (for the drift ratio).
        let he = match (a.he, a.alpha, a.size_r) {
            (Some(he), _, _) => he,
            (None, Some(al), Some(r)) => RockingBridge::from_alpha_r(omega_n, a.zeta, al, r)?.he_m,
            _ => bail!("give the column height as --he H (or --alpha A --size-r R)"),
        };
        let col = FixedBaseColumn::new(
            omega_n,
            a.zeta,
            he,
            a.uy.context("--uy is required")?,
            a.post_yield.context("--post-yield is required")?,
            a.hysteresis,
        )?;
        let r = simulate_fixed_base(&col, &motion, a.tail.min(10.0))?;
        crate::output::print_json(&rockfrag_study::outputs::fixed_base_json(&r))?;
        return Ok(ExitCode::SUCCESS);
    }
    let bridge = match (a.he, a.b, a.alpha, a.size_r) {
        (Some(he), Some(b), None, None) => RockingBridge::from_he_b(omega_n, a.zeta, he, b)?,
        (None, None, Some(al), Some(r)) => RockingBridge::from_alpha_r(omega_n, a.zeta, al, r)?,
        _ => bail!("give the bridge as --he H --b B or as --alpha A --size-r R"),
    };
    let bridge = match (a.footing_mass_ratio, a.footing_inertia_ratio, a.footing_height) {
        (0.0, None, None) => bridge,
        (_, _, None) => bail!("a footing needs its height: give --footing-height H_F (m)"),
        (m, Some(i), Some(h)) => bridge.with_footing(Footing::new(m, i, h)?)?,
        (m, None, Some(h)) => bridge.with_footing(Footing::block(m, bridge.b_m, h)?)?,
    };
    let out = {
        let opts = RockingOptions {
            impact_rule: a.impact_rule,
            column: match column {
                None => ColumnModel::default(),
                Some(c) => c.parse::<ColumnModel>().map_err(|e| anyhow::anyhow!("--column: {e}"))?,
            },
            tail_s: a.tail,
            record_history: a.history.is_some(),
            ..Default::default()
        };
        let r = simulate_rocking(&bridge, &motion, &opts)?;
        if let Some(path) = &a.history {
            rockfrag_study::io::write_atomic(path, rockfrag_study::outputs::history_csv(&r.history)?)?;
        }
        if r.coarse_sampling {
            eprintln!(
                "rockfrag: warning: the record's dt = {} s is coarser than T_n / 10 = {:.4} s; the column's response between samples is only as good as the linear interpolation of the record",
                motion.dt_s(),
                bridge.tn_s() / 10.0
            );
        }
        rockfrag_study::outputs::rocking_json(&r, a.impact_rule)
    };
    crate::output::print_json(&out)?;
    Ok(ExitCode::SUCCESS)
}

/// `rockfrag simulate --fixed-base --column fibre`: the fibre beam-column with P-Delta.
fn simulate_fibre(a: &SimulateArgs, motion: &GroundMotion) -> Result<ExitCode> {
    if a.omega_n.is_some() {
        bail!("--omega-n does not apply to --column fibre: w_n follows from the section after gravity");
    }
    let path = a.section.as_ref().context("--column fibre needs --section FILE.ron")?;
    let sec = rockfrag_study::outputs::read_section(path)?;
    let h = a.height_m.context("--column fibre needs --height-m H")?;
    let m = a.mass_kg.context("--column fibre needs --mass-kg M")?;
    let p = a.axial_load_kn.map_or(m * STANDARD_GRAVITY_M_S2, |p| p * 1e3);
    let fs = sec.fibre_section(FIBRE_LAYERS)?;
    let opts = ColumnOptions { p_delta: !a.no_p_delta, ..Default::default() };
    let r = simulate_fibre_column(&fs, h, m, p, a.zeta, motion, a.tail.min(10.0), opts)
        .with_context(|| format!("fibre column of {}", path.display()))?;
    crate::output::print_json(&rockfrag_study::outputs::fibre_json(&r, p, !a.no_p_delta))?;
    Ok(ExitCode::SUCCESS)
}
