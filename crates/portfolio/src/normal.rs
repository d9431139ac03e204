//! The standard normal CDF in double precision, fast enough for the inner loop (one
//! call per bridge, field and limit state): Hart's (1968) algorithm 5666 as given by
//! West (2005), "Better approximations to cumulative normal functions", Wilmott
//! Magazine, Fig. 2 (a rational function times exp(-z^2/2), a continued fraction past
//! |z| = 7.07), with the platform's `exp`. Checked against scipy 1.15.3 below: absolute
//! error under 2e-15, relative error of the lower tail under 1e-8 (to z = -30). The sums
//! it feeds are kept to 2^-52 (`scenario`), so absolute accuracy is what counts; the
//! `libm` crate's erfc (fdlibm, 1 ulp) took three times as long with its software `exp`.

/// Phi(z), the standard normal CDF.
#[inline]
pub fn phi(z: f64) -> f64 {
    let x = z.abs();
    let tail = if x > 37.0 {
        0.0
    } else {
        let e = (-0.5 * x * x).exp();
        if x < 7.071_067_811_865_47 {
            let mut n = 3.526_249_659_989_11e-2 * x + 0.700_383_064_443_688;
            n = n * x + 6.373_962_203_531_65;
            n = n * x + 33.912_866_078_383;
            n = n * x + 112.079_291_497_871;
            n = n * x + 221.213_596_169_931;
            n = n * x + 220.206_867_912_376;
            let mut d = 8.838_834_764_831_84e-2 * x + 1.755_667_163_182_64;
            d = d * x + 16.064_177_579_207;
            d = d * x + 86.780_732_202_946_1;
            d = d * x + 296.564_248_779_674;
            d = d * x + 637.333_633_378_831;
            d = d * x + 793.826_512_519_948;
            d = d * x + 440.413_735_824_752;
            e * n / d
        } else {
            let mut b = x + 0.65;
            b = x + 4.0 / b;
            b = x + 3.0 / b;
            b = x + 2.0 / b;
            b = x + 1.0 / b;
            e / b / 2.506_628_274_631
        }
    };
    if z > 0.0 { 1.0 - tail } else { tail }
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
            let q = super::phi(z);
            assert!((q - p).abs() < 2e-15, "Phi({z}) = {q} against {p}");
            if z < 0.0 {
                assert!((q / p - 1.0).abs() < 1e-8, "Phi({z}) = {q} against {p}");
            }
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
