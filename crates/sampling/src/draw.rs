//! Drawing one bridge from the population's distributions (Table 1) at unit
//! coordinates, with what is known of it held ([`Given`]), and the redraw of a point
//! whose column cannot carry its deck: shared by the population
//! (`crate::sample_population`) and a known bridge's samples (`crate::sample_given`).

use crate::bridge::BridgeSample;
use crate::config::PopulationConfig;
use crate::error::{Result, SamplingError, invalid};
use crate::section::Shape;
use rand::SeedableRng;

/// Number of LHS dimensions: fc, fy, rho, zeta, L1, L2/L1, B_d, H, footing ratio, spans,
/// shape, width.
pub const LHS_DIMENSIONS: usize = 12;

/// A known column: shape, transverse width and longitudinal depth, m.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct GivenColumn {
    /// Shape.
    pub shape: Shape,
    /// Transverse width b_c, m.
    pub width_m: f64,
    /// Longitudinal depth, m (the width for a circular column).
    pub depth_m: f64,
}

/// What is known of a bridge; `None` is drawn from the population.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Given {
    /// Number of spans, 2 or 3.
    pub spans: Option<u8>,
    /// Total deck length, m.
    pub deck_length_m: Option<f64>,
    /// Deck width B_d, m.
    pub deck_width_m: Option<f64>,
    /// Clear column height H, m.
    pub h_m: Option<f64>,
    /// The column.
    pub column: Option<GivenColumn>,
}

impl Given {
    /// Checks the known values (the field and value named).
    pub fn validate(&self) -> Result<()> {
        if let Some(s) = self.spans
            && s != 2
            && s != 3
        {
            return Err(invalid("spans", format!("{s}: the population has two- and three-span bridges")));
        }
        let pos = |v: Option<f64>, what: &str| match v {
            Some(x) if !(x.is_finite() && x > 0.0) => Err(invalid(what, format!("{x} must be positive"))),
            _ => Ok(()),
        };
        pos(self.deck_length_m, "deck_length_m")?;
        pos(self.deck_width_m, "deck_width_m")?;
        pos(self.h_m, "h_m")?;
        if let Some(c) = self.column {
            pos(Some(c.width_m), "column width_m")?;
            pos(Some(c.depth_m), "column depth_m")?;
        }
        Ok(())
    }
}

/// The sample of `cfg`'s distributions at the unit coordinates `u` with the known values
/// of `given` (module docs); with nothing given, the population's own sample (its
/// dimensions: 0 f'c, 1 f_y, 2 rho_long, 3 zeta, 4 L1, 5 L2/L1, 6 B_d, 7 H, 8 the footing
/// ratio, 9 spans, 10 shape, 11 width).
pub(crate) fn sample_at(cfg: &PopulationConfig, given: &Given, index: usize, u: &dyn Fn(usize) -> f64) -> BridgeSample {
    let spans = given.spans.unwrap_or(if u(9) < cfg.three_span_share { 3 } else { 2 });
    let l2 = (spans == 3).then(|| cfg.l2_over_l1.quantile(u(5)));
    let l1 = match given.deck_length_m {
        Some(l) => l / (1.0 + 2.0 * l2.unwrap_or(0.5)),
        None => cfg.l1_m.quantile(u(4)),
    };
    let shapes: Vec<(usize, f64)> = cfg.columns.iter().enumerate().map(|(i, c)| (i, c.share)).collect();
    let (shape, width, depth) = match given.column {
        Some(c) => (c.shape, c.width_m, c.depth_m),
        None => {
            let spec = &cfg.columns[pick(u(10), &shapes)];
            let w = pick(u(11), &spec.widths);
            (spec.shape, w, if spec.shape == Shape::Circular { w } else { spec.depth_m })
        }
    };
    BridgeSample {
        bridge_id: index,
        fc_mpa: cfg.fc_mpa.quantile(u(0)),
        fy_mpa: cfg.fy_mpa.quantile(u(1)),
        rho_long: cfg.rho_long.quantile(u(2)),
        zeta: cfg.zeta.quantile(u(3)),
        spans,
        l1_m: l1,
        l2_over_l1: l2,
        deck_width_m: given.deck_width_m.unwrap_or_else(|| cfg.deck_width_m.quantile(u(6))),
        deck_depth_m: cfg.deck_depth_ratio * l1,
        h_m: given.h_m.unwrap_or_else(|| cfg.h_m.quantile(u(7))),
        shape,
        col_width_m: width,
        col_depth_m: depth,
        footing_ratio: cfg.footing_ratio.quantile(u(8)),
    }
}

pub(crate) fn pick<T: Copy>(u: f64, items: &[(T, f64)]) -> T {
    let mut acc = 0.0;
    for &(t, s) in items {
        acc += s;
        if u < acc {
            return t;
        }
    }
    items[items.len() - 1].0
}

/// What [`redraw_within_strata`] makes of a point's unit coordinates (one per LHS
/// dimension).
pub(crate) type MakeAt<'a, T> = dyn Fn(&dyn Fn(usize) -> f64) -> Result<T> + 'a;

/// Point `i` of the Latin hypercube `u` (dimensions x points) through `make`, or, when
/// its column cannot carry its own axial load (the section analysis finds no
/// equilibrium: `SamplingError::Section`), redrawn within its own strata (every
/// coordinate moved inside the same 1/n interval, from a stream of its own seeded by
/// `seed` and `i`), so every stratum still holds one sample and the ranks, and with
/// them the Iman-Conover correlations, are unchanged; past 50 redraws the column shape
/// and width (the discrete choices, dimensions 10 and 11) are drawn over their whole
/// range: a deck too heavy for any column of its stratum gets a column that can carry
/// it, as a designer would have given it. Up to 200 redraws; returns the result and the
/// redraws it took. Other errors pass through; 200 failed redraws are an error whose
/// text starts "stays infeasible".
pub(crate) fn redraw_within_strata<T>(
    u: &[Vec<f64>],
    i: usize,
    seed: u64,
    make: &MakeAt<'_, T>,
) -> std::result::Result<(T, usize), String> {
    let n = u.first().map(Vec::len).unwrap_or(1);
    let mut last = match make(&|d| u[d][i]) {
        Ok(t) => return Ok((t, 0)),
        Err(e @ SamplingError::Section { .. }) => e,
        Err(e) => return Err(e.to_string()),
    };
    let mut r = rand::rngs::StdRng::seed_from_u64(seed ^ (0x5EED_0000_0000 + i as u64));
    for attempt in 1..=200 {
        let free = |d: usize| attempt > 50 && (d == 10 || d == 11);
        let v: Vec<f64> = (0..LHS_DIMENSIONS)
            .map(|d| {
                let x: f64 = rand::RngExt::random(&mut r);
                if free(d) {
                    x
                } else {
                    let k = (u[d][i] * n as f64).floor().min(n as f64 - 1.0);
                    (k + x) / n as f64
                }
            })
            .collect();
        match make(&|d| v[d]) {
            Ok(t) => return Ok((t, attempt)),
            Err(e @ SamplingError::Section { .. }) => last = e,
            Err(e) => return Err(e.to_string()),
        }
    }
    Err(format!("stays infeasible after 200 redraws within its strata: {last}"))
}
