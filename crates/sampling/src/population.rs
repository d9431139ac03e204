//! The population: Latin-hypercube samples of Table 1's distributions, Iman-Conover
//! restructured, each bridge with its properties (`sample_population`).

use crate::bridge::{Bridge, Population, properties};
use crate::config::PopulationConfig;
use crate::draw::{LHS_DIMENSIONS, redraw_within_strata};
use crate::error::{Result, SamplingError};
use crate::lhs::{iman_conover, latin_hypercube, max_abs_rank_correlation};
use rand::SeedableRng;
use rayon::prelude::*;

/// Samples the population of `cfg` (seeded by `cfg.seed`) and computes every bridge's
/// properties (in parallel; the result does not depend on the thread count).
pub fn sample_population(cfg: &PopulationConfig) -> Result<Population> {
    cfg.validate()?;
    let mut rng = rand::rngs::StdRng::seed_from_u64(cfg.seed);
    let n = cfg.n;
    let mut u = latin_hypercube(n, LHS_DIMENSIONS, &mut rng);
    let before = max_abs_rank_correlation(&u);
    let after = match cfg.decorrelation {
        crate::config::Decorrelation::None => before,
        crate::config::Decorrelation::ImanConover => iman_conover(&mut u),
    };
    let sample = |i: usize, u: &dyn Fn(usize) -> f64| crate::draw::sample_at(cfg, &crate::draw::Given::default(), i, u);
    // A bridge whose column cannot carry its own axial load (the section analysis finds
    // no equilibrium) is not a bridge of the class: it is redrawn within its own
    // Latin-hypercube strata (every coordinate moved inside the same 1/n interval, from a
    // stream of its own), so every stratum still holds one sample and the ranks, and
    // with them the Iman-Conover correlations, are unchanged; past 50 redraws the column
    // shape and width are drawn afresh (`redraw_within_strata`). `redrawn` counts them.
    let results: Vec<(Bridge, usize)> = (0..n)
        .into_par_iter()
        .map(|i| {
            redraw_within_strata(&u, i, cfg.seed, &|v| {
                let s = sample(i, v);
                properties(&s, cfg).map(|props| Bridge { sample: s, props })
            })
            .map_err(|e| SamplingError::Invalid { what: "population".to_string(), reason: format!("bridge {i} {e}") })
        })
        .collect::<Result<Vec<_>>>()?;
    let redrawn = results.iter().filter(|(_, a)| *a > 0).map(|(b, a)| (b.sample.bridge_id, *a)).collect();
    let bridges = results.into_iter().map(|(b, _)| b).collect();
    Ok(Population { bridges, max_rank_correlation_before: before, max_rank_correlation_after: after, redrawn })
}
