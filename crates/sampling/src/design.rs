//! The bridge-motion design of section 3.2: scaled motions from a record suite, two
//! random motions per bridge.

use crate::error::{Result, invalid};
use rand::{RngExt, SeedableRng};

/// A group of motions with scale factors uniform on [low, high].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScaleGroup {
    /// Number of motions.
    pub count: usize,
    /// Lowest scale factor.
    pub low: f64,
    /// Highest scale factor.
    pub high: f64,
}

/// Design options.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignConfig {
    /// Scale groups (default 456 on [0.8, 1.2] and 184 on [1.25, 2.5], as the paper).
    pub groups: Vec<ScaleGroup>,
    /// Motions per bridge (default 2).
    pub motions_per_bridge: usize,
    /// Seed.
    pub seed: u64,
}

impl Default for DesignConfig {
    fn default() -> Self {
        DesignConfig {
            groups: vec![
                ScaleGroup { count: 456, low: 0.8, high: 1.2 },
                ScaleGroup { count: 184, low: 1.25, high: 2.5 },
            ],
            motions_per_bridge: 2,
            seed: 20200102,
        }
    }
}

impl DesignConfig {
    /// The default groups rescaled to `total` motions, keeping the paper's 456 : 184 split.
    pub fn with_total(total: usize, seed: u64) -> DesignConfig {
        let low = (total as f64 * 456.0 / 640.0).round() as usize;
        let mut d = DesignConfig { seed, ..DesignConfig::default() };
        d.groups[0].count = low;
        d.groups[1].count = total - low;
        d
    }

    /// Total number of motions.
    pub fn total(&self) -> usize {
        self.groups.iter().map(|g| g.count).sum()
    }
}

/// One scaled motion.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Motion {
    /// 0-based motion id.
    pub motion_id: usize,
    /// Index of the record in the suite.
    pub record_index: usize,
    /// Record name.
    pub record: String,
    /// Amplitude scale factor.
    pub scale_factor: f64,
}

/// One bridge-motion case.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Case {
    /// 0-based case id (stable for a given configuration).
    pub case_id: usize,
    /// Bridge id.
    pub bridge_id: usize,
    /// Motion id.
    pub motion_id: usize,
    /// Record name.
    pub record: String,
    /// Index of the record in the suite.
    pub record_index: usize,
    /// Scale factor.
    pub scale_factor: f64,
}

/// The design: motions, cases, and how often each record is used.
#[derive(Debug, Clone, PartialEq)]
pub struct Design {
    /// The scaled motions.
    pub motions: Vec<Motion>,
    /// The cases, bridge by bridge.
    pub cases: Vec<Case>,
    /// (record name, number of motions using it).
    pub record_use: Vec<(String, usize)>,
}

/// Builds the design for `n_bridges` bridges from the suite's record names. Within each
/// group, records are taken in seeded random order, cycling through the whole suite
/// before any record repeats, so a suite smaller than the set is reused evenly with
/// different factors. The motions are then shuffled and dealt out
/// `motions_per_bridge` at a time.
pub fn build_design(n_bridges: usize, records: &[String], cfg: &DesignConfig) -> Result<Design> {
    if records.is_empty() {
        return Err(invalid("record suite", "no records"));
    }
    if n_bridges == 0 {
        return Err(invalid("n", "no bridges"));
    }
    if cfg.motions_per_bridge == 0 {
        return Err(invalid("motions_per_bridge", "must be at least 1"));
    }
    for g in &cfg.groups {
        if !(g.low.is_finite() && g.low > 0.0 && g.high >= g.low && g.high.is_finite()) {
            return Err(invalid("scale group", format!("[{}, {}] is not a range of positive factors", g.low, g.high)));
        }
    }
    let need = n_bridges * cfg.motions_per_bridge;
    if cfg.total() != need {
        return Err(invalid(
            "motions",
            format!(
                "{} motions for {n_bridges} bridges x {} motions each = {need}",
                cfg.total(),
                cfg.motions_per_bridge
            ),
        ));
    }
    let mut rng = rand::rngs::StdRng::seed_from_u64(cfg.seed);
    let shuffle = |v: &mut Vec<usize>, rng: &mut rand::rngs::StdRng| {
        for i in (1..v.len()).rev() {
            let j = rng.random_range(0..=i);
            v.swap(i, j);
        }
    };
    let mut motions = Vec::with_capacity(need);
    for g in &cfg.groups {
        let mut order: Vec<usize> = Vec::new();
        for _ in 0..g.count {
            if order.is_empty() {
                order = (0..records.len()).collect();
                shuffle(&mut order, &mut rng);
            }
            let ri = order.pop().expect("refilled above");
            let sf = g.low + (g.high - g.low) * rng.random::<f64>();
            motions.push(Motion {
                motion_id: motions.len(),
                record_index: ri,
                record: records[ri].clone(),
                scale_factor: sf,
            });
        }
    }
    let mut deal: Vec<usize> = (0..motions.len()).collect();
    shuffle(&mut deal, &mut rng);
    let cases = (0..need)
        .map(|c| {
            let m = &motions[deal[c]];
            Case {
                case_id: c,
                bridge_id: c / cfg.motions_per_bridge,
                motion_id: m.motion_id,
                record: m.record.clone(),
                record_index: m.record_index,
                scale_factor: m.scale_factor,
            }
        })
        .collect();
    let mut counts = vec![0usize; records.len()];
    motions.iter().for_each(|m| counts[m.record_index] += 1);
    let record_use = records.iter().cloned().zip(counts).collect();
    Ok(Design { motions, cases, record_use })
}

/// Builds the design from an explicit list of motions (record index, record name, scale
/// factor), e.g. a selection to a target: the list is shuffled (seeded) and dealt out
/// `motions_per_bridge` at a time; the scale groups do not apply.
pub fn build_design_from_list(
    n_bridges: usize,
    list: &[(usize, String, f64)],
    n_records: usize,
    motions_per_bridge: usize,
    seed: u64,
) -> Result<Design> {
    if n_bridges == 0 || motions_per_bridge == 0 {
        return Err(invalid("design", "need at least one bridge and one motion per bridge"));
    }
    let need = n_bridges * motions_per_bridge;
    if list.len() != need {
        return Err(invalid(
            "motions",
            format!("{} motions for {n_bridges} bridges x {motions_per_bridge} = {need}", list.len()),
        ));
    }
    if let Some((i, _, s)) = list.iter().find(|(i, _, s)| *i >= n_records || !(s.is_finite() && *s > 0.0)) {
        return Err(invalid("motions", format!("record index {i} with scale factor {s}")));
    }
    let motions: Vec<Motion> = list
        .iter()
        .enumerate()
        .map(|(k, (ri, name, sf))| Motion { motion_id: k, record_index: *ri, record: name.clone(), scale_factor: *sf })
        .collect();
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
    let mut deal: Vec<usize> = (0..need).collect();
    for i in (1..deal.len()).rev() {
        let j = rng.random_range(0..=i);
        deal.swap(i, j);
    }
    let cases = (0..need)
        .map(|c| {
            let m = &motions[deal[c]];
            Case {
                case_id: c,
                bridge_id: c / motions_per_bridge,
                motion_id: m.motion_id,
                record: m.record.clone(),
                record_index: m.record_index,
                scale_factor: m.scale_factor,
            }
        })
        .collect();
    let mut counts = std::collections::BTreeMap::new();
    for m in &motions {
        *counts.entry(m.record.clone()).or_insert(0usize) += 1;
    }
    Ok(Design { motions, cases, record_use: counts.into_iter().collect() })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_design_shape() {
        let recs: Vec<String> = (0..100).map(|i| format!("R{i:03}")).collect();
        let d = build_design(320, &recs, &DesignConfig::default()).unwrap();
        assert_eq!(d.cases.len(), 640);
        assert_eq!(d.motions.iter().filter(|m| (0.8..=1.2).contains(&m.scale_factor)).count(), 456);
        assert_eq!(d.motions.iter().filter(|m| (1.25..=2.5).contains(&m.scale_factor)).count(), 184);
        // Every motion used exactly once; each bridge gets two.
        let mut used: Vec<usize> = d.cases.iter().map(|c| c.motion_id).collect();
        used.sort();
        assert_eq!(used, (0..640).collect::<Vec<_>>());
        assert!(d.cases.chunks(2).enumerate().all(|(b, c)| c.iter().all(|x| x.bridge_id == b)));
        // Even reuse: 456 = 4 x 100 + 56 and 184 = 100 + 84, so 5 to 7 uses per record.
        assert!(d.record_use.iter().all(|(_, n)| (5..=7).contains(n)), "{:?}", d.record_use);
        assert_eq!(d.record_use.iter().map(|r| r.1).sum::<usize>(), 640);
        assert!(build_design(10, &recs, &DesignConfig::default()).is_err());
    }
}
