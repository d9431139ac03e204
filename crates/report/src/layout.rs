//! Where text lands in the SVG figures: its estimated width, and the check that no
//! label of a picture leaves its viewBox (the figures grow their canvas to hold their
//! titles and legends; the tests hold every figure to it).

/// The `<text>` elements of an SVG document (as this module writes them) that would
/// leave its viewBox, each with its estimated box ([`text_width`] wide, one font size
/// high; `text-anchor` and a `rotate(-90 ...)` transform taken into account): empty for
/// a picture whose every label is inside.
pub fn texts_outside(svg: &str) -> Vec<String> {
    let attr = |tag: &str, name: &str| -> Option<String> {
        let k = tag.find(&format!(" {name}=\""))? + name.len() + 3;
        Some(tag[k..k + tag[k..].find('"')?].to_string())
    };
    let num = |tag: &str, name: &str| attr(tag, name).and_then(|v| v.parse::<f64>().ok());
    let Some(vb) = svg.find("<svg").and_then(|i| attr(&svg[i..i + svg[i..].find('>').unwrap_or(0)], "viewBox")) else {
        return vec!["no viewBox".into()];
    };
    let v: Vec<f64> = vb.split_whitespace().filter_map(|x| x.parse().ok()).collect();
    let (vw, vh) = (v.get(2).copied().unwrap_or(0.0), v.get(3).copied().unwrap_or(0.0));
    let mut out = Vec::new();
    let mut rest = svg;
    while let Some(i) = rest.find("<text") {
        let tag_end = i + rest[i..].find('>').unwrap_or(0);
        let tag = &rest[i..tag_end];
        let close = tag_end + rest[tag_end..].find("</text>").unwrap_or(0);
        let content = rest[tag_end + 1..close]
            .replace("&lt;", "<")
            .replace("&gt;", ">")
            .replace("&quot;", "\"")
            .replace("&amp;", "&");
        rest = &rest[close..];
        let (x, y, size) =
            (num(tag, "x").unwrap_or(0.0), num(tag, "y").unwrap_or(0.0), num(tag, "font-size").unwrap_or(12.0));
        let w = text_width(&content, size);
        let (lo, hi) = match attr(tag, "text-anchor").as_deref() {
            Some("middle") => (-w / 2.0, w / 2.0),
            Some("end") => (-w, 0.0),
            _ => (0.0, w),
        };
        // Unrotated: the run along x, the glyphs above the baseline; rotated by -90
        // degrees about (x, y): the run along -y, the glyphs left of x.
        let (x0, x1, y0, y1) = if attr(tag, "transform").is_some_and(|t| t.starts_with("rotate(-90")) {
            (x - size, x, y - hi, y - lo)
        } else {
            (x + lo, x + hi, y - size, y)
        };
        if x0 < 0.0 || y0 < 0.0 || x1 > vw || y1 > vh {
            out.push(format!("{content:?} at ({x0:.0}..{x1:.0}, {y0:.0}..{y1:.0}) outside 0 0 {vw} {vh}"));
        }
    }
    out
}

/// The width of `text` at `size` px, estimated generously (0.6 em a character, wider
/// than Helvetica's and Arial's average): what the canvas must leave for it.
pub fn text_width(text: &str, size: f64) -> f64 {
    0.6 * size * text.chars().count() as f64
}
