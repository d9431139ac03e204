//! The fragility crate's one error type: a model set, capacity, hazard curve or
//! scenario that cannot be evaluated, named with its value.

/// Errors of the fragility crate.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum FragilityError {
    /// No built-in model set of that name.
    #[error(
        "unknown model set {0:?}: not a file, nor a built-in set (study, study-stepwise, paper-as-printed, paper-corrected)"
    )]
    UnknownModelSet(String),
    /// A model file does not parse: the file, line and key or value named.
    #[error("model set {0}")]
    Parse(String),
    /// A model needs a quantity the scenario does not define.
    #[error("model {model} needs {quantity} for predictor {predictor}, which the scenario does not define")]
    MissingQuantity {
        /// Model name.
        model: String,
        /// Predictor name.
        predictor: String,
        /// The missing quantity.
        quantity: &'static str,
    },
    /// A hazard curve that is not positive and decreasing.
    #[error("hazard curve: {0}")]
    Hazard(String),
    /// A hazard curve file that does not parse (the message names the file and line).
    #[error("{0}")]
    HazardFile(String),
    /// A hazard curve file whose values are not a hazard curve.
    #[error("{name} (rows counted after the header)")]
    HazardValues {
        /// The file.
        name: String,
        /// What is wrong with the curve.
        #[source]
        source: Box<FragilityError>,
    },
    /// A parameter out of range.
    #[error("invalid {what} = {value}: {reason}")]
    Invalid {
        /// Which.
        what: &'static str,
        /// Value.
        value: f64,
        /// Why.
        reason: &'static str,
    },
    /// A predictor evaluates to a non-finite value (log of a non-positive quantity).
    #[error("predictor {predictor} is not finite for the scenario (log of a non-positive value)")]
    NonFinitePredictor {
        /// Predictor name.
        predictor: String,
    },
}

/// Result alias of this crate.
pub type Result<T> = std::result::Result<T, FragilityError>;
