//! Each case's [`Scenario`] (the IMs and bridge parameters the models read) from the
//! cases table's scenario columns, without copying a column.

use crate::Result;
use crate::table::{SCENARIO_COLUMNS, SCENARIO_WIDTH, Table};
use rockfrag_fragility::Scenario;
use rockfrag_motions::STANDARD_GRAVITY_M_S2 as G;

/// The scenario of table row `i` from the [`SCENARIO_COLUMNS`] (accelerations from g
/// to m/s^2; the footing's mass and inertia over the deck's, the inertia about the
/// pivot m R^2).
pub(super) fn scenario_at(cols: &[&[f64]; SCENARIO_WIDTH], i: usize) -> Scenario {
    let c = |j: usize| Some(cols[j][i]);
    Scenario {
        pgv_m_s: c(0),
        pga_m_s2: Some(cols[1][i] * G),
        pgd_m: c(2),
        cav_m_s: c(3),
        cad_m: c(4),
        arias_m_s: c(5),
        iv_m2_s: c(6),
        sa_0p2_m_s2: Some(cols[7][i] * G),
        sa_1p0_m_s2: Some(cols[8][i] * G),
        psv_0p2_m_s: c(9),
        psv_1p0_m_s: c(10),
        omega_p_rad_s: c(11),
        omega_v_rad_s: c(12),
        cav2_m_s: c(13),
        t_exceed_s: c(14),
        alpha_rad: c(15),
        fr_rad_s: c(16),
        omega_n_rad_s: c(17),
        zeta: c(18),
        he_m: c(19),
        footing_mass_ratio: Some(cols[20][i] / cols[22][i]),
        footing_inertia_ratio: Some(cols[21][i] / (cols[22][i] * cols[23][i] * cols[23][i])),
    }
}

/// Every row's scenario: the IMs and bridge parameters the models read (the held-out
/// validation evaluates the models at its cases with it).
pub fn table_scenarios(t: &Table) -> Result<Vec<Scenario>> {
    let mut cols: [&[f64]; SCENARIO_WIDTH] = [&[]; SCENARIO_WIDTH];
    for (c, name) in cols.iter_mut().zip(SCENARIO_COLUMNS) {
        *c = t.floats(name)?;
    }
    Ok((0..t.n).map(|i| scenario_at(&cols, i)).collect())
}
