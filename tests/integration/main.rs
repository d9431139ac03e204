//! Workspace integration tests: one binary, one module per area.
mod dynamics;
mod gmm;
mod hysteretic_rocking;
mod impact;
mod records;
mod sampling;
mod select;
mod synth;
