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
mod tests;
