//! The answer for a site (issue 41): multiple-stripe analysis of one bridge with records
//! chosen for each stripe from the site's own hazard, instead of one set scaled to every
//! stripe.
//!
//! - [`hazard`]: the site, the rupture's distances and directivity geometry there, the
//!   ground-motion model's ln PGV and ln Sa, the site's PGV hazard from rated ruptures.
//! - [`target`]: each stripe's target given PGV = its level: the conditional spectrum,
//!   the pulse probability and period, CAV_2 and omega_v.
//! - [`pool`]: recorded motions and motions simulated for the rupture and the site.
//! - [`stripes`]: the pool filled until every stripe can be, and each stripe's records.
//! - [`bias`]: how much scaling moves the answer (scaled against unscaled records).
//! - [`run`]: the whole site assessment: the stripes analysed, the decision, the
//!   footing comparison and the scaling bias.
//! - [`output`]: `site.json`, `stripes.csv`, `targets.csv`, `scaling_bias.csv`, the
//!   figures and `site.md`.

pub mod bias;
mod error;
pub mod figures;
pub mod hazard;
pub mod output;
pub mod pool;
pub mod run;
pub mod stripes;
pub mod target;

pub use error::{Result, SiteError};
pub use hazard::{Site, SiteHazard};
pub use run::{SiteAssessment, SiteInputs, assess_site};
