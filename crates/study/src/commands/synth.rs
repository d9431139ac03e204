//! `rockfrag synth`: stochastic ground motions of earthquake scenarios, written as AT2
//! files with a `motions.csv` of scenarios, sampled model parameters and IMs.

use super::Printed;
use crate::motion_files::{simulate_set, simulate_set_calibrated, write_set};
use crate::{Context, Result, bail};
use rockfrag_motions::synth::{
    Fault, PulseChoice, Scenario, ScenarioCount, SynthModel, SynthOptions, parse_scenarios_csv,
};
use std::path::PathBuf;

/// The options of `rockfrag synth`.
#[derive(Debug, Clone)]
#[cfg_attr(feature = "clap", derive(clap::Args))]
pub struct SynthRequest {
    /// Model: far-field (Rezaeian and Der Kiureghian 2010) or near-fault (Dabaghi and
    /// Der Kiureghian 2017, 2018).
    #[cfg_attr(feature = "clap", arg(long, required_unless_present = "scenarios", value_parser = parse_model))]
    pub model: Option<SynthModel>,
    /// Moment magnitude.
    #[cfg_attr(feature = "clap", arg(long, required_unless_present = "scenarios"))]
    pub magnitude: Option<f64>,
    /// Rupture distance, km.
    #[cfg_attr(feature = "clap", arg(long, required_unless_present = "scenarios"))]
    pub rrup_km: Option<f64>,
    /// V_s30, m/s (far field: 600-1500, firm ground; near fault: 180-1100).
    #[cfg_attr(feature = "clap", arg(long, required_unless_present = "scenarios"))]
    pub vs30: Option<f64>,
    /// Style of faulting: strike-slip or reverse.
    #[cfg_attr(feature = "clap", arg(long, default_value = "strike-slip", value_parser = parse_fault))]
    pub fault: Fault,
    /// Velocity pulse (near fault): auto (Shahi-Baker probability), yes or no.
    #[cfg_attr(feature = "clap", arg(long, default_value = "auto", value_parser = parse_pulse))]
    pub pulse: PulseChoice,
    /// Depth to the top of rupture, km (near fault).
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 0.0))]
    pub ztor_km: f64,
    /// Directivity parameter s or d, km (near fault).
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 0.0))]
    pub s_or_d_km: f64,
    /// Directivity angle theta or phi, degrees (near fault).
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 0.0))]
    pub theta_or_phi_deg: f64,
    /// Number of motions.
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 1))]
    pub n: usize,
    /// A scenario list (CSV: model, magnitude, rrup_km, vs30_m_s, count [, fault, pulse,
    /// ztor_km, s_or_d_km, theta_or_phi_deg]) instead of one scenario.
    #[cfg_attr(feature = "clap", arg(long, conflicts_with_all = ["model", "magnitude", "rrup_km"]))]
    pub scenarios: Option<PathBuf>,
    /// Seed.
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 1))]
    pub seed: u64,
    /// Time step, s.
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 0.005))]
    pub dt: f64,
    /// Calibrate the far-field model's Arias-intensity median to an NGA-West2 model
    /// (bssa14 or ask14; a pilot of 200 motions per scenario,
    /// rockfrag_motions::synth::calibrate::PILOT_MOTIONS, recorded as arias_calibration in
    /// motions.csv). Default: the published model.
    #[cfg_attr(feature = "clap", arg(long, value_parser = super::gmm::parse_gmm))]
    pub calibrate: Option<rockfrag_motions::gmm::Gmm>,
    /// Output directory (replaced as a whole once every motion is simulated).
    #[cfg_attr(feature = "clap", arg(long))]
    pub out: PathBuf,
}

/// `far-field` or `near-fault`.
pub fn parse_model(s: &str) -> std::result::Result<SynthModel, String> {
    SynthModel::parse(s).ok_or_else(|| format!("{s:?}: use far-field or near-fault"))
}

/// `strike-slip` or `reverse`.
pub fn parse_fault(s: &str) -> std::result::Result<Fault, String> {
    Fault::parse(s).ok_or_else(|| format!("{s:?}: use strike-slip or reverse"))
}

/// `auto`, `yes` or `no`.
pub fn parse_pulse(s: &str) -> std::result::Result<PulseChoice, String> {
    PulseChoice::parse(s).ok_or_else(|| format!("{s:?}: use auto, yes or no"))
}

/// The scenario rows of the options.
fn rows(a: &SynthRequest) -> Result<Vec<ScenarioCount>> {
    if let Some(p) = &a.scenarios {
        let text = std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display()))?;
        return Ok(parse_scenarios_csv(&text, &p.display().to_string())?);
    }
    if a.n == 0 {
        bail!("--n must be at least 1");
    }
    let (fault, pulse) = (a.fault, a.pulse);
    let scenario = Scenario {
        model: a.model.context("--model is required without --scenarios")?,
        magnitude: a.magnitude.unwrap_or(f64::NAN),
        rrup_km: a.rrup_km.unwrap_or(f64::NAN),
        vs30_m_s: a.vs30.unwrap_or(f64::NAN),
        fault,
        pulse,
        ztor_km: a.ztor_km,
        s_or_d_km: a.s_or_d_km,
        theta_or_phi_deg: a.theta_or_phi_deg,
    };
    scenario.validate()?;
    Ok(vec![ScenarioCount { scenario, count: a.n }])
}

impl SynthRequest {
    /// Simulates and writes the motions; the lines say what was written (and the
    /// calibration, with `--calibrate`).
    pub fn run(&self) -> Result<Printed> {
        let rows = rows(self)?;
        let opts = SynthOptions { dt_s: self.dt };
        let mut lines = Vec::new();
        let motions = match self.calibrate {
            None => simulate_set(&rows, self.seed, &opts)?,
            Some(g) => {
                let (motions, cals) = simulate_set_calibrated(&rows, self.seed, &opts, g)?;
                for (r, c) in rows.iter().zip(&cals) {
                    let ratios = c.ln_ratios.iter().map(|l| format!("{:.2}", l.exp())).collect::<Vec<_>>().join(", ");
                    lines.push(format!(
                        "{}: calibrated to {g}: amplitude x {:.3} (I_a x {:.3}); before it, {g} / model medians of PGV, Sa(0.2, 1, 3 s): {ratios}",
                        r.scenario.label(),
                        c.amplitude_factor,
                        c.arias_factor(),
                    ));
                }
                motions
            }
        };
        write_set(&self.out, &motions)?;
        let pulses = motions.iter().filter(|m| m.params.pulse.is_some()).count();
        lines.push(format!(
            "rockfrag synth: {} motions ({} pulse-like) written to {} with motions.csv",
            motions.len(),
            pulses,
            self.out.display()
        ));
        Ok(Printed { stdout: String::new(), stderr: lines })
    }
}
