//! Workspace integration tests: one binary, one module per area.
mod bootstrap;
mod dynamics;
mod fragility;
mod fragility_fit;
mod impact;
mod learn;
mod logistic;
mod records;
mod sampling;
mod select;
mod synth;
