//! The impact at theta = 0 under each rule, and the energy bookkeeping (module docs,
//! "The impact").

use super::bridge::{ColumnModel, HistoryPoint, ImpactRule, RockingBridge};
use super::model::{FootingTerms, kinetic};
use rockfrag_motions::STANDARD_GRAVITY_M_S2 as G;

/// How an impact ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Landing {
    /// On the new corner: rocking continues about -s.
    Corner,
    /// On both corners: full contact (lift-off may follow at once if Eq. (3) holds).
    Flat,
}

/// The state just after an impact at theta = 0.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Impact {
    /// u'+, m/s.
    pub u_dot_m_s: f64,
    /// theta'+, rad/s (0 for a flat landing).
    pub theta_dot_rad_s: f64,
    /// Corner or flat.
    pub landing: Landing,
    /// Vertical impulse at the new corner -s per unit deck mass, m/s (>= 0; `contact`
    /// only, 0 under the other rules).
    pub impulse_new_m_s: f64,
    /// Vertical impulse at the old corner s per unit deck mass, m/s (>= 0; `contact`
    /// only).
    pub impulse_old_m_s: f64,
}

/// The impact at theta = 0 of a bridge rocking on pivot `s` (the old pivot, +1 or -1)
/// with column drift u, u'- and theta'- (s theta'- < 0: returning), under `rule` and
/// `column` (module docs, "The impact").
///
/// - `Contact`, flexible column: lands on the new corner iff u^2 + j_0 > (1 + mu) b^2,
///   with theta'+ / theta'- = (u^2 - b^2 + j_0 - mu b^2) / ((u + s b)^2 + j_0 + mu b^2)
///   and u'+ + H_e theta'+ = u'- + H_e theta'-; otherwise flat, theta'+ = 0 and
///   u'+ = u'- + H_e theta'-. The massless footing (mu = j_0 = 0) always lands flat.
/// - Rigid column (every rule): Housner's impact of the rigid body, theta'+ / theta'- =
///   (I_O - 2 m_tot b^2) / I_O when positive (cos(2 alpha) without a footing), else flat.
/// - `Rigid` / `Udot`, flexible column: u'+ = 0 or u'+ = u'-, and the angular momentum
///   about the new pivot conserved:
///   (H_e^2 + (u + s b)^2 + j_c) theta'+ + H_e u'+ = (H_e^2 + u^2 - b^2 + j_0 - mu b^2) theta'- + H_e u'-.
pub fn impact(
    bridge: &RockingBridge,
    rule: ImpactRule,
    column: ColumnModel,
    u: f64,
    u_dot: f64,
    theta_dot: f64,
    s: f64,
) -> Impact {
    let (he, b) = (bridge.he_m, bridge.b_m);
    let ft = FootingTerms::of(bridge);
    let (mu, j0) = (ft.mu, ft.j0);
    let mb2 = (1.0 + mu) * b * b;
    // w = -s theta'- > 0 for a returning footing.
    let w = -s * theta_dot;
    let corner = |ratio: f64, ud_plus: f64, impulse: f64| Impact {
        u_dot_m_s: ud_plus,
        theta_dot_rad_s: ratio * theta_dot,
        landing: Landing::Corner,
        impulse_new_m_s: impulse,
        impulse_old_m_s: 0.0,
    };
    if column == ColumnModel::Rigid {
        // Generalised coordinates (y, theta): M = diag(1 + mu, H_e^2 + j_0).
        let io = he * he + j0 + mb2;
        let num = he * he + j0 - mb2;
        if num > 0.0 {
            let ratio = num / io;
            return corner(ratio, 0.0, (1.0 + mu) * b * w * (1.0 + ratio));
        }
        let sum = (1.0 + mu) * b * w;
        let diff = (he * he + j0) * w / b;
        return Impact {
            u_dot_m_s: 0.0,
            theta_dot_rad_s: 0.0,
            landing: Landing::Flat,
            impulse_new_m_s: 0.5 * (sum + diff),
            impulse_old_m_s: 0.5 * (sum - diff),
        };
    }
    match rule {
        ImpactRule::Contact => {
            let num = u * u + j0 - mb2;
            if num > 0.0 {
                let ratio = num / ((u + s * b).powi(2) + j0 + mu * b * b);
                let ud_plus = u_dot + he * theta_dot * (1.0 - ratio);
                corner(ratio, ud_plus, w * (b * (1.0 + mu) * (1.0 + ratio) + s * u * (ratio - 1.0)))
            } else {
                let sum = w * (b * (1.0 + mu) - s * u);
                let diff = w * (u * u + j0 - s * b * u) / b;
                Impact {
                    u_dot_m_s: u_dot + he * theta_dot,
                    theta_dot_rad_s: 0.0,
                    landing: Landing::Flat,
                    impulse_new_m_s: 0.5 * (sum + diff),
                    impulse_old_m_s: 0.5 * (sum - diff),
                }
            }
        }
        ImpactRule::Rigid | ImpactRule::Udot => {
            let l = (he * he + u * u - b * b + j0 - mu * b * b) * theta_dot + he * u_dot;
            let ud_plus = if rule == ImpactRule::Rigid { 0.0 } else { u_dot };
            let thd_plus = (l - he * ud_plus) / (he * he + (u + s * b).powi(2) + j0 + mu * b * b);
            // A post-impact rotation of the wrong sign is no rocking about -s: full contact.
            let landing = if thd_plus * s < 0.0 { Landing::Corner } else { Landing::Flat };
            Impact {
                u_dot_m_s: ud_plus,
                theta_dot_rad_s: if landing == Landing::Corner { thd_plus } else { 0.0 },
                landing,
                impulse_new_m_s: 0.0,
                impulse_old_m_s: 0.0,
            }
        }
    }
}

/// Velocities (u'+, theta'+) just after an impact under `rule` on the flexible column:
/// [`impact`] without the landing and impulses. In the rigid limit (u = u' = 0, massless
/// footing) `rigid` and `udot` give theta'+ / theta'- = cos(2 alpha) and `contact` lands
/// flat.
pub fn impact_velocities(
    bridge: &RockingBridge,
    rule: ImpactRule,
    u: f64,
    u_dot: f64,
    theta_dot: f64,
    s: f64,
) -> (f64, f64) {
    let i = impact(bridge, rule, ColumnModel::Flexible, u, u_dot, theta_dot, s);
    (i.u_dot_m_s, i.theta_dot_rad_s)
}

/// Kinetic energy per unit deck mass relative to the ground (J/kg) of the rocking state on
/// pivot `s`: (u'^2 + theta'^2 (H_e^2 + (u - s b)^2 + j_c) + 2 H_e u' theta') / 2, with
/// j_c the footing's rotary inertia about the corner per unit deck mass (0 massless).
/// In full contact (theta' = 0) it is u'^2 / 2.
pub fn kinetic_energy(bridge: &RockingBridge, u: f64, u_dot: f64, theta_dot: f64, s: f64) -> f64 {
    kinetic(bridge.he_m, bridge.b_m, FootingTerms::of(bridge).jc, u, u_dot, theta_dot, s)
}

/// Total mechanical energy per unit deck mass (J/kg): kinetic energy relative to the
/// ground, gravity g Y with Y = H_e cos(theta) - (u - s b) sin(theta) the height of the
/// deck, mu g Y_f with Y_f = s b sin(theta) + (h_f / 2) cos(theta) the height of the
/// footing's centroid, and the column strain energy w_n^2 u^2 / 2. Conserved by undamped
/// free rocking between impacts.
pub fn mechanical_energy(bridge: &RockingBridge, p: &HistoryPoint) -> f64 {
    let ft = FootingTerms::of(bridge);
    let s = if p.pivot != 0 { p.pivot as f64 } else { 1.0 };
    let r = p.u_m - s * bridge.b_m;
    let (sn, cs) = p.theta_rad.sin_cos();
    let y = bridge.he_m * cs - r * sn;
    let yf = s * bridge.b_m * sn + ft.hf2 * cs;
    kinetic_energy(bridge, p.u_m, p.u_dot_m_s, p.theta_dot_rad_s, s)
        + G * (y + ft.mu * yf)
        + 0.5 * bridge.omega_n_rad_s.powi(2) * p.u_m * p.u_m
}
