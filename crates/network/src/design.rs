//! `rockfrag portfolio fragility`: every bridge of an inventory its own fragility and
//! its own footing (issue 40 part 1). In-class bridges ([`crate::known::ClassRule`])
//! get M samples each (`rockfrag_sampling::sample_given`, the bridge's own seed
//! stream), their surrogate curves ([`crate::surrogate`]), a lognormal per state fitted
//! to the mean curve (the taxonomies `{id}_asbuilt` and `{id}_rocking_aXpXXXX`) and the
//! decision on the bridge's hazard; the others get their HAZUS class.

use crate::error::{Result, invalid};
use crate::known::{ClassRule, HazusClass, KnownBridge, hazus_class, read_known};
use crate::surrogate::{self, Band, ColumnRoute};
use rayon::prelude::*;
use rockfrag_fragility::{Capacities, HazardCurve, ModelSet};
use rockfrag_motions::gmm::Gmm;
use rockfrag_portfolio::risk::RatedRupture;
use rockfrag_portfolio::{Inventory, Rupture};
use rockfrag_sampling::PopulationConfig;

/// The options of a run.
#[derive(Debug, Clone)]
pub struct DesignOptions {
    /// Samples per in-class bridge (M).
    pub samples: usize,
    /// The seed of the samples (bridge i draws from stream i).
    pub seed: u64,
    /// The alpha sweep, rad.
    pub alphas: Vec<f64>,
    /// The surrogates.
    pub models: ModelSet,
    /// How w_n is found.
    pub column: ColumnRoute,
    /// The class rule.
    pub class: ClassRule,
    /// The decision tolerance (the study's 0.01).
    pub tolerance: f64,
    /// The ground-motion model of the hazard curves.
    pub gmm: Gmm,
    /// The population whose distributions fill what is unknown.
    pub population: PopulationConfig,
    /// The rated ruptures file of the hazard curves (for the record; None: the study's
    /// example curve).
    pub ruptures_file: Option<std::path::PathBuf>,
}

/// One lognormal state: median (m/s for PGV, g for SA) and beta.
pub type Lognormal = (f64, f64);

/// One bridge's result.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct BridgeDesign {
    /// The inventory id.
    pub id: String,
    /// Whether the surrogates describe it.
    pub in_class: bool,
    /// Why not, when not.
    pub reason: Option<String>,
    /// Its as-built taxonomy (`{id}_asbuilt` or the HAZUS class).
    pub taxonomy: String,
    /// The sweep's alphas that are admissible, rad.
    pub admissible: Vec<f64>,
    /// The cost-optimal admissible alpha, rad.
    pub cost_optimal_alpha: Option<f64>,
    /// As-built DS1-DS4 lognormals (of the mean curve; HAZUS's for the others).
    pub asbuilt: Vec<Lognormal>,
    /// Rocking DS1-DS4 lognormals at each alpha.
    pub rocking: Vec<Vec<Lognormal>>,
    /// Largest |lognormal - mean curve| over the states and systems.
    pub fit_error: f64,
    /// Deck area (length x width, the samples' mean width when unknown), m^2.
    pub deck_area_m2: Option<f64>,
    /// Concrete of the rocking footings at each alpha of the sweep (every bent's block
    /// 2b x 2b x h_f, the samples' mean), m^3 (`designs.csv` gives the admissible ones').
    pub footing_volume_m3: Vec<f64>,
    /// Mean w_n over the samples, rad/s.
    pub omega_n_rad_s: Option<f64>,
    /// The curves' band (in-class bridges).
    #[serde(skip)]
    pub band: Option<Band>,
}

/// The taxonomy of bridge `id` rocking at `alpha_rad`.
pub fn rocking_taxonomy(id: &str, alpha_rad: f64) -> String {
    format!("{id}_rocking_a{}", format!("{alpha_rad:.4}").replace('.', "p"))
}

/// The result of a run.
#[derive(Debug, Clone)]
pub struct NetworkDesign {
    /// The inventory.
    pub inventory: Inventory,
    /// Per bridge, in inventory order.
    pub bridges: Vec<BridgeDesign>,
    /// The HAZUS classes used.
    pub hazus: Vec<HazusClass>,
    /// The options.
    pub options: DesignOptions,
}

/// Runs the design of every bridge (module docs). `ruptures`: the rated ruptures of
/// the hazard curves (None: the study's example curve at every bridge).
pub fn design_network(
    inventory: Inventory,
    hazus: &[HazusClass],
    ruptures: Option<(&[RatedRupture], &[Rupture])>,
    options: DesignOptions,
) -> Result<NetworkDesign> {
    if options.samples == 0 {
        return Err(invalid!("--samples 0: every in-class bridge needs at least one sample (M >= 1)"));
    }
    if options.alphas.is_empty() {
        return Err(invalid!("--alphas: the sweep is empty"));
    }
    let known = read_known(&inventory)?;
    let caps = Capacities::default();
    let levels = surrogate::curve_levels();
    let bridges: Vec<BridgeDesign> = inventory
        .bridges
        .par_iter()
        .zip(&known)
        .enumerate()
        .map(|(i, (b, k))| {
            let reason = options.class.exclusion(k);
            if let Some(r) = reason {
                let h = hazus_class(hazus, k, &b.id)?;
                return Ok(BridgeDesign {
                    id: b.id.clone(),
                    in_class: false,
                    reason: Some(r),
                    taxonomy: h.class.clone(),
                    admissible: vec![],
                    cost_optimal_alpha: None,
                    asbuilt: h.function.states.iter().map(|s| (s.median, s.beta)).collect(),
                    rocking: vec![],
                    fit_error: 0.0,
                    deck_area_m2: None,
                    footing_volume_m3: vec![],
                    omega_n_rad_s: None,
                    band: None,
                });
            }
            let hazard = bridge_hazard(b, ruptures, options.gmm)?;
            one_bridge(&b.id, k, i, &hazard, &caps, &levels, &options)
        })
        .collect::<Result<_>>()?;
    let used: std::collections::BTreeSet<&str> =
        bridges.iter().filter(|b| !b.in_class).map(|b| b.taxonomy.as_str()).collect();
    let hazus = hazus.iter().filter(|h| used.contains(h.class.as_str())).cloned().collect();
    Ok(NetworkDesign { inventory, bridges, hazus, options })
}

/// The PGV hazard curve at bridge `b` from the rated ruptures (None: the study's
/// example curve), as its decision reads it.
pub fn bridge_hazard(
    b: &rockfrag_portfolio::Bridge,
    ruptures: Option<(&[RatedRupture], &[Rupture])>,
    gmm: Gmm,
) -> Result<HazardCurve> {
    Ok(match ruptures {
        Some((list, rups)) => {
            let site = rockfrag_site::Site { lon_deg: b.lon_deg, lat_deg: b.lat_deg, vs30_m_s: b.vs30_m_s };
            rockfrag_site::hazard::hazard_curve(list, rups, site, gmm)
                .map_err(|e| invalid!("bridge {} (line {}): its hazard curve: {e}", b.id, b.line))?
        }
        None => HazardCurve::example(),
    })
}

/// The `m` samples of inventory row `index` (what `k` says held), on stream `index` of
/// `seed`: the same for `portfolio fragility` and `portfolio assess`.
pub fn bridge_samples(
    pop: &PopulationConfig,
    k: &KnownBridge,
    m: usize,
    seed: u64,
    index: usize,
) -> Result<Vec<rockfrag_sampling::GivenSample>> {
    Ok(rockfrag_sampling::sample_given(pop, &k.given, m, rockfrag_learn::seed::stream_seed(seed, index as u64))?)
}

/// Concrete of a rocking footing block 2b x 2b x h_f with b = H_e tan(alpha), under
/// each of `bents` bents, m^3.
pub fn footing_volume_m3(he_m: f64, alpha_rad: f64, height_m: f64, bents: u32) -> f64 {
    (2.0 * he_m * alpha_rad.tan()).powi(2) * height_m * bents as f64
}

/// The rated ruptures of `path` and their surfaces.
pub fn read_rated(path: &std::path::Path) -> Result<(Vec<RatedRupture>, Vec<Rupture>)> {
    let list = rockfrag_portfolio::risk::read_ruptures(path)?;
    let r = rockfrag_portfolio::risk::read_rupture_files(&list)?;
    Ok((list, r))
}

fn one_bridge(
    id: &str,
    k: &KnownBridge,
    index: usize,
    hazard: &HazardCurve,
    caps: &Capacities,
    levels: &[f64],
    o: &DesignOptions,
) -> Result<BridgeDesign> {
    let samples = bridge_samples(&o.population, k, o.samples, o.seed, index)
        .map_err(|e| invalid!("bridge {id}: its samples: {e}"))?;
    let a = &o.population.assumptions;
    let cases: Vec<_> = samples
        .iter()
        .map(|s| {
            let wn = match o.column {
                ColumnRoute::Scaled => surrogate::HYSTERETIC_OVER_CRACKED * (s.k_cracked_n_m / s.mass_kg).sqrt(),
                ColumnRoute::Calibrated => {
                    let section = rockfrag_sampling::column_section(&s.sample, a);
                    rockfrag_assess::bridge::calibrated_column(
                        &section,
                        s.he_m,
                        s.mass_kg,
                        s.sample.zeta,
                        Default::default(),
                    )
                    .map_err(|e| invalid!("bridge {id}: the calibrated column of sample {}: {e}", s.sample.bridge_id))?
                    .omega_n_rad_s
                }
            };
            Ok(surrogate::sample_case(s, wn, a))
        })
        .collect::<Result<_>>()?;
    let curves: Vec<_> =
        cases.iter().map(|c| surrogate::sample_curves(&o.models, caps, c, &o.alphas, levels)).collect::<Result<_>>()?;
    let band = surrogate::band(&curves);
    let mut fit_error: f64 = 0.0;
    let mut fits: Vec<Vec<(f64, f64)>> = band
        .mean
        .iter()
        .map(|sys| {
            (0..4)
                .map(|d| {
                    let p: Vec<f64> = sys.iter().map(|s| s[d]).collect();
                    let (m, b, e) = surrogate::fit_lognormal(levels, &p);
                    fit_error = fit_error.max(e);
                    (m, b)
                })
                .collect()
        })
        .collect();
    for f in &mut fits {
        // A fragility model needs increasing medians (as `rockfrag assess` exports).
        rockfrag_fragility::increasing_medians(f);
    }
    let decision = surrogate::decide(&o.models, caps, &cases, &o.alphas, hazard, o.tolerance)?;
    let n = samples.len() as f64;
    let width = samples.iter().map(|s| s.sample.deck_width_m).sum::<f64>() / n;
    let footing_volume_m3 = o
        .alphas
        .iter()
        .map(|&al| {
            samples.iter().map(|s| footing_volume_m3(s.he_m, al, a.footing_height_m, k.bents())).sum::<f64>() / n
        })
        .collect();
    let asbuilt = fits.remove(0);
    Ok(BridgeDesign {
        id: id.to_string(),
        in_class: true,
        reason: None,
        taxonomy: format!("{id}_asbuilt"),
        admissible: decision.rows.iter().filter(|r| r.binding == "neither").map(|r| r.alpha_rad).collect(),
        cost_optimal_alpha: decision.cost_optimal_alpha,
        asbuilt,
        rocking: fits,
        fit_error,
        deck_area_m2: k.deck_length_m.map(|l| l * width),
        footing_volume_m3,
        omega_n_rad_s: Some(cases.iter().map(|c| c.omega_n_rad_s).sum::<f64>() / n),
        band: Some(band),
    })
}
