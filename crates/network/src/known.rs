//! What an inventory row says of a bridge, which bridges belong to the class the
//! surrogates describe, and the HAZUS class of the others.
//!
//! **Columns read** (the first of each list that the inventory has; any other column
//! is kept and ignored):
//! - year built: `yearBuilt`, `year_built`;
//! - number of spans: `mainSpans`, `spans`;
//! - total deck length, m: `length_LENG`, `deck_length_m`;
//! - deck width, m: `deck_width_m`;
//! - clear column height, m: `column_height_m`;
//! - column: `column_shape` (circular, oblong, rectangular) with `column_width_m`
//!   (transverse) and `column_depth_m` (longitudinal; the width when circular);
//! - columns per bent: `columns_per_bent`.
//!
//! A value that is present but does not parse is an error naming the file, line,
//! column and value. An empty cell is unknown. What is unknown is drawn from the
//! population (`rockfrag_sampling::sample_given`).
//!
//! **The class rule** ([`ClassRule`]): a bridge is in the class when it was built before
//! `before_year` (1971 by default, the study's pre-1971 population), has a number of
//! spans in `spans` (2 or 3), one column per bent when the inventory says (the
//! Caltrans list does not: every bridge of it is taken as single-column, stated in the
//! outputs), and a main span within the population's 0.5-99.5 % range of Table 1's L1
//! (L1 = L / 2, or L / (1 + 2 x 0.57) for three spans at the mean approach ratio): the
//! surrogates were fitted there, and a 10 m culvert-like deck is not a bridge of it.
//! Every other bridge gets the first matching row of the HAZUS table.
//!
//! **The HAZUS table** (`hazus_bridge_classes.csv` of the example, replaceable):
//! `class,description,year_from,year_to,spans_min,spans_max,length_min_m,length_max_m,
//! imt,ds1,ds2,ds3,ds4,beta`, the first row whose year range [from, to), spans and
//! length contain the bridge's wins. The shipped rows are HAZUS-MH 2.1's (Technical
//! Manual, Table 7.9) medians of Sa(1.0 s) in g, beta 0.6, without the skew and 3-D
//! modification factors (the inventory has no skew); "seismic" from 1975, California's
//! boundary in HAZUS.

use crate::error::{Result, invalid, parse_err, read_text};
use rockfrag_portfolio::{FragilityFunction, Imt, Inventory, LimitState};
use rockfrag_sampling::{Given, GivenColumn, PopulationConfig, Shape};
use std::path::Path;

/// The columns read for each quantity (module docs).
pub const COLUMNS: [(&str, &[&str]); 8] = [
    ("year", &["yearBuilt", "year_built"]),
    ("spans", &["mainSpans", "spans"]),
    ("deck_length_m", &["length_LENG", "deck_length_m"]),
    ("deck_width_m", &["deck_width_m"]),
    ("column_height_m", &["column_height_m"]),
    ("column_shape", &["column_shape"]),
    ("column_width_m", &["column_width_m"]),
    ("column_depth_m", &["column_depth_m"]),
];

/// What the inventory says of one bridge.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct KnownBridge {
    /// Year built.
    pub year: Option<i32>,
    /// Number of spans (any number; the class takes 2 or 3).
    pub spans: Option<u32>,
    /// Total deck length, m.
    pub deck_length_m: Option<f64>,
    /// Columns per bent.
    pub columns_per_bent: Option<u32>,
    /// What the samples take as given.
    pub given: Given,
}

impl KnownBridge {
    /// Bents (intermediate supports, each a column and a footing): spans - 1, at least
    /// one.
    pub fn bents(&self) -> u32 {
        self.spans.unwrap_or(2).max(2) - 1
    }
}

/// The class the surrogates describe (module docs).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ClassRule {
    /// Built before this year.
    pub before_year: i32,
    /// Admissible numbers of spans.
    pub spans: Vec<u32>,
    /// The main span's admissible range, m (the population's 0.5-99.5 %).
    pub l1_range_m: (f64, f64),
}

impl ClassRule {
    /// The study's class: pre-1971, two or three spans, L1 within `pop`'s 0.5-99.5 %.
    pub fn study(pop: &PopulationConfig) -> ClassRule {
        ClassRule {
            before_year: 1971,
            spans: vec![2, 3],
            l1_range_m: (pop.l1_m.quantile(0.005), pop.l1_m.quantile(0.995)),
        }
    }

    /// None when `k` is in the class, else why not.
    pub fn exclusion(&self, k: &KnownBridge) -> Option<String> {
        match k.year {
            Some(y) if y >= self.before_year => return Some(format!("built {y}, not before {}", self.before_year)),
            None => return Some("year built unknown".into()),
            _ => {}
        }
        match k.spans {
            Some(s) if !self.spans.contains(&s) => return Some(format!("{s} spans")),
            None => return Some("number of spans unknown".into()),
            _ => {}
        }
        if let Some(c) = k.columns_per_bent
            && c != 1
        {
            return Some(format!("{c} columns per bent"));
        }
        if let (Some(l), Some(s)) = (k.deck_length_m, k.spans) {
            let l1 = if s == 3 { l / (1.0 + 2.0 * 0.57) } else { l / 2.0 };
            let (lo, hi) = self.l1_range_m;
            if l1 < lo || l1 > hi {
                return Some(format!("main span about {l1:.1} m, outside the population's {lo:.1}-{hi:.1} m"));
            }
        }
        None
    }
}

/// Reads every bridge's known values from the inventory's extra columns.
pub fn read_known(inv: &Inventory) -> Result<Vec<KnownBridge>> {
    let col = |names: &[&str]| names.iter().find_map(|n| inv.extra_columns.iter().position(|c| c == n));
    let idx: Vec<Option<usize>> = COLUMNS.iter().map(|(_, names)| col(names)).collect();
    let per_bent = col(&["columns_per_bent"]);
    inv.bridges
        .iter()
        .zip(&inv.extra_values)
        .map(|(b, row)| {
            let cell = |k: Option<usize>| k.and_then(|k| row.get(k)).map(|s| s.trim()).filter(|s| !s.is_empty());
            let name = |k: usize| inv.extra_columns[idx[k].unwrap_or(0)].clone();
            let num = |k: usize| -> Result<Option<f64>> {
                cell(idx[k])
                    .map(|s| {
                        s.parse::<f64>().ok().filter(|v| v.is_finite()).ok_or_else(|| {
                            parse_err(
                                &inv.source,
                                b.line,
                                format!("bridge {}: column {} = {s:?} is not a number", b.id, name(k)),
                            )
                        })
                    })
                    .transpose()
            };
            let int = |k: Option<usize>, what: &str| -> Result<Option<i64>> {
                cell(k)
                    .map(|s| {
                        s.parse::<f64>()
                            .ok()
                            .filter(|v| v.fract() == 0.0 && v.is_finite())
                            .map(|v| v as i64)
                            .ok_or_else(|| {
                                parse_err(
                                    &inv.source,
                                    b.line,
                                    format!("bridge {}: column {what} = {s:?} is not a whole number", b.id),
                                )
                            })
                    })
                    .transpose()
            };
            let year = int(idx[0], &name(0))?.map(|y| y as i32);
            let spans = int(idx[1], &name(1))?.map(|s| s.max(0) as u32);
            let length = num(2)?;
            let column = match cell(idx[5]) {
                None => None,
                Some(s) => {
                    let shape = match s {
                        "circular" => Shape::Circular,
                        "oblong" => Shape::Oblong,
                        "rectangular" => Shape::Rectangular,
                        _ => {
                            return Err(parse_err(
                                &inv.source,
                                b.line,
                                format!("bridge {}: column_shape {s:?} is not circular, oblong or rectangular", b.id),
                            ));
                        }
                    };
                    let w = num(6)?.ok_or_else(|| {
                        parse_err(&inv.source, b.line, format!("bridge {}: column_shape without column_width_m", b.id))
                    })?;
                    let d = if shape == Shape::Circular { w } else { num(7)?.unwrap_or(w) };
                    Some(GivenColumn { shape, width_m: w, depth_m: d })
                }
            };
            let given = Given {
                spans: spans.filter(|s| *s == 2 || *s == 3).map(|s| s as u8),
                deck_length_m: length,
                deck_width_m: num(3)?,
                h_m: num(4)?,
                column,
            };
            given.validate().map_err(|e| parse_err(&inv.source, b.line, format!("bridge {}: {e}", b.id)))?;
            Ok(KnownBridge {
                year,
                spans,
                deck_length_m: length,
                columns_per_bent: int(per_bent, "columns_per_bent")?.map(|c| c as u32),
                given,
            })
        })
        .collect()
}

/// One row of the HAZUS table.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct HazusClass {
    /// HAZUS class (HWB..), the taxonomy of its bridges.
    pub class: String,
    /// What it is.
    pub description: String,
    /// Year range [from, to).
    pub years: (i32, i32),
    /// Spans, inclusive.
    pub spans: (u32, u32),
    /// Deck length range [min, max), m.
    pub length_m: (f64, f64),
    /// Its fragility function.
    pub function: FragilityFunction,
}

/// Reads a HAZUS table (module docs); each row is checked (medians increasing, beta
/// positive, ranges not inverted) and named by line when it is not.
pub fn read_hazus(path: &Path) -> Result<Vec<HazusClass>> {
    let src = path.display().to_string();
    parse_hazus(&read_text(path)?, &src)
}

/// [`read_hazus`] of text.
pub fn parse_hazus(text: &str, src: &str) -> Result<Vec<HazusClass>> {
    let body: String = text.lines().filter(|l| !l.starts_with('#')).map(|l| format!("{l}\n")).collect();
    let skipped = text.lines().take_while(|l| l.starts_with('#')).count();
    let mut rdr = csv::ReaderBuilder::new().trim(csv::Trim::All).from_reader(body.as_bytes());
    let h = rdr.headers().map_err(|e| parse_err(src, skipped + 1, e.to_string()))?.clone();
    const NEED: [&str; 14] = [
        "class",
        "description",
        "year_from",
        "year_to",
        "spans_min",
        "spans_max",
        "length_min_m",
        "length_max_m",
        "imt",
        "ds1",
        "ds2",
        "ds3",
        "ds4",
        "beta",
    ];
    let pos: Vec<usize> = NEED
        .iter()
        .map(|n| h.iter().position(|c| c == *n).ok_or_else(|| parse_err(src, skipped + 1, format!("no column {n}"))))
        .collect::<Result<_>>()?;
    let mut out = Vec::new();
    for (k, rec) in rdr.records().enumerate() {
        let line = skipped + k + 2;
        let rec = rec.map_err(|e| parse_err(src, line, e.to_string()))?;
        let get = |i: usize| rec.get(pos[i]).unwrap_or("");
        let num = |i: usize| -> Result<f64> {
            get(i)
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| parse_err(src, line, format!("{} = {:?} is not a number", NEED[i], get(i))))
        };
        let imt = match get(8) {
            "PGA" => Imt::Pga,
            "PGV" => Imt::Pgv,
            s if s.starts_with("SA(") && s.ends_with(')') => Imt::Sa {
                period_s: s[3..s.len() - 1]
                    .parse()
                    .map_err(|_| parse_err(src, line, format!("imt {s:?}: expected PGA, PGV or SA(T)")))?,
            },
            s => return Err(parse_err(src, line, format!("imt {s:?}: expected PGA, PGV or SA(T)"))),
        };
        let beta = num(13)?;
        let medians = [num(9)?, num(10)?, num(11)?, num(12)?];
        if beta.is_nan() || beta <= 0.0 || medians.iter().any(|m| *m <= 0.0) || medians.windows(2).any(|w| w[1] < w[0])
        {
            return Err(parse_err(src, line, "medians must be positive and not decreasing, beta positive"));
        }
        let class = get(0).to_string();
        out.push(HazusClass {
            description: get(1).to_string(),
            years: (num(2)? as i32, num(3)? as i32),
            spans: (num(4)? as u32, num(5)? as u32),
            length_m: (num(6)?, num(7)?),
            function: FragilityFunction {
                id: class.clone(),
                imt,
                states: medians.iter().map(|&median| LimitState { median, beta }).collect(),
                no_damage_limit: None,
                clip: None,
                source: format!("{src}:{line}"),
            },
            class,
        });
    }
    if out.is_empty() {
        return Err(invalid!("{src}: the HAZUS table has no rows"));
    }
    Ok(out)
}

/// The first class of `table` whose ranges contain `k` (module docs), or an error
/// naming the bridge.
pub fn hazus_class<'a>(table: &'a [HazusClass], k: &KnownBridge, id: &str) -> Result<&'a HazusClass> {
    let (y, s, l) = (k.year.unwrap_or(0), k.spans.unwrap_or(1), k.deck_length_m.unwrap_or(0.0));
    table
        .iter()
        .find(|c| {
            y >= c.years.0 && y < c.years.1 && s >= c.spans.0 && s <= c.spans.1 && l >= c.length_m.0 && l < c.length_m.1
        })
        .ok_or_else(|| invalid!("bridge {id}: no row of the HAZUS table matches year {y}, {s} spans, length {l} m"))
}
