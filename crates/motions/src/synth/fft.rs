//! Radix-2 complex FFT for linear convolution, in split (re, im) arrays.
//!
//! Hand-written rather than taken from a crate so that its arithmetic is the same on
//! every CPU: no run-time choice of SIMD code paths and no FMA, hence bit-identical
//! synthetic motions everywhere (a study's summary is checked exactly). Convolution
//! needs no bit-reversal: the forward transform is decimation in frequency (natural
//! order in, bit-reversed out), the product is taken in that order, and the inverse is
//! decimation in time (bit-reversed in, natural out); Cooley and Tukey (1965),
//! Gentleman and Sande (1966).

/// Twiddle factors of one transform size: for each stage of half-length h, the h
/// factors e^(-2 pi i j / (2 h)), j = 0..h, stored one stage after another.
#[derive(Debug, Clone)]
pub(crate) struct Fft {
    n: usize,
    tw_re: Vec<f64>,
    tw_im: Vec<f64>,
}

impl Fft {
    /// A transform of `n` points (a power of two, at least 2).
    pub(crate) fn new(n: usize) -> Fft {
        assert!(n.is_power_of_two() && n >= 2, "FFT size {n} is not a power of two >= 2");
        let mut tw_re = Vec::with_capacity(n);
        let mut tw_im = Vec::with_capacity(n);
        let mut h = 1;
        while h < n {
            for j in 0..h {
                // e^(-i pi / 2) = -i exactly, so the special-cased first and last passes
                // (which multiply by -i and i as swaps) round as the general ones would.
                let (s, c) =
                    if 2 * j == h { (-1.0, 0.0) } else { (-std::f64::consts::PI * j as f64 / h as f64).sin_cos() };
                tw_re.push(c);
                tw_im.push(s);
            }
            h *= 2;
        }
        Fft { n, tw_re, tw_im }
    }

    /// The transform size.
    pub(crate) fn len(&self) -> usize {
        self.n
    }

    /// Stage twiddles of half-length `h` (offset h - 1 in the table).
    fn stage(&self, h: usize) -> (&[f64], &[f64]) {
        (&self.tw_re[h - 1..2 * h - 1], &self.tw_im[h - 1..2 * h - 1])
    }

    /// Forward transform in place, output in bit-reversed order.
    ///
    /// Two radix-2 stages (half-lengths h and h / 2) per pass over the data: the same
    /// operations in the same order as one stage per pass, with half the memory traffic.
    #[inline(always)]
    pub(crate) fn forward_bitrev(&self, re: &mut [f64], im: &mut [f64]) {
        debug_assert!(re.len() == self.n && im.len() == self.n);
        let mut h = self.n / 2;
        while h >= 4 {
            let q = h / 2;
            let (w1r, w1i) = self.stage(h);
            let (w2r, w2i) = self.stage(q);
            let (w1r, w1r_hi) = w1r.split_at(q);
            let (w1i, w1i_hi) = w1i.split_at(q);
            for (br, bi) in re.chunks_exact_mut(2 * h).zip(im.chunks_exact_mut(2 * h)) {
                let (a_r, rest_r) = br.split_at_mut(q);
                let (b_r, rest_r) = rest_r.split_at_mut(q);
                let (c_r, d_r) = rest_r.split_at_mut(q);
                let (a_i, rest_i) = bi.split_at_mut(q);
                let (b_i, rest_i) = rest_i.split_at_mut(q);
                let (c_i, d_i) = rest_i.split_at_mut(q);
                // Equal lengths stated once, so the loop has no bounds checks and vectorises.
                let (b_r, c_r, d_r, a_i, b_i, c_i, d_i) = (
                    &mut b_r[..q],
                    &mut c_r[..q],
                    &mut d_r[..q],
                    &mut a_i[..q],
                    &mut b_i[..q],
                    &mut c_i[..q],
                    &mut d_i[..q],
                );
                let (w1r, w1i, w1r_hi, w1i_hi, w2r, w2i) =
                    (&w1r[..q], &w1i[..q], &w1r_hi[..q], &w1i_hi[..q], &w2r[..q], &w2i[..q]);
                for j in 0..q {
                    // Stage h: the pairs (a, c) with w1[j] and (b, d) with w1[j + q].
                    let (xr, xi, yr, yi) = (a_r[j], a_i[j], c_r[j], c_i[j]);
                    let (s0r, s0i) = (xr + yr, xi + yi);
                    let (dr, di) = (xr - yr, xi - yi);
                    let (t0r, t0i) = (dr * w1r[j] - di * w1i[j], dr * w1i[j] + di * w1r[j]);
                    let (xr, xi, yr, yi) = (b_r[j], b_i[j], d_r[j], d_i[j]);
                    let (s1r, s1i) = (xr + yr, xi + yi);
                    let (dr, di) = (xr - yr, xi - yi);
                    let (t1r, t1i) = (dr * w1r_hi[j] - di * w1i_hi[j], dr * w1i_hi[j] + di * w1r_hi[j]);
                    // Stage q: the pairs (s0, s1) and (t0, t1) with w2[j].
                    a_r[j] = s0r + s1r;
                    a_i[j] = s0i + s1i;
                    let (dr, di) = (s0r - s1r, s0i - s1i);
                    b_r[j] = dr * w2r[j] - di * w2i[j];
                    b_i[j] = dr * w2i[j] + di * w2r[j];
                    c_r[j] = t0r + t1r;
                    c_i[j] = t0i + t1i;
                    let (dr, di) = (t0r - t1r, t0i - t1i);
                    d_r[j] = dr * w2r[j] - di * w2i[j];
                    d_i[j] = dr * w2i[j] + di * w2r[j];
                }
            }
            h /= 4;
        }
        if h == 2 {
            // The stages h = 2 (twiddles 1 and -i) and h = 1 (twiddle 1) on blocks of four.
            for (br, bi) in re.chunks_exact_mut(4).zip(im.chunks_exact_mut(4)) {
                let (s0r, s0i) = (br[0] + br[2], bi[0] + bi[2]);
                let (t0r, t0i) = (br[0] - br[2], bi[0] - bi[2]);
                let (s1r, s1i) = (br[1] + br[3], bi[1] + bi[3]);
                let (t1r, t1i) = (bi[1] - bi[3], br[3] - br[1]);
                (br[0], bi[0], br[1], bi[1]) = (s0r + s1r, s0i + s1i, s0r - s1r, s0i - s1i);
                (br[2], bi[2], br[3], bi[3]) = (t0r + t1r, t0i + t1i, t0r - t1r, t0i - t1i);
            }
        } else if h == 1 {
            for (br, bi) in re.chunks_exact_mut(2).zip(im.chunks_exact_mut(2)) {
                let (xr, xi, yr, yi) = (br[0], bi[0], br[1], bi[1]);
                (br[0], bi[0], br[1], bi[1]) = (xr + yr, xi + yi, xr - yr, xi - yi);
            }
        }
    }

    /// Inverse transform in place of a bit-reversed spectrum, output in natural order
    /// and divided by n.
    #[inline(always)]
    pub(crate) fn inverse_from_bitrev(&self, re: &mut [f64], im: &mut [f64]) {
        debug_assert!(re.len() == self.n && im.len() == self.n);
        // The conjugate-twiddle butterfly: (x, y) -> (x + y w*, x - y w*).
        #[inline(always)]
        fn bfly(xr: f64, xi: f64, yr: f64, yi: f64, wr: f64, wi: f64) -> (f64, f64, f64, f64) {
            let (tr, ti) = (yr * wr + yi * wi, yi * wr - yr * wi);
            (xr + tr, xi + ti, xr - tr, xi - ti)
        }
        let mut h = 1;
        if self.n >= 4 {
            // The stages h = 1 (twiddle 1) and h = 2 (twiddles 1 and i, conjugated) on
            // blocks of four.
            for (br, bi) in re.chunks_exact_mut(4).zip(im.chunks_exact_mut(4)) {
                let (p0r, p0i, p1r, p1i) = (br[0] + br[1], bi[0] + bi[1], br[0] - br[1], bi[0] - bi[1]);
                let (p2r, p2i, p3r, p3i) = (br[2] + br[3], bi[2] + bi[3], br[2] - br[3], bi[2] - bi[3]);
                // p3 times conj(-i) = i: (-p3i, p3r).
                (br[0], bi[0], br[2], bi[2]) = (p0r + p2r, p0i + p2i, p0r - p2r, p0i - p2i);
                (br[1], bi[1], br[3], bi[3]) = (p1r - p3i, p1i + p3r, p1r + p3i, p1i - p3r);
            }
            h = 4;
        }
        // Two stages (h and 2 h) per pass, as in the forward transform.
        while 4 * h <= self.n {
            let (w1r, w1i) = self.stage(h);
            let (w2r, w2i) = self.stage(2 * h);
            let (w2r, w2r_hi) = w2r.split_at(h);
            let (w2i, w2i_hi) = w2i.split_at(h);
            for (br, bi) in re.chunks_exact_mut(4 * h).zip(im.chunks_exact_mut(4 * h)) {
                let (a_r, rest_r) = br.split_at_mut(h);
                let (b_r, rest_r) = rest_r.split_at_mut(h);
                let (c_r, d_r) = rest_r.split_at_mut(h);
                let (a_i, rest_i) = bi.split_at_mut(h);
                let (b_i, rest_i) = rest_i.split_at_mut(h);
                let (c_i, d_i) = rest_i.split_at_mut(h);
                let (b_r, c_r, d_r, a_i, b_i, c_i, d_i) = (
                    &mut b_r[..h],
                    &mut c_r[..h],
                    &mut d_r[..h],
                    &mut a_i[..h],
                    &mut b_i[..h],
                    &mut c_i[..h],
                    &mut d_i[..h],
                );
                let (w1r, w1i, w2r, w2i, w2r_hi, w2i_hi) =
                    (&w1r[..h], &w1i[..h], &w2r[..h], &w2i[..h], &w2r_hi[..h], &w2i_hi[..h]);
                for j in 0..h {
                    // Stage h: (a, b) and (c, d) with w1[j].
                    let (p0r, p0i, p1r, p1i) = bfly(a_r[j], a_i[j], b_r[j], b_i[j], w1r[j], w1i[j]);
                    let (p2r, p2i, p3r, p3i) = bfly(c_r[j], c_i[j], d_r[j], d_i[j], w1r[j], w1i[j]);
                    // Stage 2 h: (p0, p2) with w2[j], (p1, p3) with w2[j + h].
                    (a_r[j], a_i[j], c_r[j], c_i[j]) = bfly(p0r, p0i, p2r, p2i, w2r[j], w2i[j]);
                    (b_r[j], b_i[j], d_r[j], d_i[j]) = bfly(p1r, p1i, p3r, p3i, w2r_hi[j], w2i_hi[j]);
                }
            }
            h *= 4;
        }
        if 2 * h == self.n {
            let (wr, wi) = self.stage(h);
            let (a_r, c_r) = re.split_at_mut(h);
            let (a_i, c_i) = im.split_at_mut(h);
            for j in 0..h {
                (a_r[j], a_i[j], c_r[j], c_i[j]) = bfly(a_r[j], a_i[j], c_r[j], c_i[j], wr[j], wi[j]);
            }
        }
        let s = 1.0 / self.n as f64;
        re.iter_mut().for_each(|v| *v *= s);
        im.iter_mut().for_each(|v| *v *= s);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Convolution through the transform against the direct sum.
    #[test]
    fn convolution_equals_the_direct_sum() {
        // An even and an odd number of stages (the last one unpaired).
        for n in [64, 128] {
            convolution_of_size(n);
        }
    }

    fn convolution_of_size(n: usize) {
        let f = Fft::new(n);
        assert_eq!(f.len(), n);
        let a: Vec<(f64, f64)> = (0..20).map(|i| ((i as f64 * 0.7).sin(), (i as f64 * 1.3).cos())).collect();
        let b: Vec<(f64, f64)> = (0..30).map(|i| ((i as f64 * 0.3).cos(), -(i as f64 * 0.9).sin())).collect();
        let mut ar = vec![0.0; n];
        let mut ai = vec![0.0; n];
        let mut br = vec![0.0; n];
        let mut bi = vec![0.0; n];
        for (i, &(x, y)) in a.iter().enumerate() {
            (ar[i], ai[i]) = (x, y);
        }
        for (i, &(x, y)) in b.iter().enumerate() {
            (br[i], bi[i]) = (x, y);
        }
        f.forward_bitrev(&mut ar, &mut ai);
        f.forward_bitrev(&mut br, &mut bi);
        for k in 0..n {
            let (x, y) = (ar[k] * br[k] - ai[k] * bi[k], ar[k] * bi[k] + ai[k] * br[k]);
            (ar[k], ai[k]) = (x, y);
        }
        f.inverse_from_bitrev(&mut ar, &mut ai);
        for k in 0..a.len() + b.len() - 1 {
            let (mut x, mut y) = (0.0, 0.0);
            for (i, &(p, q)) in a.iter().enumerate() {
                if let Some(&(r, s)) = k.checked_sub(i).and_then(|j| b.get(j)) {
                    x += p * r - q * s;
                    y += p * s + q * r;
                }
            }
            assert!((ar[k] - x).abs() < 1e-12 && (ai[k] - y).abs() < 1e-12, "lag {k}: {} {} vs {x} {y}", ar[k], ai[k]);
        }
        // Beyond the linear convolution the padded transform holds zeros.
        for k in a.len() + b.len() - 1..n {
            assert!(ar[k].abs() < 1e-12 && ai[k].abs() < 1e-12);
        }
    }

    /// Every size from 2 to 512 against the naive DFT (the output in bit-reversed
    /// order), and the inverse back to the input.
    #[test]
    fn transforms_equal_the_naive_dft_at_every_size() {
        let mut n = 2;
        while n <= 512 {
            let f = Fft::new(n);
            let x: Vec<(f64, f64)> = (0..n).map(|i| ((i as f64 * 0.61).sin(), (i as f64 * 0.23 + 1.0).cos())).collect();
            let (mut re, mut im): (Vec<f64>, Vec<f64>) = x.iter().copied().unzip();
            f.forward_bitrev(&mut re, &mut im);
            let bits = n.trailing_zeros();
            for k in 0..n {
                let kk = k.reverse_bits() >> (usize::BITS - bits);
                let (mut xr, mut xi) = (0.0, 0.0);
                for (j, &(a, b)) in x.iter().enumerate() {
                    let (s, c) = (-2.0 * std::f64::consts::PI * (j * kk % n) as f64 / n as f64).sin_cos();
                    xr += a * c - b * s;
                    xi += a * s + b * c;
                }
                assert!((re[k] - xr).abs() < 1e-11 && (im[k] - xi).abs() < 1e-11, "n {n}, bin {kk}");
            }
            f.inverse_from_bitrev(&mut re, &mut im);
            for (j, &(a, b)) in x.iter().enumerate() {
                assert!((re[j] - a).abs() < 1e-13 && (im[j] - b).abs() < 1e-13, "n {n}, sample {j}");
            }
            n *= 2;
        }
    }

    /// The forward transform of a unit impulse at 1 is the twiddle row (in bit-reversed
    /// order): |X_k| = 1 everywhere, and sum X_k = 0.
    #[test]
    fn forward_transform_of_a_shifted_impulse() {
        let n = 16;
        let f = Fft::new(n);
        let mut re = vec![0.0; n];
        let mut im = vec![0.0; n];
        re[1] = 1.0;
        f.forward_bitrev(&mut re, &mut im);
        for k in 0..n {
            assert!(((re[k] * re[k] + im[k] * im[k]).sqrt() - 1.0).abs() < 1e-14);
        }
        assert!(re.iter().sum::<f64>().abs() < 1e-13 && im.iter().sum::<f64>().abs() < 1e-13);
    }
}
