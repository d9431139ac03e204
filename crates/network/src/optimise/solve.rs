//! The solvers and baselines of `optimise` (module docs there): a choice is one option
//! index per bridge (0: as built).

use super::{Evaluation, Objective};

/// One option index per bridge.
pub type Choice = Vec<usize>;

/// What a choice gives.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Metrics {
    /// Bridges retrofitted.
    pub bridges: usize,
    /// Cost spent.
    pub spent: f64,
    /// Expected annual loss.
    pub eal: f64,
    /// Mean number of bridges at ds3 or worse in an earthquake of the rated set.
    pub ds3_mean: f64,
    /// Its 90 % quantile.
    pub ds3_q90: f64,
}

/// The weighted `q` quantile of `x` (the smallest value whose cumulative weight
/// reaches q of the total).
pub fn weighted_quantile(x: &[f64], w: &[f64], q: f64) -> f64 {
    let mut idx: Vec<usize> = (0..x.len()).collect();
    idx.sort_unstable_by(|a, b| x[*a].total_cmp(&x[*b]).then(a.cmp(b)));
    let total: f64 = w.iter().sum();
    let mut acc = 0.0;
    for &i in &idx {
        acc += w[i];
        if acc >= q * total * (1.0 - 1e-12) {
            return x[i];
        }
    }
    idx.last().map(|&i| x[i]).unwrap_or(0.0)
}

/// The number at ds3 or worse at every field under `choice`.
pub fn numbers(ev: &Evaluation, choice: &[usize]) -> Vec<f64> {
    let mut n = ev.base.clone();
    for (i, &o) in choice.iter().enumerate() {
        if o > 0 {
            for (x, r) in n.iter_mut().zip(&ev.reduction[i][o]) {
                *x -= *r as f64;
            }
        }
    }
    n
}

/// The metrics of `choice`.
pub fn metrics(ev: &Evaluation, choice: &[usize]) -> Metrics {
    let q90 = weighted_quantile(&numbers(ev, choice), &ev.weight, 0.9);
    Metrics {
        bridges: choice.iter().filter(|o| **o > 0).count(),
        spent: choice.iter().enumerate().map(|(i, &o)| ev.options[i][o].cost).sum(),
        eal: choice.iter().enumerate().map(|(i, &o)| ev.eal[i][o]).sum(),
        ds3_mean: choice.iter().enumerate().map(|(i, &o)| ev.ds3[i][o]).sum(),
        ds3_q90: q90,
    }
}

/// The value of `objective` (lower is better).
pub fn value(m: &Metrics, objective: Objective) -> f64 {
    match objective {
        Objective::Eal => m.eal,
        Objective::Ds3Mean => m.ds3_mean,
        Objective::Ds3Q90 => m.ds3_q90,
    }
}

/// The largest number of slots of the knapsack's budget axis.
pub const MAX_SLOTS: usize = 1 << 18;

/// The exact optimum of an additive objective for each budget: the multiple-choice
/// knapsack by dynamic programming (module docs), maximising the reduction of
/// `per_option` (per bridge and option, lower is better) within each budget. Returns
/// one choice per budget.
pub fn knapsack(ev: &Evaluation, per_option: &[Vec<f64>], budgets: &[f64]) -> Vec<Choice> {
    let n = ev.options.len();
    let items: Vec<usize> = (0..n).filter(|&i| ev.options[i].len() > 1).collect();
    let (unit, slots) = knapsack_unit(ev, budgets);
    let w = |c: f64| (c / unit * (1.0 - 1e-12)).ceil() as usize;
    let mut best = vec![0.0f64; slots + 1];
    let mut pick = vec![0u8; items.len() * (slots + 1)];
    for (k, &i) in items.iter().enumerate() {
        let opts: Vec<(usize, usize, f64)> = (1..ev.options[i].len())
            .map(|o| (o, w(ev.options[i][o].cost), per_option[i][0] - per_option[i][o]))
            .filter(|(_, wt, gain)| *wt <= slots && *gain > 0.0)
            .collect();
        if opts.is_empty() {
            continue;
        }
        let row = &mut pick[k * (slots + 1)..(k + 1) * (slots + 1)];
        for c in (0..=slots).rev() {
            let mut b = best[c];
            let mut o_best = 0u8;
            for &(o, wt, gain) in &opts {
                if wt <= c && best[c - wt] + gain > b {
                    b = best[c - wt] + gain;
                    o_best = o as u8;
                }
            }
            best[c] = b;
            row[c] = o_best;
        }
    }
    budgets
        .iter()
        .map(|&bud| {
            let mut c = ((bud / unit) * (1.0 + 1e-12)).floor().min(slots as f64) as usize;
            let mut choice = vec![0; n];
            for (k, &i) in items.iter().enumerate().rev() {
                let o = pick[k * (slots + 1) + c] as usize;
                if o > 0 {
                    choice[i] = o;
                    c -= w(ev.options[i][o].cost);
                }
            }
            // What the rounding left: the best remaining options by gain per cost.
            let spent: f64 = choice.iter().enumerate().map(|(i, &o)| ev.options[i][o].cost).sum();
            let mut rest: Vec<(f64, usize, usize)> = items
                .iter()
                .filter(|&&i| choice[i] == 0)
                .flat_map(|&i| (1..ev.options[i].len()).map(move |o| (i, o)))
                .map(|(i, o)| ((per_option[i][0] - per_option[i][o]) / ev.options[i][o].cost, i, o))
                .filter(|r| r.0 > 0.0)
                .collect();
            rest.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
            let order: Vec<(usize, usize)> = rest.into_iter().map(|r| (r.1, r.2)).collect();
            let extra = fill(ev, &order, bud - spent);
            for (i, o) in extra.into_iter().enumerate() {
                if o > 0 && choice[i] == 0 {
                    choice[i] = o;
                }
            }
            choice
        })
        .collect()
}

/// The knapsack's slot of budget and number of slots: the greatest common divisor of
/// the costs when every cost and budget is a whole number and the largest budget is
/// at most [`MAX_SLOTS`] of it (the DP is then exact), else the largest budget over
/// the slots (at most [`MAX_SLOTS`], and at most 2.5e8 bytes of choices), costs rounded
/// up to it (a choice never exceeds its budget; the budget the rounding leaves is
/// filled by gain per cost).
pub fn knapsack_unit(ev: &Evaluation, budgets: &[f64]) -> (f64, usize) {
    let items = ev.options.iter().filter(|o| o.len() > 1).count().max(1);
    let top = budgets.iter().cloned().fold(0.0, f64::max);
    let cap = MAX_SLOTS.min((250_000_000 / items).max(1024));
    let whole = |x: f64| x.fract() == 0.0 && x.abs() < 9e15;
    let costs: Vec<f64> = ev.options.iter().flat_map(|o| o.iter().skip(1).map(|x| x.cost)).collect();
    if costs.iter().chain(budgets).all(|c| whole(*c)) {
        let gcd = |mut a: u64, mut b: u64| {
            while b != 0 {
                (a, b) = (b, a % b);
            }
            a
        };
        let g = costs.iter().fold(0u64, |g, c| gcd(g, *c as u64)).max(1) as f64;
        if top / g <= cap as f64 {
            return (g, (top / g).floor() as usize);
        }
    }
    (top / cap as f64, cap)
}

/// Fills `budget` in the order of `ranked` (bridge, option): every one that still fits,
/// at most one option per bridge.
pub fn fill(ev: &Evaluation, ranked: &[(usize, usize)], budget: f64) -> Choice {
    let mut choice = vec![0; ev.options.len()];
    let mut left = budget;
    for &(i, o) in ranked {
        let c = ev.options[i][o].cost;
        if choice[i] == 0 && c <= left {
            choice[i] = o;
            left -= c;
        }
    }
    choice
}

/// The lazy greedy of the tail objective (Minoux 1978): candidates by gain in the 90 %
/// quantile per dollar, stale gains re-evaluated only when they reach the top; one
/// pass without a budget gives the order, which [`fill`] cuts at each budget.
pub fn lazy_greedy_order(ev: &Evaluation) -> Vec<(usize, usize)> {
    let mut current = ev.base.clone();
    let q = |n: &[f64]| weighted_quantile(n, &ev.weight, 0.9);
    let mut cur_q = q(&current);
    let with = |cur: &[f64], i: usize, o: usize| -> Vec<f64> {
        cur.iter().zip(&ev.reduction[i][o]).map(|(x, r)| x - *r as f64).collect()
    };
    // (ratio, stamp, bridge, option); the heap is a sorted vector (candidates are few).
    let mut cands: Vec<(f64, usize, usize, usize)> = Vec::new();
    for i in 0..ev.options.len() {
        for o in 1..ev.options[i].len() {
            let gain = cur_q - q(&with(&current, i, o));
            cands.push((gain / ev.options[i][o].cost, 0, i, o));
        }
    }
    let mut order = Vec::new();
    let mut done = vec![false; ev.options.len()];
    let mut step = 0;
    loop {
        cands.retain(|c| !done[c.2]);
        let Some(top) = (0..cands.len()).max_by(|&a, &b| cands[a].0.total_cmp(&cands[b].0).then(b.cmp(&a))) else {
            break;
        };
        let (_, stamp, i, o) = cands[top];
        if stamp == step {
            order.push((i, o));
            done[i] = true;
            current = with(&current, i, o);
            cur_q = q(&current);
            step += 1;
        } else {
            let gain = cur_q - q(&with(&current, i, o));
            cands[top] = (gain / ev.options[i][o].cost, step, i, o);
        }
    }
    order
}

/// The exact optimum of `objective` within `budget` by enumerating every choice (one
/// option or none per bridge): for the gap of the greedy on small instances.
pub fn exhaustive(ev: &Evaluation, objective: Objective, budget: f64) -> (Choice, f64) {
    let n = ev.options.len();
    let mut choice = vec![0; n];
    let mut best = (choice.clone(), value(&metrics(ev, &choice), objective));
    loop {
        // Next choice in mixed radix.
        let mut k = 0;
        while k < n {
            choice[k] += 1;
            if choice[k] < ev.options[k].len() {
                break;
            }
            choice[k] = 0;
            k += 1;
        }
        if k == n {
            return best;
        }
        let spent: f64 = choice.iter().enumerate().map(|(i, &o)| ev.options[i][o].cost).sum();
        if spent <= budget {
            let v = value(&metrics(ev, &choice), objective);
            if v < best.1 {
                best = (choice.clone(), v);
            }
        }
    }
}

/// A baseline's ranking of the bridges, each at its cost-optimal option.
pub fn ranking(ev: &Evaluation, score: &dyn Fn(usize, usize) -> f64) -> Vec<(usize, usize)> {
    let mut r: Vec<(usize, usize, f64)> = (0..ev.options.len())
        .filter_map(|i| {
            let o = (1..ev.options[i].len())
                .find(|&o| ev.options[i][o].cost_optimal)
                .or((ev.options[i].len() > 1).then_some(1))?;
            Some((i, o, score(i, o)))
        })
        .collect();
    r.sort_by(|a, b| b.2.total_cmp(&a.2).then(a.0.cmp(&b.0)));
    r.into_iter().map(|(i, o, _)| (i, o)).collect()
}
