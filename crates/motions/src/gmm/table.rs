//! The embedded coefficient tables: CSV with `#` comment lines, the last of which
//! (`#period,...`) names the columns; period 0 is PGA and -1 is PGV.

/// A coefficient table, parsed once.
#[derive(Debug)]
pub(crate) struct CoeffTable {
    columns: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl CoeffTable {
    /// Parses embedded table text. The tables are compiled into the crate and checked by
    /// the unit tests below, so a malformed table is a build defect, not user input:
    /// it panics with the table's name, line and cell.
    pub(crate) fn parse(name: &str, text: &str) -> CoeffTable {
        let mut columns = Vec::new();
        let mut rows = Vec::new();
        for (i, line) in text.lines().enumerate() {
            let line = line.trim();
            if let Some(h) = line.strip_prefix('#') {
                if h.starts_with("period") {
                    columns = h.split(',').map(|c| c.trim().to_string()).collect();
                }
                continue;
            }
            if line.is_empty() {
                continue;
            }
            let row: Vec<f64> = line
                .split(',')
                .map(|c| c.trim().parse::<f64>().unwrap_or_else(|e| panic!("{name}:{}: cell {c:?}: {e}", i + 1)))
                .collect();
            assert_eq!(row.len(), columns.len(), "{name}:{}: {} cells for {} columns", i + 1, row.len(), columns.len());
            rows.push(row);
        }
        assert!(!rows.is_empty(), "{name}: no rows");
        CoeffTable { columns, rows }
    }

    /// Index of a column (panics on a name the table lacks: a code defect).
    pub(crate) fn col(&self, name: &str) -> usize {
        self.columns.iter().position(|c| c == name).unwrap_or_else(|| panic!("no coefficient column {name}"))
    }

    /// The rows.
    pub(crate) fn rows(&self) -> &[Vec<f64>] {
        &self.rows
    }
}

/// Declares a struct of named coefficients read from a [`CoeffTable`] row by column name.
macro_rules! coefficients {
    ($(#[$m:meta])* $name:ident { $($f:ident),* $(,)? }) => {
        $(#[$m])*
        #[derive(Debug, Clone, Copy)]
        #[allow(non_snake_case)]
        pub(crate) struct $name { $(pub(crate) $f: f64),* }
        impl $name {
            #[allow(non_snake_case)]
            pub(crate) fn from_table(t: &$crate::gmm::table::CoeffTable) -> Vec<$name> {
                $(let $f = t.col(stringify!($f));)*
                t.rows().iter().map(|r| $name { $($f: r[$f]),* }).collect()
            }
        }
    };
}
pub(crate) use coefficients;
