//! The dynamics crate's one error type: an unphysical parameter (named with its value),
//! or an analysis that cannot go on (chatter past the event limit, no convergence).

/// Errors of the dynamics crate.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum DynamicsError {
    /// A parameter is outside its physical range.
    #[error("invalid parameter {name} = {value}: {reason}")]
    InvalidParameter {
        /// Parameter name (with unit suffix).
        name: &'static str,
        /// The value given.
        value: f64,
        /// Why it is rejected.
        reason: &'static str,
    },
    /// The ground motion holds a NaN or infinity.
    #[error("ground acceleration sample {index} is not finite ({value})")]
    NonFiniteInput {
        /// 0-based sample index.
        index: usize,
        /// The value.
        value: f64,
    },
    /// The ground motion is too short.
    #[error("a ground motion needs at least 2 samples, got {0}")]
    TooShort(usize),
    /// Events accumulate without time advancing (chattering contact).
    #[error("event chatter at t = {time_s} s: more than {limit} events in one record interval")]
    EventChatter {
        /// Time, s.
        time_s: f64,
        /// The event limit per interval.
        limit: usize,
    },
    /// The axial load exceeds what the column's section carries.
    #[error("axial load {axial_load_n} N exceeds the section's squash load {squash_load_n} N")]
    AxialLoad {
        /// The axial load, N (compression).
        axial_load_n: f64,
        /// The section's squash load, N.
        squash_load_n: f64,
    },
    /// A static solution of the fibre column (gravity or a pushover step) or its
    /// element's iterations did not converge.
    #[error("{what} did not converge")]
    StaticNoConvergence {
        /// What: `the element's iterations (the increment divided in 64)` or `the static equilibrium`.
        what: &'static str,
    },
    /// The nonlinear column's equilibrium iteration failed.
    #[error("equilibrium iteration did not converge at t = {time_s} s")]
    NoConvergence {
        /// Time, s.
        time_s: f64,
    },
}

/// Result alias of this crate.
pub type Result<T> = std::result::Result<T, DynamicsError>;

pub(crate) fn invalid(name: &'static str, value: f64, reason: &'static str) -> DynamicsError {
    DynamicsError::InvalidParameter { name, value, reason }
}
