//! Named numeric columns.

use crate::error::{LearnError, Result};

/// A table of named, finite numeric columns of equal length.
#[derive(Debug, Clone, PartialEq)]
pub struct Dataset {
    names: Vec<String>,
    columns: Vec<Vec<f64>>,
    n: usize,
}

impl Dataset {
    /// Checks equal lengths and finite values (errors name the row and column).
    pub fn new(names: Vec<String>, columns: Vec<Vec<f64>>) -> Result<Dataset> {
        let n = columns.first().map_or(0, Vec::len);
        for (name, c) in names.iter().zip(&columns) {
            if c.len() != n {
                return Err(LearnError::Length { name: name.clone(), len: c.len(), expected: n });
            }
            if let Some((row, &value)) = c.iter().enumerate().find(|(_, v)| !v.is_finite()) {
                return Err(LearnError::NonFinite { row, column: name.clone(), value });
            }
        }
        Ok(Dataset { names, columns, n })
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.n
    }

    /// Column names.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// A column by name.
    pub fn column(&self, name: &str) -> Result<&[f64]> {
        self.names
            .iter()
            .position(|n| n == name)
            .map(|i| self.columns[i].as_slice())
            .ok_or_else(|| LearnError::UnknownColumn(name.to_string()))
    }

    /// The rows `idx` of every column, in that order.
    pub fn subset(&self, idx: &[usize]) -> Dataset {
        Dataset {
            names: self.names.clone(),
            columns: self.columns.iter().map(|c| idx.iter().map(|&i| c[i]).collect()).collect(),
            n: idx.len(),
        }
    }
}

impl Dataset {
    /// Reads the named numeric columns of a CSV file (headers trimmed); errors name the
    /// file, line and column of a missing column or a cell that is not a finite number.
    pub fn read_csv(path: &std::path::Path, wanted: &[String]) -> crate::Result<Dataset> {
        let f = |m: String| crate::LearnError::File(m);
        let name = path.display();
        let mut r = csv::Reader::from_path(path).map_err(|e| f(format!("reading {name}: {e}")))?;
        let headers: Vec<String> =
            r.headers().map_err(|e| f(format!("{name}: {e}")))?.iter().map(|h| h.trim().to_string()).collect();
        let idx: Vec<usize> = wanted
            .iter()
            .map(|w| headers.iter().position(|h| h == w).ok_or_else(|| f(format!("{name}: no column {w:?}"))))
            .collect::<crate::Result<_>>()?;
        let mut cols = vec![Vec::new(); wanted.len()];
        for (line, rec) in r.records().enumerate() {
            let rec = rec.map_err(|e| f(format!("{name}: line {}: {e}", line + 2)))?;
            for (k, &i) in idx.iter().enumerate() {
                let cell = rec.get(i).unwrap_or("").trim();
                let v: f64 = cell.parse().map_err(|_| {
                    f(format!("{name}: line {}, column {:?}: {cell:?} is not a number", line + 2, wanted[k]))
                })?;
                if !v.is_finite() {
                    return Err(f(format!("{name}: line {}, column {:?}: {cell} is not finite", line + 2, wanted[k])));
                }
                cols[k].push(v);
            }
        }
        Dataset::new(wanted.to_vec(), cols)
    }
}
