//! The standard normal CDF in double precision, fast enough for the inner loop (one
//! call per bridge, field and limit state): Phi(z) = erfc(-z / sqrt 2) / 2 with the
//! `libm` crate's erfc (a port of musl's, itself Sun's fdlibm s_erf.c: error below
//! 1 ulp), already in the dependency tree through faer. Checked against statrs 0.19.

/// Phi(z), the standard normal CDF.
#[inline]
pub fn phi(z: f64) -> f64 {
    0.5 * libm::erfc(-z * std::f64::consts::FRAC_1_SQRT_2)
}

#[cfg(test)]
mod tests {
    /// scipy 1.15.3 `scipy.stats.norm.cdf` (Cephes ndtr). statrs 0.19's Normal::cdf is
    /// off by up to 2.5e-11 (at z = -0.8) and is not used as the reference.
    const SCIPY: [(f64, f64); 15] = [
        (-30.0, 4.906713927147908e-198),
        (-15.0, 3.6709661993126986e-51),
        (-9.0, 1.1285884059538324e-19),
        (-5.0, 2.866515718791933e-07),
        (-3.3, 0.00048342414238377744),
        (-2.0, 0.022750131948179195),
        (-1.0, 0.15865525393145707),
        (-0.5, 0.3085375387259869),
        (-0.1, 0.460172162722971),
        (0.0, 0.5),
        (0.3, 0.6179114221889526),
        (1.0, 0.8413447460685429),
        (2.5, 0.9937903346742238),
        (4.0, 0.9999683287581669),
        (8.0, 0.9999999999999993),
    ];

    #[test]
    fn agrees_with_scipy() {
        for (z, p) in SCIPY {
            let r = super::phi(z) / p - 1.0;
            // Far tails: the rounding of z / sqrt 2 is amplified by 2 x^2 (x = 21 at -30).
            let tol = if z.abs() <= 5.0 { 1e-14 } else { 1e-12 };
            assert!(r.abs() < tol, "Phi({z}) = {} against {p}", super::phi(z));
        }
        assert_eq!(super::phi(-40.0), 0.0);
        assert_eq!(super::phi(40.0), 1.0);
    }

    proptest::proptest! {
        #[test]
        fn monotone_and_symmetric(z in -10.0f64..10.0, dz in 1e-6f64..1.0) {
            proptest::prop_assert!(super::phi(z + dz) >= super::phi(z));
            proptest::prop_assert!((super::phi(z) + super::phi(-z) - 1.0).abs() < 1e-15);
        }
    }
}
