//! The 2-DOF flexible rocking bridge, Eqs. (1)-(4) of the study.
//!
//! # Model and conventions
//! A deck point mass m on a massless, axially rigid, laterally flexible column (circular
//! frequency w_n, damping zeta_n) of effective height H_e on a rigid footing of
//! half-width b that may uplift and rock on a rigid base without sliding. DOFs: u, the
//! column drift relative to the footing, and theta, the footing rotation. theta > 0 tips
//! toward +x about the corner at +b; s = sgn(theta) is the active pivot. In the footing
//! frame the mass sits at (u - s b, H_e) from the active pivot.
//!
//! # Derivation of Eqs. (1) and (2) (Lagrange)
//! With r = u - s b and the rotation taken clockwise, the mass position relative to the
//! moving pivot, its kinetic and potential energy per unit mass are
//!
//! ```text
//! X = u_g + s b + r cos(theta) + H_e sin(theta),   Y = -r sin(theta) + H_e cos(theta)
//! |v_rel|^2 = u'^2 + theta'^2 (H_e^2 + r^2) + 2 H_e u' theta'
//! T/m = |v_rel|^2 / 2 + u_g' (u' cos(theta) + theta' (H_e cos(theta) - r sin(theta))) + u_g'^2 / 2
//! V/m = g Y + w_n^2 u^2 / 2,   dissipative force on u: -2 zeta w_n u'
//! ```
//!
//! Lagrange's equation for theta gives
//!
//! ```text
//! theta'' (H_e^2 + r^2) + H_e u'' + 2 r u' theta' - g (H_e sin(theta) + r cos(theta))
//!     = -u_g'' (H_e cos(theta) - r sin(theta))
//! ```
//!
//! which is Eq. (1) term by term (H_e^2 + r^2 = H_e^2 + b^2 - 2 s b u + u^2;
//! 2 r u' theta' = -2 theta' u' (s b - u); r cos = -s b cos + u cos; -r sin = s b sin - u sin).
//! The equation for u gives
//!
//! ```text
//! u'' + H_e theta'' - theta'^2 r - g sin(theta) + w_n^2 u + 2 zeta w_n u' = -u_g'' cos(theta)
//! ```
//!
//! which is Eq. (2) (-theta'^2 r = theta'^2 (s b - u)). The mass matrix
//! [[H_e^2 + r^2, H_e], [H_e, 1]] has determinant r^2, so with f1, f2 the remaining terms,
//! theta'' = (f1 - H_e f2) / r^2 and u'' = f2 - H_e theta''.
//!
//! # Phases and events
//! * Full contact, Eq. (4): the exact Nigam-Jennings step of the linear SDOF (the
//!   hysteretic column: the as-built SDOF's Newmark step, "The hysteretic column").
//! * Uplift, Eq. (3) with H_e as lever arm: F_s(zeta) > 0 with
//!   F_s(zeta) = s H_e (w_n^2 u + 2 zeta w_n u') - g (b - s u). At theta = 0, theta'' of
//!   the rocking equations is F_s(zeta_n sin(alpha)) / r^2 (the ground acceleration
//!   cancels), so lift-off toward s needs both F_s(zeta_n) > 0 and
//!   F_s(zeta_n sin(alpha)) > 0; the instant is located by Illinois root finding on the
//!   exact contact solution.
//! * Rocking, Eqs. (1)-(2) with damping zeta_n sin(alpha) (section 2.1, item 4): classic
//!   RK4 substeps with cubic Hermite dense output; events (impact, overturning, velocity
//!   zeros for peaks) are located on the interpolant and the step is redone to the event.
//! * Impact at theta = 0: [`impact`], below.
//! * Re-contact: an impact leaving |theta'+| < 1e-4 f_r alpha (or landing flat), or a
//!   return to theta = 0 slower than that (a graze), puts the bridge back in full contact,
//!   where Eq. (3) is checked at once (an immediate lift-off is possible).
//! * Overturning: the centre of mass of deck and footing over the pivot,
//!   H_e sin|theta| - (b - s u) cos(theta) + mu ((h_f / 2) sin|theta| - b cos(theta)) >= 0.
//! * End: overturning, the end of motion plus a free-vibration tail, or full contact for
//!   1.5 T_n after the motion ended.
//!
//! # Footing inertia
//! The paper neglects the footing (4 % of the deck's mass in its sample calculation). A
//! [`Footing`] makes it a rigid body of mass m_f, rotary inertia I_f about its centroid
//! and height h_f (centroid at h_f / 2 above the interface), everything per unit deck mass
//! (mu = m_f / m). The column's lower half is lumped into it (the sampling crate's
//! footing: a 2b x 2b x h_f concrete block plus half the column); the upper half rides
//! with the deck, whose mass the paper's omega_n already defines, so m is unchanged.
//! Relative to the pivot s the centroid is at (-s b, h_f / 2) in the footing frame, so
//! Lagrange's equation for theta gains, per unit deck mass,
//!
//! ```text
//! j_c theta'' + mu g (s b cos(theta) - (h_f/2) sin(theta)) + mu u_g'' (s b sin(theta) + (h_f/2) cos(theta))
//! ```
//!
//! on its left side, with j_c = I_f / m + mu (b^2 + h_f^2 / 4) the inertia about the
//! corner; the mass matrix becomes [[H_e^2 + r^2 + j_c, H_e], [H_e, 1]] with determinant
//! r^2 + j_c. Eq. (3) becomes F_s - mu (g b + s u_g'' h_f / 2) > 0: the footing's weight
//! resists uplift and its own inertia force pushes it. The massless footing (`None`)
//! gives the paper's equations exactly.
//!
//! # The impact
//! The paper conserves angular momentum at impact (Zhang et al. 2019) but a 2-DOF jump
//! needs a second condition, which the paper leaves open. [`ImpactRule::Contact`] writes
//! the impact as what it is. At theta = 0 take q = (y, theta, u): y the height of the
//! base centre (the no-sliding friction holds the footing horizontally, so x is not a
//! coordinate; friction impulses are whatever that takes). With the deck at
//! base + R(theta) (u, H_e) and the footing's centroid at base + R(theta) (0, h_f / 2),
//! the kinetic energy per unit deck mass at theta = 0 is
//!
//! ```text
//! T = [(u' + H_e theta')^2 + (y' - u theta')^2] / 2 + mu [(h_f/2)^2 theta'^2 + y'^2] / 2 + I_f theta'^2 / 2
//! M = [[1 + mu, -u, 0], [-u, H_e^2 + u^2 + j_0, H_e], [0, H_e, 1]],   j_0 = I_f / m + mu h_f^2 / 4
//! ```
//!
//! Corner c (+1 or -1) has vertical velocity g_c' = y' - c b theta', W_c = (1, -c b, 0).
//! The column is axially rigid (an axial impulse passes to the deck) but laterally an
//! elastic spring, which carries finite force only: no lateral impulse reaches the deck,
//! and since the corner impulses do not act on u, the momentum conjugate to u, the deck's
//! horizontal momentum u' + H_e theta', is continuous. The impact is the linear
//! complementarity problem
//!
//! ```text
//! M (v+ - v-) = W_s^T P_s + W_-s^T P_-s,   P_c >= 0,   g_c'+ >= 0,   P_c g_c'+ = 0
//! ```
//!
//! (Newton restitution 0 where a corner pushes). Before it the bridge turns about s:
//! y'- = s b theta'-, s theta'- < 0. Its solution is one of two modes:
//!
//! * **Corner** (P_s = 0): rocking continues about -s. The momentum along the directions
//!   that keep corner -s on the ground is conserved: the angular momentum about -s,
//!   (H_e^2 + (u + s b)^2 + j_0 + mu b^2) theta'+ + H_e u'+ =
//!   (H_e^2 + u^2 - b^2 + j_0 - mu b^2) theta'- + H_e u'-, and u'+ + H_e theta'+ =
//!   u'- + H_e theta'-. Together: theta'+ / theta'- = (u^2 - b^2 + j_0 - mu b^2) /
//!   ((u + s b)^2 + j_0 + mu b^2). It is admissible (the old corner rises, s theta'+ < 0,
//!   and P_-s = w [b (1 + mu)(1 + rho) + s u (rho - 1)] > 0 with w = -s theta'-, |u| < b)
//!   exactly when u^2 + j_0 > (1 + mu) b^2.
//! * **Flat** (both corners): theta'+ = 0, y'+ = 0, u'+ = u'- + H_e theta'-: the deck keeps
//!   its horizontal velocity and loses its vertical one, (u - s b) theta'-. The impulses
//!   are P_-s + P_s = w ((1 + mu) b - s u) and P_-s - P_s = w (u^2 + j_0 - s b u) / b;
//!   P_-s >= 0 always and P_s >= 0 exactly when u^2 + j_0 <= (1 + mu) b^2.
//!
//! The two conditions are complementary, so the solution is unique (the other two
//! modes, old corner only or no contact, leave corner -s moving into the ground).
//! **The massless footing always lands flat**: with mu = j_0 = 0 a corner landing needs
//! u^2 > b^2, a deck past the corner. Physically, the massless footing carries no
//! momentum, so balance of the impulses on it puts the resultant of P_s and P_-s on the
//! line of the axial impulse through the deck, between the corners: a landing on -s alone
//! would need theta'+ / theta'- = (u - s b) / (u + s b) < 0, the old corner moving into
//! the ground. A realistic footing also lands flat (j_0 is about mu (b^2 + h_f^2) / 3
//! against (1 + mu) b^2); only a footing with an inertia like the deck's lands on a
//! corner. Then Eq. (3) decides whether the bridge lifts off again at once.
//!
//! **Energy.** With v+^T W^T P = sum_c P_c g_c'+ = 0 (complementarity),
//! T+ - T- = -(v+ - v-)^T M (v+ - v-) / 2 <= 0: the contact impact never raises the kinetic
//! energy. The flat landing of the massless model loses exactly (u - s b)^2 theta'^2 / 2
//! per unit mass.
//!
//! **Rigid-body limit.** [`ColumnModel::Rigid`] makes deck, column and footing one body
//! (u = 0; q = (y, theta), M = diag(1 + mu, H_e^2 + j_0)), so a lateral impulse does pass
//! to the deck. The same complementarity problem gives Housner's landing on the new
//! corner, theta'+ / theta'- = (I_O - 2 m_tot b^2) / I_O with I_O = H_e^2 + b^2 + j_0 +
//! mu b^2 the inertia of deck and footing about a corner and m_tot = 1 + mu, when that is
//! positive (cos(2 alpha) for the deck mass alone), and flat otherwise. Every rule gives
//! this impact for the rigid column.
//!
//! **Limit of the assumption.** "No lateral impulse through the column" holds when the
//! impact lasts much less than the column's period: concrete-on-concrete contact lasts
//! milliseconds against T_n = 0.3-1.2 s here, so the column spring's force changes little
//! during it. For a stiff column (T_n approaching the contact duration, a squat pier) the
//! spring transmits part of the deck's horizontal momentum during the impact, and the
//! outcome moves toward the rigid-body landing; `ColumnModel::Rigid` is that limit.
//!
//! [`ImpactRule::Rigid`] (u'+ = 0) and [`ImpactRule::Udot`] (u'+ = u'-), each with the
//! angular momentum about -s conserved, are the two assumptions the paper's description
//! allows; they are kept for the sensitivity study. `udot` can gain energy at an impact,
//! and its long chattering sequences are chaotic: they are not reproducible to 1 % under a
//! change of the record's sampling, unlike `contact` and `rigid`.
//!
//! # The hysteretic column
//! [`RockingBridge::with_column`] replaces the linear spring w_n^2 u of Eqs. (1)-(4) by the
//! lateral force per unit mass of a [`crate::FixedBaseColumn`]: f(u, history) = q(u) -
//! (P / (m H_e)) u, its hysteresis (bilinear or modified Clough, with strength loss)
//! minus the P-Delta geometric stiffness of the deck weight on the drift (the column's
//! base moment is m q H_e = V H_e + P u, so the shear it gives the deck is m f). The
//! force enters three places, and nothing else changes:
//!
//! * Eq. (2) and the rocking phase: w_n^2 u becomes f. The hysteresis is committed only
//!   at accepted steps: each RK4 stage, the dense output's redone step to an event and
//!   the Illinois evaluations take a trial force from the committed state, and the state
//!   is committed at the step's end drift (OpenSees' trial/commit discipline).
//! * Eq. (3), the uplift: F_s = s H_e (f + c u') - g (b - s u) (with the footing terms).
//!   With P-Delta, s H_e f + g s u = s m q H_e / m: the footing lifts when the column's
//!   base moment exceeds the weight's restoring moment g b, so a column weaker than that
//!   yields in full contact and never rocks.
//! * Eq. (4), full contact: the as-built SDOF's own step (`crate::fixed_base`: Newmark's
//!   average acceleration with safeguarded Newton, substeps h <= T_n / 100 of the same
//!   length), so that in full contact the rocking bridge is the as-built SDOF exactly; the
//!   uplift is checked at every substep's end and located by Illinois on the Newmark
//!   step of the trial length. The column passing the collapse drift
//!   ([`crate::COLLAPSE_DRIFT`]) ends the analysis (`column_collapsed`), as it ends the
//!   fixed-base one.
//!
//! **Damping.** Viscous damping proportional to the initial stiffness, as the as-built
//! SDOF: 2 zeta_n w_n u' in full contact and 2 zeta_n sin(alpha) w_n u' while rocking
//! (section 2.1, item 4), w_n and zeta_n the column's (the calibrated column carries the
//! fibre column's damping coefficient, `calibrate_sdof_with`), never the tangent's.
//!
//! **Why the impact maps need no stiffness.** Over an impact of duration eps, integrate
//! the equations of motion M(q) q'' = Q(q, q') + W^T lambda across it: M (v+ - v-) =
//! int Q dt + W^T P. The column force enters Q as the bounded -f(u, history) on u (|f|
//! <= max(q_peak, q_y) + P |u| / (m H_e), whatever the history), so its impulse is at most
//! eps sup|f| -> 0; so are the impulses of gravity, the ground motion and the damping
//! (all bounded, the velocities finite). The displacements are continuous (u+ - u- =
//! int u' dt = O(eps)), so the drift, and with it the hysteresis' history, does not
//! change: the column enters and leaves the impact in the same state. What remains is M
//! (v+ - v-) = W^T P with the contact conditions: the maps below, with no stiffness in
//! them, linear or hysteretic alike. (The rigid column is the exception the other way: an
//! infinite stiffness carries an impulse, so [`ColumnModel::Rigid`] has its own map.)
//!
//! # Chatter
//! A sequence of corner landings whose flights shrink geometrically (flight times
//! tau_k with ratio rho < 1) accumulates infinitely many impacts in the finite time
//! tau_k rho / (1 - rho) after impact k (a Zeno sequence; e.g. Housner's block near rest,
//! rho = cos(2 alpha)). After the last three ratios lie in (0, 1) and the remaining time
//! of the geometric sequence through the largest of them is below `zeno_periods` T_n
//! (default 1e-3 T_n, far below anything the record or the column resolves), the
//! sequence is ended at its accumulation point: the footing is in full contact with the
//! deck's horizontal velocity the last impact left, and Eq. (3) is checked at once. Each
//! such end is counted (`truncated_sequences`). The criterion involves neither the
//! record's sampling interval nor an event count; a hard limit of 10 000 events in one
//! record interval remains only as an error for non-physical input. A flight shorter
//! than the integration step is located inside the step (no zero-length flights), and
//! an uplift at once after a re-contact needs Eq. (3) above round-off (1e-12 g b (1 +
//! mu)): where a located uplift is a tangency of Eq. (3), the flight lasts no time and
//! lands at zero speed, and a re-lift on a round-off-positive Eq. (3) would repeat it
//! without end (found with the hysteretic column under `udot`); with the hysteretic
//! column the contact substep after such a flight lifts only at its end, where Eq. (3)
//! is positive by more than round-off (a tangency found under `contact`, where the
//! column's unloading made the rocking equations turn back at once).
//! Because the massless footing lands flat, `contact` has no such sequences: each
//! uplift starts from rest and lasts as long as the column shear keeps Eq. (3) satisfied.

mod bridge;
mod events;
mod impact;
mod integrator;
mod model;

pub use bridge::{
    ColumnModel, Footing, HistoryPoint, ImpactRule, ResponseClass, RockingBridge, RockingOptions, RockingResponse,
};
pub use impact::{Impact, Landing, impact, impact_velocities, kinetic_energy, mechanical_energy};
pub use integrator::{InitialState, simulate_rocking, simulate_rocking_from};
