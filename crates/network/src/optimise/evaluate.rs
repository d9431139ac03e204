//! Every bridge's damage under every option on one set of correlated fields (module
//! docs of `optimise`).

use crate::error::{Result, invalid};
use rayon::prelude::*;
use rockfrag_portfolio::risk::RatedRupture;
use rockfrag_portfolio::scenario::HAZUS_BRIDGE_COST_RATIOS;
use rockfrag_portfolio::{FragilitySet, Imt, Inventory, Rupture, Scenario, ScenarioOptions};

/// One option of a bridge: as built (`alpha_rad` None, cost 0) or a rocking footing.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Option_ {
    /// The footing's alpha, rad (None: as built).
    pub alpha_rad: Option<f64>,
    /// The taxonomy of its fragility function.
    pub taxonomy: String,
    /// The retrofit cost.
    pub cost: f64,
    /// Whether this is the bridge's cost-optimal alpha.
    pub cost_optimal: bool,
}

impl Option_ {
    /// The as-built option.
    pub fn as_built(taxonomy: &str) -> Option_ {
        Option_ { alpha_rad: None, taxonomy: taxonomy.to_string(), cost: 0.0, cost_optimal: false }
    }
}

/// What every choice is evaluated from.
#[derive(Debug, Clone)]
pub struct Evaluation {
    /// Per bridge and option: expected annual loss.
    pub eal: Vec<Vec<f64>>,
    /// Per bridge and option: mean P(>= ds3) in an earthquake of the rated set.
    pub ds3: Vec<Vec<f64>>,
    /// Per bridge and option (index 0 unused): P(>= ds3) as built less with the
    /// option, at every field (all ruptures' fields in order).
    pub reduction: Vec<Vec<Vec<f32>>>,
    /// The number of bridges at ds3 or worse as built, at every field.
    pub base: Vec<f64>,
    /// Each field's weight (the rupture's share of the rate over its fields).
    pub weight: Vec<f64>,
    /// Per bridge, the rate-weighted as-built P(>= ds3) at each rupture's median
    /// ground motion (the hazard x vulnerability score).
    pub hazard_score: Vec<f64>,
    /// Fields per rupture.
    pub fields: usize,
    /// The options evaluated.
    pub options: Vec<Vec<Option_>>,
}

/// Evaluates every option of every bridge on `fields` fields of each rupture (seed
/// stream r of `seed` for rupture r). Losses need `replacement_cost`.
pub fn evaluate(
    inventory: &Inventory,
    fragility: &FragilitySet,
    ruptures: &[(RatedRupture, Rupture)],
    options: Vec<Vec<Option_>>,
    base: ScenarioOptions,
) -> Result<Evaluation> {
    let total_rate: f64 = ruptures.iter().map(|r| r.0.annual_rate).sum();
    if total_rate.is_nan() || total_rate <= 0.0 {
        return Err(invalid!("--ruptures: the rated ruptures' total rate is 0"));
    }
    if fragility.limit_states.len() < 3 {
        return Err(invalid!(
            "the fragility model has {} limit states; ds3 needs three or more",
            fragility.limit_states.len()
        ));
    }
    let n = inventory.bridges.len();
    let costs: Vec<f64> = inventory.bridges.iter().map(|b| b.replacement_cost.unwrap_or(0.0)).collect();
    if costs.iter().any(|c| *c <= 0.0) && inventory.has_costs() {
        return Err(invalid!("{}: every bridge needs a positive replacement_cost for the losses", inventory.source));
    }
    let ratios = base.cost_ratios.clone().unwrap_or_else(|| HAZUS_BRIDGE_COST_RATIOS.to_vec());
    let mut funcs = Vec::with_capacity(n);
    for (b, opts) in inventory.bridges.iter().zip(&options) {
        let row: Vec<(rockfrag_portfolio::fragility::CompiledFunction, Imt)> = opts
            .iter()
            .map(|o| {
                let f = fragility.functions.get(&o.taxonomy).ok_or_else(|| {
                    invalid!(
                        "bridge {} (line {}): taxonomy {:?} has no function in the fragility files",
                        b.id,
                        b.line,
                        o.taxonomy
                    )
                })?;
                Ok((f.compiled(), f.imt))
            })
            .collect::<Result<_>>()?;
        funcs.push(row);
    }
    let mut ev = Evaluation {
        eal: options.iter().map(|o| vec![0.0; o.len()]).collect(),
        ds3: options.iter().map(|o| vec![0.0; o.len()]).collect(),
        reduction: options.iter().map(|o| vec![Vec::new(); o.len()]).collect(),
        base: Vec::new(),
        weight: Vec::new(),
        hazard_score: vec![0.0; n],
        fields: base.fields,
        options,
    };
    for (r, (rated, rupture)) in ruptures.iter().enumerate() {
        let opts = ScenarioOptions { seed: rockfrag_learn::seed::stream_seed(base.seed, r as u64), ..base.clone() };
        let sc = Scenario::prepare(inventory.clone(), rupture.clone(), fragility, None, opts)?;
        let imts = sc.imts();
        let imt_of = |imt: &Imt| imts.iter().position(|m| m.same(imt));
        let w = rated.annual_rate / total_rate;
        for (i, row) in funcs.iter().enumerate() {
            let Some(m) = imt_of(&row[0].1) else { continue };
            let (ln_med, _, _) = sc.site_model(m, i);
            let mut p = vec![0.0; ratios.len()];
            row[0].0.exceedance(ln_med, &mut p);
            ev.hazard_score[i] += rated.annual_rate * p[2];
        }
        // Per block: per bridge and option the sums, and the per-field numbers.
        let blocks: Vec<Block> = (0..sc.blocks())
            .into_par_iter()
            .map(|b| block(&sc, &funcs, &imts, &ratios, &costs, b))
            .collect::<Result<_>>()?;
        let e = base.fields as f64;
        for blk in blocks {
            for (i, f) in funcs.iter().enumerate() {
                for o in 0..f.len() {
                    ev.eal[i][o] += rated.annual_rate * blk.loss[i][o] / e;
                    ev.ds3[i][o] += w * blk.p3[i][o] / e;
                    if o > 0 {
                        ev.reduction[i][o].extend_from_slice(&blk.reduction[i][o]);
                    }
                }
            }
            ev.weight.extend(std::iter::repeat_n(w / e, blk.base.len()));
            ev.base.extend(blk.base);
        }
    }
    Ok(ev)
}

/// One block's reduction.
struct Block {
    loss: Vec<Vec<f64>>,
    p3: Vec<Vec<f64>>,
    reduction: Vec<Vec<Vec<f32>>>,
    base: Vec<f64>,
}

fn block(
    sc: &Scenario,
    funcs: &[Vec<(rockfrag_portfolio::fragility::CompiledFunction, Imt)>],
    imts: &[Imt],
    ratios: &[f64],
    costs: &[f64],
    b: usize,
) -> Result<Block> {
    let fields = sc.block_fields(b);
    let len = fields.first().map(|m| m.ncols()).unwrap_or(0);
    let nl = ratios.len();
    let mut out = Block {
        loss: funcs.iter().map(|f| vec![0.0; f.len()]).collect(),
        p3: funcs.iter().map(|f| vec![0.0; f.len()]).collect(),
        reduction: funcs.iter().map(|f| vec![Vec::with_capacity(if f.len() > 1 { len } else { 0 }); f.len()]).collect(),
        base: vec![0.0; len],
    };
    let mut p = vec![0.0; nl];
    for (i, row) in funcs.iter().enumerate() {
        let ms: Vec<usize> = row
            .iter()
            .map(|(_, imt)| {
                imts.iter().position(|m| m.same(imt)).ok_or_else(|| invalid!("IMT {} is not simulated", imt.name()))
            })
            .collect::<Result<_>>()?;
        for e in 0..len {
            let mut p3_0 = 0.0;
            for (o, (f, _)) in row.iter().enumerate() {
                f.exceedance(fields[ms[o]][(i, e)], &mut p);
                let mut l = 0.0;
                for k in 0..nl {
                    let next = if k + 1 < nl { p[k + 1] } else { 0.0 };
                    l += (p[k] - next) * ratios[k];
                }
                out.loss[i][o] += costs[i] * l;
                out.p3[i][o] += p[2];
                if o == 0 {
                    p3_0 = p[2];
                    out.base[e] += p[2];
                } else {
                    out.reduction[i][o].push((p3_0 - p[2]) as f32);
                }
            }
        }
    }
    Ok(out)
}
