//! Sums over the rows of a design [1, x_1, ..., x_k] held as columns, in fixed blocks
//! (issue 32): the information matrix X' diag(c) X and the score X' d of a Newton step
//! of the logistic fit, and its log-likelihood (`logistic::predict`). Each block of
//! [`BLOCK`] rows is summed on its own and the block sums are added in block order, so
//! the result is the same to the bit on one thread or many; tables of at least
//! [`PARALLEL_ROWS`] rows sum their blocks on rayon's threads.

use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;

/// Rows per block.
pub(crate) const BLOCK: usize = 2048;
/// Rows from which the blocks are summed in parallel.
pub(crate) const PARALLEL_ROWS: usize = 65_536;

/// The block sums of `f` over blocks [a, b) of `0..n`, added in block order.
pub(crate) fn reduce_blocks(n: usize, width: usize, f: impl Fn(usize, usize, &mut [f64]) + Sync) -> Vec<f64> {
    let blocks = n.div_ceil(BLOCK);
    let one = |k: usize| {
        let mut part = vec![0.0; width];
        f(k * BLOCK, ((k + 1) * BLOCK).min(n), &mut part);
        part
    };
    let parts: Vec<Vec<f64>> = if n >= PARALLEL_ROWS {
        (0..blocks).into_par_iter().map(one).collect()
    } else {
        (0..blocks).map(one).collect()
    };
    let mut total = vec![0.0; width];
    for p in &parts {
        total.iter_mut().zip(p).for_each(|(t, v)| *t += v);
    }
    total
}

/// sum_i a_i b_i with four running sums (a pattern the compiler vectorises).
#[inline]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut s = [0.0f64; 4];
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        for k in 0..4 {
            s[k] += x[k] * y[k];
        }
    }
    let mut t = (s[0] + s[1]) + (s[2] + s[3]);
    for (x, y) in ra.iter().zip(rb) {
        t += x * y;
    }
    t
}

/// The length of a block partial of [`information_block`] for `p` parameters.
pub(crate) fn information_width(p: usize) -> usize {
    p * (p + 1) / 2 + p
}

/// The partial sums of X' diag(c) X (upper triangle, row by row) and X' d over the rows
/// [a, a + c.len()) of the design [1, cols], into `out`. (A register-tiled 4 x 4 kernel
/// was measured slower than these dot products on the 2-core machine: BENCHMARKS.md.)
pub(crate) fn information_block(cols: &[&[f64]], a: usize, c: &[f64], d: &[f64], out: &mut [f64]) {
    let (p, m) = (cols.len() + 1, c.len());
    let tri = p * (p + 1) / 2;
    let col = |j: usize| -> &[f64] { &cols[j - 1][a..a + m] };
    let mut u = vec![0.0; m];
    let mut t = 0;
    for j in 0..p {
        // u = c x_j (x_0 = 1).
        if j == 0 {
            u.copy_from_slice(c);
            out[tri] = d.iter().sum::<f64>();
        } else {
            u.iter_mut().zip(c).zip(col(j)).for_each(|((u, c), x)| *u = c * x);
            out[tri + j] = dot(d, col(j));
        }
        for k in j..p {
            out[t] = if k == 0 { u.iter().sum::<f64>() } else { dot(&u, col(k)) };
            t += 1;
        }
    }
}

/// The information matrix and the score from the added block partials.
pub(crate) fn information_from(p: usize, total: &[f64]) -> (DMatrix<f64>, DVector<f64>) {
    let tri = p * (p + 1) / 2;
    let mut h = DMatrix::zeros(p, p);
    let mut t = 0;
    for j in 0..p {
        for k in j..p {
            h[(j, k)] = total[t];
            h[(k, j)] = total[t];
            t += 1;
        }
    }
    (h, DVector::from_column_slice(&total[tri..tri + p]))
}

/// X' diag(c) X (p x p, symmetric) and X' d for the design [1, cols] with the row
/// weights (c_i, d_i) = `cd(i)`.
pub(crate) fn information_and_score(
    cols: &[&[f64]],
    n: usize,
    cd: impl Fn(usize) -> (f64, f64) + Sync,
) -> (DMatrix<f64>, DVector<f64>) {
    let p = cols.len() + 1;
    let total = reduce_blocks(n, information_width(p), |a, b, out| {
        let m = b - a;
        let (mut c, mut d) = (vec![0.0; m], vec![0.0; m]);
        for i in a..b {
            (c[i - a], d[i - a]) = cd(i);
        }
        information_block(cols, a, &c, &d, out);
    });
    information_from(p, &total)
}

/// X' d for the design [1, cols], in blocks.
pub(crate) fn cross(cols: &[&[f64]], n: usize, d: &[f64]) -> DVector<f64> {
    let p = cols.len() + 1;
    let total = reduce_blocks(n, p, |a, b, out| {
        out[0] = d[a..b].iter().sum::<f64>();
        for (j, c) in cols.iter().enumerate() {
            out[j + 1] = dot(&d[a..b], &c[a..b]);
        }
    });
    DVector::from_vec(total)
}

/// A symmetric positive-definite matrix factored after scaling its diagonal to 1
/// (Jacobi equilibration: the scaled matrix's condition is that of the correlations of
/// the weighted columns, not of their units). `None` when it is not positive definite.
pub(crate) struct ScaledCholesky {
    scale: DVector<f64>,
    chol: nalgebra::linalg::Cholesky<f64, nalgebra::Dyn>,
}

impl ScaledCholesky {
    pub(crate) fn new(h: &DMatrix<f64>) -> Option<ScaledCholesky> {
        let p = h.nrows();
        let mut scale = DVector::zeros(p);
        for j in 0..p {
            let d = h[(j, j)];
            if !(d > 0.0 && d.is_finite()) {
                return None;
            }
            scale[j] = 1.0 / d.sqrt();
        }
        let hs = DMatrix::from_fn(p, p, |i, j| h[(i, j)] * scale[i] * scale[j]);
        let chol = hs.cholesky()?;
        Some(ScaledCholesky { scale, chol })
    }

    /// The diagonal of the scaled factor, squared: for a Gram matrix X'X, the share of
    /// each column's squared norm left after projecting it on the columns before it
    /// (QR's (R_jj / ||x_j||)^2).
    pub(crate) fn pivots(&self) -> Vec<f64> {
        let l = self.chol.l_dirty();
        (0..self.scale.len()).map(|j| l[(j, j)] * l[(j, j)]).collect()
    }

    /// H^-1 g.
    pub(crate) fn solve(&self, g: &DVector<f64>) -> DVector<f64> {
        let gs = g.component_mul(&self.scale);
        self.chol.solve(&gs).component_mul(&self.scale)
    }

    /// The diagonal of H^-1.
    pub(crate) fn inverse_diagonal(&self) -> Vec<f64> {
        let inv = self.chol.inverse();
        (0..self.scale.len()).map(|j| inv[(j, j)] * self.scale[j] * self.scale[j]).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The blocked sums equal the plain ones (a hand-checkable case) and do not depend
    /// on the number of threads (a table large enough to be summed in parallel).
    #[test]
    fn blocked_sums_are_the_plain_sums_and_thread_independent() {
        let n = 3 * PARALLEL_ROWS + 17;
        let x: Vec<f64> = (0..n).map(|i| ((i * 37 % 101) as f64 - 50.0) / 7.0).collect();
        let z: Vec<f64> = (0..n).map(|i| ((i * 13 % 29) as f64) / 3.0).collect();
        let cols = [&x[..], &z[..]];
        let cd = |i: usize| (1.0 + (i % 3) as f64, x[i] - 0.5);
        let (h, g) = information_and_score(&cols, n, cd);
        let mut hp = [[0.0f64; 3]; 3];
        let mut gp = [0.0f64; 3];
        for i in 0..n {
            let r = [1.0, x[i], z[i]];
            let (c, d) = cd(i);
            for j in 0..3 {
                gp[j] += d * r[j];
                for k in 0..3 {
                    hp[j][k] += c * r[j] * r[k];
                }
            }
        }
        for j in 0..3 {
            assert!((g[j] - gp[j]).abs() <= 1e-9 * gp[j].abs().max(1.0), "{j}");
            for k in 0..3 {
                assert!((h[(j, k)] - hp[j][k]).abs() <= 1e-9 * hp[j][k].abs().max(1.0), "{j} {k}");
            }
        }
        let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
        let (h1, g1) = one.install(|| information_and_score(&cols, n, cd));
        assert_eq!((h1, g1), (h, g));
    }

    /// The scaled factor solves a badly scaled system (columns in m and in um) and its
    /// pivots are QR's (R_jj / ||x_j||)^2: 1 for the first column, the sine squared of
    /// the angle for a second column.
    #[test]
    fn scaled_cholesky_solves_and_gives_the_pivots() {
        let h = DMatrix::from_row_slice(2, 2, &[4.0, 2e6, 2e6, 4e12]);
        let c = ScaledCholesky::new(&h).unwrap();
        let x = c.solve(&DVector::from_column_slice(&[1.0, 1e6]));
        let back = &h * &x;
        assert!((back[0] - 1.0).abs() < 1e-12 && (back[1] - 1e6).abs() < 1e-6, "{back}");
        // Columns (1, 0) and (1, 1): the angle is 45 degrees, sin^2 = 1/2.
        let g = DMatrix::from_row_slice(2, 2, &[1.0, 1.0, 1.0, 2.0]);
        let piv = ScaledCholesky::new(&g).unwrap().pivots();
        assert!((piv[0] - 1.0).abs() < 1e-15 && (piv[1] - 0.5).abs() < 1e-15, "{piv:?}");
        let d = ScaledCholesky::new(&g).unwrap().inverse_diagonal();
        assert!((d[0] - 2.0).abs() < 1e-12 && (d[1] - 1.0).abs() < 1e-12, "{d:?}");
        assert!(ScaledCholesky::new(&DMatrix::from_row_slice(2, 2, &[1.0, 1.0, 1.0, 1.0])).is_none());
    }
}
