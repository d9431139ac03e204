//! One row of `cases.csv`, typed. [`CaseRow`] is the one definition of the cases table:
//! [`CaseRow::schema`] gives the header and every column's kind (which the typed
//! [`crate::table::Table`] reads back and the Parquet writer uses), [`CaseRow::cells`]
//! the row in the same order. A column added here appears in the header, the rows,
//! the table and the Parquet schema at once.
//!
//! Layout: the case (`case_id`, `bridge_id`, `record`, `scale_factor`), the bridge
//! (the sampling crate's population columns, `rockfrag sample --csv`, without its id),
//! the IMs of the scaled motion (`rockfrag ims`), the main rule's rocking response and
//! the as-built column, the other impact rules' responses (suffix `_<rule>`), the stripe
//! of a multiple-stripe study, and the status.

use crate::config::{AsBuiltModel, StudyConfig};
use crate::format::num;
use rockfrag_dynamics::{ImpactRule, ResponseClass};
use rockfrag_motions::IntensityMeasures;
use rockfrag_sampling::Bridge;
use serde::{Deserialize, Serialize};

/// The kind of a cases-table column.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum ColumnKind {
    /// An integer (ids, counts).
    Int,
    /// A number; an empty cell is missing (NaN in the typed table, null in Parquet).
    Float,
    /// Text (`record`, `shape`).
    Text,
    /// A response class (`full_contact`, `rocking`, `overturned`; empty: not analysed).
    Class,
    /// The status (`ok`, `failed: ...`, `out_of_range: ...`).
    Status,
}

/// The response of the main impact rule.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RockingCells {
    /// Response class.
    pub class: ResponseClass,
    /// Peak deck drift / H_e.
    pub drift_ratio: f64,
    /// Peak deck displacement relative to the footing, m.
    pub u_max_m: f64,
    /// Peak |theta| / alpha.
    pub theta_ratio: f64,
    /// Peak |theta|, rad.
    pub theta_max_rad: f64,
    /// Impacts.
    pub impacts: usize,
    /// Impacts with |theta'| above 1 % of the largest.
    pub impacts_1pct: usize,
    /// First uplift, s.
    pub uplift_time_s: Option<f64>,
    /// Overturning, s.
    pub overturn_time_s: Option<f64>,
    /// Impacts that would have gained energy.
    pub energy_gain_impacts: usize,
    /// Flat landings.
    pub landings_flat: usize,
    /// Landings on the new corner.
    pub landings_corner: usize,
    /// Chatter sequences ended at their accumulation point.
    pub truncated_sequences: usize,
    /// dt > T_n / 10.
    pub coarse_sampling: bool,
}

/// The as-built column's response.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AsBuiltCells {
    /// Peak drift / H_e; a collapsed column's is at least the collapse drift (15 %),
    /// beyond every damage state, so that it counts as DS4 wherever drift is compared
    /// with a capacity.
    pub drift_ratio: f64,
    /// Displacement ductility u_max / u_y (u_y of the bridge's idealised section).
    pub ductility: f64,
    /// Residual displacement, m.
    pub residual_m: f64,
    /// The column collapsed (the fibre column; the SDOF column never does).
    pub collapsed: bool,
}

/// The other as-built model's response (`compare_asbuilt`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AltAsBuiltCells {
    /// Peak drift / H_e (at least the collapse drift when collapsed).
    pub drift_ratio: f64,
    /// Collapsed.
    pub collapsed: bool,
}

/// Another impact rule's response.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OtherRuleCells {
    /// Response class.
    pub class: ResponseClass,
    /// Peak deck drift / H_e.
    pub drift_ratio: f64,
    /// Peak |theta| / alpha.
    pub theta_ratio: f64,
    /// Impacts.
    pub impacts: usize,
    /// Impacts that would have gained energy.
    pub energy_gain_impacts: usize,
    /// Chatter sequences ended at their accumulation point.
    pub truncated_sequences: usize,
}

/// Where a case stands.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum RowStatus {
    /// Analysed.
    Ok,
    /// The analysis failed (`--keep-going`), with the error.
    Failed(String),
    /// A stripe's scale factor outside the caps: not analysed, counted.
    OutOfRange(String),
}

/// One row of `cases.csv`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaseRow {
    /// Case id.
    pub case_id: usize,
    /// Bridge id.
    pub bridge_id: usize,
    /// Record name.
    pub record: String,
    /// Scale factor of the record.
    pub scale_factor: f64,
    /// The bridge's population cells (`Bridge::csv_values` without the id); empty for
    /// a failed case.
    pub bridge: Vec<String>,
    /// IMs of the scaled motion (None for a failed case).
    pub ims: Option<IntensityMeasures>,
    /// The main rule's response (None unless analysed).
    pub rocking: Option<RockingCells>,
    /// The as-built response (None unless analysed).
    pub asbuilt: Option<AsBuiltCells>,
    /// The other as-built model's response (`compare_asbuilt`).
    pub asbuilt_alt: Option<AltAsBuiltCells>,
    /// Every other rule run, in `StudyConfig::other_rules` order (None unless analysed).
    pub other_rules: Vec<(ImpactRule, Option<OtherRuleCells>)>,
    /// Stripe index and level of a multiple-stripe case.
    pub stripe: Option<(usize, f64)>,
    /// Status.
    pub status: RowStatus,
}

use ColumnKind::{Class, Float, Int, Status, Text};

/// A column of one group: its name, its kind, and its cell from the group's values.
/// Each group below is the one place its columns are described: the header, every
/// column's kind ([`CaseRow::kind_of`]) and the row's cells come from it.
struct Col<T: ?Sized> {
    name: &'static str,
    kind: ColumnKind,
    cell: fn(&T) -> String,
}

const fn col<T: ?Sized>(name: &'static str, kind: ColumnKind, cell: fn(&T) -> String) -> Col<T> {
    Col { name, kind, cell }
}

fn opt(x: Option<f64>) -> String {
    x.map(num).unwrap_or_default()
}

/// The case's own columns.
const CASE: [Col<CaseRow>; 4] = [
    col("case_id", Int, |r| r.case_id.to_string()),
    col("bridge_id", Int, |r| r.bridge_id.to_string()),
    col("record", Text, |r| r.record.clone()),
    col("scale_factor", Float, |r| num(r.scale_factor)),
];

/// Kinds of the population columns (`Bridge::CSV_COLUMNS` without `bridge_id`).
fn bridge_kind(name: &str) -> ColumnKind {
    match name {
        "spans" => Int,
        "shape" => Text,
        _ => Float,
    }
}

/// The main rule's columns.
const ROCKING: [Col<RockingCells>; 14] = [
    col("class", Class, |r| r.class.as_str().to_string()),
    col("drift_ratio", Float, |r| num(r.drift_ratio)),
    col("u_max_m", Float, |r| num(r.u_max_m)),
    col("theta_ratio", Float, |r| num(r.theta_ratio)),
    col("theta_max_rad", Float, |r| num(r.theta_max_rad)),
    col("impacts", Int, |r| r.impacts.to_string()),
    col("impacts_1pct", Int, |r| r.impacts_1pct.to_string()),
    col("uplift_time_s", Float, |r| opt(r.uplift_time_s)),
    col("overturn_time_s", Float, |r| opt(r.overturn_time_s)),
    col("energy_gain_impacts", Int, |r| r.energy_gain_impacts.to_string()),
    col("landings_flat", Int, |r| r.landings_flat.to_string()),
    col("landings_corner", Int, |r| r.landings_corner.to_string()),
    col("truncated_sequences", Int, |r| r.truncated_sequences.to_string()),
    col("coarse_sampling", Int, |r| u8::from(r.coarse_sampling).to_string()),
];

/// The as-built column's columns (beside the main rule's: a decision case at the
/// sweep's later alphas has a rocking response and no as-built one).
const ASBUILT: [Col<AsBuiltCells>; 4] = [
    col("asbuilt_drift_ratio", Float, |a| num(a.drift_ratio)),
    col("asbuilt_ductility", Float, |a| num(a.ductility)),
    col("asbuilt_residual_m", Float, |a| num(a.residual_m)),
    col("asbuilt_collapsed", Int, |a| u8::from(a.collapsed).to_string()),
];

/// The other as-built model's columns, `asbuilt_<model>_` prefixed.
const ALT_ASBUILT: [Col<AltAsBuiltCells>; 2] =
    [col("drift_ratio", Float, |a| num(a.drift_ratio)), col("collapsed", Int, |a| u8::from(a.collapsed).to_string())];

/// Columns repeated for every other impact rule, suffixed `_<rule>`.
const OTHER_RULE: [Col<OtherRuleCells>; 6] = [
    col("class", Class, |a| a.class.as_str().to_string()),
    col("drift_ratio", Float, |a| num(a.drift_ratio)),
    col("theta_ratio", Float, |a| num(a.theta_ratio)),
    col("impacts", Int, |a| a.impacts.to_string()),
    col("energy_gain_impacts", Int, |a| a.energy_gain_impacts.to_string()),
    col("truncated_sequences", Int, |a| a.truncated_sequences.to_string()),
];

/// A multiple-stripe case's columns: (stripe index, level).
const STRIPE: [Col<(usize, f64)>; 2] =
    [col("stripe", Int, |(i, _)| i.to_string()), col("stripe_level", Float, |(_, level)| num(*level))];

/// The status column, last.
const STATUS: Col<RowStatus> = col("status", Status, |s| match s {
    RowStatus::Ok => "ok".to_string(),
    RowStatus::OutOfRange(why) => format!("out_of_range: {why}"),
    RowStatus::Failed(msg) => format!("failed: {msg}"),
});

/// The as-built models whose columns a study can write.
const ASBUILT_MODELS: [AsBuiltModel; 2] = [AsBuiltModel::Fibre, AsBuiltModel::Sdof];

/// The kind of an IM column (`rockfrag ims`'s columns).
fn im_kind(name: &str) -> ColumnKind {
    if name == "npts" { Int } else { Float }
}

/// The cells of a group, or as many empty cells when the values are missing.
fn cells_of<T: ?Sized>(group: &[Col<T>], values: Option<&T>, row: &mut Vec<String>) {
    match values {
        Some(v) => row.extend(group.iter().map(|c| (c.cell)(v))),
        None => row.extend(std::iter::repeat_n(String::new(), group.len())),
    }
}

impl CaseRow {
    /// The header of `cases.csv` for `cfg` with each column's kind (the other rules'
    /// columns only when they are run, the stripe's only in a multiple-stripe study).
    pub fn schema(cfg: &StudyConfig) -> Vec<(String, ColumnKind)> {
        let named = |g: &[(&str, ColumnKind)]| g.iter().map(|(n, k)| (n.to_string(), *k)).collect::<Vec<_>>();
        let mut h = named(&CASE.iter().map(|c| (c.name, c.kind)).collect::<Vec<_>>());
        h.extend(Bridge::CSV_COLUMNS[1..].iter().map(|n| (n.to_string(), bridge_kind(n))));
        h.extend(IntensityMeasures::COLUMNS.iter().map(|n| (n.to_string(), im_kind(n))));
        h.extend(ROCKING.iter().map(|c| (c.name.to_string(), c.kind)));
        h.extend(ASBUILT.iter().map(|c| (c.name.to_string(), c.kind)));
        for r in cfg.other_rules() {
            h.extend(OTHER_RULE.iter().map(|c| (format!("{}_{}", c.name, r.as_str()), c.kind)));
        }
        if cfg.compare_asbuilt {
            let m = cfg.asbuilt.other().as_str();
            h.extend(ALT_ASBUILT.iter().map(|c| (format!("asbuilt_{m}_{}", c.name), c.kind)));
        }
        if cfg.stripes.is_some() {
            h.extend(STRIPE.iter().map(|c| (c.name.to_string(), c.kind)));
        }
        h.push((STATUS.name.into(), STATUS.kind));
        h
    }

    /// The header's names.
    pub fn header(cfg: &StudyConfig) -> Vec<String> {
        Self::schema(cfg).into_iter().map(|(n, _)| n).collect()
    }

    /// The kind of any column a study can write (for a table read without its
    /// configuration): every rule's suffix, both as-built models' prefix and the stripe
    /// columns included; an unknown column is read as a number.
    pub fn kind_of(name: &str) -> ColumnKind {
        let fixed = CASE.iter().map(|c| (c.name, c.kind)).chain(ROCKING.iter().map(|c| (c.name, c.kind)));
        let fixed = fixed.chain(ASBUILT.iter().map(|c| (c.name, c.kind)));
        let fixed = fixed.chain(STRIPE.iter().map(|c| (c.name, c.kind))).chain([(STATUS.name, STATUS.kind)]);
        if let Some((_, k)) = fixed.into_iter().find(|(n, _)| *n == name) {
            return k;
        }
        if Bridge::CSV_COLUMNS.contains(&name) {
            return bridge_kind(name);
        }
        if IntensityMeasures::COLUMNS.contains(&name) {
            return im_kind(name);
        }
        for m in ASBUILT_MODELS {
            if let Some(stem) = name.strip_prefix(&format!("asbuilt_{}_", m.as_str()))
                && let Some(c) = ALT_ASBUILT.iter().find(|c| c.name == stem)
            {
                return c.kind;
            }
        }
        for rule in [ImpactRule::Contact, ImpactRule::Rigid, ImpactRule::Udot] {
            if let Some(stem) = name.strip_suffix(&format!("_{}", rule.as_str()))
                && let Some(c) = OTHER_RULE.iter().find(|c| c.name == stem)
            {
                return c.kind;
            }
        }
        Float
    }

    /// The row's cells in the order of [`CaseRow::schema`] for `cfg`; numbers in the
    /// shortest round-trip form, missing values empty.
    pub fn cells(&self, cfg: &StudyConfig) -> Vec<String> {
        let width = CASE.len() + Bridge::CSV_COLUMNS.len() - 1 + IntensityMeasures::COLUMNS.len();
        let mut row: Vec<String> = CASE.iter().map(|c| (c.cell)(self)).collect();
        if let RowStatus::Failed(msg) = &self.status {
            row.resize(Self::schema(cfg).len() - 1, String::new());
            row.push(format!("failed: {}", msg.replace(['\n', ','], " ")));
            return row;
        }
        row.extend(self.bridge.iter().cloned());
        if let Some(ims) = &self.ims {
            let v = ims.values();
            row.extend(v.iter().enumerate().map(|(i, x)| if i == 0 { ims.npts.to_string() } else { num(*x) }));
        }
        row.resize(width, String::new());
        cells_of(&ROCKING, self.rocking.as_ref(), &mut row);
        cells_of(&ASBUILT, self.asbuilt.as_ref(), &mut row);
        for rule in cfg.other_rules() {
            let cells = self.other_rules.iter().find(|(r, _)| *r == rule).and_then(|(_, c)| c.as_ref());
            cells_of(&OTHER_RULE, cells, &mut row);
        }
        if cfg.compare_asbuilt {
            cells_of(&ALT_ASBUILT, self.asbuilt_alt.as_ref(), &mut row);
        }
        if cfg.stripes.is_some() {
            cells_of(&STRIPE, self.stripe.as_ref(), &mut row);
        }
        row.push((STATUS.cell)(&self.status));
        row
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::table::{CaseStatus, Table};

    fn cfg(rules: bool, stripes: bool) -> StudyConfig {
        let mut c = StudyConfig::default_study();
        c.compare_impact_rules = rules;
        c.stripes = stripes.then(|| crate::config::Stripes::parse("pgv:0.1:1.0:3").unwrap());
        c
    }

    fn row(status: RowStatus) -> CaseRow {
        let analysed = status == RowStatus::Ok;
        CaseRow {
            case_id: 7,
            bridge_id: 3,
            record: "RSN1_A.AT2".into(),
            scale_factor: 1.25,
            bridge: Bridge::CSV_COLUMNS[1..]
                .iter()
                .map(|n| if *n == "shape" { "circular".into() } else { "2.5".into() })
                .collect(),
            ims: Some(IntensityMeasures {
                npts: 4000,
                dt_s: 0.01,
                duration_s: 40.0,
                pga_g: 0.2,
                pgv_m_s: 0.3,
                pgd_m: 0.1,
                cav_m_s: 5.0,
                cad_m: 1.0,
                arias_m_s: 0.5,
                iv_m2_s: 0.2,
                sa_0p2_g: 0.4,
                sa_1p0_g: 0.2,
                psv_0p2_m_s: 0.12,
                psv_1p0_m_s: 0.3,
                omega_p_rad_s: 20.0,
                omega_v_rad_s: 5.0,
                pga_over_pgv_1_s: 6.5,
                pgv_over_pgd_1_s: 3.0,
                cav2_m_s: 0.0,
                t_exceed_s: 0.0,
            }),
            rocking: analysed.then_some(RockingCells {
                class: ResponseClass::Rocking,
                drift_ratio: 0.0125,
                u_max_m: 0.1,
                theta_ratio: 0.4,
                theta_max_rad: 0.05,
                impacts: 12,
                impacts_1pct: 9,
                uplift_time_s: Some(3.5),
                overturn_time_s: None,
                energy_gain_impacts: 0,
                landings_flat: 12,
                landings_corner: 0,
                truncated_sequences: 1,
                coarse_sampling: false,
            }),
            asbuilt: analysed.then_some(AsBuiltCells {
                drift_ratio: 0.02,
                ductility: 1.5,
                residual_m: 0.001,
                collapsed: false,
            }),
            asbuilt_alt: None,
            other_rules: vec![(
                ImpactRule::Rigid,
                analysed.then_some(OtherRuleCells {
                    class: ResponseClass::Overturned,
                    drift_ratio: 0.1,
                    theta_ratio: 1.0,
                    impacts: 3,
                    energy_gain_impacts: 1,
                    truncated_sequences: 0,
                }),
            )],
            stripe: Some((2, 1.0)),
            status,
        }
    }

    /// Every row has the header's width, for every layout and status, and its cells
    /// read back through the typed table as the values written.
    #[test]
    fn rows_match_the_header_and_read_back() {
        for (rules, stripes) in [(false, false), (true, false), (false, true), (true, true)] {
            let c = cfg(rules, stripes);
            let header = CaseRow::header(&c);
            let statuses =
                [RowStatus::Ok, RowStatus::Failed("no, really,\nbad".into()), RowStatus::OutOfRange("scale 9".into())];
            let mut text = header.join(",") + "\n";
            for st in &statuses {
                let cells = row(st.clone()).cells(&c);
                assert_eq!(cells.len(), header.len(), "{st:?} rules {rules} stripes {stripes}");
                text += &(cells.join(",") + "\n");
            }
            // The failed row's message lost its commas and line breaks (one CSV cell).
            assert!(text.contains("failed: no  really  bad"), "{text}");
            let t = Table::from_reader(text.as_bytes(), "t").unwrap();
            assert_eq!(t.n, 3);
            assert_eq!(t.status().unwrap(), &[CaseStatus::Ok, CaseStatus::Failed, CaseStatus::OutOfRange]);
            assert_eq!(t.class("class").unwrap(), &[Some(ResponseClass::Rocking), None, None]);
            assert_eq!(t.f("drift_ratio").unwrap()[0], 0.0125);
            assert!(t.f("drift_ratio").unwrap()[1].is_nan());
            assert_eq!(t.f("npts").unwrap()[2], 4000.0);
            assert_eq!(t.f("pgv_m_s").unwrap()[0], 0.3);
            assert_eq!(t.text("record").unwrap()[1], "RSN1_A.AT2");
            assert!(t.f("overturn_time_s").unwrap()[0].is_nan());
            if rules {
                let other = format!("class_{}", c.other_rules()[0].as_str());
                let expect =
                    if c.other_rules()[0] == ImpactRule::Rigid { Some(ResponseClass::Overturned) } else { None };
                assert_eq!(t.class(&other).unwrap()[0], expect);
            }
            if stripes {
                assert_eq!(t.f("stripe").unwrap()[0], 2.0);
                assert_eq!(t.f("stripe_level").unwrap()[0], 1.0);
            }
        }
    }

    /// Integer columns are held as `f32` only while every value is one exactly: a value
    /// that is not (2^24 + 1, or 0.1) widens the column to `f64` without changing
    /// a number; text is interned and reads back cell by cell.
    #[test]
    fn compact_columns_keep_every_value() {
        let text = "case_id,impacts,record\n1,3,A.AT2\n16777217,,B.AT2\n3,0.1,A.AT2\n";
        let t = Table::from_reader(text.as_bytes(), "t").unwrap();
        let ids = t.f("case_id").unwrap();
        assert_eq!(ids.as_ref(), &[1.0, 16_777_217.0, 3.0]);
        let imp = t.f("impacts").unwrap();
        assert_eq!((imp[0], imp[2]), (3.0, 0.1));
        assert!(imp[1].is_nan());
        // A widened column is borrowed as real-valued; an f32 one is not.
        assert!(t.floats("impacts").is_ok());
        assert_eq!(t.text("record").unwrap(), vec!["A.AT2", "B.AT2", "A.AT2"]);
        let small = Table::from_reader("impacts\n7\n2.5\n".as_bytes(), "t").unwrap();
        assert_eq!(small.f("impacts").unwrap().as_ref(), &[7.0, 2.5]);
        assert!(small.floats("impacts").is_err());
    }

    /// The kind a table reader infers from a name is the kind the schema gave it.
    #[test]
    fn kinds_by_name_agree_with_the_schema() {
        for (name, kind) in CaseRow::schema(&cfg(true, true)) {
            assert_eq!(CaseRow::kind_of(&name), kind, "{name}");
        }
        assert_eq!(CaseRow::kind_of("class_udot"), ColumnKind::Class);
        assert_eq!(CaseRow::kind_of("shape"), ColumnKind::Text);
        assert_eq!(CaseRow::kind_of("spans"), ColumnKind::Int);
    }

    /// A cell of the wrong type is refused with the file, line, column and value.
    #[test]
    fn a_bad_cell_is_named() {
        let c = cfg(false, false);
        let mut cells = row(RowStatus::Ok).cells(&c);
        let k = CaseRow::header(&c).iter().position(|h| h == "class").unwrap();
        cells[k] = "wobbling".into();
        let text = CaseRow::header(&c).join(",") + "\n" + &cells.join(",") + "\n";
        let e = Table::from_reader(text.as_bytes(), "cases.csv").unwrap_err().to_string();
        assert!(e.contains("cases.csv: line 2, column class: \"wobbling\""), "{e}");
        let k = CaseRow::header(&c).iter().position(|h| h == "pgv_m_s").unwrap();
        let mut cells = row(RowStatus::Ok).cells(&c);
        cells[k] = "0.3x".into();
        let text = CaseRow::header(&c).join(",") + "\n" + &cells.join(",") + "\n";
        let e = Table::from_reader(text.as_bytes(), "cases.csv").unwrap_err().to_string();
        assert!(e.contains("line 2, column pgv_m_s: \"0.3x\""), "{e}");
    }

    /// The analyses' reader keeps only the analysis columns.
    #[test]
    fn the_analysis_reader_skips_the_population_columns() {
        let c = cfg(true, false);
        let text = CaseRow::header(&c).join(",") + "\n" + &row(RowStatus::Ok).cells(&c).join(",") + "\n";
        let t = Table::from_reader_with(text.as_bytes(), "t", &crate::table::analysis_column).unwrap();
        assert!(t.f("alpha_rad").is_ok() && t.f("impacts_rigid").is_ok() && t.class("class_udot").is_ok());
        assert!(t.f("fc_mpa").is_err() && t.f("footing_height_m").is_err() && t.f("npts").is_err());
        // The footing's mass and inertia are read: the footing predictors need them.
        assert!(t.f("footing_mass_kg").is_ok() && t.f("footing_inertia_kg_m2").is_ok());
    }
}
