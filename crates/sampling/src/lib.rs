//! The bridge class of the rockfrag study (section 3): Latin-hypercube samples of
//! pre-1971 California single-column two- and three-span concrete box-girder bridges
//! (Table 1, Fig. 5), their mechanical properties (deck mass, column stiffness from a
//! fiber moment-curvature analysis, rocking geometry, as-built strength), and the
//! bridge-motion design (640 scaled motions, two per bridge; section 3.2).
//!
//! Main items: [`PopulationConfig`] (a RON configuration; [`DEFAULT_POPULATION_RON`] is
//! the paper's), [`sample_population`] returning a [`Population`] of [`Bridge`]s, the
//! section analysis [`ColumnSection::moment_curvature`], and [`build_design`].
//!
//! ```
//! use rockfrag_sampling::{sample_population, PopulationConfig};
//! let mut cfg = PopulationConfig::study_default();
//! cfg.n = 8;
//! let pop = sample_population(&cfg).unwrap();
//! assert_eq!(pop.bridges.len(), 8);
//! assert!(pop.bridges.iter().all(|b| b.props.tn_s > 0.1 && b.props.alpha_rad > 0.0));
//! ```
#![deny(missing_docs)]

mod bridge;
mod config;
mod design;
mod dist;
mod draw;
mod error;
mod given;
mod lhs;
mod population;
mod section;

pub use bridge::{
    Bridge, BridgeProperties, BridgeSample, Population, cantilever_stiffness_n_m, column_section, deck_weight_n_m,
    properties, quantiles_5_50_95, tributary_length_m,
};
pub use config::{Assumptions, ColumnSpec, DEFAULT_POPULATION_RON, Decorrelation, PopulationConfig};
pub use design::{Case, Design, DesignConfig, Motion, ScaleGroup, build_design, build_design_from_list};
pub use dist::Dist;
pub use draw::{Given, GivenColumn, LHS_DIMENSIONS};
pub use error::{Result, SamplingError};
pub use given::{GivenSample, sample_given};
pub use lhs::{iman_conover, latin_hypercube, max_abs_rank_correlation};
pub use population::sample_population;
pub use section::{ColumnSection, ConcreteModel, FIBRE_LAYERS, MomentCurvature, Shape};
