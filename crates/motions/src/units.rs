//! Physical constants of the workspace (SI).

/// Standard gravity, 9.80665 m/s^2 (CGPM 1901): the one gravity constant of rockfrag.
pub const STANDARD_GRAVITY_M_S2: f64 = 9.80665;
