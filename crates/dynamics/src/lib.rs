//! Dynamics of the rockfrag study: the 2-DOF flexible rocking bridge of section 2
//! (Eqs. (1)-(4): uplift, rocking, impacts, re-contact, overturning) and the fixed-base
//! nonlinear column of the as-built bridge.
//!
//! The crate takes mechanical parameters and a ground acceleration (samples and dt in SI
//! units, [`GroundMotion`]) and returns peak responses; it knows nothing of files,
//! concrete or statistics. Main entry points: [`simulate_rocking`] with a
//! [`RockingBridge`] and [`RockingOptions`], [`simulate_fixed_base`] with a
//! [`FixedBaseColumn`], and [`run_batch`] for many cases in parallel.
//!
//! ```
//! use rockfrag_dynamics::*;
//! let bridge = RockingBridge::from_alpha_r(12.8, 0.05, std::f64::consts::PI / 9.0, 6.0).unwrap();
//! // A strong, long cosine pulse overturns the Fig. 3 testbed.
//! let pulse = GroundMotion::pulse(PulseShape::Cosine, 1.0 * 9.80665, 1.0).unwrap();
//! let r = simulate_rocking(&bridge, &pulse, &RockingOptions::default()).unwrap();
//! assert_eq!(r.class, ResponseClass::Overturned);
//! ```
#![deny(missing_docs)]

mod batch;
pub mod column;
pub mod element;
mod error;
mod fixed_base;
mod ground;
pub mod materials;
mod rocking;
pub mod section;

pub use batch::run_batch;
pub use column::{
    ColumnOptions, FibreColumn, FibreColumnResponse, PushoverPoint, calibrate_sdof, calibrate_sdof_with, pushover,
    simulate_fibre_column,
};
pub use element::ForceBeamColumn;
pub use error::{DynamicsError, Result};
pub use fixed_base::{
    COLLAPSE_DRIFT, Cracking, FixedBaseColumn, FixedBaseResponse, Hysteresis, Softening, simulate_fixed_base,
};
pub use ground::{GroundMotion, PulseShape};
pub use rockfrag_motions::STANDARD_GRAVITY_M_S2;
pub use rocking::{
    ColumnModel, Footing, HistoryPoint, Impact, ImpactRule, InitialState, Landing, ResponseClass, RockingBridge,
    RockingOptions, RockingResponse, impact, impact_velocities, kinetic_energy, mechanical_energy, simulate_rocking,
    simulate_rocking_from,
};
