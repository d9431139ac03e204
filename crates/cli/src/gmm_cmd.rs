//! `rockfrag gmm`: medians and ln standard deviations of an NGA-West2 ground-motion
//! model (BSSA14, ASK14) for a scenario.
use anyhow::Result;
use rockfrag_motions::gmm::{Gmm, GmmScenario, Mechanism};
use std::io::Write;
use std::process::ExitCode;

pub fn parse_gmm(s: &str) -> Result<Gmm, String> {
    s.parse().map_err(|e: rockfrag_motions::MotionError| e.to_string())
}

pub fn parse_mechanism(s: &str) -> Result<Mechanism, String> {
    s.parse().map_err(|e: rockfrag_motions::MotionError| e.to_string())
}

/// The scenario options shared by `gmm` and `select --target-scenario`.
#[derive(Debug, Clone, clap::Args)]
pub struct SiteArgs {
    /// Joyner-Boore distance, km (default: R_rup).
    #[arg(long)]
    pub rjb_km: Option<f64>,
    /// R_x, km, positive on the hanging wall (default: R_rup).
    #[arg(long)]
    pub rx_km: Option<f64>,
    /// Depth to the top of the rupture, km.
    #[arg(long, default_value_t = 0.0)]
    pub ztor_km: f64,
    /// Fault dip, degrees.
    #[arg(long, default_value_t = 90.0)]
    pub dip_deg: f64,
    /// Style of faulting: strike-slip, reverse, normal (BSSA14 also unspecified).
    #[arg(long, default_value = "strike-slip", value_parser = parse_mechanism)]
    pub fault: Mechanism,
}

impl SiteArgs {
    pub fn scenario(&self, magnitude: f64, rrup_km: f64, vs30_m_s: f64) -> GmmScenario {
        GmmScenario {
            magnitude,
            rrup_km,
            rjb_km: self.rjb_km.unwrap_or(rrup_km),
            rx_km: self.rx_km.unwrap_or(rrup_km),
            vs30_m_s,
            ztor_km: self.ztor_km,
            dip_deg: self.dip_deg,
            mechanism: self.fault,
        }
    }
}

/// Arguments of `rockfrag gmm`.
#[derive(Debug, clap::Args)]
pub struct GmmArgs {
    /// Ground-motion model: bssa14 or ask14.
    #[arg(long, value_parser = parse_gmm)]
    model: Gmm,
    /// Moment magnitude.
    #[arg(long)]
    magnitude: f64,
    /// Closest distance to the rupture, km.
    #[arg(long)]
    rrup_km: f64,
    /// V_s30, m/s.
    #[arg(long)]
    vs30: f64,
    #[command(flatten)]
    site: SiteArgs,
    /// PSA periods, s, comma-separated (default: the 22 periods of the ASK14 table).
    #[arg(long, value_delimiter = ',')]
    periods: Option<Vec<f64>>,
    /// Print CSV (the default and only format).
    #[arg(long)]
    csv: bool,
}

pub fn gmm(a: GmmArgs) -> Result<ExitCode> {
    let scenario = a.site.scenario(a.magnitude, a.rrup_km, a.vs30);
    let periods = a.periods.unwrap_or_else(|| rockfrag_motions::gmm::COMMON_PERIODS_S.to_vec());
    let text = rockfrag_study::outputs::gmm_csv(a.model, &scenario, &periods)?;
    std::io::stdout().lock().write_all(text.as_bytes())?;
    Ok(ExitCode::SUCCESS)
}
