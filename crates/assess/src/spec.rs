//! The options that an assessment and a study share: the as-built column model and its
//! integration, the stripes of a multiple-stripe analysis and the slenderness sweep
//! (`--alphas`), with their parsers. Errors name the option and the value.

use crate::{Context, Result, bail};

/// The model of the as-built (fixed-base) column.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum AsBuiltModel {
    /// The fibre beam-column with P-Delta (`rockfrag_dynamics::column`, the paper's
    /// finite-element model): the default. It can collapse.
    #[default]
    Fibre,
    /// The single-degree-of-freedom column (`hysteresis`), the fast option.
    Sdof,
}

impl AsBuiltModel {
    /// `fibre` or `sdof`.
    pub fn as_str(&self) -> &'static str {
        match self {
            AsBuiltModel::Fibre => "fibre",
            AsBuiltModel::Sdof => "sdof",
        }
    }

    /// The other model.
    pub fn other(&self) -> AsBuiltModel {
        match self {
            AsBuiltModel::Fibre => AsBuiltModel::Sdof,
            AsBuiltModel::Sdof => AsBuiltModel::Fibre,
        }
    }
}

/// The intensity measure of a multiple-stripe study.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum StripeIm {
    /// PGV, m/s.
    Pgv,
    /// Sa(T_n) of each bridge (5 % damping), g.
    SaTn,
    /// Sa(1.0 s) (5 % damping), g.
    Sa1,
}

impl StripeIm {
    /// The name in `--stripes` and the report.
    pub fn as_str(&self) -> &'static str {
        match self {
            StripeIm::Pgv => "pgv",
            StripeIm::SaTn => "satn",
            StripeIm::Sa1 => "sa1",
        }
    }

    /// The unit of the levels.
    pub fn unit(&self) -> &'static str {
        match self {
            StripeIm::Pgv => "m/s",
            _ => "g",
        }
    }
}

fn default_scale_min() -> f64 {
    0.2
}

fn default_scale_max() -> f64 {
    5.0
}

/// A multiple-stripe study (Baker 2015): every motion of the set scaled to each level of
/// `im` for every bridge, so cases = bridges x motions x levels. A case whose scale
/// factor falls outside [scale_min, scale_max] is written with status `out_of_range`
/// and counted per stripe, never analysed and never dropped.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Stripes {
    /// The IM the motions are scaled to.
    pub im: StripeIm,
    /// The levels, increasing, in the IM's unit (m/s or g).
    pub levels: Vec<f64>,
    /// Smallest scale factor analysed (default 0.2).
    #[serde(default = "default_scale_min")]
    pub scale_min: f64,
    /// Largest scale factor analysed (default 5).
    #[serde(default = "default_scale_max")]
    pub scale_max: f64,
}

impl Stripes {
    /// Parses `IM:FROM:TO:N` (N levels evenly spaced in ln IM), e.g. `pgv:0.05:2.0:12`.
    pub fn parse(s: &str) -> Result<Stripes> {
        let parts: Vec<&str> = s.split(':').collect();
        if parts.len() != 4 {
            bail!("--stripes {s:?}: expected IM:FROM:TO:N, e.g. pgv:0.05:2.0:12");
        }
        let im = match parts[0].to_ascii_lowercase().as_str() {
            "pgv" => StripeIm::Pgv,
            "satn" => StripeIm::SaTn,
            "sa1" => StripeIm::Sa1,
            x => bail!("--stripes {s:?}: unknown IM {x:?} (pgv, satn or sa1)"),
        };
        let num = |x: &str, what: &str| -> Result<f64> {
            x.parse::<f64>().with_context(|| format!("--stripes {s:?}: {what} {x:?} is not a number"))
        };
        let (from, to) = (num(parts[1], "FROM")?, num(parts[2], "TO")?);
        let n: usize = parts[3].parse().with_context(|| format!("--stripes {s:?}: N {:?} is not a count", parts[3]))?;
        if n == 0 {
            bail!("--stripes {s:?}: N must be at least 1");
        }
        let levels = if n == 1 {
            vec![from]
        } else {
            // The ends exactly as written; log-spaced between.
            (0..n)
                .map(|i| match i {
                    0 => from,
                    i if i == n - 1 => to,
                    i => (from.ln() + (to.ln() - from.ln()) * i as f64 / (n - 1) as f64).exp(),
                })
                .collect()
        };
        let st = Stripes { im, levels, scale_min: default_scale_min(), scale_max: default_scale_max() };
        st.validate()?;
        Ok(st)
    }

    /// Levels positive, finite and increasing; 0 < scale_min < scale_max.
    pub fn validate(&self) -> Result<()> {
        if self.levels.is_empty() {
            bail!("stripes: at least one level is needed");
        }
        for (i, l) in self.levels.iter().enumerate() {
            if !(l.is_finite() && *l > 0.0) {
                bail!("stripes: level {i} = {l} is not a positive number");
            }
            if i > 0 && *l <= self.levels[i - 1] {
                bail!("stripes: the levels must increase (level {i} = {l} after {})", self.levels[i - 1]);
            }
        }
        if !(self.scale_min.is_finite()
            && self.scale_min > 0.0
            && self.scale_max > self.scale_min
            && self.scale_max.is_finite())
        {
            bail!(
                "stripes: the scale-factor caps must satisfy 0 < scale_min < scale_max, got {} and {}",
                self.scale_min,
                self.scale_max
            );
        }
        Ok(())
    }
}

fn parse_angle(s: &str, whole: &str) -> Result<f64> {
    let t = s.trim();
    let bad = || crate::AssessError::Invalid(format!("--alphas {whole:?}: {t:?} is not an angle (0.2, pi/15, 2pi/15)"));
    let v = if let Some(pos) = t.find("pi") {
        let k = &t[..pos].trim_end_matches('*');
        let k: f64 = if k.is_empty() { 1.0 } else { k.parse().map_err(|_| bad())? };
        let rest = &t[pos + 2..];
        let d: f64 = match rest.strip_prefix('/') {
            Some(d) => d.parse().map_err(|_| bad())?,
            None if rest.is_empty() => 1.0,
            None => return Err(bad()),
        };
        k * std::f64::consts::PI / d
    } else {
        t.parse().map_err(|_| bad())?
    };
    Ok(v)
}

/// A model set: a built-in one (`study`, the default study's paper-form refit;
/// `study-stepwise`; `paper-as-printed`, alias `paper`; `paper-corrected`, alias
/// `paper_corrected`) or a RON file (a study's `models.ron`); a name that is neither is
/// refused with the built-in names. (`--models` of `assess`, `fragility`, `design`,
/// `validate` and `portfolio fragility`.)
pub fn load_models(spec: &str) -> Result<rockfrag_fragility::ModelSet> {
    use rockfrag_fragility::ModelSet;
    if ModelSet::BUILTIN.contains(&spec) || spec == "paper" || spec == "paper_corrected" {
        return Ok(ModelSet::builtin(spec)?);
    }
    let path = std::path::Path::new(spec);
    if !path.exists() {
        return Ok(ModelSet::builtin(spec)?);
    }
    let text = std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    Ok(ModelSet::from_ron(&text, &path.display().to_string())?)
}

/// `--alphas FROM:TO:N` (evenly spaced, ends included; each end a number or `pi/N`,
/// `K pi/N`) or a single angle.
pub fn parse_alphas(s: &str) -> Result<Vec<f64>> {
    let parts: Vec<&str> = s.split(':').collect();
    let out = match parts.as_slice() {
        [one] => vec![parse_angle(one, s)?],
        [a, b, n] => {
            let (lo, hi) = (parse_angle(a, s)?, parse_angle(b, s)?);
            // An end out of range is named as the user wrote it.
            for (end, v) in [(a, lo), (b, hi)] {
                if !(v.is_finite() && v > 0.0 && v < std::f64::consts::FRAC_PI_4) {
                    bail!("--alphas {s:?}: the end {:?} ({v:.4} rad) is outside (0, pi/4)", end.trim());
                }
            }
            let n: usize = n
                .trim()
                .parse()
                .map_err(|_| crate::AssessError::Invalid(format!("--alphas {s:?}: N {n:?} is not a count")))?;
            if n == 0 {
                bail!("--alphas {s:?}: N must be at least 1");
            }
            if n == 1 { vec![lo] } else { (0..n).map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64).collect() }
        }
        _ => bail!("--alphas {s:?}: expected FROM:TO:N (e.g. pi/30:pi/8:8) or one angle"),
    };
    check_alphas(&out).map_err(|e| crate::AssessError::Invalid(format!("--alphas {s:?}: {e}")))?;
    Ok(out)
}

pub fn check_alphas(a: &[f64]) -> Result<()> {
    if a.is_empty() {
        bail!("no alpha");
    }
    for (i, &x) in a.iter().enumerate() {
        if !(x.is_finite() && x > 0.0 && x < std::f64::consts::FRAC_PI_4) {
            bail!("alpha {x} rad is outside (0, pi/4)");
        }
        if i > 0 && x <= a[i - 1] {
            bail!("the alphas must increase ({x} after {})", a[i - 1]);
        }
    }
    Ok(())
}

/// The rocking bridge's column (issues 30 and 44, "one column, two systems").
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum RockingColumn {
    /// The as-built SDOF column calibrated to the fibre column's pushover
    /// (`rockfrag_dynamics::calibrate_sdof_with`: the secant stiffness at 0.6 of the peak
    /// strength, the modified-Clough hysteresis, the strength loss and P-Delta) as the
    /// rocking bridge's column at every amplitude, in full contact and while rocking
    /// (`RockingBridge::with_column`), so that the two systems differ only by the
    /// footing. Its w_n is the secant stiffness', T_n the effective period at yield. The
    /// default (ARCHITECTURE.md, "One column at every amplitude").
    #[default]
    Hysteretic,
    /// Linear at the as-built fibre column's own small-amplitude stiffness: the lateral
    /// tangent of `rockfrag_dynamics::FibreColumn` after gravity (issue 30; a sensitivity
    /// row since issue 44).
    FibreInitial,
    /// Linear at the population's cracked stiffness, Caltrans SDC I_eff = M_n / (E_c
    /// phi_y) of the section's idealised moment-curvature curve under the deck weight
    /// (the paper's idealisation; `caltrans_stiffness_n_m`; a sensitivity row).
    Caltrans,
}

impl RockingColumn {
    /// Every choice, the default first.
    pub const ALL: [RockingColumn; 3] =
        [RockingColumn::Hysteretic, RockingColumn::FibreInitial, RockingColumn::Caltrans];

    /// `hysteretic`, `fibre-initial` or `caltrans`.
    pub fn as_str(&self) -> &'static str {
        match self {
            RockingColumn::Hysteretic => "hysteretic",
            RockingColumn::FibreInitial => "fibre-initial",
            RockingColumn::Caltrans => "caltrans",
        }
    }
}

impl std::str::FromStr for RockingColumn {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        RockingColumn::ALL
            .into_iter()
            .find(|c| c.as_str() == s)
            .ok_or_else(|| format!("unknown rocking column {s:?} (hysteretic, fibre-initial or caltrans)"))
    }
}

/// How the fibre as-built column integrates its sections along the height (issue 30,
/// "an as-built softening branch that does not depend on the mesh").
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum FibreIntegration {
    /// Plastic-hinge integration at the base (Scott and Fenves 2006, OpenSees'
    /// `HingeRadau` with lp_J = 0 and 2 interior points), the hinge length of Priestley,
    /// Seible and Calvi (1996) Eq. (5.31) for the column's height: the default. Past
    /// peak strength the curvature localises over l_p, so the softening branch, DS4 and
    /// collapse do not depend on the number of sections.
    #[default]
    HingeRadau,
    /// Gauss-Lobatto with this many points (3 to 7) over the whole height, OpenSees'
    /// `forceBeamColumn` default (the study before issue 30 used 5): its softening
    /// branch localises over the base point's weight and changes with the count.
    Lobatto(usize),
}

impl FibreIntegration {
    /// The column options of `section` as a cantilever of height `height_m`.
    pub fn options(
        &self,
        section: &rockfrag_sampling::ColumnSection,
        height_m: f64,
    ) -> rockfrag_dynamics::ColumnOptions {
        match self {
            FibreIntegration::HingeRadau => {
                rockfrag_dynamics::ColumnOptions::hinge(section.plastic_hinge_length_m(height_m))
            }
            FibreIntegration::Lobatto(n) => {
                rockfrag_dynamics::ColumnOptions { integration_points: *n, ..Default::default() }
            }
        }
    }

    /// The integration in words, for a report.
    pub fn describe(&self) -> String {
        match self {
            FibreIntegration::HingeRadau => {
                "plastic-hinge integration at the base (HingeRadau, l_p of Priestley et al. 1996, Eq. 5.31)".into()
            }
            FibreIntegration::Lobatto(n) => format!("{n} Gauss-Lobatto sections over the height"),
        }
    }

    /// `hinge-radau` or `lobatto-N`.
    pub fn label(&self) -> String {
        match self {
            FibreIntegration::HingeRadau => "hinge-radau".into(),
            FibreIntegration::Lobatto(n) => format!("lobatto-{n}"),
        }
    }
}
