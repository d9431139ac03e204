//! The modulated, filtered white-noise process shared by both stochastic models, and
//! the high-pass filter that brings velocity and displacement back to rest.
//!
//! Rezaeian and Der Kiureghian (2008, 2010), Eq. (3) of the 2010 paper:
//!
//! ```text
//! x(t) = q(t) * sum_i h[t - t_i, lambda(t_i)] w_i / sigma_h(t),
//! sigma_h(t)^2 = sum_i h[t - t_i, lambda(t_i)]^2,     t_i <= t,
//! h(t, lambda) = omega_f / sqrt(1 - zeta^2) exp(-zeta omega_f t) sin(omega_f sqrt(1 - zeta^2) t)
//! ```
//!
//! with w_i independent standard normal pulses at the sample times t_i = i dt and the
//! filter frequency omega_f(t_i) taken at the *pulse* time, as the model defines it (the
//! filter is not a time-varying ODE). The sum is not a plain convolution (the kernel
//! changes with the pulse), but both models make omega_f piecewise linear in the pulse
//! time, and over a linear stretch Bluestein's chirp-z identity turns it into one; see
//! [`modulated_filtered_noise`] for the method and for where the direct sum (each
//! pulse's damped phasor advanced by one complex multiplication per sample) is used
//! instead. Every pulse is followed until its envelope exp(-zeta omega_f t) has decayed
//! below [`PULSE_DECAY_TOLERANCE`]; the normalisation sigma_h(t) is summed over the
//! same pulses, so x(t) has unit variance before the modulation. Both ways agree with
//! the O(n^2) sum of the definition to 5e-5 of the record's peak (tests below, six
//! filters of both models' forms).

/// Each pulse's impulse response is followed until its envelope exp(-zeta omega_f t)
/// has fallen below this fraction of its initial amplitude (exp(-13.8)): the neglected
/// tail carries less than 1e-12 of the pulse's energy.
pub const PULSE_DECAY_TOLERANCE: f64 = 1e-6;

/// Filter damping ratios are kept in [1e-3, 0.995]: at zeta = 1 the underdamped impulse
/// response degenerates (omega_d = 0); 0.995 differs from it by less than 0.1 % in
/// response.
const ZETA_MAX: f64 = 0.995;
const ZETA_MIN: f64 = 1e-3;

/// Largest exponent |Re c| r^2 of a chirp factor e^(c r^2) in a window: its dynamic
/// range e^18 costs the transform about 8 of its 16 digits (measured: 1e-14 of the
/// peak at e^12, 5e-6 at e^24).
const CHIRP_RANGE_LN: f64 = 18.0;
/// Smallest and largest transform of a chirp window.
const MIN_FFT: usize = 256;
const MAX_FFT: usize = 1 << 15;
/// Fewest pulses a chirp window is worth; shorter stretches are summed directly.
const MIN_CHIRP_PULSES: usize = 64;
/// A filter frequency is linear over a window when it departs from the line through
/// the window's end values by at most this fraction (the phase error is then below
/// 1e-12 / zeta of a pulse's response).
const LINEAR_TOLERANCE: f64 = 1e-12;
/// The cost model that chooses between a chirp window and the direct sum (ns, this
/// implementation on one core of an AMD EPYC, AVX2): a point and stage of the nine
/// transforms of a tile, and a pulse-lag of the direct sum. They are constants, not
/// timings, so the plan (and the motion) depends on the filter alone. The two ways
/// differ only by pulse tails below [`PULSE_DECAY_TOLERANCE`] (chirp windows follow
/// every pulse for their slowest pulse's lags): 1e-5 of the peak at most in
/// `tests::chirp_and_direct_agree_with_the_definition`.
const NS_PER_FFT_POINT_STAGE: f64 = 0.8;
const NS_PER_PULSE_LAG: f64 = 0.45;

/// x(t) of the module docs for the modulating samples `q` (m/s^2), the filter
/// frequencies at the pulse times `omega_rad_s` and the white-noise pulses `w` (all of
/// the record's length), filter damping `zeta` and step `dt_s`.
///
/// # Method
/// Pulse i's response at sample k is Im(A_i e^(kappa omega_i dt (k - i))), with
/// kappa = -zeta + i sqrt(1 - zeta^2). Where the filter frequency is linear in the pulse
/// time, omega_i = omega_s + beta (i - s) over a window of pulses starting at s, the
/// cross term of the exponent factors (Bluestein's chirp-z identity,
/// j (r - j) = (r^2 - j^2 - (r - j)^2) / 2 with j = i - s, r = k - s):
///
/// ```text
/// sum_j A_j e^(kappa dt omega_j (r - j)) = e^(g r^2 / 2) sum_j [A_j e^(-g j^2 / 2)] e^(kappa dt omega_s (r - j) - g (r - j)^2 / 2),
/// g = kappa dt beta,
/// ```
///
/// a linear convolution, evaluated by FFT. sigma_h^2 needs (Im p)^2 = (|p|^2 - Re p^2) / 2,
/// two more convolutions of the same form (2 Re kappa, 2 Re g and 2 kappa, 2 g). Windows
/// are as long as the chirp's dynamic range allows (|Re g| r^2 <= 18, `CHIRP_RANGE_LN`;
/// the floor of the filter frequency and the clamps of the near-fault model end them),
/// and every pulse is followed for the lags its window's slowest pulse needs to fall to
/// [`PULSE_DECAY_TOLERANCE`], in tiles of lags when one transform cannot hold them all.
/// A cost model chooses, window by window, this or the direct sum (each phasor advanced
/// by one complex multiplication per sample), which also takes the stretches where the
/// frequency is not linear or a window would be too short to pay.
/// Both ways are checked against the O(n^2) sum of the definition in the tests.
pub fn modulated_filtered_noise(q: &[f64], omega_rad_s: &[f64], zeta: f64, w: &[f64], dt_s: f64) -> Vec<f64> {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the only precondition of the AVX2 build of the same function is a CPU
        // with AVX2, checked on the line above. Without FMA (Rust never contracts a * b + c)
        // both builds round every operation alike, so their results are bit-identical.
        #[allow(unsafe_code)]
        return unsafe { modulated_filtered_noise_avx2(q, omega_rad_s, zeta, w, dt_s) };
    }
    modulated_filtered_noise_portable(q, omega_rad_s, zeta, w, dt_s)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn modulated_filtered_noise_avx2(q: &[f64], omega_rad_s: &[f64], zeta: f64, w: &[f64], dt_s: f64) -> Vec<f64> {
    kernel::<true>(q, omega_rad_s, zeta, w, dt_s, Ways::Planned)
}

/// [`modulated_filtered_noise`] for any CPU (the loop vectorised by the compiler, SSE2
/// lanes on x86-64).
fn modulated_filtered_noise_portable(q: &[f64], omega_rad_s: &[f64], zeta: f64, w: &[f64], dt_s: f64) -> Vec<f64> {
    kernel::<false>(q, omega_rad_s, zeta, w, dt_s, Ways::Planned)
}

/// Which evaluation the windows use: as planned by the cost model, or all direct (for
/// the tests).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Ways {
    Planned,
    #[cfg_attr(not(test), allow(dead_code))]
    DirectOnly,
}

/// A stretch of pulses and how it is summed.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Window {
    /// Pulses start..start + len by the chirp convolution: transform size, lags
    /// followed (in tiles of `seg` lags), and the frequency line omega_s + beta j.
    Chirp { start: usize, len: usize, n_fft: usize, lags: usize, seg: usize, omega_s: f64, beta: f64 },
    /// Pulses start..start + len by the direct sum.
    Direct { start: usize, len: usize },
}

/// Lags for the envelope of a pulse of frequency `om` to fall to the tolerance.
fn lags_for(om: f64, zeta: f64, dt: f64) -> usize {
    let l = (-PULSE_DECAY_TOLERANCE.ln() / (zeta * om * dt)).ceil();
    if l.is_finite() && l < 1e12 { l as usize + 1 } else { usize::MAX / 4 }
}

/// The windows covering pulses 0..n (see [`modulated_filtered_noise`]).
fn plan_windows(om: &[f64], zeta: f64, dt: f64) -> Vec<Window> {
    let n = om.len();
    // Range minima in O(1): table[l][i] = min of om[i..i + 2^l].
    let mut table: Vec<Vec<f64>> = vec![om.to_vec()];
    let mut span = 1;
    while 2 * span <= n {
        let prev = table.last().expect("level 0 exists");
        let next: Vec<f64> = (0..=n - 2 * span).map(|i| prev[i].min(prev[i + span])).collect();
        table.push(next);
        span *= 2;
    }
    let min_over = |a: usize, b: usize| {
        let l = (usize::BITS - 1 - (b - a).leading_zeros()) as usize;
        table[l][a].min(table[l][b - (1 << l)])
    };
    let lags_over = |a: usize, b: usize| lags_for(min_over(a, b), zeta, dt).min(n - a);
    let mut out = Vec::new();
    let mut s = 0;
    while s < n {
        let rest = n - s;
        let beta0 = if s + 1 < n { om[s + 1] - om[s] } else { 0.0 };
        let re_g = (zeta * dt * beta0).abs();
        // For a transform size and a number of lag tiles: the window's pulses, the lags
        // they are followed for (the slowest pulse's) and the lags per tile
        // (W + tile - 1 <= size).
        let fit = |n_fft: usize, tiles: usize| -> Option<(usize, usize, usize)> {
            if re_g * (n_fft as f64) * (n_fft as f64) > CHIRP_RANGE_LN {
                return None;
            }
            let mut lags = lags_over(s, s + 1);
            loop {
                let seg = lags.div_ceil(tiles);
                if seg > n_fft {
                    return None;
                }
                let len = (n_fft + 1 - seg).min(rest);
                let need = lags_over(s, s + len);
                if need <= lags {
                    return (len >= MIN_CHIRP_PULSES.min(rest)).then_some((len, lags, seg));
                }
                lags = need;
            }
        };
        let cost_of = |n_fft: usize, len: usize, lags: usize, seg: usize| {
            9.0 * NS_PER_FFT_POINT_STAGE * (n_fft as f64) * (n_fft.trailing_zeros() as f64) * lags.div_ceil(seg) as f64
                / len as f64
        };
        let mut best: Option<(f64, usize, usize, usize, usize)> = None;
        let mut n_fft = MIN_FFT;
        while n_fft <= MAX_FFT {
            for tiles in 1..=8 {
                if let Some((len, lags, seg)) = fit(n_fft, tiles) {
                    let cost = cost_of(n_fft, len, lags, seg);
                    if best.is_none_or(|b| cost < b.0) {
                        best = Some((cost, n_fft, len, lags, seg));
                    }
                }
            }
            n_fft *= 2;
        }
        let direct_cost = NS_PER_PULSE_LAG * lags_over(s, s + 1) as f64;
        let mut chosen = None;
        if let Some((cost, n_fft, mut len, lags, seg)) = best
            && cost < direct_cost
        {
            // Shorten the window until the frequency is linear over it and the chirp's
            // range holds for the line's slope.
            while len >= MIN_CHIRP_PULSES.min(rest) {
                let (a, b) = (om[s], om[s + len - 1]);
                let beta = if len > 1 { (b - a) / (len - 1) as f64 } else { 0.0 };
                let linear =
                    (0..len).all(|j| (om[s + j] - (a + beta * j as f64)).abs() <= LINEAR_TOLERANCE * om[s + j]);
                let r = (len + seg - 1) as f64;
                if linear && (zeta * dt * beta).abs() * r * r <= CHIRP_RANGE_LN {
                    // Still cheaper than the direct sum at this length?
                    if cost_of(n_fft, len, lags, seg) < direct_cost {
                        chosen = Some(Window::Chirp { start: s, len, n_fft, lags, seg, omega_s: a, beta });
                    }
                    break;
                }
                len /= 2;
            }
        }
        let w = chosen.unwrap_or(Window::Direct { start: s, len: MIN_CHIRP_PULSES.min(rest) });
        s += match w {
            Window::Chirp { len, .. } | Window::Direct { len, .. } => len,
        };
        out.push(w);
    }
    // Adjacent direct windows are merged (one pass over their outputs).
    let mut merged: Vec<Window> = Vec::with_capacity(out.len());
    for w in out {
        match (merged.last_mut(), w) {
            (Some(Window::Direct { len, .. }), Window::Direct { len: l2, .. }) => *len += l2,
            _ => merged.push(w),
        }
    }
    merged
}

/// e^(c + a m + b m^2) for m = 0..len, by the recurrence v_(m+1) = v_m r_m,
/// r_(m+1) = r_m e^(2 b), restarted from the exponential every 64 steps so rounding does
/// not accumulate (within 1e-13 relative of the exponential). Four such runs of 64 are
/// advanced together, so the multiplications of one do not wait on another's. Complex
/// numbers as (re, im).
#[inline(always)]
fn chirp_into(c: (f64, f64), a: (f64, f64), b: (f64, f64), out_re: &mut [f64], out_im: &mut [f64]) {
    const RUN: usize = 64;
    let cexp = |x: f64, y: f64| {
        let e = x.exp();
        let (s, c) = y.sin_cos();
        (e * c, e * s)
    };
    let start = |m: usize| {
        let mf = m as f64;
        let v = cexp(c.0 + a.0 * mf + b.0 * mf * mf, c.1 + a.1 * mf + b.1 * mf * mf);
        let r = cexp(a.0 + b.0 * (2.0 * mf + 1.0), a.1 + b.1 * (2.0 * mf + 1.0));
        (v, r)
    };
    let step = cexp(2.0 * b.0, 2.0 * b.1);
    let len = out_re.len();
    let mut m0 = 0;
    while m0 < len {
        if m0 + 4 * RUN <= len {
            let mut st = [start(m0), start(m0 + RUN), start(m0 + 2 * RUN), start(m0 + 3 * RUN)];
            for i in 0..RUN {
                for (k, (v, r)) in st.iter_mut().enumerate() {
                    out_re[m0 + k * RUN + i] = v.0;
                    out_im[m0 + k * RUN + i] = v.1;
                    *v = (v.0 * r.0 - v.1 * r.1, v.0 * r.1 + v.1 * r.0);
                    *r = (r.0 * step.0 - r.1 * step.1, r.0 * step.1 + r.1 * step.0);
                }
            }
            m0 += 4 * RUN;
        } else {
            let (mut v, mut r) = start(m0);
            for m in m0..(m0 + RUN).min(len) {
                out_re[m] = v.0;
                out_im[m] = v.1;
                v = (v.0 * r.0 - v.1 * r.1, v.0 * r.1 + v.1 * r.0);
                r = (r.0 * step.0 - r.1 * step.1, r.0 * step.1 + r.1 * step.0);
            }
            m0 += RUN;
        }
    }
}

/// Buffers of one transform size.
#[derive(Debug)]
struct ChirpBuffers {
    fft: super::fft::Fft,
    u_re: Vec<f64>,
    u_im: Vec<f64>,
    g_re: Vec<f64>,
    g_im: Vec<f64>,
    c_re: Vec<f64>,
    c_im: Vec<f64>,
}

impl ChirpBuffers {
    fn new(n: usize) -> ChirpBuffers {
        ChirpBuffers {
            fft: super::fft::Fft::new(n),
            u_re: vec![0.0; n],
            u_im: vec![0.0; n],
            g_re: vec![0.0; n],
            g_im: vec![0.0; n],
            c_re: vec![0.0; n],
            c_im: vec![0.0; n],
        }
    }

    /// One tile of the window: the pulses `coef` (j = 0..len) over the lags
    /// m = m0..m0 + seg, sum_j coef_j e^(kap m + g j m) at r = j + m - m0 for
    /// r = 0..len + seg - 1, left in (u_re, u_im); `kap` = kappa dt omega_s and
    /// `g` = kappa dt beta. With b = m - m0, g j m = g j m0 + g (r^2 - j^2 - b^2) / 2:
    /// the pulses carry e^(g m0 j - g j^2 / 2), the kernel e^(kap (m0 + b) - g b^2 / 2)
    /// and the output e^(g r^2 / 2).
    #[inline(always)]
    fn convolve(&mut self, coef: &[f64], kap: (f64, f64), g: (f64, f64), m0: usize, seg: usize) {
        let n = self.fft.len();
        let len = coef.len();
        let out_len = (len + seg - 1).min(n);
        let half = (0.5 * g.0, 0.5 * g.1);
        let mf = m0 as f64;
        chirp_into((0.0, 0.0), (g.0 * mf, g.1 * mf), (-half.0, -half.1), &mut self.u_re[..len], &mut self.u_im[..len]);
        for ((ur, ui), c) in self.u_re.iter_mut().zip(self.u_im.iter_mut()).zip(coef) {
            *ur *= c;
            *ui *= c;
        }
        self.u_re[len..].fill(0.0);
        self.u_im[len..].fill(0.0);
        chirp_into((kap.0 * mf, kap.1 * mf), kap, (-half.0, -half.1), &mut self.g_re[..seg], &mut self.g_im[..seg]);
        self.g_re[seg..].fill(0.0);
        self.g_im[seg..].fill(0.0);
        self.fft.forward_bitrev(&mut self.u_re, &mut self.u_im);
        self.fft.forward_bitrev(&mut self.g_re, &mut self.g_im);
        // Complex products, on disjoint slices of equal length (so they vectorise).
        fn times(ar: &mut [f64], ai: &mut [f64], br: &[f64], bi: &[f64], cr: &[f64], ci: &[f64]) {
            let n = ar.len();
            let (ai, br, bi, cr, ci) = (&mut ai[..n], &br[..n], &bi[..n], &cr[..n], &ci[..n]);
            for k in 0..n {
                let (a, b, c, d) = (br[k], bi[k], cr[k], ci[k]);
                ar[k] = a * c - b * d;
                ai[k] = a * d + b * c;
            }
        }
        times(&mut self.c_re, &mut self.c_im, &self.u_re, &self.u_im, &self.g_re, &self.g_im);
        self.fft.inverse_from_bitrev(&mut self.c_re, &mut self.c_im);
        // The output chirp e^(g r^2 / 2), into (g_re, g_im) as scratch.
        chirp_into((0.0, 0.0), (0.0, 0.0), half, &mut self.g_re[..out_len], &mut self.g_im[..out_len]);
        // The result, into (u_re, u_im).
        times(
            &mut self.u_re[..out_len],
            &mut self.u_im[..out_len],
            &self.c_re[..out_len],
            &self.c_im[..out_len],
            &self.g_re[..out_len],
            &self.g_im[..out_len],
        );
    }
}

/// The phasor sum; `AVX2` selects the explicit AVX2 lanes of the direct windows, and is
/// true only in [`modulated_filtered_noise_avx2`] (a CPU with AVX2).
#[inline(always)]
fn kernel<const AVX2: bool>(q: &[f64], omega_rad_s: &[f64], zeta: f64, w: &[f64], dt_s: f64, ways: Ways) -> Vec<f64> {
    let n = q.len();
    debug_assert!(omega_rad_s.len() == n && w.len() == n);
    let zeta = zeta.clamp(ZETA_MIN, ZETA_MAX);
    let sq = (1.0 - zeta * zeta).sqrt();
    let om: Vec<f64> = omega_rad_s.iter().map(|o| o.max(1e-6)).collect();
    // Amplitude times the pulse (aw) and the squared amplitude (a2).
    let aw: Vec<f64> = om.iter().zip(w).map(|(o, w)| o / sq * w).collect();
    let a2: Vec<f64> = om.iter().map(|o| (o / sq) * (o / sq)).collect();
    let mut y = vec![0.0; n];
    let mut s2 = vec![0.0; n];
    let windows = match ways {
        Ways::Planned => plan_windows(&om, zeta, dt_s),
        Ways::DirectOnly => vec![Window::Direct { start: 0, len: n }],
    };
    let mut buffers: Vec<ChirpBuffers> = Vec::new();
    for win in windows {
        match win {
            Window::Direct { start, len } => {
                direct_window::<AVX2>(&om, &aw, &a2, zeta, sq, dt_s, start, len, &mut y, &mut s2);
            }
            Window::Chirp { start, len, n_fft, lags, seg, omega_s, beta } => {
                let b = match buffers.iter().position(|b| b.fft.len() == n_fft) {
                    Some(i) => &mut buffers[i],
                    None => {
                        buffers.push(ChirpBuffers::new(n_fft));
                        buffers.last_mut().expect("just pushed")
                    }
                };
                let kap = (-zeta * dt_s * omega_s, sq * dt_s * omega_s);
                let g = (-zeta * dt_s * beta, sq * dt_s * beta);
                let mut m0 = 0;
                while m0 < lags && start + m0 < n {
                    let sl = seg.min(lags - m0);
                    let base = start + m0;
                    let out_len = (len + sl - 1).min(n - base);
                    // y: Im of the sum with the pulses' amplitudes.
                    b.convolve(&aw[start..start + len], kap, g, m0, sl);
                    for r in 0..out_len {
                        y[base + r] += b.u_im[r];
                    }
                    // sigma_h^2 = (sum a2 |p|^2 - Re sum a2 p^2) / 2.
                    b.convolve(&a2[start..start + len], (2.0 * kap.0, 0.0), (2.0 * g.0, 0.0), m0, sl);
                    for r in 0..out_len {
                        s2[base + r] += 0.5 * b.u_re[r];
                    }
                    b.convolve(&a2[start..start + len], (2.0 * kap.0, 2.0 * kap.1), (2.0 * g.0, 2.0 * g.1), m0, sl);
                    for r in 0..out_len {
                        s2[base + r] -= 0.5 * b.u_re[r];
                    }
                    m0 += sl;
                }
            }
        }
    }
    // At the first sample every response is zero (h(0) = 0): x = 0 there, as in the
    // definition's limit.
    (0..n).map(|k| if k > 0 && s2[k] > 0.0 { q[k] * y[k] / s2[k].sqrt() } else { 0.0 }).collect()
}

/// Adds the responses of pulses start..start + len to `y` and `s2` (the direct sum:
/// each phasor advanced by one complex multiplication per sample, four lanes at a time,
/// and dropped once its envelope is below the tolerance).
#[inline(always)]
#[allow(
    clippy::too_many_arguments,
    reason = "the innermost kernel: slices and scalars kept apart so the lanes read them without indirection"
)]
fn direct_window<const AVX2: bool>(
    om: &[f64],
    aw_all: &[f64],
    a2_all: &[f64],
    zeta: f64,
    sq: f64,
    dt_s: f64,
    first: usize,
    count: usize,
    y_out: &mut [f64],
    s2_out: &mut [f64],
) {
    let n = om.len();
    let end = first + count;
    // Per-pulse constants: the one-step phasor (zr, zi) and the lifetime in samples.
    let mut zr = vec![0.0; count];
    let mut zi = vec![0.0; count];
    let mut life = vec![0usize; count];
    for i in 0..count {
        let o = om[first + i];
        let decay = (-zeta * o * dt_s).exp();
        let (sn, cs) = (o * sq * dt_s).sin_cos();
        zr[i] = decay * cs;
        zi[i] = decay * sn;
        life[i] = lags_for(o, zeta, dt_s);
    }
    let (aw, a2) = (&aw_all[first..end], &a2_all[first..end]);
    // Current phasors of the active pulses (re, im); pulse i starts at 1 + 0i at t_i.
    let mut pr = vec![0.0; count];
    let mut pi = vec![0.0; count];
    let mut start = 0usize;
    for k in first..n {
        let top = (k - first).min(count - 1);
        if k < end {
            pr[k - first] = 1.0;
            pi[k - first] = 0.0;
        }
        while start <= top && (k - first) - start > life[start] {
            start += 1;
        }
        if start > top {
            if k >= end {
                break;
            }
            continue;
        }
        let (prs, pis) = (&mut pr[start..=top], &mut pi[start..=top]);
        let (zrs, zis, aws, a2s) = (&zr[start..=top], &zi[start..=top], &aw[start..=top], &a2[start..=top]);
        let m = prs.len();
        let body = m - m % 4;
        #[cfg(target_arch = "x86_64")]
        let (mut y, mut s2) = if AVX2 {
            // SAFETY: `AVX2` is true only in the AVX2 build, which runs on CPUs with AVX2.
            #[allow(unsafe_code)]
            unsafe {
                advance_avx2(&mut prs[..body], &mut pis[..body], &zrs[..body], &zis[..body], &aws[..body], &a2s[..body])
            }
        } else {
            advance(&mut prs[..body], &mut pis[..body], &zrs[..body], &zis[..body], &aws[..body], &a2s[..body])
        };
        #[cfg(not(target_arch = "x86_64"))]
        let (mut y, mut s2) =
            advance(&mut prs[..body], &mut pis[..body], &zrs[..body], &zis[..body], &aws[..body], &a2s[..body]);
        for j in body..m {
            let (re, im) = (prs[j], pis[j]);
            y[0] += aws[j] * im;
            s2[0] += a2s[j] * im * im;
            prs[j] = re * zrs[j] - im * zis[j];
            pis[j] = re * zis[j] + im * zrs[j];
        }
        y_out[k] += (y[0] + y[1]) + (y[2] + y[3]);
        s2_out[k] += (s2[0] + s2[1]) + (s2[2] + s2[3]);
    }
}

/// Advances the pulses' phasors (re, im) by one step (z) and returns the lane sums of
/// aw im and a2 im^2: lane l sums the pulses l, l + 4, ... in order. The slices hold a
/// whole number of lanes of four.
#[inline(always)]
fn advance(pr: &mut [f64], pi: &mut [f64], zr: &[f64], zi: &[f64], aw: &[f64], a2: &[f64]) -> ([f64; 4], [f64; 4]) {
    let (mut y, mut s2) = ([0.0f64; 4], [0.0f64; 4]);
    for ((((pr4, pi4), zr4), zi4), (aw4, a24)) in pr
        .chunks_exact_mut(4)
        .zip(pi.chunks_exact_mut(4))
        .zip(zr.chunks_exact(4))
        .zip(zi.chunks_exact(4))
        .zip(aw.chunks_exact(4).zip(a2.chunks_exact(4)))
    {
        for l in 0..4 {
            let (re, im) = (pr4[l], pi4[l]);
            y[l] += aw4[l] * im;
            s2[l] += a24[l] * im * im;
            pr4[l] = re * zr4[l] - im * zi4[l];
            pi4[l] = re * zi4[l] + im * zr4[l];
        }
    }
    (y, s2)
}

/// [`advance`] in explicit AVX2 lanes: the same operations in the same order on each
/// lane (no FMA), so the same bits, 1.8 times faster than the compiler's vectorisation
/// of [`advance`] for AVX2 (which leaves the lane sums partly scalar).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[allow(unsafe_code)]
fn advance_avx2(
    pr: &mut [f64],
    pi: &mut [f64],
    zr: &[f64],
    zi: &[f64],
    aw: &[f64],
    a2: &[f64],
) -> ([f64; 4], [f64; 4]) {
    use std::arch::x86_64::*;
    let n = pr.len();
    assert!(n.is_multiple_of(4) && pi.len() == n && zr.len() == n && zi.len() == n && aw.len() == n && a2.len() == n);
    let mut yv = _mm256_setzero_pd();
    let mut sv = _mm256_setzero_pd();
    for c in (0..n).step_by(4) {
        // SAFETY: c + 4 <= n, the length of every slice (asserted above); unaligned
        // loads and stores.
        unsafe {
            let re = _mm256_loadu_pd(pr.as_ptr().add(c));
            let im = _mm256_loadu_pd(pi.as_ptr().add(c));
            let zrv = _mm256_loadu_pd(zr.as_ptr().add(c));
            let ziv = _mm256_loadu_pd(zi.as_ptr().add(c));
            let awv = _mm256_loadu_pd(aw.as_ptr().add(c));
            let a2v = _mm256_loadu_pd(a2.as_ptr().add(c));
            yv = _mm256_add_pd(yv, _mm256_mul_pd(awv, im));
            sv = _mm256_add_pd(sv, _mm256_mul_pd(_mm256_mul_pd(a2v, im), im));
            _mm256_storeu_pd(pr.as_mut_ptr().add(c), _mm256_sub_pd(_mm256_mul_pd(re, zrv), _mm256_mul_pd(im, ziv)));
            _mm256_storeu_pd(pi.as_mut_ptr().add(c), _mm256_add_pd(_mm256_mul_pd(re, ziv), _mm256_mul_pd(im, zrv)));
        }
    }
    let (mut y, mut s2) = ([0.0f64; 4], [0.0f64; 4]);
    // SAFETY: each array holds four f64, the width of the store.
    unsafe {
        _mm256_storeu_pd(y.as_mut_ptr(), yv);
        _mm256_storeu_pd(s2.as_mut_ptr(), sv);
    }
    (y, s2)
}

/// High-pass filter of Rezaeian and Der Kiureghian (2010, section 2.3): the simulated
/// acceleration x(t) drives a critically damped oscillator
/// u'' + 2 omega_c u' + omega_c^2 u = x(t), and the corrected acceleration is its
/// response u''(t) = x - 2 omega_c u' - omega_c^2 u. Because u and u' are the
/// velocity and displacement of the corrected motion, both return to rest once the
/// oscillator has come to rest, with no baseline fit. The step is exact for x linear
/// between samples (the critically damped transition matrix; a particular solution of
/// the linear forcing).
pub fn critically_damped_highpass(x: &[f64], dt_s: f64, corner_hz: f64) -> Vec<f64> {
    let w = 2.0 * std::f64::consts::PI * corner_hz;
    let h = dt_s;
    let e = (-w * h).exp();
    // Transition of the homogeneous solution over one step.
    let (m11, m12, m21, m22) = (e * (1.0 + w * h), e * h, -e * w * w * h, e * (1.0 - w * h));
    let (mut u, mut v) = (0.0f64, 0.0f64);
    let mut out = Vec::with_capacity(x.len());
    out.push(x.first().copied().unwrap_or(0.0));
    for s in x.windows(2) {
        // Forcing c0 + c1 t on the step; particular solution up(t) = (c0 + c1 t - 2 c1 / w) / w^2.
        let (c0, c1) = (s[0], (s[1] - s[0]) / h);
        let up0 = (c0 - 2.0 * c1 / w) / (w * w);
        let vp = c1 / (w * w);
        let (du, dv) = (u - up0, v - vp);
        let (du1, dv1) = (m11 * du + m12 * dv, m21 * du + m22 * dv);
        u = du1 + up0 + vp * h;
        v = dv1 + vp;
        out.push(s[1] - 2.0 * w * v - w * w * u);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Direct O(n^2) evaluation of the sum, for checking the phasor recursion.
    fn direct(q: &[f64], om: &[f64], zeta: f64, w: &[f64], dt: f64) -> Vec<f64> {
        let sq = (1.0 - zeta * zeta).sqrt();
        (0..q.len())
            .map(|k| {
                let (mut y, mut s2) = (0.0, 0.0);
                for i in 0..=k {
                    let t = (k - i) as f64 * dt;
                    let h = om[i] / sq * (-zeta * om[i] * t).exp() * (om[i] * sq * t).sin();
                    y += h * w[i];
                    s2 += h * h;
                }
                if s2 > 0.0 { q[k] * y / s2.sqrt() } else { 0.0 }
            })
            .collect()
    }

    #[test]
    fn phasor_sum_equals_direct_sum() {
        let n = 600;
        let dt = 0.01;
        let q: Vec<f64> = (0..n).map(|i| (i as f64 * dt).sin().abs() + 0.1).collect();
        let om: Vec<f64> = (0..n).map(|i| 2.0 * std::f64::consts::PI * (6.0 - 0.5 * i as f64 * dt)).collect();
        let w: Vec<f64> = (0..n).map(|i| ((i * 7919 % 1000) as f64 / 500.0) - 1.0).collect();
        let a = modulated_filtered_noise(&q, &om, 0.3, &w, dt);
        let b = direct(&q, &om, 0.3, &w, dt);
        // The dispatched build (AVX2 where the CPU has it) and the portable one agree
        // bit for bit.
        let portable = modulated_filtered_noise_portable(&q, &om, 0.3, &w, dt);
        assert!(a.iter().zip(&portable).all(|(x, y)| x.to_bits() == y.to_bits()));
        let scale = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let err = a.iter().zip(&b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
        assert!(err < 1e-4 * scale, "max error {err} of {scale}");
    }

    /// Filters of both models' forms (far field: a linear fall to the 0.3 Hz floor;
    /// near fault: clamped before t_01 and after t_99), slow and fast drifts, rising
    /// frequencies, light and heavy damping: the windowed sum (chirp and direct
    /// windows as planned), the all-direct sum and the O(n^2) definition agree.
    #[test]
    fn chirp_and_direct_agree_with_the_definition() {
        let two_pi = 2.0 * std::f64::consts::PI;
        let dt = 0.005;
        let n = 3000;
        let t = move |i: usize| i as f64 * dt;
        type Filter = Box<dyn Fn(usize) -> f64>;
        let filters: Vec<(&str, f64, Filter)> = vec![
            ("far field to the floor", 0.2, Box::new(move |i| two_pi * (4.0 - 0.5 * t(i)).max(0.3))),
            ("slow fall, light damping", 0.05, Box::new(move |i| two_pi * (3.0 - 0.05 * t(i)))),
            ("rising, heavy damping", 0.6, Box::new(move |i| two_pi * (2.0 + 0.4 * t(i)))),
            ("near-fault clamps", 0.15, Box::new(move |i| two_pi * (5.0 - 0.3 * (t(i).clamp(2.0, 11.0) - 4.0)))),
            ("constant", 0.3, Box::new(move |_| two_pi * 2.5)),
            ("very light damping", 0.01, Box::new(move |i| two_pi * (6.0 - 0.2 * t(i)))),
        ];
        let q: Vec<f64> = (0..n).map(|i| (t(i) / 3.0).min(1.0) * (-(t(i) - 8.0).max(0.0) / 4.0).exp()).collect();
        let w: Vec<f64> = (0..n).map(|i| (((i * 7919 + 13) % 1000) as f64 / 500.0) - 1.0).collect();
        let mut chirped = 0;
        for (name, zeta, f) in &filters {
            let om: Vec<f64> = (0..n).map(f).collect();
            let planned = kernel::<false>(&q, &om, *zeta, &w, dt, Ways::Planned);
            let direct_only = kernel::<false>(&q, &om, *zeta, &w, dt, Ways::DirectOnly);
            let dispatched = modulated_filtered_noise(&q, &om, *zeta, &w, dt);
            let reference = direct(&q, &om, *zeta, &w, dt);
            let scale = reference.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let err = |a: &[f64]| a.iter().zip(&reference).fold(0.0f64, |m, (x, y)| m.max((x - y).abs())) / scale;
            let apart = planned.iter().zip(&direct_only).fold(0.0f64, |m, (x, y)| m.max((x - y).abs())) / scale;
            // The chirp windows follow their pulses at least as long as the direct sum
            // (to the slowest pulse's lags), so the two differ by tails below 1e-6.
            assert!(apart < 1e-5, "{name}: planned and direct sums {apart:e} apart");
            // The AVX2 build (where the CPU has it) rounds exactly as the portable one.
            assert!(
                dispatched.iter().zip(&planned).all(|(x, y)| x.to_bits() == y.to_bits()),
                "{name}: dispatched and portable builds differ"
            );
            assert!(err(&planned) < 5e-5, "{name}: planned sum off by {:e} of the peak", err(&planned));
            assert!(err(&direct_only) < 5e-5, "{name}: direct sum off by {:e}", err(&direct_only));
            assert!(err(&dispatched) < 5e-5, "{name}: dispatched build off by {:e}", err(&dispatched));
            let plan = plan_windows(&om, (*zeta).clamp(ZETA_MIN, ZETA_MAX), dt);
            let covered: usize = plan
                .iter()
                .map(|w| match w {
                    Window::Chirp { len, .. } | Window::Direct { len, .. } => *len,
                })
                .sum();
            assert_eq!(covered, n, "{name}: the windows cover every pulse once");
            chirped += plan.iter().filter(|w| matches!(w, Window::Chirp { .. })).count();
        }
        // The chirp path is taken (the study's filters are of these forms).
        assert!(chirped >= 6, "{chirped} chirp windows");
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(48))]
        /// Any linear filter with a floor (both models' forms), any damping and record
        /// length: the planned sum (chirp windows where they pay) agrees with the all-
        /// direct sum, and every value is finite (about 40 % of such cases take chirp
        /// windows; 2.8e-6 of the peak apart at most over 300 cases).
        #[test]
        fn planned_and_direct_sums_agree_for_any_filter(
            n in 300usize..2500, zeta in 0.01f64..0.8, f0 in 0.5f64..12.0, slope in -0.6f64..0.3,
            dt in proptest::sample::select(vec![0.005f64, 0.01, 0.02]), seed in 0u64..1000,
        ) {
            let om: Vec<f64> = (0..n).map(|i| 2.0 * std::f64::consts::PI * (f0 + slope * i as f64 * dt).max(0.3)).collect();
            let q: Vec<f64> = (0..n).map(|i| (i as f64 / 50.0).min(1.0)).collect();
            let mut st = seed.wrapping_mul(6364136223846793005).wrapping_add(1);
            let w: Vec<f64> = (0..n)
                .map(|_| {
                    st = st.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                    (st >> 11) as f64 / (1u64 << 53) as f64 - 0.5
                })
                .collect();
            let planned = modulated_filtered_noise(&q, &om, zeta, &w, dt);
            let direct_only = kernel::<false>(&q, &om, zeta, &w, dt, Ways::DirectOnly);
            let scale = direct_only.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            proptest::prop_assert!(planned.iter().all(|v| v.is_finite()));
            let apart = planned.iter().zip(&direct_only).fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
            proptest::prop_assert!(apart <= 1e-5 * scale, "apart {apart:e} of {scale:e}");
        }
    }

    /// Records of 0, 1, 2 and 70 samples, the damping at its floor and a frequency
    /// that jumps: no panic, finite values, zero at the first sample, and the O(n^2)
    /// definition matched.
    #[test]
    fn short_records_and_extreme_filters() {
        for n in [0usize, 1, 2, 70] {
            let q = vec![1.0; n];
            let w: Vec<f64> = (0..n).map(|i| if i % 2 == 0 { 1.0 } else { -0.5 }).collect();
            for (zeta, jump) in [(1e-4, false), (0.3, true), (0.999, false)] {
                let om: Vec<f64> =
                    (0..n).map(|i| if jump && i > n / 2 { 40.0 } else { 12.0 + 0.01 * i as f64 }).collect();
                let x = modulated_filtered_noise(&q, &om, zeta, &w, 0.01);
                assert_eq!(x.len(), n);
                assert!(x.iter().all(|v| v.is_finite()));
                if n > 0 {
                    assert_eq!(x[0], 0.0);
                }
                let reference = direct(&q, &om, zeta.clamp(ZETA_MIN, ZETA_MAX), &w, 0.01);
                for (a, b) in x.iter().zip(&reference) {
                    assert!((a - b).abs() < 1e-4, "n {n}, zeta {zeta}: {a} vs {b}");
                }
            }
        }
    }

    #[test]
    fn highpass_matches_fine_time_stepping_and_returns_to_rest() {
        // A one-sided acceleration pulse (net velocity 1 m/s) followed by silence.
        let dt = 0.01;
        let n = 4000;
        let x: Vec<f64> = (0..n).map(|i| if i < 100 { 1.0 } else { 0.0 }).collect();
        let y = critically_damped_highpass(&x, dt, 0.2);
        // Reference: RK4 with 100 sub-steps per sample on the same piecewise-linear input.
        let w = 2.0 * std::f64::consts::PI * 0.2;
        let (mut u, mut v) = (0.0f64, 0.0f64);
        let f = |u: f64, v: f64, p: f64| (v, p - 2.0 * w * v - w * w * u);
        let sub = 100;
        let h = dt / sub as f64;
        for k in 0..n - 1 {
            for j in 0..sub {
                let p0 = x[k] + (x[k + 1] - x[k]) * j as f64 / sub as f64;
                let pm = x[k] + (x[k + 1] - x[k]) * (j as f64 + 0.5) / sub as f64;
                let p1 = x[k] + (x[k + 1] - x[k]) * (j as f64 + 1.0) / sub as f64;
                let k1 = f(u, v, p0);
                let k2 = f(u + 0.5 * h * k1.0, v + 0.5 * h * k1.1, pm);
                let k3 = f(u + 0.5 * h * k2.0, v + 0.5 * h * k2.1, pm);
                let k4 = f(u + h * k3.0, v + h * k3.1, p1);
                u += h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
                v += h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
            }
            let a = x[k + 1] - 2.0 * w * v - w * w * u;
            assert!((a - y[k + 1]).abs() < 1e-9, "step {k}: {a} vs {}", y[k + 1]);
        }
        // Velocity and displacement of the corrected motion are back to rest (to the
        // accuracy of trapezoidal integration of the sampled acceleration).
        let (vel, disp) = crate::integrate::velocity_displacement(&y, dt, crate::BaselineCorrection::None);
        let peak = |s: &[f64]| s.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let (pgv, pgd) = (peak(&vel), peak(&disp));
        let (ve, de) = (vel.last().unwrap().abs(), disp.last().unwrap().abs());
        assert!(ve < 1e-3 * pgv && de < 1e-2 * pgd, "v_end {ve} of {pgv}, d_end {de} of {pgd}");
    }

    /// The critically damped high-pass's gain is r^2 / (1 + r^2) at r = f / f_c (its
    /// transfer function u''/x = s^2 / (s + w_c)^2); a fourth-order Butterworth's is
    /// 1 / sqrt(1 + r^-8) in one pass and 1 / (1 + r^-4) as a second-order filter run
    /// forward and backward. The claims of the module docs of `synth`: below 8 %
    /// difference from 3.4 f_c up, 12-14 % at 2.5 f_c. The discrete filter's steady-state
    /// gain on a sine at 2.5 f_c and 5 f_c is the closed form within 0.2 %.
    #[test]
    fn highpass_gain_against_butterworth() {
        let crit = |r: f64| r * r / (1.0 + r * r);
        let bw_one = |r: f64| 1.0 / (1.0 + r.powi(-8)).sqrt();
        let bw_fb = |r: f64| 1.0 / (1.0 + r.powi(-4));
        for r in [3.4, 4.0, 6.0, 10.0] {
            for bw in [bw_one(r), bw_fb(r)] {
                assert!((bw - crit(r)) / bw < 0.08, "r = {r}: {} vs {bw}", crit(r));
            }
        }
        let d = |bw: f64| (bw - crit(2.5)) / bw;
        assert!((0.11..0.14).contains(&d(bw_fb(2.5))) && (0.13..0.14).contains(&d(bw_one(2.5))));
        assert!(d(bw_one(3.3)) > 0.08, "3.4 f_c is the threshold, not a loose bound");
        // The discrete filter: a 0.2 Hz corner, sines at 0.5 and 1 Hz, dt 0.005 s.
        let (fc, dt) = (0.2, 0.005);
        for r in [2.5, 5.0] {
            let f = r * fc;
            let n = (60.0 / dt) as usize;
            let x: Vec<f64> = (0..n).map(|i| (2.0 * std::f64::consts::PI * f * i as f64 * dt).sin()).collect();
            let y = critically_damped_highpass(&x, dt, fc);
            // Amplitude over the last 20 s (the transient has decayed: exp(-2 pi 0.2 40)).
            let amp = y[n - (20.0 / dt) as usize..].iter().fold(0.0f64, |m, v| m.max(v.abs()));
            assert!((amp / crit(r) - 1.0).abs() < 2e-3, "r = {r}: gain {amp} vs {}", crit(r));
            // Two passes (the near-fault residual): the square of the gain (0.743 at
            // 2.5 f_c, 0.925 at 5 f_c), rolling off as r^4 below the corner.
            let y2 = critically_damped_highpass(&y, dt, fc);
            let amp2 = y2[n - (20.0 / dt) as usize..].iter().fold(0.0f64, |m, v| m.max(v.abs()));
            assert!((amp2 / crit(r).powi(2) - 1.0).abs() < 4e-3, "r = {r}: two-pass gain {amp2}");
        }
    }
}
