//! `report.html`: the report as one self-contained web page, made from the very
//! markdown the templates render (so both say the same): CommonMark with tables by
//! pulldown-cmark, every heading given the anchor GitHub would give it, a table of
//! contents of the sections, every figure inlined as SVG (its ids made unique to the
//! figure), tables that sort by a click on a column's header, and a print-friendly
//! style. No file is fetched when the page loads.
//!
//! The page checks itself when it loads (`data-check` on `<body>`: the number of
//! figures, whether the summary's top is above the fold, and any script error), which
//! the browser test (`tools/browser/check_report.py`, headless Chromium) reads.

use pulldown_cmark::{CowStr, Event, HeadingLevel, Options, Parser, Tag, TagEnd};
use std::path::Path;

/// The anchor GitHub gives a heading: lower case, spaces to `-`, every character
/// that is not alphanumeric, `-` or `_` dropped.
pub fn slug(text: &str) -> String {
    text.trim()
        .to_lowercase()
        .chars()
        .filter_map(|c| match c {
            ' ' => Some('-'),
            c if c.is_alphanumeric() || c == '-' || c == '_' => Some(c),
            _ => None,
        })
        .collect()
}

/// Escapes text for HTML.
fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// An SVG file's markup for inlining as figure `k`: without an XML declaration, with
/// its ids (and the references to them) suffixed by `-k` so that figures do not share
/// a clip path.
fn inline_svg(svg: &str, k: usize) -> String {
    let body = match svg.find("<svg") {
        Some(i) => &svg[i..],
        None => svg,
    };
    let mut out = body.to_string();
    let mut ids: Vec<String> = Vec::new();
    let mut rest = body;
    while let Some(i) = rest.find(" id=\"") {
        let start = i + 5;
        let Some(len) = rest[start..].find('"') else { break };
        ids.push(rest[start..start + len].to_string());
        rest = &rest[start + len..];
    }
    for id in ids {
        out = out
            .replace(&format!(" id=\"{id}\""), &format!(" id=\"{id}-{k}\""))
            .replace(&format!("url(#{id})"), &format!("url(#{id}-{k})"));
    }
    out
}

/// A section of the table of contents: (level 2 or 3, text, anchor).
type TocEntry = (u8, String, String);

/// The HTML of `report.md` (`md`), whose images are the SVG files of `dir`; a figure
/// that cannot be read is an error naming it.
pub fn report_html(md: &str, dir: &Path) -> std::io::Result<String> {
    let events: Vec<Event> = Parser::new_ext(md, Options::ENABLE_TABLES).collect();
    let mut out: Vec<Event> = Vec::with_capacity(events.len());
    let mut toc: Vec<TocEntry> = Vec::new();
    let mut title = String::from("rockfrag study report");
    let mut figures = 0usize;
    let mut i = 0;
    while i < events.len() {
        match &events[i] {
            Event::Start(Tag::Heading { level, classes, attrs, .. }) => {
                let text: String = events[i + 1..]
                    .iter()
                    .take_while(|e| !matches!(e, Event::End(TagEnd::Heading(_))))
                    .filter_map(|e| match e {
                        Event::Text(t) | Event::Code(t) => Some(t.to_string()),
                        _ => None,
                    })
                    .collect();
                let id = slug(&text);
                match level {
                    HeadingLevel::H1 => title = text.clone(),
                    // The contents list the sections; their subsections (one per fitted
                    // model, per IM table) would bury them.
                    HeadingLevel::H2 => toc.push((2, text.clone(), id.clone())),
                    _ => {}
                }
                out.push(Event::Start(Tag::Heading {
                    level: *level,
                    id: Some(CowStr::from(id)),
                    classes: classes.clone(),
                    attrs: attrs.clone(),
                }));
                i += 1;
            }
            Event::Start(Tag::Image { dest_url, .. }) => {
                let alt: String = events[i + 1..]
                    .iter()
                    .take_while(|e| !matches!(e, Event::End(TagEnd::Image)))
                    .filter_map(|e| match e {
                        Event::Text(t) => Some(t.to_string()),
                        _ => None,
                    })
                    .collect();
                let path = dir.join(dest_url.as_ref());
                let svg = std::fs::read_to_string(&path)
                    .map_err(|e| std::io::Error::new(e.kind(), format!("reading figure {}: {e}", path.display())))?;
                figures += 1;
                out.push(Event::Html(CowStr::from(format!(
                    "<figure>{}<figcaption>{}</figcaption></figure>",
                    inline_svg(&svg, figures),
                    esc(&alt)
                ))));
                // Skip to the image's end.
                while i < events.len() && !matches!(events[i], Event::End(TagEnd::Image)) {
                    i += 1;
                }
                i += 1;
            }
            e => {
                out.push(e.clone());
                i += 1;
            }
        }
    }
    let mut body = String::new();
    pulldown_cmark::html::push_html(&mut body, out.into_iter());
    Ok(page(&title, &toc, &body, figures))
}

/// The page around the report's body: the style, the table of contents, the sorting
/// and the self-check.
fn page(title: &str, toc: &[TocEntry], body: &str, figures: usize) -> String {
    let mut nav = String::from("<nav id=\"toc\"><p><strong>Contents</strong></p><ul>");
    for (level, text, id) in toc {
        nav.push_str(&format!("<li class=\"l{level}\"><a href=\"#{id}\">{}</a></li>", esc(text)));
    }
    nav.push_str("</ul></nav>");
    format!(
        r#"<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>{title}</title>
<style>{STYLE}</style>
</head>
<body data-figures="{figures}">
{nav}
<main>
{body}
</main>
<script>{SCRIPT}</script>
</body>
</html>
"#,
        title = esc(title),
    )
}

/// The page's style: a contents column at the left, the report in a readable measure,
/// figures scaled to the column, zebra tables with sortable headers.
const STYLE: &str = r#"
body { margin: 0; font-family: Helvetica, Arial, sans-serif; color: #222; line-height: 1.45; }
#toc { position: fixed; top: 0; left: 0; bottom: 0; width: 15rem; overflow-y: auto; padding: 0.5rem 1rem;
       background: #f6f7f9; border-right: 1px solid #ddd; font-size: 0.85rem; }
#toc ul { list-style: none; padding-left: 0; margin: 0; }
#toc li.l3 { padding-left: 1rem; }
#toc a { color: #1f4e8c; text-decoration: none; }
main { margin-left: 17rem; max-width: 62rem; padding: 0 1.5rem 3rem; }
h1 { margin-top: 0.6rem; font-size: 1.7rem; }
h2 { border-bottom: 1px solid #ddd; padding-bottom: 0.2rem; margin-top: 2rem; }
#summary + ul { background: #eef4fb; border-left: 4px solid #1f77b4; padding: 0.6rem 0.6rem 0.6rem 2rem; }
table { border-collapse: collapse; margin: 0.8rem 0; font-size: 0.85rem; display: block; overflow-x: auto; }
th, td { border: 1px solid #ccc; padding: 0.25rem 0.5rem; text-align: left; }
th { background: #eef0f3; cursor: pointer; user-select: none; }
th.asc::after { content: " \25B2"; } th.desc::after { content: " \25BC"; }
tr:nth-child(even) td { background: #fafafa; }
code { background: #f2f2f2; padding: 0 0.2rem; border-radius: 3px; }
figure { margin: 1rem 0; }
figure svg { max-width: 100%; height: auto; border: 1px solid #eee; }
figcaption { font-size: 0.85rem; color: #555; }
@media print { #toc { display: none; } main { margin-left: 0; } }
"#;

/// Sorting by a click on a header (numbers as numbers, the rest as text), and the
/// page's self-check for the browser test.
const SCRIPT: &str = r#"
(function () {
  var errors = [];
  window.addEventListener('error', function (e) { errors.push(String(e.message)); });
  function key(cell) {
    var t = cell.textContent.trim();
    var m = t.match(/^[-+]?(\d+\.?\d*|\.\d+)(e[-+]?\d+)?/i);
    return m ? parseFloat(m[0]) : t.toLowerCase();
  }
  document.querySelectorAll('table').forEach(function (table) {
    var heads = table.querySelectorAll('thead th');
    heads.forEach(function (th, col) {
      th.title = 'sort by this column';
      th.addEventListener('click', function () {
        var body = table.tBodies[0];
        if (!body) { return; }
        var asc = !th.classList.contains('asc');
        heads.forEach(function (h) { h.classList.remove('asc', 'desc'); });
        th.classList.add(asc ? 'asc' : 'desc');
        var rows = Array.prototype.slice.call(body.rows);
        rows.sort(function (a, b) {
          var x = key(a.cells[col] || a), y = key(b.cells[col] || b);
          if (typeof x === typeof y) { return (x < y ? -1 : x > y ? 1 : 0) * (asc ? 1 : -1); }
          return (typeof x === 'number' ? -1 : 1) * (asc ? 1 : -1);
        });
        rows.forEach(function (r) { body.appendChild(r); });
      });
    });
  });
  window.addEventListener('load', function () {
    var summary = document.getElementById('summary');
    var top = summary ? summary.getBoundingClientRect().top : -1;
    document.body.setAttribute('data-check', JSON.stringify({
      figures: document.querySelectorAll('figure svg').length,
      expected_figures: parseInt(document.body.getAttribute('data-figures'), 10),
      summary_top: top,
      viewport_height: window.innerHeight,
      summary_above_fold: summary !== null && top >= 0 && top < window.innerHeight,
      tables: document.querySelectorAll('table').length,
      errors: errors
    }));
  });
})();
"#;

#[cfg(test)]
mod tests {
    use super::*;

    /// GitHub's anchors for the report's headings (as the summary's links use them).
    #[test]
    fn headings_get_githubs_anchors() {
        assert_eq!(slug("The slenderness decision, explained"), "the-slenderness-decision-explained");
        assert_eq!(slug("Admissible slenderness (section 5)"), "admissible-slenderness-section-5");
        assert_eq!(slug("Uncertainty: case-resampling bootstrap"), "uncertainty-case-resampling-bootstrap");
        assert_eq!(slug("Summary"), "summary");
    }

    /// A small report: headings with anchors and a contents entry each, a sortable
    /// table, a figure inlined with its ids made its own, nothing fetched.
    #[test]
    fn a_report_becomes_one_page_with_its_figures_inline() {
        let dir = std::env::temp_dir().join(format!("rockfrag-html-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let svg = r#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 10 10"><clipPath id="plot"><rect/></clipPath><line clip-path="url(#plot)"/></svg>"#;
        std::fs::write(dir.join("a.svg"), svg).unwrap();
        let md = "# rockfrag study report\n\n## Summary\n\n- the answer\n\n## Set-up\n\n| a | b |\n| --- | --- |\n| 1 | x |\n\n![Fig. 1: a & b](a.svg)\n";
        let html = report_html(md, &dir).unwrap();
        assert!(html.starts_with("<!DOCTYPE html>"));
        assert!(html.contains("<h2 id=\"summary\">Summary</h2>") && html.contains("<h2 id=\"set-up\">Set-up</h2>"));
        assert!(html.contains("<li class=\"l2\"><a href=\"#summary\">Summary</a></li>"));
        assert!(html.contains("<table>") && html.contains("<th>a</th>"));
        assert!(
            html.contains("<clipPath id=\"plot-1\">") && html.contains("url(#plot-1)") && !html.contains("url(#plot)")
        );
        assert!(html.contains("<figcaption>Fig. 1: a &amp; b</figcaption>"));
        assert!(!html.contains("<img") && !html.contains("src=\"") && !html.contains("href=\"http"));
        assert!(html.contains("data-figures=\"1\""));
        // A figure that is not there is an error naming it.
        let e = report_html("![x](missing.svg)", &dir).unwrap_err();
        assert!(e.to_string().contains("missing.svg"), "{e}");
        std::fs::remove_dir_all(&dir).ok();
    }
}
