//! Correlation of within-event residuals across sites and across IMTs, and the factors
//! that impose it on independent standard normals.
//!
//! **Across sites:** Jayaram and Baker (2009), "Correlation model for spatially
//! distributed ground-motion intensities", EESD 38, 1687-1708, Eqs. (17)-(20):
//! rho(h) = exp(-3 h / b), with b = 8.5 + 17.2 T (case 1) or 40.7 - 15.0 T (case 2,
//! V_s30 clustered) for T < 1 s and b = 22.0 + 3.7 T for T >= 1 s; PGA at T = 0 and PGV
//! at T = 1 s, as OpenQuake's `JB2009CorrelationModel`. h is the great-circle distance
//! (OpenQuake's `geodetic_distance`).
//!
//! **The factor:** one lower Cholesky factor L of the correlation matrix per IMT (faer,
//! blocked, in place: memory n^2 doubles), reused for every field. Sites at one position
//! share one node (their residuals are equal: rho(0) = 1, and a duplicated row would make
//! the matrix singular). Nearly coincident nodes can make it numerically semi-definite:
//! the factorisation then lifts the failing pivots by 1e-10 (faer's dynamic
//! regularisation) and the run reports how many.
//!
//! **Past about 10^4 nodes** (the exact factor is n^2 memory and n^3/3 work), sites are
//! grouped on a square grid of side `cell_km` in a local equirectangular projection:
//! every site of a cell takes the residual of the cell's node, placed at the mean of its
//! sites. Pairs in one cell are then correlated 1 instead of exp(-3h/b) (h < sqrt(2)
//! cell_km), pairs in different cells by their cells' distance. The error of this
//! approximation, against the exact factor, is measured in the crate's tests and
//! BENCHMARKS.md ("portfolio: grid approximation").
//!
//! **Across IMTs** (when the fragility functions use several): the independent
//! normals of each node are first correlated across IMTs by the Cholesky factor of the
//! matrix of [`cross_imt_correlation`] (Baker and Jayaram 2008 between spectral
//! accelerations, PGA taken at T = 0.01 s; Bradley 2012 between PGV and PGA or SA), then
//! spatially by each IMT's own factor; the between-event residuals are correlated across
//! IMTs by the same matrix. At one site the resulting cross-IMT correlation is rho_BJ08(T1, T2)
//! times sum_k L1[i,k] L2[i,k] (1 for equal ranges b, slightly less otherwise): a
//! separable approximation of the Loth and Baker (2013) linear model of
//! coregionalisation, stated here because OpenQuake (JB2009, no cross-correlation) has
//! no counterpart.

use crate::error::{PortfolioError, Result};
use crate::fragility::Imt;
use crate::rupture::geodetic_distance_km;
use faer::Mat;

/// The spatial correlation model.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub enum SpatialModel {
    /// Jayaram and Baker (2009).
    Jb2009 {
        /// Case 2 (V_s30 clustered) instead of case 1.
        vs30_clustering: bool,
    },
    /// Independent residuals at every site.
    None,
}

/// Range b of JB2009, km, at a period (module docs).
pub fn jb2009_range_km(period_s: f64, vs30_clustering: bool) -> f64 {
    if period_s < 1.0 {
        if vs30_clustering { 40.7 - 15.0 * period_s } else { 8.5 + 17.2 * period_s }
    } else {
        22.0 + 3.7 * period_s
    }
}

/// The nodes that carry residuals: distinct positions (or grid cells) and the node of
/// each site.
#[derive(Debug, Clone, PartialEq)]
pub struct Nodes {
    /// (lon, lat) of each node, degrees.
    pub positions: Vec<[f64; 2]>,
    /// Node of each site.
    pub of_site: Vec<usize>,
    /// The grid cell side, km, when sites were grouped (None: exact positions).
    pub cell_km: Option<f64>,
}

impl Nodes {
    /// Sites at exactly equal positions share a node; nothing else is merged.
    pub fn exact(lonlat: &[[f64; 2]]) -> Nodes {
        let mut map = std::collections::HashMap::new();
        let mut positions = Vec::new();
        let of_site = lonlat
            .iter()
            .map(|p| {
                *map.entry((p[0].to_bits(), p[1].to_bits())).or_insert_with(|| {
                    positions.push(*p);
                    positions.len() - 1
                })
            })
            .collect();
        Nodes { positions, of_site, cell_km: None }
    }

    /// Sites grouped on a grid of side `cell_km` (module docs).
    pub fn grid(lonlat: &[[f64; 2]], cell_km: f64) -> Nodes {
        let lat0 = lonlat.iter().map(|p| p[1]).sum::<f64>() / lonlat.len() as f64;
        let km_per_deg = crate::rupture::EARTH_RADIUS_KM * std::f64::consts::PI / 180.0;
        let kx = km_per_deg * lat0.to_radians().cos();
        let mut map = std::collections::HashMap::new();
        let mut sums: Vec<[f64; 3]> = Vec::new();
        let of_site: Vec<usize> = lonlat
            .iter()
            .map(|p| {
                let key = ((p[0] * kx / cell_km).floor() as i64, (p[1] * km_per_deg / cell_km).floor() as i64);
                let k = *map.entry(key).or_insert_with(|| {
                    sums.push([0.0; 3]);
                    sums.len() - 1
                });
                sums[k][0] += p[0];
                sums[k][1] += p[1];
                sums[k][2] += 1.0;
                k
            })
            .collect();
        Nodes { positions: sums.iter().map(|s| [s[0] / s[2], s[1] / s[2]]).collect(), of_site, cell_km: Some(cell_km) }
    }

    /// Exact nodes up to `max_nodes`; past it, the smallest grid (0.25 km doubled) that
    /// brings them to `max_nodes` or fewer.
    pub fn auto(lonlat: &[[f64; 2]], max_nodes: usize) -> Nodes {
        let exact = Nodes::exact(lonlat);
        if exact.positions.len() <= max_nodes {
            return exact;
        }
        let mut cell = 0.25;
        loop {
            let g = Nodes::grid(lonlat, cell);
            if g.positions.len() <= max_nodes {
                return g;
            }
            cell *= 2.0;
        }
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.positions.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.positions.is_empty()
    }
}

/// A lower Cholesky factor of a spatial correlation matrix, and how many pivots were
/// regularised.
#[derive(Debug)]
pub struct SpatialFactor {
    /// L, lower triangular, n x n (the upper triangle is zero).
    pub l: Mat<f64>,
    /// Pivots lifted by the regularisation (0 for a well-conditioned matrix).
    pub regularised: usize,
}

/// The JB2009 correlation matrix of the nodes at `period_s` (lower triangle filled,
/// the upper left as zeros: the input of the in-place factorisation).
pub fn correlation_matrix(nodes: &Nodes, period_s: f64, vs30_clustering: bool) -> Mat<f64> {
    let b = jb2009_range_km(period_s, vs30_clustering);
    let n = nodes.len();
    let p = &nodes.positions;
    Mat::from_fn(n, n, |i, j| {
        if i == j {
            1.0
        } else if i > j {
            (-3.0 * geodetic_distance_km(p[i][0], p[i][1], p[j][0], p[j][1]) / b).exp()
        } else {
            0.0
        }
    })
}

/// Factors the JB2009 matrix of the nodes at `period_s` in place (module docs).
pub fn factor(nodes: &Nodes, period_s: f64, vs30_clustering: bool) -> Result<SpatialFactor> {
    let mut a = correlation_matrix(nodes, period_s, vs30_clustering);
    let regularised = cholesky_lower_in_place(&mut a)?;
    Ok(SpatialFactor { l: a, regularised })
}

/// In-place lower Cholesky factor of a symmetric matrix whose lower triangle is given;
/// the upper triangle is zeroed. Returns the number of regularised pivots.
pub fn cholesky_lower_in_place(a: &mut Mat<f64>) -> Result<usize> {
    use faer::dyn_stack::{MemBuffer, MemStack};
    use faer::linalg::cholesky::llt::factor::{
        LltParams, LltRegularization, cholesky_in_place, cholesky_in_place_scratch,
    };
    let n = a.nrows();
    let par = faer::Par::Seq;
    let params: faer::Spec<LltParams, f64> = Default::default();
    let mut buf = MemBuffer::new(cholesky_in_place_scratch::<f64>(n, par, params));
    let reg = LltRegularization { dynamic_regularization_delta: 1e-10, dynamic_regularization_epsilon: 1e-13 };
    let info = cholesky_in_place(a.as_mut(), reg, par, MemStack::new(&mut buf), params).map_err(|e| {
        PortfolioError::Factor(format!("the site correlation matrix ({n} nodes) is not positive definite: {e:?}"))
    })?;
    for j in 0..n {
        for i in 0..j {
            a[(i, j)] = 0.0;
        }
    }
    Ok(info.dynamic_regularization_count)
}

/// Correlation of PGV's residual with that of PGA or SA(T): Bradley (2012), "Empirical
/// correlations between peak ground velocity and spectrum-based intensity measures",
/// Earthquake Spectra 28(1), 17-35, Eq. (2): rho = (a_n + b_n)/2 - (a_n - b_n)/2
/// tanh(d_n ln(T / c_n)) for e_(n-1) <= T < e_n, T in 0.01-10 s (PGA at 0.01 s).
pub fn bradley_2012_pgv(period_s: f64) -> f64 {
    const A: [f64; 4] = [0.73, 0.54, 0.80, 0.76];
    const B: [f64; 4] = [0.54, 0.81, 0.76, 0.70];
    const C: [f64; 4] = [0.045, 0.28, 1.1, 5.0];
    const D: [f64; 4] = [1.8, 1.5, 3.0, 3.2];
    const E: [f64; 3] = [0.1, 0.75, 2.5];
    let t = period_s.clamp(0.01, 10.0);
    let n = E.iter().position(|e| t < *e).unwrap_or(3);
    (A[n] + B[n]) / 2.0 - (A[n] - B[n]) / 2.0 * (D[n] * (t / C[n]).ln()).tanh()
}

/// Correlation of two IMTs' residuals at one site (module docs).
pub fn cross_imt_correlation(a: &Imt, b: &Imt) -> f64 {
    let t = |m: &Imt| match m {
        Imt::Pga => 0.01,
        Imt::Sa { period_s } => *period_s,
        Imt::Pgv => f64::NAN,
    };
    match (a, b) {
        (Imt::Pgv, Imt::Pgv) => 1.0,
        (Imt::Pgv, o) | (o, Imt::Pgv) => bradley_2012_pgv(t(o)),
        _ => rockfrag_motions::select::baker_jayaram_2008(t(a).max(0.01), t(b).max(0.01)),
    }
}

/// The lower Cholesky factor of the correlation of several IMTs' residuals
/// ([`cross_imt_correlation`]), row-major K x K.
pub fn cross_imt_factor(imts: &[Imt]) -> Result<Vec<Vec<f64>>> {
    let k = imts.len();
    let mut a = Mat::from_fn(k, k, |i, j| {
        if i == j {
            1.0
        } else if i > j {
            cross_imt_correlation(&imts[i], &imts[j])
        } else {
            0.0
        }
    });
    cholesky_lower_in_place(&mut a)?;
    Ok((0..k).map(|i| (0..k).map(|j| a[(i, j)]).collect()).collect())
}

/// The error of the grid approximation against the exact correlation, measured on
/// the sites themselves: the largest and the root-mean-square difference between the
/// exact site-pair correlation exp(-3h/b) and the one the grid imposes (1 within a cell,
/// the node distance otherwise), and the ratio of the variance of the sites' mean
/// residual (1' R 1 / n^2, which drives the spread of a network count) under the grid
/// to the exact one.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct GridError {
    /// Largest |rho_grid - rho_exact| over site pairs.
    pub max_abs: f64,
    /// Root-mean-square difference over site pairs.
    pub rms: f64,
    /// Var(mean residual) under the grid / exact.
    pub mean_variance_ratio: f64,
}

/// [`GridError`] of a grid of side `cell_km` at `period_s` (O(n^2): for measuring).
pub fn grid_error(lonlat: &[[f64; 2]], cell_km: f64, period_s: f64, vs30_clustering: bool) -> GridError {
    let b = jb2009_range_km(period_s, vs30_clustering);
    let g = Nodes::grid(lonlat, cell_km);
    let n = lonlat.len();
    let (mut max_abs, mut ss, mut se, mut sg) = (0.0f64, 0.0, 0.0, 0.0);
    for i in 0..n {
        for j in 0..i {
            let e = (-3.0 * geodetic_distance_km(lonlat[i][0], lonlat[i][1], lonlat[j][0], lonlat[j][1]) / b).exp();
            let (a, c) = (g.positions[g.of_site[i]], g.positions[g.of_site[j]]);
            let r = if g.of_site[i] == g.of_site[j] {
                1.0
            } else {
                (-3.0 * geodetic_distance_km(a[0], a[1], c[0], c[1]) / b).exp()
            };
            max_abs = max_abs.max((r - e).abs());
            ss += (r - e).powi(2);
            se += e;
            sg += r;
        }
    }
    let pairs = (n * (n - 1) / 2).max(1) as f64;
    GridError { max_abs, rms: (ss / pairs).sqrt(), mean_variance_ratio: (n as f64 + 2.0 * sg) / (n as f64 + 2.0 * se) }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// OpenQuake 3.26.2 correlation.py jbcorrelation, eqs. (17)-(19), by hand.
    #[test]
    fn ranges() {
        assert_eq!(jb2009_range_km(0.0, false), 8.5);
        assert_eq!(jb2009_range_km(0.0, true), 40.7);
        assert!((jb2009_range_km(1.0, false) - 25.7).abs() < 1e-12);
        assert!((jb2009_range_km(0.5, true) - 33.2).abs() < 1e-12);
    }

    /// L L^T reproduces the matrix; co-located sites share a node.
    #[test]
    fn factor_reproduces_matrix() {
        let sites: Vec<[f64; 2]> = (0..40)
            .map(|k| [-122.0 + 0.013 * (k % 7) as f64, 37.5 + 0.011 * (k / 7) as f64])
            .chain([[-122.0, 37.5]])
            .collect();
        let nodes = Nodes::exact(&sites);
        assert_eq!(nodes.len(), 40);
        assert_eq!(nodes.of_site[40], 0);
        let f = factor(&nodes, 1.0, false).unwrap();
        assert_eq!(f.regularised, 0);
        let c = correlation_matrix(&nodes, 1.0, false);
        for i in 0..40 {
            for j in 0..=i {
                let s: f64 = (0..40).map(|k| f.l[(i, k)] * f.l[(j, k)]).sum();
                assert!((s - c[(i, j)]).abs() < 1e-12, "{i} {j}");
            }
        }
    }

    /// Bradley (2012) Fig. 4 by hand: about 0.73 at 0.01 s, 0.54 near 0.1 s, 0.79 at 1 s.
    #[test]
    fn pgv_cross_correlation() {
        assert!((bradley_2012_pgv(1.0) - (0.78 + 0.02 * (3.0 * (1.1f64).ln()).tanh())).abs() < 1e-12);
        assert!((bradley_2012_pgv(0.01) - 0.729).abs() < 2e-3);
        assert!((bradley_2012_pgv(0.1) - 0.58).abs() < 0.03);
        assert_eq!(cross_imt_correlation(&Imt::Pgv, &Imt::Pgv), 1.0);
        let f = cross_imt_factor(&[Imt::Pgv, Imt::Sa { period_s: 1.0 }]).unwrap();
        assert!((f[1][0] - bradley_2012_pgv(1.0)).abs() < 1e-15);
    }

    #[test]
    fn grid_groups_sites() {
        let sites = [[-122.0, 37.5], [-122.0001, 37.5001], [-121.5, 37.9]];
        let g = Nodes::grid(&sites, 1.0);
        assert_eq!(g.len(), 2);
        assert_eq!(g.of_site, [0, 0, 1]);
        assert_eq!(Nodes::auto(&sites, 2).len(), 2);
    }
}
