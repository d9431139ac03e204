//! Separation in logistic regression, by its definition (Albert and Anderson 1984): the
//! data are separated when a direction beta != 0 exists with s_i x_i' beta >= 0 for
//! every row (s_i = 2 y_i - 1), along which the log-likelihood increases without bound;
//! complete when all inequalities can be strict, quasi-complete otherwise. Decided by
//! the linear program of Konis (2007, as in R's `detectseparation`):
//! maximise sum_i s_i x_i' beta subject to s_i x_i' beta >= 0 and -1 <= beta_j <= 1; the
//! optimum is positive exactly when the data are separated (the design has full rank),
//! and the optimal beta names the separating predictors. Solved by a simplex
//! with Bland's rule (no cycling on the degenerate zero right-hand sides) on the condensed
//! tableau, whose memory grows with the rows times the predictors.

use nalgebra::DMatrix;

/// A separation found by the linear program.
#[derive(Debug, Clone, PartialEq)]
pub struct Separation {
    /// `complete` or `quasi-complete`.
    pub kind: &'static str,
    /// Indices of the design columns (0 = intercept) with a non-zero separating direction.
    pub columns: Vec<usize>,
    /// Rows on the separating hyperplane (s_i x_i' beta = 0).
    pub rows_on_boundary: usize,
}

/// Maximises c'z subject to A z <= b, z >= 0, b >= 0, by the simplex method with
/// Bland's rule on the condensed (Tucker) tableau: only the non-basic columns are
/// stored, so a problem of m constraints in n variables takes (m + 1) (n + 1) numbers
/// (a 10^6-row design with a handful of predictors fits in memory; a full tableau with
/// its m slack columns would take m^2). Each pivot performs the same floating-point
/// operations as the full tableau on the columns it keeps, and the entering variable is
/// the lowest-index non-basic one with a negative reduced cost, as Bland's rule over the
/// full tableau (basic variables have zero reduced cost). Returns (optimum, z), or None
/// if unbounded or the iteration limit is reached.
fn simplex_max(a: &[Vec<f64>], b: &[f64], c: &[f64]) -> Option<(f64, Vec<f64>)> {
    let (m, n) = (a.len(), c.len());
    let cols = n + 1;
    // Rows 0..m: x_basic[i] = t[i][n] - sum_j t[i][j] x_nonbasic[j]; row m: -c (objective).
    let mut t = vec![0.0; (m + 1) * cols];
    for i in 0..m {
        t[i * cols..i * cols + n].copy_from_slice(&a[i]);
        t[i * cols + n] = b[i];
    }
    for j in 0..n {
        t[m * cols + j] = -c[j];
    }
    // Variables 0..n are the unknowns, n..n + m the slacks.
    let mut basis: Vec<usize> = (n..n + m).collect();
    let mut nonbasic: Vec<usize> = (0..n).collect();
    let eps = 1e-11;
    for _ in 0..50_000 {
        // Entering: the lowest variable index with a negative reduced cost (Bland).
        let entering = (0..n).filter(|&j| t[m * cols + j] < -eps).min_by_key(|&j| nonbasic[j]);
        let Some(e) = entering else {
            let mut z = vec![0.0; n];
            for (i, &bv) in basis.iter().enumerate() {
                if bv < n {
                    z[bv] = t[i * cols + n];
                }
            }
            return Some((t[m * cols + n], z));
        };
        // Leaving: minimum ratio, ties broken by the lowest basic index (Bland).
        let mut leave: Option<(usize, f64)> = None;
        for i in 0..m {
            let aie = t[i * cols + e];
            if aie > eps {
                let r = t[i * cols + n] / aie;
                match leave {
                    None => leave = Some((i, r)),
                    Some((li, lr)) => {
                        if r < lr - 1e-14 || (r <= lr + 1e-14 && basis[i] < basis[li]) {
                            leave = Some((i, r));
                        }
                    }
                }
            }
        }
        let (r, _) = leave?;
        let piv = t[r * cols + e];
        // The pivot row, normalised; column e then holds the leaving variable, whose
        // full-tableau column was the unit vector of row r.
        for j in 0..cols {
            t[r * cols + j] /= piv;
        }
        t[r * cols + e] = 1.0 / piv;
        for i in 0..=m {
            if i != r {
                let f = t[i * cols + e];
                if f != 0.0 {
                    for j in 0..cols {
                        if j != e {
                            t[i * cols + j] -= f * t[r * cols + j];
                        }
                    }
                    t[i * cols + e] = 0.0 - f * t[r * cols + e];
                }
            }
        }
        std::mem::swap(&mut basis[r], &mut nonbasic[e]);
    }
    None
}

/// Tests the design `x` (rows, with the intercept column) and the 0/1 response `y`
/// for separation (module docs). None: the maximum-likelihood estimate exists.
pub fn detect_separation(x: &DMatrix<f64>, y: &[f64]) -> Option<Separation> {
    // Column-major storage: column j is one contiguous run of the rows.
    let n = x.nrows();
    let cols: Vec<&[f64]> = (0..x.ncols()).map(|j| &x.as_slice()[j * n..(j + 1) * n]).collect();
    separation_of(&cols, y)
}

/// [`detect_separation`] of the design [1, columns...] without building it (the
/// logistic fit's columns; the same numbers and the same answer).
pub fn detect_separation_columns(columns: &[&[f64]], y: &[f64]) -> Option<Separation> {
    let ones = vec![1.0; y.len()];
    let mut cols: Vec<&[f64]> = vec![&ones];
    cols.extend_from_slice(columns);
    separation_of(&cols, y)
}

/// The test on the design's columns `cols` (the intercept's among them).
fn separation_of(cols: &[&[f64]], y: &[f64]) -> Option<Separation> {
    let (n, p) = (y.len(), cols.len());
    // Column scaling keeps the unit box meaningful for predictors of any magnitude.
    let scale: Vec<f64> = cols.iter().map(|c| c.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-300)).collect();
    // The rows s_i x_i / scale, one flat n x p array (a 10^6-row design: 8 p bytes a row).
    let mut flat = vec![0.0; n * p];
    for i in 0..n {
        let s = if y[i] == 1.0 { 1.0 } else { -1.0 };
        for j in 0..p {
            flat[i * p + j] = s * cols[j][i] / scale[j];
        }
    }
    let v: Vec<&[f64]> = (0..n).map(|i| &flat[i * p..(i + 1) * p]).collect();
    // z = [beta+, beta-]; rows: -v_i (beta+ - beta-) <= 0; beta+_j <= 1; beta-_j <= 1.
    // A row repeated exactly (the same s_i x_i) repeats its constraint: one copy is kept
    // (the feasible set and the objective, which counts every row, are unchanged).
    // Duplicates found by sorting row indices on the rows' bits (no copy of a row); the
    // first occurrence of each row is kept, in the original order.
    let bits = |i: usize| v[i].iter().map(|x| x.to_bits());
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| bits(a).cmp(bits(b)).then(a.cmp(&b)));
    let mut firsts: Vec<usize> = Vec::new();
    for (k, &i) in order.iter().enumerate() {
        if k == 0 || !bits(order[k - 1]).eq(bits(i)) {
            firsts.push(i);
        }
    }
    drop(order);
    firsts.sort_unstable();
    let distinct: Vec<&[f64]> = firsts.iter().map(|&i| v[i]).collect();
    let mut a = Vec::with_capacity(distinct.len() + 2 * p);
    let mut b = Vec::with_capacity(distinct.len() + 2 * p);
    for vi in &distinct {
        let mut row: Vec<f64> = vi.iter().map(|x| -x).collect();
        row.extend(vi.iter().cloned());
        a.push(row);
        b.push(0.0);
    }
    for j in 0..2 * p {
        let mut row = vec![0.0; 2 * p];
        row[j] = 1.0;
        a.push(row);
        b.push(1.0);
    }
    let mut c: Vec<f64> = (0..p).map(|j| v.iter().map(|vi| vi[j]).sum()).collect();
    c.extend((0..p).map(|j| -v.iter().map(|vi| vi[j]).sum::<f64>()));
    let (opt, z) = simplex_max(&a, &b, &c)?;
    let tol = 1e-7 * n as f64;
    if opt <= tol {
        return None;
    }
    let beta: Vec<f64> = (0..p).map(|j| z[j] - z[p + j]).collect();
    // Complete or quasi-complete: maximise the smallest margin t (s_i x_i' beta >= t,
    // -1 <= beta <= 1, t <= 1); complete exactly when t > 0.
    let m = distinct.len();
    let mut a2: Vec<Vec<f64>> = a.iter().map(|r| r.iter().cloned().chain([0.0]).collect()).collect();
    for r in a2.iter_mut().take(m) {
        r[2 * p] = 1.0;
    }
    let mut t_row = vec![0.0; 2 * p + 1];
    t_row[2 * p] = 1.0;
    a2.push(t_row);
    let mut b2 = b.clone();
    b2.push(1.0);
    let mut c2 = vec![0.0; 2 * p + 1];
    c2[2 * p] = 1.0;
    let strict = simplex_max(&a2, &b2, &c2).filter(|(t, _)| *t > 1e-9);
    let (beta, kind) = match strict {
        Some((_, z2)) => ((0..p).map(|j| z2[j] - z2[p + j]).collect::<Vec<f64>>(), "complete"),
        None => (beta, "quasi-complete"),
    };
    let margin = |vi: &[f64]| vi.iter().zip(&beta).map(|(a, b)| a * b).sum::<f64>();
    let on = if kind == "complete" { 0 } else { v.iter().filter(|vi| margin(vi).abs() <= 1e-9).count() };
    let columns = (0..p).filter(|&j| beta[j].abs() > 1e-9).collect();
    Some(Separation { kind, columns, rows_on_boundary: on })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn design(x: &[f64]) -> DMatrix<f64> {
        DMatrix::from_fn(x.len(), 2, |i, j| if j == 0 { 1.0 } else { x[i] })
    }

    #[test]
    fn complete_quasi_and_overlap() {
        let x: Vec<f64> = (0..20).map(|i| i as f64).collect();
        let y: Vec<f64> = x.iter().map(|v| if *v >= 10.0 { 1.0 } else { 0.0 }).collect();
        let s = detect_separation(&design(&x), &y).unwrap();
        assert_eq!(s.kind, "complete");
        assert!(s.columns.contains(&1));
        // Quasi-complete: one tied point of each class at x = 10.
        let mut x2 = x.clone();
        x2.push(10.0);
        let mut y2: Vec<f64> = x.iter().map(|v| if *v > 10.0 { 1.0 } else { 0.0 }).collect();
        y2.push(1.0);
        let s = detect_separation(&design(&x2), &y2).unwrap();
        assert_eq!(s.kind, "quasi-complete");
        assert!(s.rows_on_boundary >= 2);
        // Overlap of a single pair: the MLE exists.
        let mut y3 = y.clone();
        y3[9] = 1.0;
        y3[10] = 0.0;
        assert!(detect_separation(&design(&x), &y3).is_none());
    }

    /// The column form gives the design form's answer, and repeated rows (kept once in
    /// the LP, first occurrences in order) do not change it.
    #[test]
    fn columns_and_repeats_give_the_same_answer() {
        let x: Vec<f64> = (0..20).map(|i| i as f64).collect();
        let mut x2 = x.clone();
        x2.push(10.0);
        let mut y2: Vec<f64> = x.iter().map(|v| if *v > 10.0 { 1.0 } else { 0.0 }).collect();
        y2.push(1.0);
        let d = detect_separation(&design(&x2), &y2);
        assert_eq!(detect_separation_columns(&[&x2], &y2), d);
        let (xr, yr): (Vec<f64>, Vec<f64>) = x2.iter().chain(&x2).copied().zip(y2.iter().chain(&y2).copied()).unzip();
        let r = detect_separation_columns(&[&xr], &yr).unwrap();
        let d = d.unwrap();
        assert_eq!((r.kind, &r.columns), (d.kind, &d.columns));
        assert_eq!(r.rows_on_boundary, 2 * d.rows_on_boundary);
    }
}
