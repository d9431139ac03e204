//! Maps of the network (hand-written SVG, as the portfolio's): each bridge a dot at its
//! position (equirectangular, x scaled by cos(latitude)), coloured by a category with
//! its legend and count.

use crate::design::NetworkDesign;
use crate::text::esc;
use std::fmt::Write as _;

/// A colour-blind-safe sequence (Okabe-Ito) for categories, then grey for the rest.
const COLOURS: [&str; 8] = ["#0072B2", "#E69F00", "#009E73", "#CC79A7", "#56B4E9", "#D55E00", "#F0E442", "#000000"];
const GREY: &str = "#c8c8c8";

/// One dot: lon, lat (degrees), category index (None: grey background).
pub type Dot = (f64, f64, Option<usize>);

/// The SVG of `dots` with `title` and the category names `legend` (in order).
pub fn scatter(title: &str, dots: &[Dot], legend: &[String], background: &str) -> String {
    let at: Vec<(usize, String)> = legend.iter().cloned().enumerate().collect();
    scatter_with(title, dots, &at, background)
}

/// [`scatter`] with each legend entry's category index given.
pub fn scatter_with(title: &str, dots: &[Dot], legend: &[(usize, String)], background: &str) -> String {
    let (w, h, pad, right) = (760.0, 620.0, 40.0, 230.0);
    let lon = |d: &Dot| d.0;
    let lat = |d: &Dot| d.1;
    let (x0, x1) = dots.iter().map(lon).fold((f64::INFINITY, f64::NEG_INFINITY), |a, x| (a.0.min(x), a.1.max(x)));
    let (y0, y1) = dots.iter().map(lat).fold((f64::INFINITY, f64::NEG_INFINITY), |a, y| (a.0.min(y), a.1.max(y)));
    let k = ((y0 + y1) / 2.0).to_radians().cos();
    let (sx, sy) = (((x1 - x0) * k).max(1e-6), (y1 - y0).max(1e-6));
    let scale = ((w - right - 2.0 * pad) / sx).min((h - 2.0 * pad - 30.0) / sy);
    let px = |x: f64| pad + (x - x0) * k * scale;
    let py = |y: f64| h - pad - (y - y0) * scale;
    let mut s = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 {w} {h}\" width=\"{w}\" height=\"{h}\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"{w}\" height=\"{h}\" fill=\"white\"/>\n<text x=\"{pad}\" y=\"24\" font-size=\"15\">{}</text>\n",
        esc(title)
    );
    let mut counts = vec![0usize; COLOURS.len()];
    let mut grey = 0;
    // Background first, then each category on top.
    for d in dots.iter().filter(|d| d.2.is_none()) {
        grey += 1;
        let _ = writeln!(s, "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"2\" fill=\"{GREY}\"/>", px(d.0), py(d.1));
    }
    for d in dots.iter().filter(|d| d.2.is_some()) {
        let c = d.2.unwrap_or(0);
        counts[c % COLOURS.len()] += 1;
        let _ = writeln!(
            s,
            "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"3.2\" fill=\"{}\" stroke=\"white\" stroke-width=\"0.5\"/>",
            px(d.0),
            py(d.1),
            COLOURS[c % COLOURS.len()]
        );
    }
    let lx = w - right + 10.0;
    for (row, (c, name)) in legend.iter().enumerate() {
        let y = 60.0 + 20.0 * row as f64;
        let _ = writeln!(
            s,
            "<circle cx=\"{lx}\" cy=\"{y}\" r=\"5\" fill=\"{}\"/><text x=\"{}\" y=\"{}\">{} ({})</text>",
            COLOURS[c % COLOURS.len()],
            lx + 12.0,
            y + 4.0,
            esc(name),
            counts[c % COLOURS.len()]
        );
    }
    let y = 60.0 + 20.0 * legend.len() as f64;
    let _ = writeln!(
        s,
        "<circle cx=\"{lx}\" cy=\"{y}\" r=\"4\" fill=\"{GREY}\"/><text x=\"{}\" y=\"{}\">{} ({grey})</text>",
        lx + 12.0,
        y + 4.0,
        esc(background)
    );
    // A 10 km scale bar.
    let km = 10.0 / 111.195 * scale;
    let _ = writeln!(
        s,
        "<line x1=\"{pad}\" y1=\"{0}\" x2=\"{1:.1}\" y2=\"{0}\" stroke=\"black\" stroke-width=\"2\"/><text x=\"{pad}\" y=\"{2}\">10 km</text>",
        h - 14.0,
        pad + km,
        h - 20.0
    );
    s + "</svg>\n"
}

/// `design_map.svg`: each in-class bridge by its cost-optimal alpha (or "no admissible
/// alpha"), the others grey.
pub fn design_map(d: &NetworkDesign) -> String {
    // The alphas that occur, in order; then "no admissible alpha" in a colour of its own.
    let mut used: Vec<f64> = d.bridges.iter().filter_map(|b| b.cost_optimal_alpha).collect();
    used.sort_by(f64::total_cmp);
    used.dedup();
    let mut legend: Vec<String> =
        used.iter().map(|a| format!("alpha {a:.4} rad (pi/{:.1})", std::f64::consts::PI / a)).collect();
    legend.push("in class, no admissible alpha".into());
    let none = COLOURS.len() - 1;
    let dots: Vec<Dot> = d
        .inventory
        .bridges
        .iter()
        .zip(&d.bridges)
        .map(|(b, r)| {
            let c = r
                .in_class
                .then(|| r.cost_optimal_alpha.and_then(|a| used.iter().position(|x| *x == a)).unwrap_or(none));
            (b.lon_deg, b.lat_deg, c)
        })
        .collect();
    // The "none" category is drawn in the last colour (black) with its legend entry.
    let mut legend_at: Vec<(usize, String)> = legend[..used.len()].iter().cloned().enumerate().collect();
    legend_at.push((none, legend[used.len()].clone()));
    scatter_with(
        "Cost-optimal rocking footing of each in-class bridge (surrogates)",
        &dots,
        &legend_at,
        "not in the class (HAZUS class)",
    )
}

/// `chosen_map.svg`: the bridges a choice retrofits, by alpha, at `budget`.
pub fn chosen_map(
    inv: &rockfrag_portfolio::Inventory,
    ev: &crate::optimise::Evaluation,
    choice: &[usize],
    budget: f64,
) -> String {
    let mut alphas: Vec<f64> = ev.options.iter().flat_map(|o| o.iter().filter_map(|x| x.alpha_rad)).collect();
    alphas.sort_by(f64::total_cmp);
    alphas.dedup();
    let legend: Vec<String> = alphas.iter().map(|a| format!("retrofit at alpha {a:.4} rad")).collect();
    let dots: Vec<Dot> = inv
        .bridges
        .iter()
        .zip(choice)
        .enumerate()
        .map(|(i, (b, &o))| {
            let c = ev.options[i][o].alpha_rad.and_then(|a| alphas.iter().position(|x| *x == a));
            (b.lon_deg, b.lat_deg, if o == 0 { None } else { c })
        })
        .collect();
    let title = format!("The optimum's retrofits with a budget of {}", crate::text::short(budget));
    scatter(&title, &dots, &legend, "as built")
}
