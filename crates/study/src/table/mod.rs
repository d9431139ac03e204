//! The cases table: [`CaseRow`], the one definition of a row of `cases.csv` (its
//! schema written once), the typed [`Table`] it reads back as, and the Parquet copy of
//! a large table.

pub mod parquet;
mod row;
mod typed;

pub use parquet::Format;
pub use row::{AltAsBuiltCells, AsBuiltCells, CaseRow, ColumnKind, OtherRuleCells, RockingCells, RowStatus};
pub use typed::{
    ANALYSIS_COLUMNS, ASBUILT_COLUMNS, CaseStatus, SCENARIO_COLUMNS, SCENARIO_WIDTH, Table, analysis_column,
};
