//! `rockfrag simulate`: one rocking analysis (Eqs. (1)-(4)) or one as-built analysis
//! (the SDOF of `rockfrag_dynamics::fixed_base` or the fibre beam-column with P-Delta).

use super::Printed;
use crate::{Context, Result, bail, io, outputs};
use rockfrag_dynamics::{
    ColumnModel, ColumnOptions, FibreColumnResponse, FixedBaseColumn, FixedBaseResponse, Footing, GroundMotion,
    Hysteresis, ImpactRule, PulseShape, RockingBridge, RockingOptions, RockingResponse, STANDARD_GRAVITY_M_S2,
    simulate_fibre_column, simulate_fixed_base, simulate_rocking,
};
use rockfrag_sampling::FIBRE_LAYERS;
use std::path::PathBuf;

/// The options of one analysis (the flags of `rockfrag simulate`).
#[derive(Debug, Clone)]
#[cfg_attr(feature = "clap", derive(clap::Args))]
pub struct SimulateRequest {
    /// Column circular frequency w_n, rad/s (not with --column fibre, whose w_n follows
    /// from the section after gravity).
    #[cfg_attr(feature = "clap", arg(long))]
    pub omega_n: Option<f64>,
    /// Column damping ratio zeta_n.
    #[cfg_attr(feature = "clap", arg(long))]
    pub zeta: f64,
    /// Effective height H_e, m (with --b for a rocking analysis).
    #[cfg_attr(feature = "clap", arg(long, conflicts_with_all = ["alpha", "size_r"]))]
    pub he: Option<f64>,
    /// Footing half-width b, m (with --he).
    #[cfg_attr(feature = "clap", arg(long, requires = "he"))]
    pub b: Option<f64>,
    /// Slenderness alpha, rad (with --size-r).
    #[cfg_attr(feature = "clap", arg(long, requires = "size_r"))]
    pub alpha: Option<f64>,
    /// Size R = sqrt(H_e^2 + b^2), m (with --alpha).
    #[cfg_attr(feature = "clap", arg(long, requires = "alpha"))]
    pub size_r: Option<f64>,
    /// Ground-motion record (AT2, optionally .gz).
    #[cfg_attr(feature = "clap", arg(long, conflicts_with = "pulse"))]
    pub record: Option<PathBuf>,
    /// Amplitude scale factor of the record.
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 1.0))]
    pub scale: f64,
    /// One-cycle pulse instead of a record: cosine or sine.
    #[cfg_attr(feature = "clap", arg(long, requires_all = ["ap", "wp"], value_parser = parse_pulse))]
    pub pulse: Option<PulseShape>,
    /// Pulse amplitude a_p, m/s^2.
    #[cfg_attr(feature = "clap", arg(long))]
    pub ap: Option<f64>,
    /// Pulse circular frequency w_p, rad/s.
    #[cfg_attr(feature = "clap", arg(long))]
    pub wp: Option<f64>,
    /// Impact rule: contact (default; unilateral contact at both footing corners), rigid
    /// (u'+ = 0) or udot (u'+ = u'-).
    #[cfg_attr(feature = "clap", arg(long, default_value = "contact"))]
    pub impact_rule: ImpactRule,
    /// Column model. Rocking: flexible (default, the paper's) or rigid (one rigid body,
    /// Housner). Fixed base (--fixed-base): sdof (default; --uy, --post-yield) or fibre
    /// (the fibre beam-column with P-Delta; --section, --height-m, --mass-kg).
    #[cfg_attr(feature = "clap", arg(long, value_parser = ["flexible", "rigid", "sdof", "fibre"]))]
    pub column: Option<String>,
    /// Fibre column: the section, a RON `ColumnSection` file.
    #[cfg_attr(feature = "clap", arg(long))]
    pub section: Option<PathBuf>,
    /// Fibre column: height h, m (the deck mass at the top).
    #[cfg_attr(feature = "clap", arg(long, allow_hyphen_values = true, value_parser = super::positive))]
    pub height_m: Option<f64>,
    /// Fibre column: deck mass, kg.
    #[cfg_attr(feature = "clap", arg(long, allow_hyphen_values = true, value_parser = super::positive))]
    pub mass_kg: Option<f64>,
    /// Fibre column: axial load, kN (compression; default: the deck weight M g).
    #[cfg_attr(feature = "clap", arg(long, allow_hyphen_values = true, value_parser = super::non_negative))]
    pub axial_load_kn: Option<f64>,
    /// Fibre column: without P-Delta.
    #[cfg_attr(feature = "clap", arg(long))]
    pub no_p_delta: bool,
    /// Footing mass over deck mass m_f / m (default 0: the paper's massless footing).
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 0.0, allow_hyphen_values = true))]
    pub footing_mass_ratio: f64,
    /// Footing rotary inertia about its centroid over deck mass I_f / m, m^2 (default:
    /// a uniform block 2b x h_f, m_f ((2b)^2 + h_f^2) / 12).
    #[cfg_attr(feature = "clap", arg(long, requires = "footing_height", allow_hyphen_values = true))]
    pub footing_inertia_ratio: Option<f64>,
    /// Footing height h_f, m (needed with a footing mass).
    #[cfg_attr(feature = "clap", arg(long, allow_hyphen_values = true))]
    pub footing_height: Option<f64>,
    /// Write the time history to this CSV file.
    #[cfg_attr(feature = "clap", arg(long))]
    pub history: Option<PathBuf>,
    /// Free-vibration tail after the motion, s.
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 30.0))]
    pub tail: f64,
    /// Analyse the as-built fixed-base nonlinear column instead.
    #[cfg_attr(feature = "clap", arg(long))]
    pub fixed_base: bool,
    /// Yield displacement u_y, m (fixed base).
    #[cfg_attr(feature = "clap", arg(long))]
    pub uy: Option<f64>,
    /// Post-yield stiffness ratio (fixed base).
    #[cfg_attr(feature = "clap", arg(long))]
    pub post_yield: Option<f64>,
    /// Hysteresis: bilinear (Steel01-like) or degrading (modified Clough).
    #[cfg_attr(feature = "clap", arg(long, default_value = "bilinear"))]
    pub hysteresis: Hysteresis,
}

/// `cosine` or `sine`.
pub fn parse_pulse(s: &str) -> std::result::Result<PulseShape, String> {
    match s {
        "cosine" => Ok(PulseShape::Cosine),
        "sine" => Ok(PulseShape::Sine),
        other => Err(format!("unknown pulse {other:?} (cosine or sine)")),
    }
}

/// One analysis's response, with what its JSON needs.
#[derive(Debug, Clone)]
pub enum Simulated {
    /// The rocking bridge (Eqs. (1)-(4)).
    Rocking {
        /// The bridge analysed (its T_n names a coarse record step; boxed: with its
        /// column law it is the largest variant).
        bridge: Box<RockingBridge>,
        /// The response.
        response: RockingResponse,
        /// The impact rule.
        rule: ImpactRule,
    },
    /// The as-built SDOF column.
    Sdof(FixedBaseResponse),
    /// The fibre beam-column.
    Fibre {
        /// The response.
        response: FibreColumnResponse,
        /// The axial load, N (compression).
        axial_load_n: f64,
        /// With P-Delta.
        p_delta: bool,
    },
}

impl Simulated {
    /// The JSON of `rockfrag simulate` (and of Python's `simulate_*`).
    pub fn json(&self) -> serde_json::Value {
        match self {
            Simulated::Rocking { response, rule, .. } => outputs::rocking_json(response, *rule),
            Simulated::Sdof(r) => outputs::fixed_base_json(r),
            Simulated::Fibre { response, axial_load_n, p_delta } => {
                outputs::fibre_json(response, *axial_load_n, *p_delta)
            }
        }
    }

    /// The warning of a record step coarser than T_n / 10 (rocking analyses).
    pub fn coarse_warning(&self, motion: &GroundMotion) -> Option<String> {
        match self {
            Simulated::Rocking { bridge, response, .. } if response.coarse_sampling => Some(format!(
                "the record's dt = {} s is coarser than T_n / 10 = {:.4} s; the column's response between samples is only as good as the linear interpolation of the record",
                motion.dt_s(),
                bridge.tn_s() / 10.0
            )),
            _ => None,
        }
    }
}

impl SimulateRequest {
    /// A request with the flags' defaults and no bridge, record or column yet (Python's
    /// `simulate_*` fill in theirs): what `rockfrag simulate --omega-n W --zeta Z` means.
    pub fn new(omega_n: Option<f64>, zeta: f64) -> SimulateRequest {
        SimulateRequest {
            omega_n,
            zeta,
            he: None,
            b: None,
            alpha: None,
            size_r: None,
            record: None,
            scale: 1.0,
            pulse: None,
            ap: None,
            wp: None,
            impact_rule: ImpactRule::default(),
            column: None,
            section: None,
            height_m: None,
            mass_kg: None,
            axial_load_kn: None,
            no_p_delta: false,
            footing_mass_ratio: 0.0,
            footing_inertia_ratio: None,
            footing_height: None,
            history: None,
            tail: 30.0,
            fixed_base: false,
            uy: None,
            post_yield: None,
            hysteresis: Hysteresis::default(),
        }
    }

    /// Runs the analysis: its JSON (and the history file if asked), with a warning
    /// where the record's step is coarse for the column.
    pub fn run(&self) -> Result<Printed> {
        let motion = self.motion()?;
        let sim = self.analyse(&motion, self.history.is_some())?;
        if let (Some(path), Simulated::Rocking { response, .. }) = (&self.history, &sim) {
            io::write_atomic(path, outputs::history_csv(&response.history)?)?;
        }
        let mut out = Printed::json(&sim.json())?;
        if let Some(w) = sim.coarse_warning(&motion) {
            out.warn(w);
        }
        Ok(out)
    }

    /// The analysis of `motion` (the request's record and pulse options are not read):
    /// what `run` and Python's `simulate_rocking` and `simulate_fixed_base` compute.
    /// `record_history`: keep the rocking bridge's time history in the response.
    pub fn analyse(&self, motion: &GroundMotion, record_history: bool) -> Result<Simulated> {
        let column = self.column.as_deref();
        if self.fixed_base && column == Some("fibre") {
            return self.fibre(motion);
        }
        if !self.fixed_base && matches!(column, Some("fibre") | Some("sdof")) {
            bail!("--column {} is an as-built column: add --fixed-base", column.unwrap_or_default());
        }
        let omega_n = self.omega_n.context("--omega-n is required (rad/s)")?;
        if self.fixed_base {
            return self.sdof(motion, omega_n);
        }
        let bridge = match (self.he, self.b, self.alpha, self.size_r) {
            (Some(he), Some(b), None, None) => RockingBridge::from_he_b(omega_n, self.zeta, he, b)?,
            (None, None, Some(al), Some(r)) => RockingBridge::from_alpha_r(omega_n, self.zeta, al, r)?,
            _ => bail!("give the bridge as --he H --b B or as --alpha A --size-r R"),
        };
        let bridge = match (self.footing_mass_ratio, self.footing_inertia_ratio, self.footing_height) {
            (0.0, None, None) => bridge,
            (_, _, None) => bail!("a footing needs its height: give --footing-height H_F (m)"),
            (m, Some(i), Some(h)) => bridge.with_footing(Footing::new(m, i, h)?)?,
            (m, None, Some(h)) => bridge.with_footing(Footing::block(m, bridge.b_m, h)?)?,
        };
        let opts = RockingOptions {
            impact_rule: self.impact_rule,
            column: match column {
                None => ColumnModel::default(),
                Some(c) => {
                    c.parse::<ColumnModel>().map_err(|e| crate::StudyError::Invalid(format!("--column: {e}")))?
                }
            },
            tail_s: self.tail,
            record_history,
            ..Default::default()
        };
        let response = simulate_rocking(&bridge, motion, &opts)?;
        Ok(Simulated::Rocking { bridge: Box::new(bridge), response, rule: self.impact_rule })
    }

    /// The record (scaled) or the pulse.
    fn motion(&self) -> Result<GroundMotion> {
        Ok(match (&self.record, &self.pulse) {
            (Some(path), None) => {
                let rec = rockfrag_motions::read_record(path)?.scaled(self.scale)?;
                GroundMotion::new(rec.dt_s(), rec.accel_m_s2().to_vec())?
            }
            (None, Some(shape)) => {
                GroundMotion::pulse(*shape, self.ap.context("--ap is required")?, self.wp.context("--wp is required")?)?
            }
            _ => bail!("give either --record FILE or --pulse cosine|sine --ap A --wp W"),
        })
    }

    /// The as-built SDOF column (`--fixed-base`).
    fn sdof(&self, motion: &GroundMotion, omega_n: f64) -> Result<Simulated> {
        if let Some(c) = self.column.as_deref()
            && c != "sdof"
        {
            bail!("unknown as-built column {c:?} (sdof or fibre)");
        }
        // The as-built column needs only its height (for the drift ratio).
        let he = match (self.he, self.alpha, self.size_r) {
            (Some(he), _, _) => he,
            (None, Some(al), Some(r)) => RockingBridge::from_alpha_r(omega_n, self.zeta, al, r)?.he_m,
            _ => bail!("give the column height as --he H (or --alpha A --size-r R)"),
        };
        let col = FixedBaseColumn::new(
            omega_n,
            self.zeta,
            he,
            self.uy.context("--uy is required")?,
            self.post_yield.context("--post-yield is required")?,
            self.hysteresis,
        )?;
        Ok(Simulated::Sdof(simulate_fixed_base(&col, motion, self.tail.min(10.0))?))
    }

    /// The fibre beam-column with P-Delta (`--fixed-base --column fibre`); the values
    /// are checked here too, for callers without the flags' parsers.
    fn fibre(&self, motion: &GroundMotion) -> Result<Simulated> {
        if self.omega_n.is_some() {
            bail!("--omega-n does not apply to --column fibre: w_n follows from the section after gravity");
        }
        let path = self.section.as_ref().context("--column fibre needs --section FILE.ron")?;
        let sec = outputs::read_section(path)?;
        let h = self.height_m.context("--column fibre needs --height-m H")?;
        let m = self.mass_kg.context("--column fibre needs --mass-kg M")?;
        for (flag, v) in [("--height-m", h), ("--mass-kg", m)] {
            if !(v.is_finite() && v > 0.0) {
                bail!("{flag} must be positive, got {v}");
            }
        }
        let p = match self.axial_load_kn {
            Some(p) if !(p.is_finite() && p >= 0.0) => bail!("--axial-load-kn must be >= 0 (compression), got {p}"),
            Some(p) => p * 1e3,
            None => m * STANDARD_GRAVITY_M_S2,
        };
        let fs = sec.fibre_section(FIBRE_LAYERS)?;
        let opts = ColumnOptions { p_delta: !self.no_p_delta, ..Default::default() };
        let response = simulate_fibre_column(&fs, h, m, p, self.zeta, motion, self.tail.min(10.0), opts)
            .with_context(|| format!("fibre column of {}", path.display()))?;
        Ok(Simulated::Fibre { response, axial_load_n: p, p_delta: !self.no_p_delta })
    }
}
