//! Figures of a portfolio run, as self-contained SVG: the map of bridges coloured by
//! their probability of the headline state (DS3 or worse) with the rupture and a scale,
//! the distribution over fields of the number of bridges at or beyond it, and the
//! exceedance curve of a risk run.

use crate::results::ScenarioResult;
use crate::scenario::Scenario;
use crate::text::num;
use std::fmt::Write;

/// Viridis, sampled at 9 stops (matplotlib's `viridis`).
const VIRIDIS: [[f64; 3]; 9] = [
    [68.0, 1.0, 84.0],
    [71.0, 44.0, 122.0],
    [59.0, 81.0, 139.0],
    [44.0, 113.0, 142.0],
    [33.0, 144.0, 141.0],
    [39.0, 173.0, 129.0],
    [92.0, 200.0, 99.0],
    [170.0, 220.0, 50.0],
    [253.0, 231.0, 37.0],
];

fn colour(t: f64) -> String {
    let t = t.clamp(0.0, 1.0) * 8.0;
    let k = (t.floor() as usize).min(7);
    let w = t - k as f64;
    let c: Vec<u8> = (0..3).map(|j| (VIRIDIS[k][j] + w * (VIRIDIS[k + 1][j] - VIRIDIS[k][j])).round() as u8).collect();
    format!("#{:02x}{:02x}{:02x}", c[0], c[1], c[2])
}

fn nice_ceiling(x: f64) -> f64 {
    if x <= 0.0 {
        return 1.0;
    }
    let e = 10f64.powf(x.log10().floor());
    [1.0, 1.2, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0]
        .iter()
        .map(|m| m * e)
        .find(|v| *v >= x * (1.0 - 1e-12))
        .unwrap_or(10.0 * e)
}

/// A tick label: the value to 6 decimals, printed shortest (`0.3`, not the
/// `0.30000000000000004` of 0.1 x 3).
pub fn tick(x: f64) -> String {
    num((x * 1e6).round() / 1e6)
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

/// `map.svg` of system `k`.
pub fn map(s: &Scenario, r: &ScenarioResult, k: usize) -> String {
    let h = r.headline_state();
    let ls = &r.limit_states[h];
    let p: Vec<f64> = r.systems[k].exceedance.iter().map(|e| e[h]).collect();
    let b = &s.inventory.bridges;
    let outline = s.rupture.geometry().surface_outline(&s.rupture);
    let lons = b.iter().map(|x| x.lon_deg).chain(outline.iter().map(|c| c[0]));
    let lats: Vec<f64> = b.iter().map(|x| x.lat_deg).chain(outline.iter().map(|c| c[1])).collect();
    let (lo0, lo1) = lons.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, z), v| (a.min(v), z.max(v)));
    let (la0, la1) = lats.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, z), v| (a.min(*v), z.max(*v)));
    let kx = ((la0 + la1) / 2.0).to_radians().cos();
    let (w_deg, h_deg) = (((lo1 - lo0) * kx).max(1e-3), (la1 - la0).max(1e-3));
    let plot_w = 720.0;
    let plot_h = (plot_w * h_deg / w_deg).clamp(300.0, 900.0);
    let sc = (plot_w / w_deg).min(plot_h / h_deg);
    let (ox, oy) = (60.0, 70.0);
    let x = |lon: f64| ox + (lon - lo0) * kx * sc;
    let y = |lat: f64| oy + (la1 - lat) * sc;
    let (wd, ht) = (plot_w + 200.0, plot_h + 140.0);
    let vmax = nice_ceiling(p.iter().copied().fold(0.0, f64::max));
    let mut o = String::new();
    let _ = writeln!(
        o,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{wd:.0}" height="{ht:.0}" viewBox="0 0 {wd:.0} {ht:.0}" font-family="sans-serif" font-size="13">"#
    );
    let _ = writeln!(o, r##"<rect width="100%" height="100%" fill="#ffffff"/>"##);
    let sys = if k == 0 { "as built" } else { "retrofitted" };
    let _ = writeln!(
        o,
        r#"<text x="{ox}" y="28" font-size="17" font-weight="bold">P(at or beyond {}) of each bridge, {sys}</text>"#,
        esc(ls)
    );
    let m = &r.systems[k].bridges_at_or_beyond[h].moments;
    let _ = writeln!(
        o,
        r##"<text x="{ox}" y="50" fill="#444">M {:.1} {}, {}, {} fields: {:.1} of {} bridges at or beyond {} on average (90 %: {:.1})</text>"##,
        s.rupture.magnitude,
        crate::rupture::mechanism_name(s.rupture.mechanism()),
        s.options.gmm.name(),
        r.fields,
        m.mean,
        b.len(),
        esc(ls),
        m.p90
    );
    let _ = writeln!(
        o,
        r##"<rect x="{ox}" y="{oy}" width="{:.1}" height="{:.1}" fill="#f4f6f8" stroke="#999"/>"##,
        w_deg * sc,
        h_deg * sc
    );
    // Rupture: surface projection and top edge.
    let pts: Vec<String> = outline.iter().map(|c| format!("{:.1},{:.1}", x(c[0]), y(c[1]))).collect();
    let _ = writeln!(
        o,
        r##"<polygon points="{}" fill="#e34a33" fill-opacity="0.25" stroke="#e34a33" stroke-width="1"/>"##,
        pts.join(" ")
    );
    let _ = writeln!(
        o,
        r##"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="#b30000" stroke-width="4" stroke-linecap="round"><title>rupture top edge</title></line>"##,
        x(outline[0][0]),
        y(outline[0][1]),
        x(outline[1][0]),
        y(outline[1][1])
    );
    let hy = s.rupture.hypocenter;
    let _ = writeln!(
        o,
        r##"<circle cx="{:.1}" cy="{:.1}" r="6" fill="none" stroke="#b30000" stroke-width="2"><title>hypocentre</title></circle>"##,
        x(hy.lon_deg),
        y(hy.lat_deg)
    );
    let mut order: Vec<usize> = (0..b.len()).collect();
    order.sort_by(|&i, &j| p[i].total_cmp(&p[j]));
    for i in order {
        let _ = writeln!(
            o,
            r##"<circle cx="{:.1}" cy="{:.1}" r="3.2" fill="{}" stroke="#333" stroke-width="0.3"><title>{}: {}</title></circle>"##,
            x(b[i].lon_deg),
            y(b[i].lat_deg),
            colour(p[i] / vmax),
            esc(&b[i].id),
            num((p[i] * 1e4).round() / 1e4)
        );
    }
    // Scale bar: a round length near a fifth of the width.
    let width_km = w_deg * 111.195;
    let bar_km = nice_ceiling(width_km / 5.0) / if nice_ceiling(width_km / 5.0) > width_km / 3.0 { 2.0 } else { 1.0 };
    let bar_px = bar_km / 111.195 * sc;
    let (bx, by) = (ox + 10.0, oy + h_deg * sc - 16.0);
    let _ = writeln!(o, r##"<rect x="{bx:.1}" y="{:.1}" width="{bar_px:.1}" height="5" fill="#222"/>"##, by);
    let _ = writeln!(o, r#"<text x="{bx:.1}" y="{:.1}">{} km</text>"#, by - 5.0, num(bar_km));
    // Colour bar.
    let (cx, cy, ch) = (ox + w_deg * sc + 30.0, oy + 20.0, 200.0);
    for j in 0..50 {
        let t = 1.0 - j as f64 / 50.0;
        let _ = writeln!(
            o,
            r#"<rect x="{cx:.1}" y="{:.1}" width="18" height="{:.2}" fill="{}"/>"#,
            cy + j as f64 * ch / 50.0,
            ch / 50.0 + 0.3,
            colour(t)
        );
    }
    let _ = writeln!(o, r#"<text x="{cx:.1}" y="{:.1}">P(&#8805; {})</text>"#, cy - 8.0, esc(ls));
    for j in 0..=4 {
        let t = j as f64 / 4.0;
        let _ =
            writeln!(o, r#"<text x="{:.1}" y="{:.1}">{}</text>"#, cx + 24.0, cy + ch * (1.0 - t) + 4.0, tick(t * vmax));
    }
    let _ = writeln!(o, r##"<text x="{cx:.1}" y="{:.1}" fill="#b30000">&#9644; rupture</text>"##, cy + ch + 30.0);
    let _ = writeln!(
        o,
        r##"<text x="{ox}" y="{:.1}" fill="#666">lon {:.2} to {:.2}, lat {:.2} to {:.2} (equirectangular)</text>"##,
        oy + h_deg * sc + 24.0,
        lo0,
        lo1,
        la0,
        la1
    );
    o += "</svg>\n";
    o
}

/// Bars of a histogram over [0, hi).
fn bars(values: &[f64], hi: f64, bins: usize) -> Vec<f64> {
    let mut c = vec![0.0; bins];
    for v in values {
        let k = ((v / hi) * bins as f64).floor() as usize;
        c[k.min(bins - 1)] += 1.0 / values.len() as f64;
    }
    c
}

/// `distribution.svg`: the number of bridges at or beyond the headline state over fields.
pub fn distribution(r: &ScenarioResult) -> String {
    let h = r.headline_state();
    let ls = &r.limit_states[h];
    let series: Vec<Vec<f64>> = r.systems.iter().map(|s| s.at_or_beyond.iter().map(|e| e[h]).collect()).collect();
    let top = series.iter().flatten().copied().fold(0.0, f64::max);
    let hi = nice_ceiling(top.max(1e-9));
    let bins = 40;
    let hist: Vec<Vec<f64>> = series.iter().map(|v| bars(v, hi, bins)).collect();
    let ymax = nice_ceiling(hist.iter().flatten().copied().fold(0.0, f64::max).max(1e-9));
    let (ox, oy, pw, ph) = (70.0, 60.0, 640.0, 300.0);
    let mut o = String::new();
    let _ = writeln!(
        o,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="760" height="430" viewBox="0 0 760 430" font-family="sans-serif" font-size="13">"#
    );
    let _ = writeln!(o, r##"<rect width="100%" height="100%" fill="#ffffff"/>"##);
    let _ = writeln!(
        o,
        r#"<text x="{ox}" y="28" font-size="17" font-weight="bold">Bridges at or beyond {} in a field ({} fields)</text>"#,
        esc(ls),
        r.fields
    );
    let colours = ["#3b6ea5", "#e08214"];
    for (k, hs) in hist.iter().enumerate() {
        for (j, v) in hs.iter().enumerate() {
            let bw = pw / bins as f64;
            let bh = v / ymax * ph;
            let _ = writeln!(
                o,
                r#"<rect x="{:.1}" y="{:.1}" width="{:.1}" height="{bh:.1}" fill="{}" fill-opacity="{}"/>"#,
                ox + j as f64 * bw,
                oy + ph - bh,
                bw - 1.0,
                colours[k % 2],
                if k == 0 { "0.85" } else { "0.6" }
            );
        }
        let m = &r.systems[k].bridges_at_or_beyond[h].moments;
        for (q, dash) in [(m.mean, ""), (m.p90, r#" stroke-dasharray="5,3""#)] {
            let xq = ox + q / hi * pw;
            let _ = writeln!(
                o,
                r#"<line x1="{xq:.1}" y1="{oy}" x2="{xq:.1}" y2="{:.1}" stroke="{}" stroke-width="2"{dash}/>"#,
                oy + ph,
                colours[k % 2]
            );
        }
        let name = if k == 0 { "as built" } else { "retrofitted" };
        let _ = writeln!(
            o,
            r#"<text x="{:.1}" y="{:.1}" fill="{}" text-anchor="end">{name}: mean {:.1}, 90 % {:.1}, 99 % {:.1}</text>"#,
            ox + pw - 6.0,
            oy + 18.0 + 18.0 * k as f64,
            colours[k % 2],
            m.mean,
            m.p90,
            m.p99
        );
    }
    let _ = writeln!(
        o,
        r##"<text x="{:.1}" y="{:.1}" fill="#555" text-anchor="end">solid line: mean; dashed: 90 % quantile</text>"##,
        ox + pw - 6.0,
        oy + 18.0 + 18.0 * hist.len() as f64
    );
    let _ =
        writeln!(o, r##"<line x1="{ox}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="#222"/>"##, oy + ph, ox + pw, oy + ph);
    let _ = writeln!(o, r##"<line x1="{ox}" y1="{oy}" x2="{ox}" y2="{:.1}" stroke="#222"/>"##, oy + ph);
    for j in 0..=5 {
        let t = j as f64 / 5.0;
        let _ = writeln!(
            o,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
            ox + t * pw,
            oy + ph + 18.0,
            num(t * hi)
        );
        let _ = writeln!(
            o,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="end">{}</text>"#,
            ox - 6.0,
            oy + ph * (1.0 - t) + 4.0,
            num((t * ymax * 1e4).round() / 1e4)
        );
    }
    axis_labels(
        &mut o,
        [ox, oy, pw, ph],
        &format!("expected number of bridges at or beyond {ls} in the field"),
        "share of fields",
    );
    o
}

/// The x label under and the y label left of the plot area [x, y, width, height], and
/// the closing tag.
fn axis_labels(o: &mut String, [ox, oy, pw, ph]: [f64; 4], x_label: &str, y_label: &str) {
    let _ = writeln!(
        o,
        r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
        ox + pw / 2.0,
        oy + ph + 42.0,
        esc(x_label)
    );
    let _ = writeln!(
        o,
        r#"<text transform="translate(18,{:.1}) rotate(-90)" text-anchor="middle">{}</text>"#,
        oy + ph / 2.0,
        esc(y_label)
    );
    *o += "</svg>\n";
}

/// An exceedance-curve figure: annual rate of exceeding x, log-log, one or two series.
pub fn exceedance(title: &str, x_label: &str, series: &[(&str, Vec<(f64, f64)>)]) -> String {
    let pts: Vec<(f64, f64)> =
        series.iter().flat_map(|s| s.1.iter().copied()).filter(|(x, y)| *x > 0.0 && *y > 0.0).collect();
    let mut o = String::new();
    let _ = writeln!(
        o,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="760" height="460" viewBox="0 0 760 460" font-family="sans-serif" font-size="13">"#
    );
    let _ = writeln!(o, r##"<rect width="100%" height="100%" fill="#ffffff"/>"##);
    let _ = writeln!(o, r#"<text x="80" y="28" font-size="17" font-weight="bold">{}</text>"#, esc(title));
    if pts.is_empty() {
        let _ = writeln!(o, r#"<text x="80" y="80">no field exceeds any level: nothing to plot</text>"#);
        o += "</svg>\n";
        return o;
    }
    let (x0, x1) = pts.iter().fold((f64::INFINITY, 0.0f64), |(a, b), (x, _)| (a.min(*x), b.max(*x)));
    let (y0, y1) = pts.iter().fold((f64::INFINITY, 0.0f64), |(a, b), (_, y)| (a.min(*y), b.max(*y)));
    let (lx0, lx1) = (x0.log10().floor(), x1.log10().ceil().max(x0.log10().floor() + 1.0));
    let (ly0, ly1) = (y0.log10().floor(), y1.log10().ceil().max(y0.log10().floor() + 1.0));
    let (ox, oy, pw, ph) = (80.0, 50.0, 620.0, 330.0);
    let px = |x: f64| ox + (x.log10() - lx0) / (lx1 - lx0) * pw;
    let py = |y: f64| oy + ph - (y.log10() - ly0) / (ly1 - ly0) * ph;
    let _ = writeln!(o, r##"<rect x="{ox}" y="{oy}" width="{pw}" height="{ph}" fill="none" stroke="#222"/>"##);
    for d in (lx0 as i64)..=(lx1 as i64) {
        let xv = ox + (d as f64 - lx0) / (lx1 - lx0) * pw;
        let _ = writeln!(
            o,
            r##"<line x1="{xv:.1}" y1="{oy}" x2="{xv:.1}" y2="{:.1}" stroke="#ddd"/><text x="{xv:.1}" y="{:.1}" text-anchor="middle">1e{d}</text>"##,
            oy + ph,
            oy + ph + 18.0
        );
    }
    for d in (ly0 as i64)..=(ly1 as i64) {
        let yv = oy + ph - (d as f64 - ly0) / (ly1 - ly0) * ph;
        let _ = writeln!(
            o,
            r##"<line x1="{ox}" y1="{yv:.1}" x2="{:.1}" y2="{yv:.1}" stroke="#ddd"/><text x="{:.1}" y="{:.1}" text-anchor="end">1e{d}</text>"##,
            ox + pw,
            ox - 6.0,
            yv + 4.0
        );
    }
    let colours = ["#3b6ea5", "#e08214"];
    for (k, (_, s)) in series.iter().enumerate() {
        let path: Vec<String> = s
            .iter()
            .filter(|(x, y)| *x > 0.0 && *y > 0.0)
            .map(|(x, y)| format!("{:.1},{:.1}", px(*x), py(*y)))
            .collect();
        let _ = writeln!(
            o,
            r#"<polyline points="{}" fill="none" stroke="{}" stroke-width="2.2"/>"#,
            path.join(" "),
            colours[k % 2]
        );
    }
    // The legend: a framed box in the top-right corner, each name beside a sample of
    // its line (issue 42: a bare label sat on the other curve).
    let (lx, ly) = (ox + pw - 190.0, oy + 10.0);
    let _ = writeln!(
        o,
        r##"<rect x="{lx:.1}" y="{ly:.1}" width="180" height="{:.1}" fill="#ffffff" fill-opacity="0.9" stroke="#999"/>"##,
        10.0 + 18.0 * series.len() as f64
    );
    for (k, (name, _)) in series.iter().enumerate() {
        let y = ly + 18.0 + 18.0 * k as f64;
        let _ = writeln!(
            o,
            r#"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="{}" stroke-width="2.2"/><text x="{:.1}" y="{:.1}">{}</text>"#,
            lx + 8.0,
            y - 4.0,
            lx + 36.0,
            y - 4.0,
            colours[k % 2],
            lx + 44.0,
            y,
            esc(name)
        );
    }
    axis_labels(&mut o, [ox, oy, pw, ph], x_label, "annual rate of exceedance (1/yr)");
    o
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_print_with_sensible_precision() {
        assert_eq!(tick(0.1 * 3.0), "0.3");
        assert_eq!(tick(0.75 * 0.4), "0.3");
        assert_eq!(tick(2.5e-7), "0");
        assert_eq!(tick(12.0), "12");
    }

    #[test]
    fn every_curve_has_its_own_legend_line_and_the_axes_their_units() {
        let svg = exceedance(
            "t",
            "network repair cost in an event (the unit of the inventory's replacement_cost)",
            &[("as built", vec![(1.0, 0.1), (10.0, 0.01)]), ("retrofitted", vec![(1.0, 0.05), (10.0, 0.001)])],
        );
        // A line sample of each colour beside each name, inside one framed box.
        for (name, colour) in [("as built", "#3b6ea5"), ("retrofitted", "#e08214")] {
            let i = svg.find(&format!(">{name}</text>")).unwrap();
            let before = &svg[..i];
            let line = before.rfind("<line").unwrap();
            assert!(before[line..].contains(&format!("stroke=\"{colour}\"")), "{name}");
        }
        assert!(svg.contains("replacement_cost)</text>") && svg.contains("annual rate of exceedance (1/yr)"));
    }
}
