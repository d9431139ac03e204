//! Event location on a step and the accumulation of a chatter sequence: Hermite
//! interpolation, the Illinois root finder and the Zeno test (module docs, "Chatter").

pub(super) fn hermite(y0: f64, d0: f64, y1: f64, d1: f64, h: f64, x: f64) -> f64 {
    let x2 = x * x;
    let x3 = x2 * x;
    (2.0 * x3 - 3.0 * x2 + 1.0) * y0 + (x3 - 2.0 * x2 + x) * h * d0 + (-2.0 * x3 + 3.0 * x2) * y1 + (x3 - x2) * h * d1
}

/// Illinois (modified regula falsi) root of `f` on [a, b] with f(a) and f(b) of opposite
/// signs; returns the bracket end where `f` has the sign of f(b).
pub(super) fn illinois(
    mut f: impl FnMut(f64) -> f64,
    mut a: f64,
    mut b: f64,
    mut fa: f64,
    mut fb: f64,
    tol: f64,
) -> f64 {
    let mut side = 0i8;
    for _ in 0..100 {
        if (b - a).abs() <= tol {
            break;
        }
        let c = if fb != fa { (a * fb - b * fa) / (fb - fa) } else { 0.5 * (a + b) };
        let c = if c <= a.min(b) || c >= a.max(b) { 0.5 * (a + b) } else { c };
        let fc = f(c);
        if fc == 0.0 {
            return c;
        }
        if (fc > 0.0) == (fb > 0.0) {
            b = c;
            fb = fc;
            if side == 1 {
                fa *= 0.5;
            }
            side = 1;
        } else {
            a = c;
            fa = fc;
            if side == -1 {
                fb *= 0.5;
            }
            side = -1;
        }
    }
    b
}

/// Events in one record interval past which the analysis is refused as non-physical
/// (never reached by a decaying sequence, which the accumulation-point criterion ends).
pub(super) const EVENT_LIMIT: usize = 10_000;

/// The accumulation-point test of a sequence of corner landings (module docs,
/// "Chatter"): the last three flight-time ratios lie in (0, 1) and the remaining flights
/// of the geometric sequence through the largest of them, tau_k rho / (1 - rho), sum to
/// less than `window_s`.
pub(super) fn zeno_accumulates(flights: &[f64; 4], n: usize, window_s: f64) -> bool {
    if n < 4 {
        return false;
    }
    let mut rho: f64 = 0.0;
    for i in 1..4 {
        if flights[i - 1] <= 0.0 {
            return false;
        }
        let r = flights[i] / flights[i - 1];
        if !(r > 0.0 && r < 1.0) {
            return false;
        }
        rho = rho.max(r);
    }
    flights[3] * rho / (1.0 - rho) < window_s
}
