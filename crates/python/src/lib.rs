//! `rockfrag` from Python: the library crates as a CPython extension module (PyO3,
//! stable ABI 3.9+), numpy arrays in and pandas DataFrames out.
//!
//! Every function calls the same library code as the `rockfrag` binary, and the
//! tables and dictionaries are the binary's own: the keys of `simulate --json` come from
//! `rockfrag_study::outputs::rocking_json`, the columns of `sample --csv` from
//! `rockfrag_study::outputs::population_csv`, and so on. A table reaches pandas as the
//! very CSV text the binary prints, so every number is the binary's to the last bit
//! (`float_precision="round_trip"` on pandas 1-2; pandas 3 parses exactly by default).
//!
//! Conventions:
//! - accelerations in g (as in AT2 files), SI everywhere else, units in the names;
//! - a float64, C-contiguous 1-D array is read in place; anything else array-like is
//!   converted once by numpy (a complex, string or object array, or one that is not
//!   1-D, is refused);
//! - errors are Python exceptions with rockfrag's messages: `FileNotFoundError` /
//!   `PermissionError` / `OSError` for files, `ValueError` for bad values, `TypeError`
//!   for arguments of the wrong kind; a Rust panic (a bug) becomes `RuntimeError`;
//! - long calls (`ims`, `spectrum`, `synth`, the simulations, `fragility`,
//!   `Study.run`) release the GIL, and rayon runs in parallel inside them.

mod assess;
mod convert;
mod dynamics;
mod fragility;
mod motions;
mod portfolio;
mod study;

use pyo3::prelude::*;

/// Panics with `message`: the test hook of the panic guard (a panic must reach
/// Python as `RuntimeError`, never as PyO3's `PanicException`).
#[pyfunction]
fn _panic(message: &str) -> PyResult<()> {
    convert::guard(|| panic!("{message}"))
}

/// The Python module `rockfrag`.
#[pymodule]
fn rockfrag(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<motions::PyRecord>()?;
    m.add_class::<study::PyStudy>()?;
    m.add_class::<study::PyStudyResult>()?;
    m.add_function(wrap_pyfunction!(motions::read_record, m)?)?;
    m.add_function(wrap_pyfunction!(motions::embedded_suite, m)?)?;
    m.add_function(wrap_pyfunction!(motions::ims, m)?)?;
    m.add_function(wrap_pyfunction!(motions::spectrum, m)?)?;
    m.add_function(wrap_pyfunction!(motions::synth, m)?)?;
    m.add_function(wrap_pyfunction!(dynamics::simulate_rocking, m)?)?;
    m.add_function(wrap_pyfunction!(dynamics::simulate_fixed_base, m)?)?;
    m.add_function(wrap_pyfunction!(fragility::sample_population, m)?)?;
    m.add_function(wrap_pyfunction!(fragility::fragility, m)?)?;
    m.add_function(wrap_pyfunction!(motions::gmm, m)?)?;
    m.add_function(wrap_pyfunction!(motions::conditional_spectrum, m)?)?;
    m.add_function(wrap_pyfunction!(study::read_cases, m)?)?;
    m.add_function(wrap_pyfunction!(assess::assess, m)?)?;
    m.add_function(wrap_pyfunction!(portfolio::portfolio_scenario, m)?)?;
    m.add_function(wrap_pyfunction!(portfolio::portfolio_risk, m)?)?;
    m.add_function(wrap_pyfunction!(_panic, m)?)?;
    Ok(())
}
