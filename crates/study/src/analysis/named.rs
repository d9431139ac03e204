//! Named serde forms of the tuples and fixed arrays that the analyses compute with, so
//! that the report's templates read every value by a field name (`x.value`, not
//! `x[0]`), for `#[serde(serialize_with = "...")]` on the results' fields.

use serde::{Serialize, Serializer};

/// An estimate and its standard error.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Estimate {
    /// The estimate.
    pub value: f64,
    /// Its standard error.
    pub std_error: f64,
}

/// `(estimate, standard error)` as an [`Estimate`].
pub fn estimate<S: Serializer>(x: &(f64, f64), s: S) -> Result<S::Ok, S::Error> {
    Estimate { value: x.0, std_error: x.1 }.serialize(s)
}

/// One value per damage state DS1-DS4 (slight, moderate, extensive, complete).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PerState<T> {
    /// DS1.
    pub ds1: T,
    /// DS2.
    pub ds2: T,
    /// DS3.
    pub ds3: T,
    /// DS4.
    pub ds4: T,
}

impl<T: Copy> From<[T; 4]> for PerState<T> {
    fn from([ds1, ds2, ds3, ds4]: [T; 4]) -> PerState<T> {
        PerState { ds1, ds2, ds3, ds4 }
    }
}

/// A DS1-DS4 array as a [`PerState`].
pub fn per_state<T: Copy + Serialize, S: Serializer>(v: &[T; 4], s: S) -> Result<S::Ok, S::Error> {
    PerState::from(*v).serialize(s)
}

/// The p-values of an IM's residuals against the scenario (sufficiency).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Sufficiency {
    /// Against M.
    pub magnitude: Option<f64>,
    /// Against ln R_rup.
    pub ln_rrup: Option<f64>,
    /// Against ln (scale factor).
    pub ln_scale: Option<f64>,
}

/// `[p(M), p(ln R), p(ln SF)]` as a [`Sufficiency`].
pub fn sufficiency<S: Serializer>(p: &[Option<f64>; 3], s: S) -> Result<S::Ok, S::Error> {
    Sufficiency { magnitude: p[0], ln_rrup: p[1], ln_scale: p[2] }.serialize(s)
}

/// The lowest and highest scale factor a stripe analyses.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Caps {
    /// Lowest.
    pub min: f64,
    /// Highest.
    pub max: f64,
}

/// `(min, max)` as [`Caps`].
pub fn caps<S: Serializer>(c: &(f64, f64), s: S) -> Result<S::Ok, S::Error> {
    Caps { min: c.0, max: c.1 }.serialize(s)
}

/// The cases of one stripe by status and class.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct StripeCounts {
    /// Analysed.
    pub analysed: usize,
    /// Out of the scale caps.
    pub out_of_range: usize,
    /// Failed.
    pub failed: usize,
    /// Full contact.
    pub full_contact: usize,
    /// Rocking.
    pub rocking: usize,
    /// Overturned.
    pub overturned: usize,
}

/// Per-stripe `[analysed, out of range, failed, full contact, rocking, overturned]` as
/// [`StripeCounts`].
pub fn stripe_counts<S: Serializer>(v: &[[usize; 6]], s: S) -> Result<S::Ok, S::Error> {
    s.collect_seq(v.iter().map(|c| StripeCounts {
        analysed: c[0],
        out_of_range: c[1],
        failed: c[2],
        full_contact: c[3],
        rocking: c[4],
        overturned: c[5],
    }))
}

/// The observed class shares of one stripe.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ObservedShares {
    /// P(U): share of the analysed cases that uplifted.
    pub p_uplift: f64,
    /// P(O): share that overturned.
    pub p_overturn: f64,
}

/// Per-stripe `(P(U), P(O))` as [`ObservedShares`].
pub fn observed_shares<S: Serializer>(v: &[(f64, f64)], s: S) -> Result<S::Ok, S::Error> {
    s.collect_seq(v.iter().map(|&(p_uplift, p_overturn)| ObservedShares { p_uplift, p_overturn }))
}
