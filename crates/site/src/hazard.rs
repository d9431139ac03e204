//! A site and what a rupture does there: the distances (`rockfrag_portfolio`'s planar
//! rupture), the directivity geometry of the pulse probability, the ground-motion
//! model's ln PGV and ln Sa, and, with rated ruptures, the site's PGV hazard curve.

use crate::error::{Result, invalid, motions};
use rockfrag_motions::gmm::{Gmm, GmmScenario, Im, Mechanism, Prediction};
use rockfrag_portfolio::risk::RatedRupture;
use rockfrag_portfolio::{Rupture, SiteDistances};
use serde::Serialize;

/// V_s30 of a site given without one, m/s: the NEHRP C/D boundary, the assumption of the
/// Bay Area example (`examples/portfolio/bayarea_inventory.csv`).
pub const DEFAULT_VS30_M_S: f64 = 360.0;

/// A site.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Site {
    /// Longitude, degrees east.
    pub lon_deg: f64,
    /// Latitude, degrees north.
    pub lat_deg: f64,
    /// Time-averaged shear-wave velocity of the top 30 m, m/s.
    pub vs30_m_s: f64,
}

impl Site {
    /// Parses `LON,LAT[,VS30]` (degrees, m/s; V_s30 defaults to [`DEFAULT_VS30_M_S`]).
    pub fn parse(s: &str) -> Result<Site> {
        let parts: Vec<&str> = s.split(',').map(str::trim).collect();
        if !(2..=3).contains(&parts.len()) {
            invalid!("--site {s:?}: give LON,LAT or LON,LAT,VS30 (degrees, m/s)");
        }
        let num = |name: &str, v: &str| -> Result<f64> {
            match v.parse::<f64>() {
                Ok(x) if x.is_finite() => Ok(x),
                _ => invalid!("--site {s:?}: {name} {v:?} is not a number"),
            }
        };
        let site = Site {
            lon_deg: num("longitude", parts[0])?,
            lat_deg: num("latitude", parts[1])?,
            vs30_m_s: if parts.len() == 3 { num("V_s30", parts[2])? } else { DEFAULT_VS30_M_S },
        };
        if !(-180.0..=180.0).contains(&site.lon_deg) || !(-90.0..=90.0).contains(&site.lat_deg) {
            invalid!("--site {s:?}: longitude in [-180, 180] and latitude in [-90, 90] degrees");
        }
        if site.vs30_m_s <= 0.0 {
            invalid!("--site {s:?}: V_s30 {} m/s must be positive", site.vs30_m_s);
        }
        Ok(site)
    }
}

/// The directivity geometry of Somerville et al. (1997) as Shahi and Baker (2014) use
/// it: for a strike-slip rupture, s is the distance along strike from the epicentre to
/// the site's projection on the strike line, limited to the rupture's ends, and theta
/// the angle between the strike and the epicentre-to-site ray (0-90 degrees); for a
/// dipping rupture, d is the down-dip distance from the hypocentre to the top edge and
/// phi the angle between the rupture plane and the hypocentre-to-site ray (the site on a
/// local flat earth, equirectangular about the epicentre; errors of a few per cent at
/// 50 km, far below the model's scatter).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Directivity {
    /// s (strike-slip) or d (dipping), km.
    pub s_or_d_km: f64,
    /// theta or phi, degrees.
    pub theta_or_phi_deg: f64,
}

const KM_PER_DEG: f64 = 111.195;

/// Local (east, north) km of a point about an origin.
fn local(lon0: f64, lat0: f64, lon: f64, lat: f64) -> [f64; 2] {
    [(lon - lon0) * lat0.to_radians().cos() * KM_PER_DEG, (lat - lat0) * KM_PER_DEG]
}

/// The directivity geometry of `site` for `rupture` ([`Directivity`]).
pub fn directivity(rupture: &Rupture, site: &Site, d: &SiteDistances) -> Directivity {
    let h = rupture.hypocenter;
    let st = rupture.strike_deg.to_radians();
    let along = [st.sin(), st.cos()];
    let p = local(h.lon_deg, h.lat_deg, site.lon_deg, site.lat_deg);
    if rupture.mechanism() == Mechanism::StrikeSlip || rupture.dip_deg >= 80.0 {
        let ends: Vec<f64> = rupture.corners[..2]
            .iter()
            .map(|c| {
                let q = local(h.lon_deg, h.lat_deg, c.lon_deg, c.lat_deg);
                q[0] * along[0] + q[1] * along[1]
            })
            .collect();
        let a = p[0] * along[0] + p[1] * along[1];
        let c = p[0] * along[1] - p[1] * along[0];
        let s = a.clamp(ends[0].min(ends[1]), ends[0].max(ends[1])).abs();
        Directivity { s_or_d_km: s, theta_or_phi_deg: c.abs().atan2(a.abs()).to_degrees() }
    } else {
        let dip = rupture.dip_deg.to_radians();
        let d_km = ((h.depth_km - rupture.ztor_km()).max(0.0) / dip.sin().max(1e-6)).max(0.0);
        // Angle between the plane and the ray to the site, from R_rup and the ray's
        // length (R_rup is the site's distance to the plane).
        let ray = (p[0] * p[0] + p[1] * p[1] + h.depth_km * h.depth_km).sqrt().max(1e-6);
        let phi = (d.rrup_km / ray).clamp(0.0, 1.0).asin().to_degrees();
        Directivity { s_or_d_km: d_km, theta_or_phi_deg: phi }
    }
}

/// What one rupture does at a site.
#[derive(Debug, Clone, Serialize)]
pub struct SiteHazard {
    /// The site.
    pub site: Site,
    /// The ground-motion model (`bssa14` or `ask14`).
    pub gmm: String,
    #[serde(skip)]
    model: Gmm,
    /// The model's inputs at the site.
    pub scenario: GmmScenario,
    /// The distances.
    pub distances: SiteDistances,
    /// The directivity geometry.
    pub directivity: Directivity,
    /// The rupture's moment magnitude.
    pub magnitude: f64,
    /// The rupture file's name.
    pub rupture: String,
    /// Median PGV, m/s, and its total ln standard deviation.
    pub pgv_median_m_s: f64,
    /// See `pgv_median_m_s`.
    pub pgv_ln_std: f64,
}

impl SiteHazard {
    /// The rupture at the site under `gmm`; a site outside the model's range is refused
    /// with the value (`Gmm::check`).
    pub fn new(rupture: &Rupture, site: Site, gmm: Gmm) -> Result<SiteHazard> {
        let g = rupture.geometry();
        let (scenario, distances) = rupture.scenario_at(&g, site.lon_deg, site.lat_deg, site.vs30_m_s);
        let ctx = format!(
            "site {:.4},{:.4} (V_s30 {} m/s, R_rup {:.1} km) under {}",
            site.lon_deg,
            site.lat_deg,
            site.vs30_m_s,
            distances.rrup_km,
            gmm.name()
        );
        gmm.check(&scenario).map_err(motions(ctx.clone()))?;
        let pgv = gmm.predict(&scenario, Im::Pgv).map_err(motions(ctx))?;
        Ok(SiteHazard {
            site,
            gmm: gmm.name().into(),
            model: gmm,
            scenario,
            directivity: directivity(rupture, &site, &distances),
            distances,
            magnitude: rupture.magnitude,
            rupture: rupture.source.clone(),
            pgv_median_m_s: pgv.median,
            pgv_ln_std: pgv.ln_std,
        })
    }

    /// The model.
    pub fn model(&self) -> Gmm {
        self.model
    }

    /// The model's prediction of Sa(T) (g) at the site.
    pub fn sa(&self, period_s: f64) -> Result<Prediction> {
        self.model.predict(&self.scenario, Im::Sa(period_s)).map_err(motions(format!("Sa({period_s} s) at the site")))
    }

    /// The prediction of PGV (m/s) at another distance: the same rupture and site
    /// condition, the horizontal distances scaled with R_rup ([`SiteHazard::at_distance`]).
    pub fn pgv_at(&self, rrup_km: f64) -> Result<Prediction> {
        let s = self.at_distance(rrup_km);
        self.model.predict(&s, Im::Pgv).map_err(motions(format!("PGV at R_rup {rrup_km:.1} km")))
    }

    /// The model's inputs at R_rup `rrup_km`, the horizontal distances scaled with it.
    pub fn at_distance(&self, rrup_km: f64) -> GmmScenario {
        let k = if self.scenario.rrup_km > 0.0 { rrup_km / self.scenario.rrup_km } else { 1.0 };
        GmmScenario {
            rrup_km,
            rjb_km: (self.scenario.rjb_km * k).min(rrup_km),
            rx_km: self.scenario.rx_km * k,
            ..self.scenario
        }
    }
}

/// The site's PGV hazard curve from rated ruptures: lambda(PGV > x) = sum over ruptures
/// of rate P(PGV > x | rupture), lognormal with the model's median and total sigma at
/// the site (no truncation), on 60 levels log-spaced from 0.01 to 5 m/s, cut where the
/// rate falls below 1e-10 a year.
pub fn hazard_curve(
    list: &[RatedRupture],
    ruptures: &[Rupture],
    site: Site,
    gmm: Gmm,
) -> Result<rockfrag_fragility::HazardCurve> {
    use statrs::distribution::{ContinuousCDF, Normal};
    let preds: Vec<(f64, SiteHazard)> = list
        .iter()
        .zip(ruptures)
        .map(|(r, rup)| Ok((r.annual_rate, SiteHazard::new(rup, site, gmm)?)))
        .collect::<Result<_>>()?;
    let n = Normal::standard();
    let (mut im, mut rate) = (Vec::new(), Vec::new());
    for i in 0..60 {
        let x = 0.01 * (5.0f64 / 0.01).powf(i as f64 / 59.0);
        let lam: f64 = preds.iter().map(|(r, h)| r * n.sf((x / h.pgv_median_m_s).ln() / h.pgv_ln_std)).sum();
        if lam < 1e-10 || rate.last().is_some_and(|l| lam >= *l) {
            break;
        }
        im.push(x);
        rate.push(lam);
    }
    if im.len() < 2 {
        invalid!("--ruptures: the site's PGV hazard falls below 1e-10 a year already at 0.01 m/s");
    }
    Ok(rockfrag_fragility::HazardCurve::new(im, rate)?)
}
