//! The site's figures, hand-written SVG (as the report's and the portfolio's are):
//! `site_spectra.svg`, one panel per stripe with the target conditional spectrum
//! (median and the 2.5-97.5 % band) against the selected records' scaled spectra; and
//! `site_bias.svg`, the scaling-bias ratios with their bootstrap intervals on a log axis.

use crate::run::SiteAssessment;
use std::fmt::Write;

const W: f64 = 200.0;
const H: f64 = 170.0;
const PAD_L: f64 = 38.0;
const PAD_B: f64 = 28.0;
const PAD_T: f64 = 30.0;

fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

/// The spectra figure (module docs).
pub fn spectra_svg(s: &SiteAssessment) -> String {
    let n = s.targets.len();
    let cols = n.clamp(1, 5);
    let rows = n.div_ceil(cols).max(1);
    let (tw, th) = (cols as f64 * W + 20.0, rows as f64 * H + 60.0);
    let mut o = String::new();
    let _ = write!(
        o,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{tw}" height="{th}" viewBox="0 0 {tw} {th}" font-family="sans-serif" font-size="10">"#
    );
    let _ = write!(
        o,
        r##"<text x="10" y="18" font-size="13" font-weight="bold">Records selected per stripe against the conditional spectrum given PGV ({} at the site)</text><text x="10" y="34" fill="#555">grey: the selected records, scaled; black: the target median; band: its 2.5-97.5 %; red dashed: the selected median. Sa (g) against T (s), log-log.</text>"##,
        esc(&s.hazard.gmm)
    );
    let periods = &s.periods_s;
    let (t0, t1) = (periods[0].ln(), periods[periods.len() - 1].ln());
    for (k, t) in s.targets.iter().enumerate() {
        let (ox, oy) = (10.0 + (k % cols) as f64 * W, 44.0 + (k / cols) as f64 * H);
        let sel = &s.selected_ln_sa[k];
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for (i, m) in t.spectrum.mean_ln_sa_g.iter().enumerate() {
            lo = lo.min(m - 2.0 * t.spectrum.sd_ln_sa[i]);
            hi = hi.max(m + 2.0 * t.spectrum.sd_ln_sa[i]);
        }
        for r in sel {
            for v in r {
                lo = lo.min(*v);
                hi = hi.max(*v);
            }
        }
        let (lo, hi) = ((lo / std::f64::consts::LN_10).floor(), (hi / std::f64::consts::LN_10).ceil());
        let x = |lt: f64| ox + PAD_L + (lt - t0) / (t1 - t0).max(1e-9) * (W - PAD_L - 8.0);
        let y = |ls: f64| {
            oy + PAD_T + (1.0 - (ls / std::f64::consts::LN_10 - lo) / (hi - lo).max(1e-9)) * (H - PAD_T - PAD_B)
        };
        let _ = write!(
            o,
            r##"<rect x="{}" y="{}" width="{}" height="{}" fill="none" stroke="#999"/>"##,
            ox + PAD_L,
            oy + PAD_T,
            W - PAD_L - 8.0,
            H - PAD_T - PAD_B
        );
        let m = &s.selections[k].matched;
        let _ = write!(
            o,
            r#"<text x="{}" y="{}" font-weight="bold">PGV {:.2} m/s</text><text x="{}" y="{}">pulse {:.0} % (target {:.0} %), SF {:.2}-{:.2}</text>"#,
            ox + PAD_L,
            oy + 12.0,
            t.level_m_s,
            ox + PAD_L,
            oy + 24.0,
            100.0 * m.pulse_share,
            100.0 * t.pulse_probability,
            m.scale_factors[0],
            m.scale_factors[2]
        );
        // Decades on y.
        let mut d = lo;
        while d <= hi + 1e-9 {
            let yy = y(d * std::f64::consts::LN_10);
            let _ = write!(
                o,
                r##"<line x1="{}" x2="{}" y1="{yy}" y2="{yy}" stroke="#eee"/><text x="{}" y="{}" text-anchor="end" fill="#555">{}</text>"##,
                ox + PAD_L,
                ox + W - 8.0,
                ox + PAD_L - 3.0,
                yy + 3.0,
                fmt_pow(d)
            );
            d += 1.0;
        }
        for tk in [0.1, 0.3, 1.0, 3.0, 10.0] {
            let lt = f64::ln(tk);
            if lt >= t0 - 1e-9 && lt <= t1 + 1e-9 {
                let _ = write!(
                    o,
                    r##"<text x="{}" y="{}" text-anchor="middle" fill="#555">{tk}</text>"##,
                    x(lt),
                    oy + H - PAD_B + 12.0
                );
            }
        }
        let band: Vec<String> = (0..periods.len())
            .map(|i| {
                format!(
                    "{:.1},{:.1}",
                    x(periods[i].ln()),
                    y(t.spectrum.mean_ln_sa_g[i] - 1.96 * t.spectrum.sd_ln_sa[i])
                )
            })
            .chain((0..periods.len()).rev().map(|i| {
                format!(
                    "{:.1},{:.1}",
                    x(periods[i].ln()),
                    y(t.spectrum.mean_ln_sa_g[i] + 1.96 * t.spectrum.sd_ln_sa[i])
                )
            }))
            .collect();
        let _ = write!(o, r##"<polygon points="{}" fill="#1f77b4" fill-opacity="0.18"/>"##, band.join(" "));
        for r in sel {
            let _ = write!(
                o,
                r##"<polyline points="{}" fill="none" stroke="#888" stroke-opacity="0.45" stroke-width="0.7"/>"##,
                line(&x, &y, periods, r)
            );
        }
        let _ = write!(
            o,
            r##"<polyline points="{}" fill="none" stroke="#000" stroke-width="1.6"/>"##,
            line(&x, &y, periods, &t.spectrum.mean_ln_sa_g)
        );
        let _ = write!(
            o,
            r##"<polyline points="{}" fill="none" stroke="#d62728" stroke-width="1.4" stroke-dasharray="4 3"/>"##,
            line(&x, &y, periods, &m.mean_ln_sa)
        );
    }
    o.push_str("</svg>\n");
    o
}

fn fmt_pow(d: f64) -> String {
    let v = 10f64.powf(d);
    if (0.001..10000.0).contains(&v) { format!("{}", v) } else { format!("1e{d}") }
}

fn line(x: &dyn Fn(f64) -> f64, y: &dyn Fn(f64) -> f64, periods: &[f64], v: &[f64]) -> String {
    periods.iter().zip(v).map(|(t, s)| format!("{:.1},{:.1}", x(t.ln()), y(*s))).collect::<Vec<_>>().join(" ")
}

/// The scaling-bias figure (module docs).
pub fn bias_svg(s: &SiteAssessment) -> String {
    let (tw, th) = (620.0, 322.0);
    let mut o = String::new();
    let _ = write!(
        o,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{tw}" height="{th}" viewBox="0 0 {tw} {th}" font-family="sans-serif" font-size="11">"#
    );
    o.push_str(r#"<text x="10" y="18" font-size="13" font-weight="bold">Scaled over unscaled: the site scenario's motions scaled to the level against motions that have it</text>"#);
    let (x0, x1, y0, y1) = (70.0, 600.0, 40.0, 250.0);
    let (lo, hi) = (0.1f64.ln(), 10f64.ln());
    let y = |r: f64| y1 - (r.clamp(0.1, 10.0).ln() - lo) / (hi - lo) * (y1 - y0);
    let _ =
        write!(o, r##"<rect x="{x0}" y="{y0}" width="{}" height="{}" fill="none" stroke="#999"/>"##, x1 - x0, y1 - y0);
    for r in [0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0] {
        let yy = y(r);
        let stroke = if r == 1.0 { "#000" } else { "#eee" };
        let _ = write!(
            o,
            r##"<line x1="{x0}" x2="{x1}" y1="{yy}" y2="{yy}" stroke="{stroke}"/><text x="{}" y="{}" text-anchor="end" fill="#555">{r}</text>"##,
            x0 - 4.0,
            yy + 4.0
        );
    }
    let _ = write!(
        o,
        r##"<text x="14" y="{}" transform="rotate(-90 14 {})" text-anchor="middle">ratio (log)</text>"##,
        (y0 + y1) / 2.0,
        (y0 + y1) / 2.0
    );
    let n = s.bias.len().max(1) as f64;
    for (k, b) in s.bias.iter().enumerate() {
        let cx = x0 + (k as f64 + 0.5) / n * (x1 - x0);
        let _ = write!(
            o,
            r##"<text x="{cx}" y="{}" text-anchor="middle">PGV {:.2} m/s (SF {:.1}-{:.1})</text>"##,
            y1 + 16.0,
            b.level_m_s,
            b.scale_range[0],
            b.scale_range[1]
        );
        let _ = write!(
            o,
            r##"<text x="{cx}" y="{}" text-anchor="middle" fill="#ff7f0e">orange at pi/{:.1}</text>"##,
            y1 + 30.0,
            std::f64::consts::PI / b.alpha_mid_rad
        );
        let series = [
            ("P_O", &b.p_o, "#d62728"),
            ("P_O where near 0.5", &b.p_o_mid, "#ff7f0e"),
            ("as-built DS4", &b.asbuilt_ds4, "#1f77b4"),
        ];
        for (j, (name, r, col)) in series.into_iter().enumerate() {
            let px = cx + (j as f64 - 1.0) * 36.0;
            match r.ratio {
                Some(v) => {
                    if let Some((a, c)) = r.band {
                        let _ = write!(
                            o,
                            r#"<line x1="{px}" x2="{px}" y1="{}" y2="{}" stroke="{col}" stroke-width="2"/>"#,
                            y(a),
                            y(c)
                        );
                    }
                    let _ = write!(
                        o,
                        r#"<circle cx="{px}" cy="{}" r="4.5" fill="{col}"><title>{name}: {v:.3}</title></circle>"#,
                        y(v)
                    );
                }
                None => {
                    let _ = write!(
                        o,
                        r##"<text x="{px}" y="{}" text-anchor="middle" fill="{col}">n/a</text>"##,
                        y(1.0) - 6.0
                    );
                }
            }
        }
    }
    let _ = write!(
        o,
        r##"<circle cx="80" cy="307" r="4.5" fill="#d62728"/><text x="90" y="311">P_O at {:.3} rad</text><circle cx="200" cy="307" r="4.5" fill="#ff7f0e"/><text x="210" y="311">P_O where near 0.5</text><circle cx="320" cy="307" r="4.5" fill="#1f77b4"/><text x="330" y="311">as-built DS4</text><text x="440" y="311" fill="#555">bars: 5-95 % bootstrap</text>"##,
        s.bias.first().map(|b| b.alpha_rad).unwrap_or(0.0)
    );
    o.push_str("</svg>\n");
    o
}
