//! Scenario damage and annual risk of a bridge inventory under spatially correlated
//! ground motion: the regional question behind the study (how many bridges does a
//! Hayward M 7 leave at extensive damage or worse, as built and with rocking isolation,
//! and at what annual loss?), with OpenQuake's inputs and outputs.
//!
//! - [`Inventory`]: bridges with positions, V_s30, taxonomy and costs (CSV).
//! - [`Rupture`]: an OpenQuake NRML `singlePlaneRupture` and exact site distances.
//! - [`FragilitySet`]: OpenQuake NRML continuous fragility models and pelicun CSV.
//! - [`correlation`]: Jayaram-Baker (2009) across sites, Baker-Jayaram (2008) across
//!   IMTs, the Cholesky factor and its grid approximation past about 10^4 sites.
//! - [`Scenario`]: fields in blocks, reduced as they are made; [`Partial`]s of block
//!   ranges (shards) merge exactly; [`ScenarioResult`] and [`output`] give OpenQuake's
//!   `avg_damages` and `risk_by_event` and the figures.
//! - [`risk`]: expected annual numbers, loss and exceedance curves over rated ruptures.
//!
//! Checked against OpenQuake engine 3.26.2 `scenario_damage` on the same inputs
//! (`tools/reference/openquake_portfolio.py`, `tests/openquake.rs`).
#![deny(missing_docs)]

pub mod correlation;
mod error;
pub mod fragility;
pub mod html;
pub mod inventory;
pub mod normal;
pub mod notes;
pub mod output;
pub mod plan;
pub mod request;
pub mod results;
pub mod risk;
pub mod rupture;
pub mod scenario;
pub mod stats;
pub mod svg;
pub mod text;

pub use error::{PortfolioError, Result};
pub use fragility::{FragilityFunction, FragilitySet, Imt, LimitState};
pub use inventory::{Bridge, Inventory, InventoryDefaults};
pub use results::ScenarioResult;
pub use rupture::{Rupture, SiteDistances};
pub use scenario::{BLOCK, Grouping, Partial, Scenario, ScenarioOptions};
