//! Latin hypercube sampling (McKay, Beckman and Conover 1979) and the Iman-Conover (1982)
//! rank restructuring that removes spurious correlation between its columns.

use nalgebra::DMatrix;
use rand::{Rng, RngExt};
use statrs::distribution::{ContinuousCDF, Normal};

/// `k` columns of `n` probabilities: column j is (pi_j(i) + U_ij) / n with an
/// independent random permutation pi_j and U_ij uniform on [0, 1), so each of the n
/// equiprobable strata of every dimension holds exactly one sample.
pub fn latin_hypercube<R: Rng + ?Sized>(n: usize, k: usize, rng: &mut R) -> Vec<Vec<f64>> {
    (0..k)
        .map(|_| {
            let mut perm: Vec<usize> = (0..n).collect();
            // Fisher-Yates.
            for i in (1..n).rev() {
                let j = rng.random_range(0..=i);
                perm.swap(i, j);
            }
            perm.iter().map(|&p| (p as f64 + rng.random::<f64>()) / n as f64).collect()
        })
        .collect()
}

/// 0-based ranks of `x` (ties broken by index).
fn ranks(x: &[f64]) -> Vec<usize> {
    let mut idx: Vec<usize> = (0..x.len()).collect();
    idx.sort_by(|&a, &b| x[a].total_cmp(&x[b]).then(a.cmp(&b)));
    let mut r = vec![0; x.len()];
    for (rank, &i) in idx.iter().enumerate() {
        r[i] = rank;
    }
    r
}

fn pearson(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len() as f64;
    let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        sab += (x - ma) * (y - mb);
        saa += (x - ma) * (x - ma);
        sbb += (y - mb) * (y - mb);
    }
    if saa == 0.0 || sbb == 0.0 { 0.0 } else { sab / (saa * sbb).sqrt() }
}

/// Largest absolute Spearman rank correlation between two different columns.
pub fn max_abs_rank_correlation(cols: &[Vec<f64>]) -> f64 {
    let r: Vec<Vec<f64>> = cols.iter().map(|c| ranks(c).into_iter().map(|v| v as f64).collect()).collect();
    let mut m = 0.0f64;
    for i in 0..r.len() {
        for j in i + 1..r.len() {
            m = m.max(pearson(&r[i], &r[j]).abs());
        }
    }
    m
}

/// Reorders each column (keeping its values, so the LHS strata are untouched) so that the
/// rank correlation matrix approaches the identity: van der Waerden scores of the current
/// ranks are decorrelated with the inverse Cholesky factor of their correlation matrix
/// and the columns take the ranks of the decorrelated scores (Iman and Conover 1982).
/// Repeated a few times while it improves. Returns the largest |rank correlation| after.
pub fn iman_conover(cols: &mut [Vec<f64>]) -> f64 {
    let k = cols.len();
    if k < 2 || cols[0].len() < k + 2 {
        return max_abs_rank_correlation(cols);
    }
    let n = cols[0].len();
    let normal = Normal::standard();
    let mut best = max_abs_rank_correlation(cols);
    for _ in 0..6 {
        let mut s = DMatrix::<f64>::zeros(n, k);
        for (j, c) in cols.iter().enumerate() {
            for (i, r) in ranks(c).into_iter().enumerate() {
                s[(i, j)] = normal.inverse_cdf((r as f64 + 1.0) / (n as f64 + 1.0));
            }
        }
        let mut e = DMatrix::<f64>::identity(k, k);
        for a in 0..k {
            for b in a + 1..k {
                let v = pearson(s.column(a).as_slice(), s.column(b).as_slice());
                e[(a, b)] = v;
                e[(b, a)] = v;
            }
        }
        let Some(ch) = e.cholesky() else { break };
        let Some(linv) = ch.l().try_inverse() else { break };
        let t = &s * linv.transpose();
        let mut trial: Vec<Vec<f64>> = cols.to_vec();
        for j in 0..k {
            let target = ranks(t.column(j).as_slice());
            let mut sorted = cols[j].clone();
            sorted.sort_by(f64::total_cmp);
            for i in 0..n {
                trial[j][i] = sorted[target[i]];
            }
        }
        let m = max_abs_rank_correlation(&trial);
        if m < best {
            best = m;
            cols.clone_from_slice(&trial);
        } else {
            break;
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn one_sample_per_stratum() {
        let mut rng = rand::rngs::StdRng::seed_from_u64(7);
        let cols = latin_hypercube(50, 4, &mut rng);
        for c in &cols {
            let mut strata: Vec<usize> = c.iter().map(|u| (u * 50.0).floor() as usize).collect();
            strata.sort();
            assert_eq!(strata, (0..50).collect::<Vec<_>>());
        }
    }

    #[test]
    fn iman_conover_reduces_correlation_and_keeps_strata() {
        let mut rng = rand::rngs::StdRng::seed_from_u64(11);
        let mut cols = latin_hypercube(320, 12, &mut rng);
        let before = max_abs_rank_correlation(&cols);
        let mut sorted_before: Vec<Vec<f64>> = cols.clone();
        sorted_before.iter_mut().for_each(|c| c.sort_by(f64::total_cmp));
        let after = iman_conover(&mut cols);
        assert!(after < before / 3.0, "before {before}, after {after}");
        for (c, s) in cols.iter().zip(&sorted_before) {
            let mut c = c.clone();
            c.sort_by(f64::total_cmp);
            assert_eq!(&c, s);
        }
    }
}
