//! Scenario damage: ground-motion fields of one rupture at every bridge, and the damage
//! each field causes (OpenQuake's `scenario_damage`, with its `avg_damages` and
//! `risk_by_event`).
//!
//! In field e at site i, for each IMT m the fragility functions use,
//!
//! ln IM_m(i, e) = ln median_m(i) + tau_m(i) eta_m(e) + phi_m(i) eps_m(i, e),
//!
//! with the model's median, between-event and within-event standard deviations at the
//! site, eta_m one standard normal per field shared by all sites, and eps_m correlated
//! across sites ([`crate::correlation`]): eps_m = L_m z_m with z_m independent. (OpenQuake
//! multiplies L by phi z; the two agree where phi does not vary between sites, as for
//! BSSA14 within 110 km at V_s30 above 225 m/s.) With `truncation = K` the independent
//! normals (z and eta) are drawn from the normal truncated at +-K before they are
//! correlated, as OpenQuake does.
//!
//! **Blocks.** Fields are made [`BLOCK`] at a time: the block's normals (drawn from its
//! own Xoshiro256++ stream, seeded from the user seed and the block's index) are
//! correlated by one matrix product with each IMT's factor (faer's triangular product),
//! the damage is computed and reduced, and the block is dropped: memory is the factors
//! (n^2) plus n x BLOCK per IMT and thread. Blocks run in parallel; each block's result
//! depends only on its index, and the per-bridge sums over fields are kept in fixed
//! point (2^-52 per unit of probability, in 128-bit integers), which adds exactly in any
//! order. So a run, any number of threads, and any split of the blocks into shards
//! merged afterwards give byte-identical outputs.
//!
//! **Damage.** For each bridge and field, P(LS >= k) from its taxonomy's function at its
//! IMT. The expected number of bridges at or beyond each limit state in each field is the
//! sum over bridges; the loss is sum_i cost_i sum_s P(ds_s) r_s with the repair-cost
//! ratios r (HAZUS-MH 2.1 Technical Manual, Table 7.11, highway bridges: 0.03, 0.08,
//! 0.25, 1.0 for slight, moderate, extensive, complete), when every bridge has a cost.
//!
//! **Retrofit.** A second set of taxonomies (one per bridge) is evaluated on the same
//! fields (common random numbers): the network difference is then free of Monte Carlo
//! noise from the fields.

use crate::correlation::{Nodes, SpatialFactor, SpatialModel, cross_imt_factor, factor};
use crate::error::{PortfolioError, Result, invalid};
use crate::fragility::{CompiledFunction, FragilityFunction, FragilitySet, Imt};
use crate::inventory::Inventory;
use crate::rupture::{Rupture, SiteDistances};
use faer::linalg::matmul::triangular::{BlockStructure, matmul};
use faer::{Accum, Mat, Par};
use rand::SeedableRng;
use rand::rngs::Xoshiro256PlusPlus;
use rand_distr::{Distribution, StandardNormal};
use rayon::prelude::*;
use rockfrag_motions::gmm::Gmm;
use std::ops::Range;
use std::sync::Arc;

/// A receiver of each block's fields (block index, ln IM per IMT), in block order.
pub type FieldSink<'a> = dyn FnMut(usize, &[Mat<f64>]) -> Result<()> + 'a;

/// One reduced block: its fields when they are kept, its bridge sums, its events.
type BlockOut = (Option<Vec<Mat<f64>>>, Vec<Vec<u128>>, Vec<EventRow>);

/// Fields per block (part of the definition of the random stream: a given seed gives
/// the same fields whatever the threads or shards).
pub const BLOCK: usize = 128;

/// Fixed-point scale of the per-bridge probability sums.
const FIX: f64 = 4_503_599_627_370_496.0; // 2^52

/// HAZUS-MH repair-cost ratios of highway bridges (module docs).
pub const HAZUS_BRIDGE_COST_RATIOS: [f64; 4] = [0.03, 0.08, 0.25, 1.0];

/// How sites are grouped for the correlation factor.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub enum Grouping {
    /// Exact positions up to `max_nodes` distinct positions, a grid past it.
    Auto {
        /// The largest exact factor.
        max_nodes: usize,
    },
    /// Exact positions, however many.
    Exact,
    /// A grid of this side, km.
    Grid {
        /// Cell side, km.
        cell_km: f64,
    },
}

/// Options of a scenario run.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ScenarioOptions {
    /// The ground-motion model.
    pub gmm: Gmm,
    /// The spatial correlation model.
    pub correlation: SpatialModel,
    /// Truncation of the standard normals at +-K (None: untruncated).
    pub truncation: Option<f64>,
    /// Number of fields (events).
    pub fields: usize,
    /// The user seed.
    pub seed: u64,
    /// Grouping of sites for the factor.
    pub grouping: Grouping,
    /// Repair-cost ratios of the damage states (one per limit state), for losses.
    pub cost_ratios: Option<Vec<f64>>,
}

impl Default for ScenarioOptions {
    fn default() -> ScenarioOptions {
        ScenarioOptions {
            gmm: Gmm::Bssa14,
            correlation: SpatialModel::Jb2009 { vs30_clustering: false },
            truncation: None,
            fields: 10_000,
            seed: 42,
            grouping: Grouping::Auto { max_nodes: 10_000 },
            cost_ratios: None,
        }
    }
}

/// The ground motion of one IMT at every bridge: ln median and the two sigmas.
#[derive(Debug, Clone)]
struct ImtSites {
    imt: Imt,
    ln_median: Vec<f64>,
    tau: Vec<f64>,
    phi: Vec<f64>,
    factor: Option<Arc<SpatialFactor>>,
}

/// One set of taxonomies (as built, or retrofitted): the function of each bridge.
#[derive(Debug, Clone)]
struct System {
    function_of: Vec<usize>,
}

/// A prepared scenario: every input checked, every site's model values and every
/// correlation factor computed. Nothing has been written.
#[derive(Debug)]
pub struct Scenario {
    /// The inventory.
    pub inventory: Inventory,
    /// The rupture.
    pub rupture: Rupture,
    /// The options.
    pub options: ScenarioOptions,
    /// Names of the limit states.
    pub limit_states: Vec<String>,
    /// The distances of each bridge.
    pub distances: Vec<SiteDistances>,
    /// The nodes of the correlation factor.
    pub nodes: Nodes,
    /// Ids of the functions, in the order `functions` are indexed.
    pub function_ids: Vec<String>,
    functions: Vec<CompiledFunction>,
    imt_of_function: Vec<usize>,
    imts: Vec<ImtSites>,
    cross: Vec<Vec<f64>>,
    systems: Vec<System>,
    /// Taxonomies of the retrofitted system, when there is one.
    pub retrofit_taxonomies: Option<Vec<String>>,
    costs: Option<Vec<f64>>,
    /// Bridges the retrofit map changed.
    pub retrofitted: usize,
    /// A hash of every input and option (shards of one run share it).
    pub fingerprint: String,
    /// The fragility files the functions used come from, and what they say of
    /// themselves ([`FragilitySet::stated`]).
    pub fragility_files: Vec<String>,
    /// See `fragility_files`.
    pub fragility_stated: Vec<(String, String)>,
}

/// The reduction of a range of blocks: what shards carry and merge.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Partial {
    /// The run's fingerprint.
    pub fingerprint: String,
    /// The blocks reduced, [start, end).
    pub blocks: Range<usize>,
    /// Per system, bridge and limit state: sum over fields of P(LS >= k), fixed point
    /// (decimal strings of 128-bit integers in JSON).
    #[serde(with = "u128_strings")]
    pub bridge_sums: Vec<Vec<u128>>,
    /// Per field of the blocks: per system, the expected number of bridges at or
    /// beyond each limit state, then the loss (0 without costs).
    pub events: Vec<EventRow>,
}

/// One field's network outcome (in shard files, floats as their IEEE-754 bits, so that
/// a merge reads back exactly what the shard computed).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EventRow {
    /// Field index, 0-based.
    pub event_id: usize,
    /// Per system: expected number of bridges at or beyond each limit state.
    #[serde(with = "f64_bits_2d")]
    pub at_or_beyond: Vec<Vec<f64>>,
    /// Per system: loss (0 without costs).
    #[serde(with = "f64_bits")]
    pub loss: Vec<f64>,
}

mod f64_bits {
    use serde::{Deserialize, Deserializer, Serializer};
    pub fn serialize<S: Serializer>(v: &[f64], s: S) -> Result<S::Ok, S::Error> {
        serde::Serialize::serialize(&v.iter().map(|x| x.to_bits()).collect::<Vec<u64>>(), s)
    }
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
        Ok(Vec::<u64>::deserialize(d)?.into_iter().map(f64::from_bits).collect())
    }
}

mod f64_bits_2d {
    use serde::{Deserialize, Deserializer, Serializer};
    pub fn serialize<S: Serializer>(v: &[Vec<f64>], s: S) -> Result<S::Ok, S::Error> {
        let t: Vec<Vec<u64>> = v.iter().map(|r| r.iter().map(|x| x.to_bits()).collect()).collect();
        serde::Serialize::serialize(&t, s)
    }
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<Vec<f64>>, D::Error> {
        Ok(Vec::<Vec<u64>>::deserialize(d)?.into_iter().map(|r| r.into_iter().map(f64::from_bits).collect()).collect())
    }
}

mod u128_strings {
    use serde::{Deserialize, Deserializer, Serializer};
    pub fn serialize<S: Serializer>(v: &[Vec<u128>], s: S) -> Result<S::Ok, S::Error> {
        let t: Vec<Vec<String>> = v.iter().map(|r| r.iter().map(|x| x.to_string()).collect()).collect();
        serde::Serialize::serialize(&t, s)
    }
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<Vec<u128>>, D::Error> {
        let t: Vec<Vec<String>> = Vec::deserialize(d)?;
        t.iter().map(|r| r.iter().map(|x| x.parse::<u128>().map_err(serde::de::Error::custom)).collect()).collect()
    }
}

fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, b| (h ^ *b as u64).wrapping_mul(0x0100_0000_01b3))
}

impl Scenario {
    /// Checks every input and prepares the run (module docs): a taxonomy without a
    /// function (row named), a site outside the model's range (id and row named),
    /// fields = 0, a bad truncation or cost ratios are errors here, before any field.
    pub fn prepare(
        inventory: Inventory,
        rupture: Rupture,
        fragility: &FragilitySet,
        retrofit: Option<(Vec<String>, usize)>,
        options: ScenarioOptions,
    ) -> Result<Scenario> {
        Scenario::prepare_with(inventory, rupture, fragility, retrofit, options, true)
    }

    /// [`Scenario::prepare`] without the correlation factors: for writing the outputs of
    /// merged shards, which need the inputs but no field (at 10^4 sites the factor is
    /// 10 s and 800 MB). Its [`Scenario::run_blocks`] refuses to make fields.
    pub fn prepare_for_outputs(
        inventory: Inventory,
        rupture: Rupture,
        fragility: &FragilitySet,
        retrofit: Option<(Vec<String>, usize)>,
        options: ScenarioOptions,
    ) -> Result<Scenario> {
        Scenario::prepare_with(inventory, rupture, fragility, retrofit, options, false)
    }

    fn prepare_with(
        inventory: Inventory,
        rupture: Rupture,
        fragility: &FragilitySet,
        retrofit: Option<(Vec<String>, usize)>,
        options: ScenarioOptions,
        factors: bool,
    ) -> Result<Scenario> {
        if options.fields == 0 {
            return Err(invalid!("--fields 0: a scenario needs at least one field"));
        }
        if let Some(k) = options.truncation
            && !(k.is_finite() && k > 0.0)
        {
            return Err(invalid!("--truncation {k}: need a positive number of standard deviations (or none)"));
        }
        if let Grouping::Grid { cell_km } = options.grouping
            && !(cell_km.is_finite() && cell_km > 0.0)
        {
            return Err(invalid!("--cluster-km {cell_km}: need a positive cell size in km"));
        }
        let ls = fragility.limit_states.clone();
        let n = inventory.bridges.len();
        // Functions used, in id order.
        let mut function_ids: Vec<String> = Vec::new();
        let mut index_of = std::collections::HashMap::new();
        let mut lookup = |tax: &str, line: usize, what: &str| -> Result<usize> {
            if let Some(&k) = index_of.get(tax) {
                return Ok(k);
            }
            if !fragility.functions.contains_key(tax) {
                let known: Vec<&str> = fragility.functions.keys().map(String::as_str).collect();
                return Err(invalid!(
                    "{}:{line}: {what} taxonomy {tax:?} has no fragility function (the fragility files define {})",
                    inventory.source,
                    if known.len() > 12 {
                        format!("{} functions: {} ...", known.len(), known[..12].join(", "))
                    } else {
                        known.join(", ")
                    }
                ));
            }
            function_ids.push(tax.to_string());
            index_of.insert(tax.to_string(), function_ids.len() - 1);
            Ok(function_ids.len() - 1)
        };
        let mut systems = vec![System {
            function_of: inventory.bridges.iter().map(|b| lookup(&b.taxonomy, b.line, "the")).collect::<Result<_>>()?,
        }];
        let (retrofit_taxonomies, retrofitted) = match retrofit {
            Some((t, changed)) => {
                let f = inventory
                    .bridges
                    .iter()
                    .zip(&t)
                    .map(|(b, tax)| lookup(tax, b.line, "the retrofit"))
                    .collect::<Result<_>>()?;
                systems.push(System { function_of: f });
                (Some(t), changed)
            }
            None => (None, 0),
        };
        let funcs: Vec<&FragilityFunction> = function_ids.iter().map(|id| &fragility.functions[id]).collect();
        let mut fragility_files: Vec<String> = funcs.iter().map(|f| f.source.clone()).collect();
        fragility_files.sort();
        fragility_files.dedup();
        let mut imt_list: Vec<Imt> = Vec::new();
        let imt_of_function: Vec<usize> = funcs
            .iter()
            .map(|f| match imt_list.iter().position(|m| m.same(&f.imt)) {
                Some(k) => k,
                None => {
                    imt_list.push(f.imt);
                    imt_list.len() - 1
                }
            })
            .collect();
        let costs = if inventory.has_costs() {
            let r = match &options.cost_ratios {
                Some(r) => r.clone(),
                None if ls.len() == 4 => HAZUS_BRIDGE_COST_RATIOS.to_vec(),
                None => {
                    return Err(invalid!(
                        "the inventory has replacement costs but the fragility model has {} limit states: give --cost-ratios (one per state)",
                        ls.len()
                    ));
                }
            };
            if r.len() != ls.len() || r.iter().any(|x| !(x.is_finite() && *x >= 0.0)) {
                return Err(invalid!("--cost-ratios: need {} non-negative ratios, got {:?}", ls.len(), r));
            }
            Some(inventory.bridges.iter().map(|b| b.replacement_cost.unwrap_or(0.0)).collect::<Vec<f64>>())
        } else {
            None
        };
        let (distances, mut imts) = site_values(&inventory, &rupture, options.gmm, &imt_list)?;
        let lonlat: Vec<[f64; 2]> = inventory.bridges.iter().map(|b| [b.lon_deg, b.lat_deg]).collect();
        let nodes = match (options.correlation, options.grouping) {
            (SpatialModel::None, _) => Nodes { positions: lonlat.clone(), of_site: (0..n).collect(), cell_km: None },
            (_, Grouping::Auto { max_nodes }) => Nodes::auto(&lonlat, max_nodes),
            (_, Grouping::Exact) => Nodes::exact(&lonlat),
            (_, Grouping::Grid { cell_km }) => Nodes::grid(&lonlat, cell_km),
        };
        if let (SpatialModel::Jb2009 { vs30_clustering }, true) = (options.correlation, factors) {
            // One factor per distinct JB2009 range.
            let mut done: Vec<(f64, usize)> = Vec::new();
            for k in 0..imts.len() {
                let b = crate::correlation::jb2009_range_km(imts[k].imt.correlation_period_s(), vs30_clustering);
                if let Some(&(_, j)) = done.iter().find(|(bb, _)| *bb == b) {
                    imts[k].factor = imts[j].factor.clone();
                } else {
                    imts[k].factor =
                        Some(Arc::new(factor(&nodes, imts[k].imt.correlation_period_s(), vs30_clustering)?));
                    done.push((b, k));
                }
            }
        }
        let cross = cross_imt_factor(&imts.iter().map(|m| m.imt).collect::<Vec<_>>())?;
        let functions = funcs.iter().map(|f| f.compiled()).collect();
        let fingerprint = fingerprint(&inventory, &rupture, &funcs, &retrofit_taxonomies, &options, &ls);
        Ok(Scenario {
            inventory,
            rupture,
            options,
            limit_states: ls,
            distances,
            nodes,
            function_ids,
            functions,
            imt_of_function,
            imts,
            cross,
            systems,
            retrofit_taxonomies,
            costs,
            retrofitted,
            fingerprint,
            fragility_files,
            fragility_stated: fragility.stated.clone(),
        })
    }

    /// The same inventory, functions and correlation factors under another rupture and
    /// seed (a risk run's ruptures share the factors, which depend on the sites only).
    pub fn with_rupture(&self, rupture: Rupture, seed: u64) -> Result<Scenario> {
        let imt_list: Vec<Imt> = self.imts.iter().map(|m| m.imt).collect();
        let (distances, mut imts) = site_values(&self.inventory, &rupture, self.options.gmm, &imt_list)?;
        for (new, old) in imts.iter_mut().zip(&self.imts) {
            new.factor = old.factor.clone();
        }
        let options = ScenarioOptions { seed, ..self.options.clone() };
        let funcs: Vec<&FragilityFunction> = Vec::new();
        let fp =
            fingerprint(&self.inventory, &rupture, &funcs, &self.retrofit_taxonomies, &options, &self.limit_states);
        Ok(Scenario {
            inventory: self.inventory.clone(),
            rupture,
            options,
            limit_states: self.limit_states.clone(),
            distances,
            nodes: self.nodes.clone(),
            function_ids: self.function_ids.clone(),
            functions: self.functions.clone(),
            imt_of_function: self.imt_of_function.clone(),
            imts,
            cross: self.cross.clone(),
            systems: self.systems.clone(),
            retrofit_taxonomies: self.retrofit_taxonomies.clone(),
            costs: self.costs.clone(),
            retrofitted: self.retrofitted,
            fingerprint: format!("{fp}-{}", self.fingerprint),
            fragility_files: self.fragility_files.clone(),
            fragility_stated: self.fragility_stated.clone(),
        })
    }

    /// Number of blocks of the run.
    pub fn blocks(&self) -> usize {
        self.options.fields.div_ceil(BLOCK)
    }

    /// Number of systems (1, or 2 with a retrofit).
    pub fn systems(&self) -> usize {
        self.systems.len()
    }

    /// The IMTs the run simulates.
    pub fn imts(&self) -> Vec<Imt> {
        self.imts.iter().map(|m| m.imt).collect()
    }

    /// ln median, tau and phi of IMT `m` at bridge `i`.
    pub fn site_model(&self, m: usize, i: usize) -> (f64, f64, f64) {
        let s = &self.imts[m];
        (s.ln_median[i], s.tau[i], s.phi[i])
    }

    /// Pivots regularised in the correlation factors (0 normally).
    pub fn regularised_pivots(&self) -> usize {
        self.imts.iter().filter_map(|m| m.factor.as_ref()).map(|f| f.regularised).max().unwrap_or(0)
    }

    /// Whether losses are computed.
    pub fn has_losses(&self) -> bool {
        self.costs.is_some()
    }

    fn cost_increments(&self) -> Vec<f64> {
        let r = self.options.cost_ratios.clone().unwrap_or_else(|| HAZUS_BRIDGE_COST_RATIOS.to_vec());
        (0..self.limit_states.len()).map(|k| r[k] - if k == 0 { 0.0 } else { r[k - 1] }).collect()
    }

    fn draw(&self, rng: &mut Xoshiro256PlusPlus) -> f64 {
        loop {
            let z: f64 = StandardNormal.sample(rng);
            match self.options.truncation {
                Some(k) if z.abs() > k => continue,
                _ => return z,
            }
        }
    }

    /// The standardised residuals of the fields of block `b`: per IMT, the spatially
    /// correlated within-event residuals eps (nodes x fields, unit variance) and the
    /// between-event residuals eta (one per field).
    pub fn block_residuals(&self, b: usize) -> (Vec<Mat<f64>>, Vec<Vec<f64>>) {
        let start = b * BLOCK;
        let len = BLOCK.min(self.options.fields - start);
        let seed = rockfrag_learn::seed::stream_seed(self.options.seed, b as u64);
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
        let nn = self.nodes.len();
        let k = self.imts.len();
        let mut z: Vec<Mat<f64>> = (0..k).map(|_| Mat::from_fn(nn, len, |_, _| self.draw(&mut rng))).collect();
        let mut eta: Vec<Vec<f64>> = (0..k).map(|_| (0..len).map(|_| self.draw(&mut rng)).collect()).collect();
        if k > 1 {
            let c = &self.cross;
            let mix = |v: &[f64]| -> Vec<f64> { (0..k).map(|i| (0..=i).map(|j| c[i][j] * v[j]).sum()).collect() };
            for e in 0..len {
                for i in 0..nn {
                    let v: Vec<f64> = (0..k).map(|m| z[m][(i, e)]).collect();
                    for (m, x) in mix(&v).into_iter().enumerate() {
                        z[m][(i, e)] = x;
                    }
                }
                let v: Vec<f64> = (0..k).map(|m| eta[m][e]).collect();
                for (m, x) in mix(&v).into_iter().enumerate() {
                    eta[m][e] = x;
                }
            }
        }
        let eps = z
            .into_iter()
            .zip(&self.imts)
            .map(|(zm, s)| match &s.factor {
                Some(f) => {
                    let mut out = Mat::<f64>::zeros(nn, len);
                    matmul(
                        out.as_mut(),
                        BlockStructure::Rectangular,
                        Accum::Replace,
                        f.l.as_ref(),
                        BlockStructure::TriangularLower,
                        zm.as_ref(),
                        BlockStructure::Rectangular,
                        1.0,
                        Par::Seq,
                    );
                    out
                }
                None => zm,
            })
            .collect();
        (eps, eta)
    }

    /// ln IM of every IMT at every bridge in the fields of block `b`: per IMT a
    /// bridges x fields matrix.
    pub fn block_fields(&self, b: usize) -> Vec<Mat<f64>> {
        let (eps, eta) = self.block_residuals(b);
        let n = self.inventory.bridges.len();
        eps.iter()
            .zip(&eta)
            .zip(&self.imts)
            .map(|((ep, em), s)| {
                Mat::from_fn(n, em.len(), |i, e| {
                    s.ln_median[i] + s.tau[i] * em[e] + s.phi[i] * ep[(self.nodes.of_site[i], e)]
                })
            })
            .collect()
    }

    fn reduce_block(&self, b: usize, fields: &[Mat<f64>]) -> (Vec<Vec<u128>>, Vec<EventRow>) {
        let n = self.inventory.bridges.len();
        let nl = self.limit_states.len();
        let len = fields.first().map(|m| m.ncols()).unwrap_or(0);
        let inc = self.cost_increments();
        let mut sums = vec![vec![0u128; n * nl]; self.systems.len()];
        let mut events = Vec::with_capacity(len);
        let mut p = vec![0.0; nl];
        let ns = self.systems.len();
        let mut q = vec![0.0; nl];
        for e in 0..len {
            let mut at = vec![vec![0.0; nl]; ns];
            let mut loss = vec![0.0; ns];
            for i in 0..n {
                let mut last = usize::MAX;
                for (s, sys) in self.systems.iter().enumerate() {
                    let f = sys.function_of[i];
                    // A bridge the retrofit leaves alone reuses its probabilities.
                    if f != last {
                        let x = fields[self.imt_of_function[f]][(i, e)];
                        self.functions[f].exceedance(x, &mut q);
                        p.copy_from_slice(&q);
                        last = f;
                    }
                    let row = &mut sums[s][i * nl..(i + 1) * nl];
                    let mut li = 0.0;
                    for k in 0..nl {
                        // p in [0, 1]: p 2^52 + 1/2 fits u64; truncation rounds half up.
                        row[k] += (p[k] * FIX + 0.5) as u64 as u128;
                        at[s][k] += p[k];
                        li += p[k] * inc[k];
                    }
                    if let Some(c) = &self.costs {
                        loss[s] += c[i] * li;
                    }
                }
            }
            events.push(EventRow { event_id: b * BLOCK + e, at_or_beyond: at, loss });
        }
        (sums, events)
    }

    /// Reduces the blocks `blocks` (all of them: `0..self.blocks()`), in parallel.
    /// `on_fields`, when given, receives each block's fields in block order (for
    /// `gmf.csv`): the blocks are then made a few at a time.
    pub fn run_blocks(
        &self,
        blocks: Range<usize>,
        mut on_fields: Option<&mut FieldSink<'_>>,
        progress: &(dyn Fn(usize) + Sync),
    ) -> Result<Partial> {
        if matches!(self.options.correlation, SpatialModel::Jb2009 { .. })
            && self.imts.iter().any(|m| m.factor.is_none())
        {
            return Err(PortfolioError::Shard(
                "this scenario was prepared for outputs only: it has no correlation factor".into(),
            ));
        }
        if blocks.end > self.blocks() || blocks.start > blocks.end {
            return Err(PortfolioError::Shard(format!("blocks {blocks:?} are outside the run's 0..{}", self.blocks())));
        }
        let n = self.inventory.bridges.len();
        let nl = self.limit_states.len();
        let mut sums = vec![vec![0u128; n * nl]; self.systems.len()];
        let mut events: Vec<EventRow> = Vec::new();
        let add = |acc: &mut Vec<Vec<u128>>, part: Vec<Vec<u128>>| {
            for (a, p) in acc.iter_mut().zip(part) {
                a.iter_mut().zip(p).for_each(|(x, y)| *x += y);
            }
        };
        let list: Vec<usize> = blocks.clone().collect();
        if on_fields.is_none() {
            // Blocks reduced as they finish (integer sums: any order gives the same
            // bytes); memory O(n x BLOCK) per thread whatever the number of fields.
            let zero = || (vec![vec![0u128; n * nl]; self.systems.len()], Vec::new());
            let (s, mut e) = list
                .par_iter()
                .fold(zero, |(mut acc, mut ev): (Vec<Vec<u128>>, Vec<EventRow>), &b| {
                    let f = self.block_fields(b);
                    let (s, e) = self.reduce_block(b, &f);
                    progress(e.len());
                    add(&mut acc, s);
                    ev.extend(e);
                    (acc, ev)
                })
                .reduce(zero, |(mut a, mut ea), (b, eb)| {
                    add(&mut a, b);
                    ea.extend(eb);
                    (a, ea)
                });
            e.sort_by_key(|r| r.event_id);
            sums = s;
            events = e;
        }
        // With a receiver of the fields: a few blocks per thread at a time, handed over
        // in block order.
        let chunk = 4 * rayon::current_num_threads().max(1);
        let groups: Vec<&[usize]> = if on_fields.is_some() { list.chunks(chunk).collect() } else { Vec::new() };
        for group in groups {
            let out: Vec<BlockOut> = group
                .par_iter()
                .map(|&b| {
                    let f = self.block_fields(b);
                    let (s, e) = self.reduce_block(b, &f);
                    progress(e.len());
                    (Some(f), s, e)
                })
                .collect();
            for (k, (f, s, e)) in out.into_iter().enumerate() {
                if let (Some(cb), Some(f)) = (on_fields.as_mut(), f) {
                    cb(group[k], &f)?;
                }
                add(&mut sums, s);
                events.extend(e);
            }
        }
        Ok(Partial { fingerprint: self.fingerprint.clone(), blocks, bridge_sums: sums, events })
    }

    /// Runs every block.
    pub fn run(&self) -> Result<Partial> {
        self.run_blocks(0..self.blocks(), None, &|_| {})
    }
}

fn fingerprint(
    inventory: &Inventory,
    rupture: &Rupture,
    funcs: &[&FragilityFunction],
    retrofit: &Option<Vec<String>>,
    options: &ScenarioOptions,
    ls: &[String],
) -> String {
    // Contents only: the same inputs under other paths (a plan's absolute ones) agree.
    let rupture = Rupture { source: String::new(), ..rupture.clone() };
    let funcs: Vec<FragilityFunction> =
        funcs.iter().map(|f| FragilityFunction { source: String::new(), ..(*f).clone() }).collect();
    let bridges: Vec<_> = inventory.bridges.iter().map(|b| crate::inventory::Bridge { line: 0, ..b.clone() }).collect();
    let text = format!("{bridges:?}|{rupture:?}|{funcs:?}|{retrofit:?}|{options:?}|{ls:?}|{BLOCK}");
    format!("{:016x}", fnv1a(text.as_bytes()))
}

/// Distances and model values of every IMT at every bridge, each site checked against
/// the model's range (the bridge's id and inventory line named).
fn site_values(
    inventory: &Inventory,
    rupture: &Rupture,
    gmm: Gmm,
    imt_list: &[Imt],
) -> Result<(Vec<SiteDistances>, Vec<ImtSites>)> {
    let n = inventory.bridges.len();
    let geom = rupture.geometry();
    // What the rupture alone decides (its magnitude and mechanism) is checked against
    // the model first, at a site well inside every range (10 km, V_s30 760 m/s), so
    // that it is reported against the rupture file and not the inventory's first bridge.
    let (mut probe, _) = rupture.scenario_at(&geom, 0.0, 0.0, 760.0);
    (probe.rrup_km, probe.rjb_km, probe.rx_km) = (10.0, 10.0, 10.0);
    gmm.check(&probe).map_err(|source| PortfolioError::Gmm {
        context: format!(
            "{}: the rupture (magnitude {}, rake {} deg)",
            rupture.source, rupture.magnitude, rupture.rake_deg
        ),
        source,
    })?;
    let mut distances = Vec::with_capacity(n);
    let mut imts: Vec<ImtSites> = imt_list
        .iter()
        .map(|&imt| ImtSites {
            imt,
            ln_median: Vec::with_capacity(n),
            tau: Vec::with_capacity(n),
            phi: Vec::with_capacity(n),
            factor: None,
        })
        .collect();
    for b in &inventory.bridges {
        let (s, d) = rupture.scenario_at(&geom, b.lon_deg, b.lat_deg, b.vs30_m_s);
        for m in imts.iter_mut() {
            let p = gmm.predict(&s, m.imt.gmm_im()).map_err(|source| PortfolioError::Gmm {
                context: format!(
                    "{}:{}: bridge {} (lon {}, lat {}, V_s30 {} m/s, R_rup {:.1} km, R_JB {:.1} km), {}",
                    inventory.source,
                    b.line,
                    b.id,
                    b.lon_deg,
                    b.lat_deg,
                    b.vs30_m_s,
                    d.rrup_km,
                    d.rjb_km,
                    m.imt.name()
                ),
                source,
            })?;
            if !(p.median > 0.0 && p.median.is_finite() && p.tau.is_finite() && p.phi.is_finite()) {
                return Err(invalid!("bridge {}: {} predicted a non-finite value", b.id, gmm));
            }
            m.ln_median.push(p.median.ln());
            m.tau.push(p.tau);
            m.phi.push(p.phi);
        }
        distances.push(d);
    }
    Ok((distances, imts))
}

impl Partial {
    /// Joins partials of one run (any order); they must cover disjoint blocks.
    pub fn merge(mut parts: Vec<Partial>) -> Result<Partial> {
        parts.sort_by_key(|p| p.blocks.start);
        let mut it = parts.into_iter();
        let Some(mut acc) = it.next() else {
            return Err(PortfolioError::Shard("no shards to merge".into()));
        };
        for p in it {
            if p.fingerprint != acc.fingerprint {
                return Err(PortfolioError::Shard(format!(
                    "shard of blocks {:?} belongs to another run (fingerprint {} against {})",
                    p.blocks, p.fingerprint, acc.fingerprint
                )));
            }
            if p.blocks.start != acc.blocks.end {
                return Err(PortfolioError::Shard(format!(
                    "shards do not join: blocks {:?} then {:?} (a shard is missing or repeated)",
                    acc.blocks, p.blocks
                )));
            }
            acc.blocks.end = p.blocks.end;
            for (a, b) in acc.bridge_sums.iter_mut().zip(p.bridge_sums) {
                a.iter_mut().zip(b).for_each(|(x, y)| *x += y);
            }
            acc.events.extend(p.events);
        }
        Ok(acc)
    }

    /// Mean over the fields of P(LS >= k): per system, bridge x limit state.
    pub fn mean_exceedance(&self, fields: usize, limit_states: usize) -> Vec<Vec<Vec<f64>>> {
        self.bridge_sums
            .iter()
            .map(|s| {
                s.chunks(limit_states).map(|r| r.iter().map(|&x| x as f64 / FIX / fields as f64).collect()).collect()
            })
            .collect()
    }
}
