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
