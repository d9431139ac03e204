//! The cases table read back typed: [`Table`] parses each column of `cases.csv` once
//! by the kind [`CaseRow::schema`] gives it (numbers, exact `f32` integers, interned
//! text, response classes, statuses), and the lists of the columns the analyses read.

use super::row::{CaseRow, ColumnKind};
use crate::{Context, Result, bail};
use rockfrag_dynamics::ResponseClass;
use std::collections::BTreeMap;
use std::path::Path;

/// Where a case stands: analysed, failed (`--keep-going`), or outside a stripe's scale
/// caps (not analysed, counted).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CaseStatus {
    /// Analysed.
    Ok,
    /// The analysis failed; the message is in the `status` cell of `cases.csv`.
    Failed,
    /// Out of a stripe's scale caps, not analysed.
    OutOfRange,
}

impl CaseStatus {
    /// The status of a `status` cell (`ok`, `failed: ...`, `out_of_range: ...`).
    pub fn parse(cell: &str) -> Option<CaseStatus> {
        if cell == "ok" {
            Some(CaseStatus::Ok)
        } else if cell.starts_with("failed") {
            Some(CaseStatus::Failed)
        } else if cell.starts_with("out_of_range") {
            Some(CaseStatus::OutOfRange)
        } else {
            None
        }
    }
}

/// A response class cell: empty (a failed or out-of-range case) or a class name.
fn parse_class(cell: &str) -> Option<Option<ResponseClass>> {
    match cell {
        "" => Some(None),
        "full_contact" => Some(Some(ResponseClass::FullContact)),
        "rocking" => Some(Some(ResponseClass::Rocking)),
        "overturned" => Some(Some(ResponseClass::Overturned)),
        _ => None,
    }
}

/// One typed column of the cases table.
#[derive(Debug)]
enum Column {
    Num(Vec<f64>),
    /// An integer column (`ColumnKind::Int`: counts, ids, flags) held as `f32` while
    /// every value is one exactly (|v| < 2^24, or NaN for an empty cell); a value that
    /// is not turns the column into `Num`. Half the memory, the same numbers.
    Int(Vec<f32>),
    Class(Vec<Option<ResponseClass>>),
    /// Text cells interned: each distinct string once, and its index per row (a record
    /// name is about 30 bytes; 10^6 cases use a few hundred distinct records).
    Text {
        values: Vec<String>,
        at: Vec<u32>,
        index: std::collections::HashMap<String, u32>,
    },
    Status(Vec<CaseStatus>),
}

impl Column {
    fn push_num(&mut self, v: f64) {
        match self {
            Column::Num(c) => c.push(v),
            Column::Int(c) => {
                let f = v as f32;
                if f64::from(f) == v || v.is_nan() {
                    c.push(f);
                } else {
                    let mut wide: Vec<f64> = c.iter().map(|&x| f64::from(x)).collect();
                    wide.push(v);
                    *self = Column::Num(wide);
                }
            }
            _ => unreachable!("push_num on a column that is not numeric"),
        }
    }

    fn push_text(&mut self, v: &str) {
        let Column::Text { values, at, index } = self else { unreachable!("push_text on a column that is not text") };
        let k = match index.get(v) {
            Some(&k) => k,
            None => {
                let k = values.len() as u32;
                values.push(v.to_string());
                index.insert(v.to_string(), k);
                k
            }
        };
        at.push(k);
    }

    /// Frees the growth room of the vectors and the interning index.
    fn shrink(&mut self) {
        match self {
            Column::Num(c) => c.shrink_to_fit(),
            Column::Int(c) => c.shrink_to_fit(),
            Column::Class(c) => c.shrink_to_fit(),
            Column::Status(c) => c.shrink_to_fit(),
            Column::Text { at, index, .. } => {
                at.shrink_to_fit();
                *index = Default::default();
            }
        }
    }
}

/// `cases.csv` as typed columns (the kinds of [`CaseRow::schema`]), parsed once: numbers as `f64` (empty cells NaN;
/// integer columns as exact `f32`), response classes and statuses as enums, `record` and
/// `shape` as interned text. Streamed row by row; a 10^6-case table of the analysis
/// columns ([`Table::read_for_analysis`]) takes about 0.3 GB.
#[derive(Debug)]
pub struct Table {
    cols: BTreeMap<String, Column>,
    /// Rows.
    pub n: usize,
}

impl Table {
    /// Reads a cases table; a cell that is not of its column's type is an error naming
    /// the file, line and column.
    pub fn read(path: &Path) -> Result<Table> {
        let file = std::fs::File::open(path).with_context(|| format!("reading {}", path.display()))?;
        Table::from_reader(std::io::BufReader::new(file), &path.display().to_string())
    }

    /// Reads a cases table from any reader (`name` is used in errors).
    pub fn from_reader(reader: impl std::io::Read, name: &str) -> Result<Table> {
        Table::from_reader_with(reader, name, &|_| true)
    }

    /// Reads only the columns the learning and the report's analyses use
    /// ([`ANALYSIS_COLUMNS`], [`SCENARIO_COLUMNS`], every rule's), so that a 10^6-case table takes about
    /// 45 numbers a case instead of 85.
    pub fn read_for_analysis(path: &Path) -> Result<Table> {
        let file = std::fs::File::open(path).with_context(|| format!("reading {}", path.display()))?;
        Table::from_reader_with(std::io::BufReader::new(file), &path.display().to_string(), &analysis_column)
    }

    /// Reads the columns for which `keep` holds (the others are skipped, not stored).
    pub fn from_reader_with(reader: impl std::io::Read, name: &str, keep: &dyn Fn(&str) -> bool) -> Result<Table> {
        let mut r = csv::Reader::from_reader(reader);
        let h: Vec<String> = r.headers().with_context(|| format!("reading {name}"))?.iter().map(String::from).collect();
        let kept: Vec<bool> = h.iter().map(|k| keep(k)).collect();
        let mut cols: Vec<Column> = h
            .iter()
            .map(|k| match CaseRow::kind_of(k) {
                ColumnKind::Text => Column::Text { values: Vec::new(), at: Vec::new(), index: Default::default() },
                ColumnKind::Status => Column::Status(Vec::new()),
                ColumnKind::Class => Column::Class(Vec::new()),
                ColumnKind::Int => Column::Int(Vec::new()),
                ColumnKind::Float => Column::Num(Vec::new()),
            })
            .collect();
        let mut n = 0;
        let mut rec = csv::StringRecord::new();
        while r.read_record(&mut rec).with_context(|| format!("reading {name}"))? {
            let line = n + 2;
            for (k, (col, v)) in cols.iter_mut().zip(rec.iter()).enumerate().filter(|(k, _)| kept[*k]) {
                let bad = || {
                    format!("{name}: line {line}, column {}: {v:?} is not a valid {:?}", h[k], CaseRow::kind_of(&h[k]))
                };
                match col {
                    Column::Num(_) | Column::Int(_) => {
                        col.push_num(if v.is_empty() { f64::NAN } else { v.parse::<f64>().ok().with_context(bad)? })
                    }
                    Column::Class(c) => c.push(parse_class(v).with_context(bad)?),
                    Column::Status(c) => c.push(CaseStatus::parse(v).with_context(bad)?),
                    Column::Text { .. } => col.push_text(v),
                }
            }
            n += 1;
        }
        cols.iter_mut().for_each(Column::shrink);
        Ok(Table { cols: h.into_iter().zip(cols).zip(kept).filter(|x| x.1).map(|x| x.0).collect(), n })
    }

    fn col(&self, name: &str) -> Result<&Column> {
        self.cols.get(name).with_context(|| format!("cases table has no column {name}"))
    }

    /// A numeric column (empty cells are NaN): borrowed for a real-valued column, widened
    /// from `f32` for an integer one.
    pub fn f(&self, name: &str) -> Result<std::borrow::Cow<'_, [f64]>> {
        match self.col(name)? {
            Column::Num(v) => Ok(std::borrow::Cow::Borrowed(v)),
            Column::Int(v) => Ok(std::borrow::Cow::Owned(v.iter().map(|&x| f64::from(x)).collect())),
            _ => bail!("cases table column {name} is not numeric"),
        }
    }

    /// A real-valued column, borrowed (an error for an integer column stored as `f32`).
    pub fn floats(&self, name: &str) -> Result<&[f64]> {
        match self.col(name)? {
            Column::Num(v) => Ok(v),
            _ => bail!("cases table column {name} is not a real-valued column"),
        }
    }

    /// A response-class column (`class` or `class_<rule>`; `None` where not analysed).
    pub fn class(&self, name: &str) -> Result<&[Option<ResponseClass>]> {
        match self.col(name)? {
            Column::Class(v) => Ok(v),
            _ => bail!("cases table column {name} is not a response class"),
        }
    }

    /// A text column (`record`, `shape`), a cell a row.
    pub fn text(&self, name: &str) -> Result<Vec<&str>> {
        match self.col(name)? {
            Column::Text { values, at, .. } => Ok(at.iter().map(|&k| values[k as usize].as_str()).collect()),
            _ => bail!("cases table column {name} is not text"),
        }
    }

    /// The `status` column.
    pub fn status(&self) -> Result<&[CaseStatus]> {
        match self.col("status")? {
            Column::Status(v) => Ok(v),
            _ => bail!("cases table column status is not a status"),
        }
    }
}

/// The columns of the cases table that the learning and the report's analyses read
/// besides the scenario columns ([`SCENARIO_COLUMNS`]); each rule's suffixed copy of a
/// response column is read too.
pub const ANALYSIS_COLUMNS: [&str; 17] = [
    "case_id",
    "bridge_id",
    "record",
    "scale_factor",
    "class",
    "drift_ratio",
    "theta_ratio",
    "impacts",
    "energy_gain_impacts",
    "landings_flat",
    "landings_corner",
    "truncated_sequences",
    "coarse_sampling",
    "asbuilt_drift_ratio",
    "stripe",
    "stripe_level",
    "status",
];

/// The as-built collapse flag and the other as-built model's columns, read when present.
pub const ASBUILT_COLUMNS: [&str; 5] = [
    "asbuilt_collapsed",
    "asbuilt_sdof_drift_ratio",
    "asbuilt_sdof_collapsed",
    "asbuilt_fibre_drift_ratio",
    "asbuilt_fibre_collapsed",
];

/// Whether the analyses read the column `name` (a rule's suffixed copy included).
pub fn analysis_column(name: &str) -> bool {
    ANALYSIS_COLUMNS.contains(&name)
        || ASBUILT_COLUMNS.contains(&name)
        || SCENARIO_COLUMNS.contains(&name)
        || ["_contact", "_rigid", "_udot"]
            .iter()
            .any(|s| name.strip_suffix(s).is_some_and(|stem| ANALYSIS_COLUMNS.contains(&stem)))
}

/// The scenario columns of the cases table (the IMs and bridge parameters the
/// predictors read).
pub const SCENARIO_COLUMNS: [&str; SCENARIO_WIDTH] = [
    "pgv_m_s",
    "pga_g",
    "pgd_m",
    "cav_m_s",
    "cad_m",
    "arias_m_s",
    "iv_m2_s",
    "sa_0p2_g",
    "sa_1p0_g",
    "psv_0p2_m_s",
    "psv_1p0_m_s",
    "omega_p_rad_s",
    "omega_v_rad_s",
    "cav2_m_s",
    "t_exceed_s",
    "alpha_rad",
    "fr_rad_s",
    "omega_n_rad_s",
    "zeta",
    "he_m",
    "footing_mass_kg",
    "footing_inertia_kg_m2",
    "mass_kg",
    "r_m",
];

/// Number of [`SCENARIO_COLUMNS`].
pub const SCENARIO_WIDTH: usize = 24;
