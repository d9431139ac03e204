//! Workspace integration tests: one binary, one module per area.
mod dynamics;
mod records;
mod sampling;
