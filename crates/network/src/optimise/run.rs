//! The optimiser run: evaluate, solve every budget, compare with the baselines.

use super::output::{BudgetAnswer, OptimiseAnswer};
use super::solve::{self, Choice};
use super::{CostModel, DesignRow, Evaluation, Objective, check_budgets, evaluate, options_of};
use crate::error::Result;
use rockfrag_portfolio::risk::RatedRupture;
use rockfrag_portfolio::{FragilitySet, Inventory, Rupture, ScenarioOptions};

/// Everything a run needs, read and checked.
#[derive(Debug, Clone)]
pub struct OptimiseInputs {
    /// The inventory (taxonomy filled: `inventory.csv` of `portfolio fragility`).
    pub inventory: Inventory,
    /// The fragility functions of every option.
    pub fragility: FragilitySet,
    /// The design rows.
    pub designs: Vec<DesignRow>,
    /// `designs.csv`'s name (for messages).
    pub designs_src: String,
    /// The rated ruptures and their surfaces.
    pub ruptures: Vec<(RatedRupture, Rupture)>,
    /// Budgets.
    pub budgets: Vec<f64>,
    /// The objective.
    pub objective: Objective,
    /// The retrofit cost model.
    pub cost_model: CostModel,
    /// Fields, seed, GMM and correlation.
    pub scenario: ScenarioOptions,
    /// OpenQuake's BCR interest rate, 1/yr.
    pub interest_rate: f64,
    /// OpenQuake's BCR asset life, years.
    pub asset_life_years: f64,
}

/// Runs the optimiser (module docs of `optimise`); errors before any field when an
/// input is wrong.
pub fn optimise(inp: &OptimiseInputs) -> Result<(OptimiseAnswer, Evaluation)> {
    check_budgets(&inp.budgets)?;
    let options = options_of(&inp.inventory, &inp.designs, inp.cost_model, &inp.designs_src)?;
    let ev = evaluate(&inp.inventory, &inp.fragility, &inp.ruptures, options, inp.scenario.clone())?;
    let none = vec![0; ev.options.len()];
    let as_built = solve::metrics(&ev, &none);
    let additive = match inp.objective {
        Objective::Eal => &ev.eal,
        Objective::Ds3Mean | Objective::Ds3Q90 => &ev.ds3,
    };
    let optimum = solve::knapsack(&ev, additive, &inp.budgets);
    let greedy = (inp.objective == Objective::Ds3Q90).then(|| solve::lazy_greedy_order(&ev));
    let annuity = (1.0 - (-inp.interest_rate * inp.asset_life_years).exp()) / inp.interest_rate;
    let year = |i: usize| {
        let col = inp.inventory.extra_columns.iter().position(|c| c == "yearBuilt" || c == "year_built");
        col.and_then(|c| inp.inventory.extra_values[i].get(c))
            .and_then(|v| v.parse::<f64>().ok())
            .unwrap_or(f64::INFINITY)
    };
    let by_year = solve::ranking(&ev, &|i, _| -year(i));
    let by_bcr = solve::ranking(&ev, &|i, o| (ev.eal[i][0] - ev.eal[i][o]) * annuity / ev.options[i][o].cost);
    let by_hazard = solve::ranking(&ev, &|i, _| ev.hazard_score[i]);
    let budgets = inp
        .budgets
        .iter()
        .zip(optimum)
        .map(|(&b, opt)| {
            let (best, tail_solver) = match &greedy {
                Some(order) => {
                    let g = solve::fill(&ev, order, b);
                    let (mg, mo) = (solve::metrics(&ev, &g), solve::metrics(&ev, &opt));
                    if mg.ds3_q90 < mo.ds3_q90 { (g, Some("lazy greedy")) } else { (opt, Some("ds3_mean optimum")) }
                }
                None => (opt, None),
            };
            let choices: Vec<Choice> = vec![
                best,
                solve::fill(&ev, &by_year, b),
                solve::fill(&ev, &by_bcr, b),
                solve::fill(&ev, &by_hazard, b),
            ];
            BudgetAnswer {
                budget: b,
                methods: choices.iter().map(|c| solve::metrics(&ev, c)).collect(),
                choices,
                tail_solver: tail_solver.map(String::from),
            }
        })
        .collect();
    let candidates = ev.options.iter().filter(|o| o.len() > 1).count();
    let (unit, _) = solve::knapsack_unit(&ev, &inp.budgets);
    Ok((
        OptimiseAnswer {
            objective: inp.objective,
            as_built,
            budgets,
            cost_model: inp.cost_model.describe(),
            fields: inp.scenario.fields,
            candidates,
            knapsack_unit: unit,
        },
        ev,
    ))
}
