//! `rockfrag synth`: stochastic ground motions of earthquake scenarios, written as AT2
//! files with a `motions.csv` of scenarios, sampled model parameters and IMs.
use anyhow::{Context, Result, bail};
use rockfrag_motions::synth::{
    Fault, PulseChoice, Scenario, ScenarioCount, SynthModel, SynthOptions, parse_scenarios_csv,
};
use rockfrag_study::motion_files::{simulate_set, simulate_set_calibrated, write_set};
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `rockfrag synth`.
#[derive(Debug, clap::Args)]
pub struct SynthArgs {
    /// Model: far-field (Rezaeian and Der Kiureghian 2010) or near-fault (Dabaghi and
    /// Der Kiureghian 2017, 2018).
    #[arg(long, required_unless_present = "scenarios", value_parser = parse_model)]
    model: Option<SynthModel>,
    /// Moment magnitude.
    #[arg(long, required_unless_present = "scenarios")]
    magnitude: Option<f64>,
    /// Rupture distance, km.
    #[arg(long, required_unless_present = "scenarios")]
    rrup_km: Option<f64>,
    /// V_s30, m/s (far field: 600-1500, firm ground; near fault: 180-1100).
    #[arg(long, required_unless_present = "scenarios")]
    vs30: Option<f64>,
    /// Style of faulting: strike-slip or reverse.
    #[arg(long, default_value = "strike-slip", value_parser = parse_fault)]
    fault: Fault,
    /// Velocity pulse (near fault): auto (Shahi-Baker probability), yes or no.
    #[arg(long, default_value = "auto", value_parser = parse_pulse)]
    pulse: PulseChoice,
    /// Depth to the top of rupture, km (near fault).
    #[arg(long, default_value_t = 0.0)]
    ztor_km: f64,
    /// Directivity parameter s or d, km (near fault).
    #[arg(long, default_value_t = 0.0)]
    s_or_d_km: f64,
    /// Directivity angle theta or phi, degrees (near fault).
    #[arg(long, default_value_t = 0.0)]
    theta_or_phi_deg: f64,
    /// Number of motions.
    #[arg(long, default_value_t = 1)]
    n: usize,
    /// A scenario list (CSV: model, magnitude, rrup_km, vs30_m_s, count [, fault, pulse,
    /// ztor_km, s_or_d_km, theta_or_phi_deg]) instead of one scenario.
    #[arg(long, conflicts_with_all = ["model", "magnitude", "rrup_km"])]
    scenarios: Option<PathBuf>,
    /// Seed.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Time step, s.
    #[arg(long, default_value_t = 0.005)]
    dt: f64,
    /// Calibrate the far-field model's Arias-intensity median to an NGA-West2 model
    /// (bssa14 or ask14; a pilot of 200 motions per scenario,
    /// rockfrag_motions::synth::calibrate::PILOT_MOTIONS, recorded as arias_calibration in
    /// motions.csv). Default: the published model.
    #[arg(long, value_parser = crate::gmm_cmd::parse_gmm)]
    calibrate: Option<rockfrag_motions::gmm::Gmm>,
    /// Output directory (replaced as a whole once every motion is simulated).
    #[arg(long)]
    out: PathBuf,
}

/// The scenario rows of the arguments.
fn parse_model(s: &str) -> Result<SynthModel, String> {
    SynthModel::parse(s).ok_or_else(|| format!("{s:?}: use far-field or near-fault"))
}

fn parse_fault(s: &str) -> Result<Fault, String> {
    Fault::parse(s).ok_or_else(|| format!("{s:?}: use strike-slip or reverse"))
}

fn parse_pulse(s: &str) -> Result<PulseChoice, String> {
    PulseChoice::parse(s).ok_or_else(|| format!("{s:?}: use auto, yes or no"))
}

fn rows(a: &SynthArgs) -> Result<Vec<ScenarioCount>> {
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

pub fn synth(a: SynthArgs) -> Result<ExitCode> {
    let rows = rows(&a)?;
    let opts = SynthOptions { dt_s: a.dt };
    let motions = match a.calibrate {
        None => simulate_set(&rows, a.seed, &opts)?,
        Some(g) => {
            let (motions, cals) = simulate_set_calibrated(&rows, a.seed, &opts, g)?;
            for (r, c) in rows.iter().zip(&cals) {
                eprintln!(
                    "{}: calibrated to {g}: amplitude x {:.3} (I_a x {:.3}); before it, {g} / model medians of PGV, Sa(0.2, 1, 3 s): {}",
                    r.scenario.label(),
                    c.amplitude_factor,
                    c.arias_factor(),
                    c.ln_ratios.iter().map(|l| format!("{:.2}", l.exp())).collect::<Vec<_>>().join(", ")
                );
            }
            motions
        }
    };
    write_set(&a.out, &motions)?;
    let pulses = motions.iter().filter(|m| m.params.pulse.is_some()).count();
    eprintln!(
        "rockfrag synth: {} motions ({} pulse-like) written to {} with motions.csv",
        motions.len(),
        pulses,
        a.out.display()
    );
    Ok(ExitCode::SUCCESS)
}
