//! The outcome of a scenario run, from its merged [`Partial`]: per-bridge state
//! probabilities, per-field network counts and losses, and their statistics.

use crate::error::{PortfolioError, Result};
use crate::scenario::{Partial, Scenario};
use crate::stats::Moments;
use serde::Serialize;

/// One system's (as built, or retrofitted) outcome.
#[derive(Debug, Clone, Serialize)]
pub struct SystemResult {
    /// "as_built" or "retrofit".
    pub name: String,
    /// Per bridge, mean over fields of P(LS >= k).
    #[serde(skip)]
    pub exceedance: Vec<Vec<f64>>,
    /// Per field: expected number of bridges at or beyond each limit state.
    #[serde(skip)]
    pub at_or_beyond: Vec<Vec<f64>>,
    /// Per field: loss (empty without costs).
    #[serde(skip)]
    pub loss: Vec<f64>,
    /// Over fields, the number of bridges at or beyond each limit state.
    pub bridges_at_or_beyond: Vec<NamedMoments>,
    /// Over fields, the network loss (without costs: none).
    pub loss_moments: Option<Moments>,
    /// Sum of replacement costs (without costs: none).
    pub exposed_value: Option<f64>,
}

/// Moments of one limit state's count.
#[derive(Debug, Clone, Serialize)]
pub struct NamedMoments {
    /// The limit state.
    pub limit_state: String,
    /// Its moments over fields.
    #[serde(flatten)]
    pub moments: Moments,
}

/// A run's result.
#[derive(Debug, Clone, Serialize)]
pub struct ScenarioResult {
    /// Limit-state names.
    pub limit_states: Vec<String>,
    /// Number of fields.
    pub fields: usize,
    /// The systems: as built, then retrofitted if there is a retrofit.
    pub systems: Vec<SystemResult>,
}

impl ScenarioResult {
    /// From a complete partial (every block).
    pub fn new(s: &Scenario, p: &Partial) -> Result<ScenarioResult> {
        if p.fingerprint != s.fingerprint {
            return Err(PortfolioError::Shard(format!(
                "the shards belong to another run (fingerprint {} against this run's {})",
                p.fingerprint, s.fingerprint
            )));
        }
        if p.blocks != (0..s.blocks()) {
            return Err(PortfolioError::Shard(format!(
                "the shards cover blocks {:?} of 0..{}: a shard is missing",
                p.blocks,
                s.blocks()
            )));
        }
        let nl = s.limit_states.len();
        let f = s.options.fields;
        let ex = p.mean_exceedance(f, nl);
        let costs: Option<f64> =
            s.has_losses().then(|| s.inventory.bridges.iter().filter_map(|b| b.replacement_cost).sum());
        let systems = (0..s.systems())
            .map(|k| {
                let at: Vec<Vec<f64>> = p.events.iter().map(|e| e.at_or_beyond[k].clone()).collect();
                let loss: Vec<f64> =
                    if s.has_losses() { p.events.iter().map(|e| e.loss[k]).collect() } else { Vec::new() };
                let bridges_at_or_beyond = (0..nl)
                    .map(|l| NamedMoments {
                        limit_state: s.limit_states[l].clone(),
                        moments: Moments::of(&at.iter().map(|r| r[l]).collect::<Vec<_>>()),
                    })
                    .collect();
                SystemResult {
                    name: if k == 0 { "as_built".into() } else { "retrofit".into() },
                    exceedance: ex[k].clone(),
                    loss_moments: s.has_losses().then(|| Moments::of(&loss)),
                    at_or_beyond: at,
                    loss,
                    bridges_at_or_beyond,
                    exposed_value: costs,
                }
            })
            .collect();
        Ok(ScenarioResult { limit_states: s.limit_states.clone(), fields: f, systems })
    }

    /// Index of the limit state the map and the headline use: the third ("DS3 or
    /// worse", extensive damage) when there are three or more, else the last.
    pub fn headline_state(&self) -> usize {
        if self.limit_states.len() >= 3 { 2 } else { self.limit_states.len() - 1 }
    }
}
