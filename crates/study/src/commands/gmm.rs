//! `rockfrag gmm`: medians and ln standard deviations of an NGA-West2 ground-motion
//! model (BSSA14, ASK14) for a scenario; the scenario options that `select` shares.

use super::Printed;
use crate::{Result, outputs};
use rockfrag_motions::gmm::{Gmm, GmmScenario, Mechanism};

/// `bssa14` or `ask14`.
pub fn parse_gmm(s: &str) -> std::result::Result<Gmm, String> {
    s.parse().map_err(|e: rockfrag_motions::MotionError| e.to_string())
}

/// `strike-slip`, `reverse`, `normal` or `unspecified`.
pub fn parse_mechanism(s: &str) -> std::result::Result<Mechanism, String> {
    s.parse().map_err(|e: rockfrag_motions::MotionError| e.to_string())
}

/// The scenario options shared by `gmm` and `select --target-scenario`.
#[derive(Debug, Clone)]
#[cfg_attr(feature = "clap", derive(clap::Args))]
pub struct SiteRequest {
    /// Joyner-Boore distance, km (default: R_rup).
    #[cfg_attr(feature = "clap", arg(long))]
    pub rjb_km: Option<f64>,
    /// R_x, km, positive on the hanging wall (default: R_rup).
    #[cfg_attr(feature = "clap", arg(long))]
    pub rx_km: Option<f64>,
    /// Depth to the top of the rupture, km.
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 0.0))]
    pub ztor_km: f64,
    /// Fault dip, degrees.
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 90.0))]
    pub dip_deg: f64,
    /// Style of faulting: strike-slip, reverse, normal (BSSA14 also unspecified).
    #[cfg_attr(feature = "clap", arg(long, default_value = "strike-slip", value_parser = parse_mechanism))]
    pub fault: Mechanism,
}

impl SiteRequest {
    /// The scenario of a magnitude, a rupture distance and V_s30 with these options.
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

/// The options of `rockfrag gmm`.
#[derive(Debug, Clone)]
#[cfg_attr(feature = "clap", derive(clap::Args))]
pub struct GmmRequest {
    /// Ground-motion model: bssa14 or ask14.
    #[cfg_attr(feature = "clap", arg(long, value_parser = parse_gmm))]
    pub model: Gmm,
    /// Moment magnitude.
    #[cfg_attr(feature = "clap", arg(long))]
    pub magnitude: f64,
    /// Closest distance to the rupture, km.
    #[cfg_attr(feature = "clap", arg(long))]
    pub rrup_km: f64,
    /// V_s30, m/s.
    #[cfg_attr(feature = "clap", arg(long))]
    pub vs30: f64,
    #[cfg_attr(feature = "clap", command(flatten))]
    pub site: SiteRequest,
    /// PSA periods, s, comma-separated (default: the 22 periods of the ASK14 table).
    #[cfg_attr(feature = "clap", arg(long, value_delimiter = ','))]
    pub periods: Option<Vec<f64>>,
    /// Print CSV (the default and only format).
    #[cfg_attr(feature = "clap", arg(long))]
    pub csv: bool,
}

impl GmmRequest {
    /// The CSV of medians and sigmas.
    pub fn run(&self) -> Result<Printed> {
        let scenario = self.site.scenario(self.magnitude, self.rrup_km, self.vs30);
        let periods = self.periods.clone().unwrap_or_else(|| rockfrag_motions::gmm::COMMON_PERIODS_S.to_vec());
        Ok(Printed::text(outputs::gmm_csv(self.model, &scenario, &periods)?))
    }
}
