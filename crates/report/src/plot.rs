//! Minimal SVG charts (lines and scatter, linear or log axes, legend) for the fragility
//! figures and the study report. Hand-written: text is emitted as SVG `<text>` in a
//! generic sans-serif font, so no font library is needed to draw or read a figure.

use crate::layout::text_width;
use std::fmt::Write;

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    /// Polyline.
    Line,
    /// Dashed polyline.
    Dashed,
    /// Circles.
    Points,
    /// A shaded band: `points` holds the lower edge left to right, then the upper edge
    /// right to left (see [`band`]); not in the legend.
    Band,
}

/// [`band`] with a name for the legend (bands of one name share one entry).
pub fn named_band(name: &str, tri: &[(f64, f64, f64)], color: Option<usize>) -> Series {
    Series { name: name.into(), ..band(tri, color) }
}

/// A shaded band series from (x, lower, upper) triples.
pub fn band(tri: &[(f64, f64, f64)], color: Option<usize>) -> Series {
    let mut points: Vec<(f64, f64)> = tri.iter().map(|t| (t.0, t.1)).collect();
    points.extend(tri.iter().rev().map(|t| (t.0, t.2)));
    Series { name: String::new(), points, style: Style::Band, color }
}

/// One series.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend label.
    pub name: String,
    /// (x, y) points; non-finite points are skipped.
    pub points: Vec<(f64, f64)>,
    /// Style.
    pub style: Style,
    /// Palette index (None: the series' position), so a solid and a dashed series can
    /// share a colour.
    pub color: Option<usize>,
}

/// A chart.
#[derive(Debug, Clone)]
pub struct Chart {
    /// Title.
    pub title: String,
    /// x-axis label with unit.
    pub x_label: String,
    /// y-axis label with unit.
    pub y_label: String,
    /// Logarithmic x axis.
    pub x_log: bool,
    /// Fixed y range (default: from the data).
    pub y_range: Option<(f64, f64)>,
    /// Fixed x range (default: from the data).
    pub x_range: Option<(f64, f64)>,
    /// Draw the line y = x (predicted-versus-actual plots).
    pub diagonal: bool,
    /// Series.
    pub series: Vec<Series>,
}

impl Chart {
    /// A fragility chart: probability in [0, 1] against PGV (m/s) on a log axis.
    pub fn fragility(title: &str, series: Vec<Series>) -> Chart {
        Chart {
            title: title.into(),
            x_label: "PGV (m/s)".into(),
            y_label: "Probability".into(),
            x_log: true,
            y_range: Some((0.0, 1.0)),
            x_range: None,
            diagonal: false,
            series,
        }
    }
}

const COLORS: [&str; 10] =
    ["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"];

fn nice_ticks(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    let span = (hi - lo).max(1e-12);
    let raw = span / n as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 2.5, 5.0, 10.0].iter().map(|m| m * mag).find(|s| *s >= raw).unwrap_or(10.0 * mag);
    let mut t = (lo / step).ceil() * step;
    let mut out = Vec::new();
    while t <= hi + 1e-9 * span {
        out.push(if t.abs() < 1e-12 * span { 0.0 } else { t });
        t += step;
    }
    out
}

fn fmt_tick(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else if v.abs() >= 1e4 || v.abs() < 1e-3 {
        format!("{v:.0e}")
    } else {
        let s = format!("{v:.4}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    }
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

/// The plot area of a chart and its data ranges: where a data point lands on the
/// canvas.
struct Frame {
    /// Canvas width and height, px.
    w: f64,
    h: f64,
    /// Left and top margins, px.
    ml: f64,
    mt: f64,
    /// Plot width and height, px.
    pw: f64,
    ph: f64,
    x0: f64,
    x1: f64,
    y0: f64,
    y1: f64,
    x_log: bool,
    /// The legend's entries, to the right of the plot.
    legend: Vec<LegendEntry>,
}

impl Frame {
    /// The frame of chart `c`: the data's extent (finite points only; positive x on a
    /// log axis), overridden by the chart's ranges, padded by 5 % in y, squared for a
    /// diagonal.
    fn of(c: &Chart) -> Frame {
        let (w, h): (f64, f64) = (800.0, 480.0);
        let (ml, mr, mt, mb) = (80.0, 270.0, 40.0, 60.0);
        let pts = c.series.iter().flat_map(|s| s.points.iter()).filter(|p| c.plottable(p));
        let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
        for &(x, y) in pts {
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
        if !x0.is_finite() {
            (x0, x1, y0, y1) = (if c.x_log { 0.1 } else { 0.0 }, 1.0, 0.0, 1.0);
        }
        if let Some((a, b)) = c.x_range {
            (x0, x1) = (a, b);
        }
        if let Some((a, b)) = c.y_range {
            (y0, y1) = (a, b);
        } else {
            let pad = 0.05 * (y1 - y0).max(1e-9);
            y0 -= pad;
            y1 += pad;
        }
        if c.diagonal {
            let lo = x0.min(y0);
            let hi = x1.max(y1);
            (x0, x1, y0, y1) = (lo, hi, lo, hi);
        }
        if x1 <= x0 {
            x1 = x0 + 1.0;
        }
        if y1 <= y0 {
            y1 = y0 + 1.0;
        }
        // The canvas grows to hold the title and the legend (its widest entry, and one
        // row of 20 px per entry), so that no text leaves the picture.
        let entries = legend_entries(c);
        let widest = entries.iter().map(|e| text_width(&e.name, 12.0)).fold(0.0, f64::max);
        let legend_w = 12.0 + 30.0 + widest + 10.0;
        let w = w.max(ml + (w - ml - mr) + legend_w).max(text_width(&c.title, 16.0) + 20.0);
        let h = h.max(mt + 14.0 + 20.0 * entries.len() as f64 + 10.0);
        Frame { w, h, ml, mt, pw: 800.0 - ml - mr, ph: h - mt - mb, x0, x1, y0, y1, x_log: c.x_log, legend: entries }
    }

    /// Canvas x of data x.
    fn tx(&self, x: f64) -> f64 {
        let (ml, pw, x0, x1) = (self.ml, self.pw, self.x0, self.x1);
        if self.x_log { ml + (x.ln() - x0.ln()) / (x1.ln() - x0.ln()) * pw } else { ml + (x - x0) / (x1 - x0) * pw }
    }

    /// Canvas y of data y.
    fn ty(&self, y: f64) -> f64 {
        self.mt + self.ph - (y - self.y0) / (self.y1 - self.y0) * self.ph
    }

    /// The x ticks: 1, 2, 5 per decade on a log axis, nice steps otherwise.
    fn x_ticks(&self) -> Vec<f64> {
        let (x0, x1) = (self.x0, self.x1);
        if !self.x_log {
            return nice_ticks(x0, x1, 6);
        }
        let mut v = Vec::new();
        let mut d = 10f64.powf(x0.log10().floor());
        while d <= x1 * 1.0001 {
            for m in [1.0, 2.0, 5.0] {
                let t = d * m;
                if t >= x0 * 0.9999 && t <= x1 * 1.0001 {
                    v.push(t);
                }
            }
            d *= 10.0;
        }
        v
    }
}

impl Chart {
    /// Whether a point can be drawn (finite; positive x on a log axis).
    fn plottable(&self, p: &(f64, f64)) -> bool {
        p.0.is_finite() && p.1.is_finite() && (!self.x_log || p.0 > 0.0)
    }
}

/// Renders a line/scatter chart as a standalone SVG document (800 x 480 px): the frame and axes, the shaded
/// bands under the lines, then each other series with its legend entry.
pub fn render_svg(c: &Chart) -> String {
    let f = Frame::of(c);
    let mut s = String::new();
    svg_axes(&mut s, c, &f);
    svg_bands(&mut s, c, &f);
    svg_series(&mut s, c, &f);
    s.push_str("</svg>\n");
    s
}

/// The canvas, the title, the grid with its ticks, the axis labels and the diagonal.
fn svg_axes(s: &mut String, c: &Chart, f: &Frame) {
    let (w, h, ml, mt, pw, ph) = (f.w, f.h, f.ml, f.mt, f.pw, f.ph);
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="Helvetica, Arial, sans-serif">"#
    );
    let _ = writeln!(s, r#"<rect width="{w}" height="{h}" fill="white"/>"#);
    // The title over the plot, or over the canvas when it is wider than the plot.
    let tx_title = if text_width(&c.title, 16.0) + 20.0 <= 2.0 * (ml + pw / 2.0) { ml + pw / 2.0 } else { w / 2.0 };
    let _ = writeln!(s, r#"<text x="{tx_title}" y="24" font-size="16" text-anchor="middle">{}</text>"#, esc(&c.title));
    for t in &f.x_ticks() {
        let x = f.tx(*t);
        let _ = writeln!(s, r##"<line x1="{x:.1}" y1="{mt}" x2="{x:.1}" y2="{:.1}" stroke="#e0e0e0"/>"##, mt + ph);
        let _ = writeln!(
            s,
            r#"<text x="{x:.1}" y="{:.1}" font-size="12" text-anchor="middle">{}</text>"#,
            mt + ph + 18.0,
            fmt_tick(*t)
        );
    }
    for t in nice_ticks(f.y0, f.y1, 6) {
        let y = f.ty(t);
        let _ = writeln!(s, r##"<line x1="{ml}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="#e0e0e0"/>"##, ml + pw);
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{:.1}" font-size="12" text-anchor="end">{}</text>"#,
            ml - 6.0,
            y + 4.0,
            fmt_tick(t)
        );
    }
    let _ = writeln!(s, r#"<rect x="{ml}" y="{mt}" width="{pw}" height="{ph}" fill="none" stroke="black"/>"#);
    let _ = writeln!(
        s,
        r#"<text x="{:.1}" y="{:.1}" font-size="14" text-anchor="middle">{}</text>"#,
        ml + pw / 2.0,
        h - 16.0,
        esc(&c.x_label)
    );
    let _ = writeln!(
        s,
        r#"<text x="18" y="{:.1}" font-size="14" text-anchor="middle" transform="rotate(-90 18 {:.1})">{}</text>"#,
        mt + ph / 2.0,
        mt + ph / 2.0,
        esc(&c.y_label)
    );
    if c.diagonal {
        let _ = writeln!(
            s,
            r##"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="#444" stroke-dasharray="4 3"/>"##,
            f.tx(f.x0),
            f.ty(f.x0),
            f.tx(f.x1),
            f.ty(f.x1)
        );
    }
    let _ = writeln!(s, r#"<clipPath id="plot"><rect x="{ml}" y="{mt}" width="{pw}" height="{ph}"/></clipPath>"#);
}

/// The bands, first, under the lines.
fn svg_bands(s: &mut String, c: &Chart, f: &Frame) {
    for (i, ser) in c.series.iter().enumerate().filter(|(_, s)| s.style == Style::Band) {
        let col = COLORS[ser.color.unwrap_or(i) % COLORS.len()];
        let pts: Vec<String> = ser
            .points
            .iter()
            .filter(|p| c.plottable(p))
            .map(|(x, y)| format!("{:.1},{:.1}", f.tx(*x), f.ty(y.clamp(f.y0, f.y1))))
            .collect();
        let _ = writeln!(
            s,
            r#"<polygon points="{}" fill="{col}" fill-opacity="0.15" stroke="none" clip-path="url(#plot)"/>"#,
            pts.join(" ")
        );
    }
}

/// Every series but the bands, then the legend to the right of the plot: one entry per
/// line or point series, and one per distinct band name (a shaded swatch).
fn svg_series(s: &mut String, c: &Chart, f: &Frame) {
    for (i, ser) in c.series.iter().enumerate() {
        if ser.style == Style::Band {
            continue;
        }
        let col = COLORS[ser.color.unwrap_or(i) % COLORS.len()];
        let ok: Vec<(f64, f64)> = ser.points.iter().cloned().filter(|p| c.plottable(p)).collect();
        let dash = if ser.style == Style::Dashed { r#" stroke-dasharray="6 4""# } else { "" };
        match ser.style {
            Style::Points => {
                for (x, y) in &ok {
                    let _ = writeln!(
                        s,
                        r#"<circle cx="{:.1}" cy="{:.1}" r="2.5" fill="{col}" fill-opacity="0.6" clip-path="url(#plot)"/>"#,
                        f.tx(*x),
                        f.ty(*y)
                    );
                }
            }
            Style::Band => {}
            Style::Line | Style::Dashed => {
                let path: Vec<String> = ok.iter().map(|(x, y)| format!("{:.1},{:.1}", f.tx(*x), f.ty(*y))).collect();
                let _ = writeln!(
                    s,
                    r#"<polyline points="{}" fill="none" stroke="{col}" stroke-width="2"{dash} clip-path="url(#plot)"/>"#,
                    path.join(" ")
                );
            }
        }
    }
    let lx = f.ml + f.pw + 12.0;
    for (slot, e) in f.legend.iter().enumerate() {
        let ly = f.mt + 14.0 + 20.0 * slot as f64;
        let col = e.color;
        match e.style {
            Style::Points => {
                let _ = writeln!(s, r#"<circle cx="{:.1}" cy="{:.1}" r="4" fill="{col}"/>"#, lx + 12.0, ly - 4.0);
            }
            Style::Band => {
                let _ = writeln!(
                    s,
                    r#"<rect x="{lx:.1}" y="{:.1}" width="24" height="10" fill="{col}" fill-opacity="0.25"/>"#,
                    ly - 9.0
                );
            }
            Style::Line | Style::Dashed => {
                let dash = if e.style == Style::Dashed { r#" stroke-dasharray="6 4""# } else { "" };
                let _ = writeln!(
                    s,
                    r#"<line x1="{lx:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="{col}" stroke-width="2"{dash}/>"#,
                    ly - 4.0,
                    lx + 24.0,
                    ly - 4.0
                );
            }
        }
        let _ = writeln!(s, r#"<text x="{:.1}" y="{ly:.1}" font-size="12">{}</text>"#, lx + 30.0, esc(&e.name));
    }
}

/// One entry of a chart's legend.
struct LegendEntry {
    name: String,
    style: Style,
    color: &'static str,
}

/// The legend of a chart: every line and point series in order, then one entry per
/// distinct name of the named bands (in the bands' colour when they share one, grey
/// otherwise).
fn legend_entries(c: &Chart) -> Vec<LegendEntry> {
    let color = |i: usize, ser: &Series| COLORS[ser.color.unwrap_or(i) % COLORS.len()];
    let mut out: Vec<LegendEntry> = c
        .series
        .iter()
        .enumerate()
        .filter(|(_, s)| s.style != Style::Band)
        .map(|(i, s)| LegendEntry { name: s.name.clone(), style: s.style, color: color(i, s) })
        .collect();
    let mut bands: Vec<LegendEntry> = Vec::new();
    for (i, s) in c.series.iter().enumerate().filter(|(_, s)| s.style == Style::Band && !s.name.is_empty()) {
        match bands.iter_mut().find(|b| b.name == s.name) {
            Some(b) if b.color != color(i, s) => b.color = "#888888",
            Some(_) => {}
            None => bands.push(LegendEntry { name: s.name.clone(), style: Style::Band, color: color(i, s) }),
        }
    }
    out.extend(bands);
    out
}

/// One histogram panel.
#[derive(Debug, Clone)]
pub struct Histogram {
    /// Panel title.
    pub title: String,
    /// x-axis label with unit.
    pub x_label: String,
    /// The values (non-finite or, on a log axis, non-positive values are skipped).
    pub values: Vec<f64>,
    /// Logarithmic bins.
    pub x_log: bool,
    /// Number of bins.
    pub bins: usize,
}

/// Renders up to four histogram panels in a 2 x 2 grid (1000 x 720 px), counts on the
/// y axes, with the median marked.
pub fn render_histograms(title: &str, panels: &[Histogram]) -> String {
    let (w, h) = (1000.0, 720.0);
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="Helvetica, Arial, sans-serif">"#
    );
    let _ = writeln!(s, r#"<rect width="{w}" height="{h}" fill="white"/>"#);
    let _ = writeln!(s, r#"<text x="{}" y="26" font-size="18" text-anchor="middle">{}</text>"#, w / 2.0, esc(title));
    for (k, p) in panels.iter().take(4).enumerate() {
        let (ox, oy) = (if k % 2 == 0 { 0.0 } else { w / 2.0 }, if k < 2 { 40.0 } else { 40.0 + (h - 40.0) / 2.0 });
        let (pw, ph) = (w / 2.0 - 110.0, (h - 40.0) / 2.0 - 90.0);
        let (ml, mt) = (ox + 70.0, oy + 30.0);
        let vals: Vec<f64> = p.values.iter().cloned().filter(|v| v.is_finite() && (!p.x_log || *v > 0.0)).collect();
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{:.1}" font-size="14" text-anchor="middle">{}</text>"#,
            ml + pw / 2.0,
            oy + 18.0,
            esc(&format!("({}) {}", (b'a' + k as u8) as char, p.title))
        );
        if vals.is_empty() {
            continue;
        }
        let f = |v: f64| if p.x_log { v.ln() } else { v };
        let (mut lo, mut hi) =
            vals.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(f(*v)), b.max(f(*v))));
        if hi <= lo {
            hi = lo + 1.0;
            lo -= 1.0;
        }
        let nb = p.bins.max(1);
        let mut counts = vec![0usize; nb];
        for v in &vals {
            let i = (((f(*v) - lo) / (hi - lo)) * nb as f64).floor() as usize;
            counts[i.min(nb - 1)] += 1;
        }
        let cmax = *counts.iter().max().unwrap_or(&1) as f64;
        let ytop = 1.12 * cmax;
        let yt = nice_ticks(0.0, ytop, 4);
        let tx = |u: f64| ml + (u - lo) / (hi - lo) * pw;
        let ty = |c: f64| mt + ph - c / ytop * ph;
        for t in &yt {
            let y = ty(*t);
            let _ =
                writeln!(s, r##"<line x1="{ml:.1}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="#e0e0e0"/>"##, ml + pw);
            let _ = writeln!(
                s,
                r#"<text x="{:.1}" y="{:.1}" font-size="11" text-anchor="end">{}</text>"#,
                ml - 5.0,
                y + 4.0,
                fmt_tick(*t)
            );
        }
        for (i, c) in counts.iter().enumerate() {
            let (x0, x1) = (tx(lo + (hi - lo) * i as f64 / nb as f64), tx(lo + (hi - lo) * (i + 1) as f64 / nb as f64));
            let y = ty(*c as f64);
            let _ = writeln!(
                s,
                r##"<rect x="{x0:.1}" y="{y:.1}" width="{:.1}" height="{:.1}" fill="#1f77b4" fill-opacity="0.75" stroke="white" stroke-width="0.5"/>"##,
                (x1 - x0).max(0.5),
                mt + ph - y
            );
        }
        // x ticks.
        let xt: Vec<f64> = if p.x_log {
            let mut v = Vec::new();
            let mut d = 10f64.powf((lo.exp()).log10().floor());
            while d <= hi.exp() * 1.0001 {
                for m in [1.0, 2.0, 5.0] {
                    let t = d * m;
                    if t.ln() >= lo - 1e-9 && t.ln() <= hi + 1e-9 {
                        v.push(t);
                    }
                }
                d *= 10.0;
            }
            v
        } else {
            nice_ticks(lo, hi, 5)
        };
        for t in xt {
            let x = tx(f(t));
            let _ = writeln!(
                s,
                r##"<line x1="{x:.1}" y1="{:.1}" x2="{x:.1}" y2="{:.1}" stroke="black"/>"##,
                mt + ph,
                mt + ph + 4.0
            );
            let _ = writeln!(
                s,
                r#"<text x="{x:.1}" y="{:.1}" font-size="11" text-anchor="middle">{}</text>"#,
                mt + ph + 17.0,
                fmt_tick(t)
            );
        }
        let mut sorted = vals.clone();
        sorted.sort_by(f64::total_cmp);
        // The median as the report's tables give it (type 7: interpolated between the two
        // middle values of an even count).
        let pos = 0.5 * (sorted.len() - 1) as f64;
        let (i, fr) = (pos.floor() as usize, pos.fract());
        let med = if i + 1 < sorted.len() { sorted[i] * (1.0 - fr) + sorted[i + 1] * fr } else { sorted[i] };
        let xm = tx(f(med));
        let _ = writeln!(
            s,
            r##"<line x1="{xm:.1}" y1="{mt:.1}" x2="{xm:.1}" y2="{:.1}" stroke="#d62728" stroke-width="2" stroke-dasharray="5 3"/>"##,
            mt + ph
        );
        let _ = writeln!(
            s,
            r##"<text x="{:.1}" y="{:.1}" font-size="11" fill="#d62728">median {}</text>"##,
            xm + 4.0,
            mt + 12.0,
            fmt_tick((med * 1000.0).round() / 1000.0)
        );
        let _ = writeln!(
            s,
            r#"<rect x="{ml:.1}" y="{mt:.1}" width="{pw:.1}" height="{ph:.1}" fill="none" stroke="black"/>"#
        );
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{:.1}" font-size="12" text-anchor="middle">{}</text>"#,
            ml + pw / 2.0,
            mt + ph + 36.0,
            esc(&p.x_label)
        );
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{:.1}" font-size="12" text-anchor="middle" transform="rotate(-90 {:.1} {:.1})">number of motions</text>"#,
            ox + 22.0,
            mt + ph / 2.0,
            ox + 22.0,
            mt + ph / 2.0
        );
    }
    s.push_str("</svg>\n");
    s
}

/// Fig. 21-style chart of a curve set.
pub fn curves_chart(title: &str, pts: &[rockfrag_fragility::CurvePoint]) -> Chart {
    let col = |f: fn(&rockfrag_fragility::CurvePoint) -> f64| pts.iter().map(|p| (p.pgv_m_s, f(p))).collect::<Vec<_>>();
    let s = |name: &str, f: fn(&rockfrag_fragility::CurvePoint) -> f64, style| Series {
        name: name.into(),
        points: col(f),
        style,
        color: None,
    };
    Chart::fragility(
        title,
        vec![
            s("P_C rocking column (DS1)", |p| p.p_column, Style::Line),
            s("P_I rocking impact", |p| p.p_impact, Style::Line),
            s("P_O rocking overturn", |p| p.p_overturn, Style::Line),
            s("As-built DS1", |p| p.asbuilt[0], Style::Dashed),
            s("As-built DS2", |p| p.asbuilt[1], Style::Dashed),
            s("As-built DS3", |p| p.asbuilt[2], Style::Dashed),
            s("As-built DS4", |p| p.asbuilt[3], Style::Dashed),
            s("P(U)", |p| p.p_uplift, Style::Dashed),
        ],
    )
}

/// The slenderness sweep of `rockfrag design --svg`: the largest excess of rocking
/// overturning over as-built DS4 and of rocking column damage over as-built DS1, per
/// alpha (the design admits alpha where both are at most 0), with the zero line over
/// `alpha_range_rad`.
pub fn design_chart(model_set: &str, pts: &[rockfrag_fragility::DesignPoint], alpha_range_rad: (f64, f64)) -> Chart {
    let line = |name: &str, f: fn(&rockfrag_fragility::DesignPoint) -> f64| Series {
        name: name.into(),
        points: pts.iter().map(|p| (p.alpha_rad, f(p))).collect(),
        style: Style::Line,
        color: None,
    };
    Chart {
        title: format!("Slenderness design, models {model_set}"),
        x_label: "alpha (rad)".into(),
        y_label: "Largest excess over the PGV range".into(),
        x_log: false,
        y_range: None,
        x_range: None,
        diagonal: false,
        series: vec![
            line("P_O - as-built DS4", |p| p.max_overturn_excess),
            line("P_C - as-built DS1", |p| p.max_column_excess),
            Series {
                name: "zero".into(),
                points: vec![(alpha_range_rad.0, 0.0), (alpha_range_rad.1, 0.0)],
                style: Style::Dashed,
                color: None,
            },
        ],
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::layout::texts_outside;

    /// Checks that `svg` is well-formed XML as far as a renderer needs: every element
    /// closed in order, attributes quoted, no stray `<` or `&` in text. Returns the text
    /// content of the `<text>` elements.
    fn well_formed_texts(svg: &str) -> Vec<String> {
        let mut stack: Vec<String> = Vec::new();
        let mut texts = Vec::new();
        let mut rest = svg;
        let mut in_text = false;
        while let Some(i) = rest.find('<') {
            let body = &rest[..i];
            assert!(!body.contains('>'), "a stray '>' in {body:?}");
            for (k, _) in body.match_indices('&') {
                let ent = &body[k..];
                assert!(
                    ["&amp;", "&lt;", "&gt;", "&quot;", "&apos;"].iter().any(|e| ent.starts_with(e)),
                    "an unescaped '&' in {body:?}"
                );
            }
            if in_text && !body.trim().is_empty() {
                texts.push(body.to_string());
            }
            let j = rest[i..].find('>').expect("an unclosed tag") + i;
            let tag = &rest[i + 1..j];
            assert_eq!(tag.matches('"').count() % 2, 0, "unbalanced quotes in <{tag}>");
            if let Some(name) = tag.strip_prefix('/') {
                assert_eq!(stack.pop().as_deref(), Some(name.trim()), "</{name}> closes the wrong element");
                in_text = false;
            } else if !tag.starts_with('?') && !tag.starts_with('!') && !tag.ends_with('/') {
                let name = tag.split_whitespace().next().unwrap().to_string();
                in_text = name == "text";
                stack.push(name);
            }
            rest = &rest[j + 1..];
        }
        assert!(stack.is_empty(), "unclosed elements {stack:?}");
        texts
    }

    #[test]
    fn a_chart_is_well_formed_svg_with_its_labels_as_text() {
        let chart = Chart::fragility(
            "P(O) & as-built <DS4>",
            vec![
                Series {
                    name: "overturning".into(),
                    points: vec![(0.05, 0.0), (0.5, 0.2), (2.0, 0.9)],
                    style: Style::Line,
                    color: None,
                },
                Series {
                    name: "as-built DS4".into(),
                    points: vec![(0.05, 0.01), (0.5, 0.6), (2.0, 1.0)],
                    style: Style::Dashed,
                    color: None,
                },
            ],
        );
        let svg = render_svg(&chart);
        assert!(svg.contains("<svg") && svg.contains("xmlns=\"http://www.w3.org/2000/svg\""));
        assert!(!svg.contains("NaN") && !svg.contains("inf"), "a non-finite coordinate");
        let texts = well_formed_texts(&svg);
        for label in ["P(O) &amp; as-built &lt;DS4&gt;", "PGV (m/s)", "Probability", "overturning", "as-built DS4"] {
            assert!(texts.iter().any(|t| t.contains(label)), "no <text> holds {label:?}: {texts:?}");
        }
    }

    fn series(name: &str, style: Style, points: Vec<(f64, f64)>) -> Series {
        Series { name: name.into(), points, style, color: None }
    }

    /// The frame maps the data's ends to the plot's edges (80 px from the left, 270 px
    /// of legend on the right, 40 px top, 60 px bottom of 800 x 480), with 5 % padding
    /// in y; a log axis ticks 1, 2 and 5 of every decade.
    #[test]
    fn the_frame_maps_the_data_to_the_plot_area() {
        let mut c = Chart::fragility("t", vec![series("a", Style::Line, vec![(0.05, 0.0), (2.0, 1.0)])]);
        c.y_range = None;
        let f = Frame::of(&c);
        assert!((f.tx(0.05) - 80.0).abs() < 1e-9 && (f.tx(2.0) - 530.0).abs() < 1e-9);
        assert!((f.y0 + 0.05).abs() < 1e-12 && (f.y1 - 1.05).abs() < 1e-12);
        assert!((f.ty(f.y0) - 420.0).abs() < 1e-9 && (f.ty(f.y1) - 40.0).abs() < 1e-9);
        assert!(f.x_log);
        assert_eq!(f.x_ticks(), vec![0.05, 0.1, 0.2, 0.5, 1.0, 2.0]);
        // A non-finite point and, on a log axis, x <= 0 are left out of the frame.
        c.series.push(series("b", Style::Points, vec![(0.0, 5.0), (f64::NAN, 3.0)]));
        assert_eq!(Frame::of(&c).x0, 0.05);
    }

    /// Bands are drawn under every line, lines and points each get a legend entry in
    /// order, a band none.
    #[test]
    fn bands_lie_under_the_lines_and_every_line_has_its_legend_entry() {
        let c = Chart::fragility(
            "t",
            vec![
                series("line", Style::Line, vec![(0.1, 0.1), (1.0, 0.5)]),
                band(&[(0.1, 0.0, 0.2), (1.0, 0.4, 0.6)], Some(0)),
                series("dashed", Style::Dashed, vec![(0.1, 0.2), (1.0, 0.7)]),
                series("points", Style::Points, vec![(0.2, 0.3), (0.5, 0.4)]),
            ],
        );
        let svg = render_svg(&c);
        let polygon = svg.find("<polygon").expect("the band");
        assert!(polygon < svg.find("<polyline").expect("a line"), "the band is drawn first");
        assert_eq!(svg.matches("<polygon").count(), 1);
        assert_eq!(svg.matches("<polyline").count(), 2);
        // Two data points and one legend marker.
        assert_eq!(svg.matches("<circle").count(), 3);
        let texts = well_formed_texts(&svg);
        let legend: Vec<&String> =
            texts.iter().filter(|t| ["line", "dashed", "points"].contains(&t.as_str())).collect();
        assert_eq!(legend, ["line", "dashed", "points"]);
        assert_eq!(svg.matches("stroke-dasharray=\"6 4\"").count(), 2, "the dashed line and its legend entry");
    }

    /// A long title and long legend entries widen the canvas instead of leaving it; a
    /// named band gets one legend entry however many bands carry the name.
    #[test]
    fn long_titles_and_legends_stay_inside_the_picture() {
        let long = "rocking repair cost, as-built from outcomes, study paper form, impact rule udot";
        let mut series = vec![series(long, Style::Line, vec![(0.1, 0.1), (1.0, 0.5)])];
        for k in 0..3 {
            series.push(named_band("shaded: 90 % bootstrap band", &[(0.1, 0.0, 0.2), (1.0, 0.4, 0.6)], Some(k)));
        }
        let c = Chart::fragility(&format!("Fig. 21: overturning vs as-built DS4, {long}"), series);
        let svg = render_svg(&c);
        assert!(texts_outside(&svg).is_empty(), "{:?}", texts_outside(&svg));
        assert_eq!(svg.matches("shaded: 90 % bootstrap band").count(), 1);
        assert!(svg.contains(r##"fill="#888888" fill-opacity="0.25""##), "bands of three colours: a grey swatch");
        // The checker itself: a label pushed past the right edge is found.
        let moved = svg.replacen(r#"<text x="572.0""#, r#"<text x="2572.0""#, 1);
        assert_eq!(texts_outside(&moved).len(), 1, "{moved}");
    }
}
