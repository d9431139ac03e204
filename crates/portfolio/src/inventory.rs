//! The bridge inventory: a CSV file with `id,lon,lat,vs30_m_s,taxonomy` (WGS84
//! degrees), an optional `replacement_cost`, and any other columns, which are kept and
//! passed to the outputs.
//!
//! An inventory without a `vs30_m_s` or `taxonomy` column (the Caltrans list has
//! neither) takes the value the caller states for every bridge
//! ([`InventoryDefaults`]); a blank cell is an error either way, naming the row.

use crate::error::{PortfolioError, Result, invalid, parse_err};
use std::collections::HashSet;
use std::path::Path;

/// One bridge of the inventory.
#[derive(Debug, Clone, PartialEq)]
pub struct Bridge {
    /// The bridge's id (unique in the inventory).
    pub id: String,
    /// Longitude, degrees east (WGS84).
    pub lon_deg: f64,
    /// Latitude, degrees north (WGS84).
    pub lat_deg: f64,
    /// V_s30 at the bridge, m/s.
    pub vs30_m_s: f64,
    /// The taxonomy: the id of the fragility function that describes the bridge.
    pub taxonomy: String,
    /// Replacement cost (any currency; losses are in the same unit), if given.
    pub replacement_cost: Option<f64>,
    /// 1-based line of the inventory file (for messages).
    pub line: usize,
}

/// An inventory: its bridges and the columns it carries besides the standard ones.
#[derive(Debug, Clone, PartialEq)]
pub struct Inventory {
    /// The bridges, in file order.
    pub bridges: Vec<Bridge>,
    /// Names of the extra columns, in file order.
    pub extra_columns: Vec<String>,
    /// The extra columns' values, one row per bridge.
    pub extra_values: Vec<Vec<String>>,
    /// What was assumed: where the file has no column (flags), and what the inventory
    /// and the retrofit map state of themselves (`# assumption:` lines).
    pub assumed: Vec<String>,
    /// The file (for messages).
    pub source: String,
    /// The retrofit map's file and its total cost (the sum of its optional
    /// `retrofit_cost` column, in the unit of `replacement_cost`), once read.
    pub retrofit: Option<(String, Option<f64>)>,
}

/// Values for columns the inventory does not have.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct InventoryDefaults {
    /// V_s30 of every bridge when there is no `vs30_m_s` column, m/s.
    pub vs30_m_s: Option<f64>,
    /// Taxonomy of every bridge when there is no `taxonomy` column.
    pub taxonomy: Option<String>,
}

const STANDARD: [&str; 6] = ["id", "lon", "lat", "vs30_m_s", "taxonomy", "replacement_cost"];

impl Inventory {
    /// Reads an inventory file.
    pub fn read(path: &Path, defaults: &InventoryDefaults) -> Result<Inventory> {
        let text = crate::error::read_text(path)?;
        Inventory::parse(&text, &path.display().to_string(), defaults)
    }

    /// Parses inventory text; `source` names it in messages.
    pub fn parse(text: &str, source: &str, defaults: &InventoryDefaults) -> Result<Inventory> {
        // Leading `# assumption: ...` lines (crate::text::split_assumptions).
        let (stated, text, skipped) = crate::text::split_assumptions(text);
        let mut rdr = csv::ReaderBuilder::new().trim(csv::Trim::All).from_reader(text.as_bytes());
        let headers = rdr.headers().map_err(|e| parse_err(source, skipped + 1, e.to_string()))?.clone();
        let col = |name: &str| headers.iter().position(|h| h == name);
        let need = |name: &str| {
            col(name).ok_or_else(|| {
                parse_err(
                    source,
                    skipped + 1,
                    format!("no column `{name}` (the inventory needs id, lon, lat, vs30_m_s, taxonomy)"),
                )
            })
        };
        let (i_id, i_lon, i_lat) = (need("id")?, need("lon")?, need("lat")?);
        let file = crate::text::file_name(Path::new(source));
        let mut assumed: Vec<String> = stated.iter().map(|a| format!("{a} (stated by {file})")).collect();
        let i_vs30 = match (col("vs30_m_s"), defaults.vs30_m_s) {
            (Some(i), _) => Some(i),
            (None, Some(v)) => {
                if !(v.is_finite() && v > 0.0) {
                    return Err(invalid!("--vs30 {v}: need a positive V_s30 in m/s"));
                }
                assumed.push(format!("V_s30 = {v} m/s at every bridge (the inventory has no vs30_m_s column)"));
                None
            }
            (None, None) => {
                return Err(parse_err(
                    source,
                    skipped + 1,
                    "no column `vs30_m_s` (or give a V_s30 for every bridge, --vs30)",
                ));
            }
        };
        let i_tax = match (col("taxonomy"), &defaults.taxonomy) {
            (Some(i), _) => Some(i),
            (None, Some(t)) => {
                assumed.push(format!("taxonomy `{t}` for every bridge (the inventory has no taxonomy column)"));
                None
            }
            (None, None) => {
                return Err(parse_err(
                    source,
                    skipped + 1,
                    "no column `taxonomy` (or give one for every bridge, --taxonomy)",
                ));
            }
        };
        let i_cost = col("replacement_cost");
        let extra: Vec<usize> = (0..headers.len()).filter(|&i| !STANDARD.contains(&&headers[i])).collect();
        let mut bridges = Vec::new();
        let mut extra_values = Vec::new();
        let mut seen = HashSet::new();
        for (k, rec) in rdr.records().enumerate() {
            let line = skipped + k + 2;
            let rec = rec.map_err(|e| parse_err(source, line, e.to_string()))?;
            let cell = |i: usize, name: &str| -> Result<&str> {
                match rec.get(i) {
                    Some(s) if !s.is_empty() => Ok(s),
                    _ => Err(parse_err(source, line, format!("column `{name}` is empty"))),
                }
            };
            let number = |i: usize, name: &str| -> Result<f64> {
                let s = cell(i, name)?;
                let v: f64 = s
                    .parse()
                    .map_err(|_| parse_err(source, line, format!("column `{name}`: {s:?} is not a number")))?;
                if v.is_finite() {
                    Ok(v)
                } else {
                    Err(parse_err(source, line, format!("column `{name}`: {s} is not finite")))
                }
            };
            let id = cell(i_id, "id")?.to_string();
            if !seen.insert(id.clone()) {
                return Err(parse_err(source, line, format!("bridge id {id:?} appears twice")));
            }
            let lon_deg = number(i_lon, "lon")?;
            let lat_deg = number(i_lat, "lat")?;
            if !(-180.0..=180.0).contains(&lon_deg) || !(-90.0..=90.0).contains(&lat_deg) {
                return Err(parse_err(
                    source,
                    line,
                    format!("bridge {id}: lon {lon_deg}, lat {lat_deg} is not a WGS84 position in degrees"),
                ));
            }
            let vs30_m_s = match i_vs30 {
                Some(i) => number(i, "vs30_m_s")?,
                None => defaults.vs30_m_s.unwrap_or_default(),
            };
            if vs30_m_s <= 0.0 {
                return Err(parse_err(source, line, format!("bridge {id}: vs30_m_s = {vs30_m_s} must be positive")));
            }
            let taxonomy = match i_tax {
                Some(i) => cell(i, "taxonomy")?.to_string(),
                None => defaults.taxonomy.clone().unwrap_or_default(),
            };
            let replacement_cost = match i_cost {
                Some(i) if rec.get(i).is_some_and(|s| !s.is_empty()) => {
                    let c = number(i, "replacement_cost")?;
                    if c < 0.0 {
                        return Err(parse_err(
                            source,
                            line,
                            format!("bridge {id}: replacement_cost = {c} is negative"),
                        ));
                    }
                    Some(c)
                }
                _ => None,
            };
            extra_values.push(extra.iter().map(|&i| rec.get(i).unwrap_or("").to_string()).collect());
            bridges.push(Bridge { id, lon_deg, lat_deg, vs30_m_s, taxonomy, replacement_cost, line });
        }
        if bridges.is_empty() {
            return Err(parse_err(source, 0, "the inventory has no bridges"));
        }
        Ok(Inventory {
            bridges,
            extra_columns: extra.iter().map(|&i| headers[i].to_string()).collect(),
            extra_values,
            assumed,
            source: source.to_string(),
            retrofit: None,
        })
    }

    /// Whether every bridge has a replacement cost (losses are computed only then).
    pub fn has_costs(&self) -> bool {
        self.bridges.iter().all(|b| b.replacement_cost.is_some())
    }

    /// Replaces taxonomies from a retrofit map (CSV `id,taxonomy`): bridges it names take
    /// its taxonomy, the others keep theirs. Returns the taxonomies, one per bridge, and
    /// the number of bridges the map changed. The map's own `# assumption:` lines join
    /// the inventory's `assumed`.
    pub fn retrofit_taxonomies(&mut self, map_path: &Path) -> Result<(Vec<String>, usize)> {
        let text = crate::error::read_text(map_path)?;
        let src = map_path.display().to_string();
        let (stated, text, skipped) = crate::text::split_assumptions(&text);
        let file = crate::text::file_name(map_path);
        self.assumed.extend(stated.iter().map(|a| format!("{a} (stated by {file})")));
        let mut rdr = csv::ReaderBuilder::new().trim(csv::Trim::All).from_reader(text.as_bytes());
        let h = rdr.headers().map_err(|e| parse_err(&src, skipped + 1, e.to_string()))?.clone();
        let (Some(ii), Some(it)) = (h.iter().position(|c| c == "id"), h.iter().position(|c| c == "taxonomy")) else {
            return Err(parse_err(&src, skipped + 1, "a retrofit map needs the columns id,taxonomy"));
        };
        let index: std::collections::HashMap<&str, usize> =
            self.bridges.iter().enumerate().map(|(k, b)| (b.id.as_str(), k)).collect();
        let mut tax: Vec<String> = self.bridges.iter().map(|b| b.taxonomy.clone()).collect();
        let mut changed = 0;
        let i_cost = h.iter().position(|c| c == "retrofit_cost");
        let mut cost = 0.0;
        for (k, rec) in rdr.records().enumerate() {
            let line = skipped + k + 2;
            let rec = rec.map_err(|e| parse_err(&src, line, e.to_string()))?;
            let id = rec.get(ii).unwrap_or("");
            let t = rec.get(it).unwrap_or("");
            if t.is_empty() {
                return Err(parse_err(&src, line, format!("bridge {id:?}: empty taxonomy")));
            }
            let Some(&b) = index.get(id) else {
                return Err(parse_err(&src, line, format!("bridge {id:?} is not in the inventory {}", self.source)));
            };
            if tax[b] != t {
                changed += 1;
            }
            tax[b] = t.to_string();
            if let Some(i) = i_cost {
                let s = rec.get(i).unwrap_or("");
                match s.parse::<f64>() {
                    Ok(c) if c.is_finite() && c >= 0.0 => cost += c,
                    _ => {
                        return Err(parse_err(
                            &src,
                            line,
                            format!("bridge {id:?}: retrofit_cost {s:?} is not a cost (a number >= 0)"),
                        ));
                    }
                }
            }
        }
        self.retrofit = Some((file, i_cost.map(|_| cost)));
        Ok((tax, changed))
    }
}

impl From<csv::Error> for PortfolioError {
    fn from(e: csv::Error) -> PortfolioError {
        PortfolioError::Invalid(e.to_string())
    }
}
