//! The intensity measures of a scaled record, as a study's case and an assessment's
//! stripe read them.

use rockfrag_motions::{IntensityMeasures, Record, STANDARD_GRAVITY_M_S2 as G, cav_above_threshold};

/// IMs of the scaled motion of a case: amplitude IMs scale with the factor (Arias and
/// I_V with its square, frequencies and ratios not at all), which is exact for a linear
/// scaling; CAV_2 and the exceedance time are computed at g tan(alpha).
pub fn case_ims(base: &IntensityMeasures, rec: &Record, scale: f64, alpha: f64) -> IntensityMeasures {
    let s = scale;
    let (cav2, t) = cav_above_threshold(rec.accel_m_s2(), rec.dt_s(), G * alpha.tan() / s);
    IntensityMeasures {
        pga_g: base.pga_g * s,
        pgv_m_s: base.pgv_m_s * s,
        pgd_m: base.pgd_m * s,
        cav_m_s: base.cav_m_s * s,
        cad_m: base.cad_m * s,
        arias_m_s: base.arias_m_s * s * s,
        iv_m2_s: base.iv_m2_s * s * s,
        sa_0p2_g: base.sa_0p2_g * s,
        sa_1p0_g: base.sa_1p0_g * s,
        psv_0p2_m_s: base.psv_0p2_m_s * s,
        psv_1p0_m_s: base.psv_1p0_m_s * s,
        cav2_m_s: cav2 * s,
        t_exceed_s: t,
        ..base.clone()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rockfrag_motions::ImOptions;

    #[test]
    fn scaled_ims_equal_the_ims_of_the_scaled_record() {
        let suite = rockfrag_motions::embedded_suite().unwrap();
        let rec = &suite[7].record;
        let base = IntensityMeasures::compute(rec, &ImOptions::default()).unwrap();
        let (scale, alpha) = (1.7, 0.2f64);
        let fast = case_ims(&base, rec, scale, alpha);
        let opts = ImOptions { threshold_g: alpha.tan(), ..ImOptions::default() };
        let direct = IntensityMeasures::compute(&rec.scaled(scale).unwrap(), &opts).unwrap();
        for (k, (a, b)) in IntensityMeasures::COLUMNS.iter().zip(fast.values().iter().zip(direct.values())) {
            assert!((a - b).abs() <= 1e-9 * b.abs().max(1e-12), "{k}: {a} vs {b}");
        }
    }
}
