//! Ground motions for rockfrag: PEER NGA records in, every intensity measure of the
//! study out.
//!
//! The study (Seismic fragilities of single-column highway bridges with rocking
//! column-footing, sections 3.2, 4.1 and 4.3) characterises each scaled ground motion by
//! intensity measures (IMs): PGA, PGV, PGD, CAV, CAD, Arias intensity, velocity intensity,
//! spectral accelerations and pseudo-velocities at 0.2 s and 1.0 s, the frequencies of the
//! peak pseudo-acceleration and pseudo-velocity (omega_p, omega_v), PGA/PGV, PGV/PGD and the
//! threshold measure CAV_2. This crate owns:
//!
//! * [`Record`]: a uniformly sampled acceleration history in SI units (m/s^2, s), read
//!   from PEER AT2 files of every header style ([`read_record`], [`parse_peer`]), from
//!   VT2/DT2 velocity and displacement files ([`parse_peer_series`]), or from plain text
//!   columns ([`parse_plain`]); gzip-compressed files are read transparently.
//! * [`integrate`]: velocity and displacement by trapezoidal integration.
//! * [`ResponseSpectrum`]: elastic spectra by the exact piecewise-linear recurrence of
//!   Nigam and Jennings (1969), vectorised across periods.
//! * [`IntensityMeasures`]: all IMs of the study for one record, with units in names.
//! * [`embedded_suite`]: the 100 FEMA P695 horizontal components shipped with the crate.
//! * [`gmm`]: the NGA-West2 ground-motion models BSSA14 and ASK14 and conditional spectra.
//!
//! All quantities are SI; accelerations given in g are converted with
//! [`STANDARD_GRAVITY_M_S2`], the single gravity constant of the whole workspace.
//!
//! ```
//! use rockfrag_motions::{Record, IntensityMeasures, ImOptions, STANDARD_GRAVITY_M_S2};
//! // A 1 Hz sine of 0.3 g amplitude sampled at 100 Hz for 10 s.
//! let dt = 0.01;
//! let a: Vec<f64> = (0..1001)
//!     .map(|i| 0.3 * STANDARD_GRAVITY_M_S2 * (2.0 * std::f64::consts::PI * i as f64 * dt).sin())
//!     .collect();
//! let rec = Record::new("sine", dt, a).unwrap();
//! let ims = IntensityMeasures::compute(&rec, &ImOptions::default()).unwrap();
//! assert!((ims.pga_g - 0.3).abs() < 1e-3);
//! ```
#![deny(missing_docs)]

mod error;
pub mod gmm;
mod ims;
pub mod integrate;
pub use integrate::BaselineCorrection;
mod record;
pub mod select;
mod spectrum;
mod suite;
pub mod synth;
mod units;

pub use error::{MotionError, Result};
pub use ims::{ImOptions, IntensityMeasures, cav_above_threshold, im_column};
pub use record::{
    Header, Record, SeriesKind, SeriesUnit, TimeSeries, parse_peer, parse_peer_series, parse_plain, read_record,
    read_series,
};
pub use spectrum::{
    NjCoefficients, ResponseSpectrum, SpectrumGrid, hermite_interior_peak, log_periods, sa_at_period_m_s2, sdof_history,
};
pub use suite::{SOURCE_HASH, SuiteRecord, embedded_metadata, embedded_suite, load_record_dir};

pub use units::STANDARD_GRAVITY_M_S2;
