//! `report.html`: one self-contained page of a scenario run, the answer first (the
//! number of bridges at or beyond the headline state, as built and retrofitted, and the
//! loss), then the table of every state, the figures inline and the inputs with what was
//! assumed. The page checks itself when it loads (`data-check` on `<body>`: inline
//! figures, the summary above the fold, tables, script errors), the protocol of
//! `tools/browser/check_report.py`, which `.ci/run` runs on it in Chromium (the study's
//! report, `rockfrag-report`'s html.rs, sets the same attribute; this crate does not
//! depend on that one).

use crate::results::ScenarioResult;
use crate::scenario::Scenario;
use std::fmt::Write;

fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

fn money(x: f64) -> String {
    if x.abs() >= 1e9 {
        format!("{:.2} billion", x / 1e9)
    } else if x.abs() >= 1e6 {
        format!("{:.2} million", x / 1e6)
    } else {
        format!("{x:.0}")
    }
}

/// Strips the XML prolog of an SVG so that it can be inlined.
fn inline(svg: &str) -> &str {
    svg.find("<svg").map(|k| &svg[k..]).unwrap_or(svg)
}

const CHECK: &str = r#"<script>
(function () {
  var errors = [];
  window.addEventListener('error', function (e) { errors.push(String(e.message)); });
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
</script>"#;

/// The page (module docs); `figures` are the SVG texts of the maps and the distribution,
/// with their captions; `files` every file of the run, linked at the end.
pub fn report_html(s: &Scenario, r: &ScenarioResult, figures: &[(String, String)], files: &[String]) -> String {
    let h = r.headline_state();
    let ls = &r.limit_states[h];
    let n = s.inventory.bridges.len();
    let mut o = String::new();
    let _ = write!(
        o,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>rockfrag portfolio: M {:.1} {}, {n} bridges</title>\n\
<style>body{{font-family:sans-serif;max-width:1000px;margin:1.5em auto;padding:0 1em;color:#222}}\
table{{border-collapse:collapse;margin:0.8em 0}}td,th{{border:1px solid #ccc;padding:0.25em 0.6em;text-align:right}}\
th{{background:#f2f4f7}}td:first-child,th:first-child{{text-align:left}}.answer{{font-size:1.15em;background:#f4f8fb;\
border-left:4px solid #3b6ea5;padding:0.6em 1em}}figure{{margin:1.2em 0}}figure svg{{max-width:100%;height:auto}}\
figcaption{{color:#555;font-size:0.9em}}</style></head>\n<body data-figures=\"{}\">\n",
        s.rupture.magnitude,
        crate::rupture::mechanism_name(s.rupture.mechanism()),
        figures.len()
    );
    let _ = writeln!(
        o,
        "<h1>Scenario damage of {n} bridges: M {:.1} {}, {}, {} fields</h1>",
        s.rupture.magnitude,
        crate::rupture::mechanism_name(s.rupture.mechanism()),
        s.options.gmm.name(),
        r.fields
    );
    let _ = writeln!(o, "<h2 id=\"summary\">Summary</h2>\n<div class=\"answer\">");
    for sys in &r.systems {
        let m = &sys.bridges_at_or_beyond[h].moments;
        let name = if sys.name == "as_built" { "As built" } else { "Retrofitted" };
        let loss = sys.loss_moments.map(|l| format!("; mean repair cost {}", money(l.mean))).unwrap_or_default();
        let _ = writeln!(
            o,
            "<p><b>{name}: {:.1} of {n} bridges at or beyond {} on average</b> (90 % of fields: {:.1}, 99 %: {:.1}){loss}.</p>",
            m.mean,
            esc(ls),
            m.p90,
            m.p99
        );
    }
    if r.systems.len() > 1 {
        let (a, b) = (&r.systems[0], &r.systems[1]);
        let avoided = a.bridges_at_or_beyond[h].moments.mean - b.bridges_at_or_beyond[h].moments.mean;
        let file = s.inventory.retrofit.as_ref().map(|x| x.0.clone()).unwrap_or_default();
        let cost = s.inventory.retrofit.as_ref().and_then(|x| x.1);
        let loss_avoided = a.loss_moments.zip(b.loss_moments).map(|(x, y)| x.mean - y.mean);
        let cost_text = match cost {
            Some(c) => format!("costs {}", money(c)),
            None => format!("has no stated cost (a <code>retrofit_cost</code> column in {} gives one)", esc(&file)),
        };
        let benefit = match (loss_avoided, cost) {
            (Some(l), Some(c)) if c > 0.0 => {
                format!("; it avoids {} of repair cost in this scenario on average, {:.3} of its cost", money(l), l / c)
            }
            (Some(l), _) => format!("; it avoids {} of repair cost in this scenario on average", money(l)),
            _ => String::new(),
        };
        let _ = writeln!(
            o,
            "<p>The retrofit ({}) changes {} bridges and {cost_text}: {avoided:.1} fewer bridges at or beyond {} on average{benefit}. Both systems see the same fields, so the difference carries no noise from them.</p>",
            esc(&file),
            s.retrofitted,
            esc(ls)
        );
    }
    o += "</div>\n<h2 id=\"assumptions\">What this run assumes</h2>\n<ul>\n";
    for a in crate::notes::assumptions(s) {
        let _ = writeln!(o, "<li>{}</li>", esc(&a));
    }
    let _ = writeln!(
        o,
        "<li>Fields: {}.</li>\n<li>Costs: {}.</li>\n</ul>",
        esc(crate::notes::FIELD_DEFINITION),
        esc(crate::notes::CURRENCY_NOTE)
    );
    o += "<h2 id=\"damage-states\">Damage states</h2>\n";
    let _ = writeln!(
        o,
        "<p>The limit states {} of the fragility functions used ({}), as their files define them:</p>\n<ul>",
        esc(&r.limit_states.join(", ")),
        esc(&s.function_ids.join(", "))
    );
    if s.fragility_stated.is_empty() {
        o += "<li>The fragility files do not define their damage states (an NRML &lt;description&gt; or a CSV <code># assumption:</code> line would).</li>\n";
    }
    for (f, t) in &s.fragility_stated {
        let _ = writeln!(o, "<li>{}: {}</li>", esc(f), esc(t));
    }
    o += "</ul>\n<h2 id=\"states\">Bridges at or beyond each damage state</h2>\n<table><thead><tr><th>system</th><th>state</th><th>mean</th><th>sd</th><th>50 %</th><th>90 %</th><th>99 %</th></tr></thead><tbody>\n";
    for sys in &r.systems {
        for m in &sys.bridges_at_or_beyond {
            let q = &m.moments;
            let _ = writeln!(
                o,
                "<tr><td>{}</td><td>{}</td><td>{:.2}</td><td>{:.2}</td><td>{:.2}</td><td>{:.2}</td><td>{:.2}</td></tr>",
                esc(&sys.name),
                esc(&m.limit_state),
                q.mean,
                q.std,
                q.p50,
                q.p90,
                q.p99
            );
        }
    }
    o += "</tbody></table>\n";
    for (k, (cap, svg)) in figures.iter().enumerate() {
        let _ = writeln!(
            o,
            "<figure id=\"figure-{}\">{}<figcaption>{}</figcaption></figure>",
            k + 1,
            inline(svg),
            esc(cap)
        );
    }
    let corr = match s.options.correlation {
        crate::correlation::SpatialModel::Jb2009 { vs30_clustering } => {
            format!("Jayaram and Baker (2009), case {}", if vs30_clustering { 2 } else { 1 })
        }
        crate::correlation::SpatialModel::None => "none (independent sites)".into(),
    };
    o += "<h2 id=\"inputs\">Inputs</h2>\n<table><tbody>\n";
    let rows = [
        ("inventory", format!("{} ({n} bridges)", s.inventory.source)),
        ("rupture", s.rupture.source.clone()),
        ("ground-motion model", s.options.gmm.name().to_string()),
        ("spatial correlation", corr),
        (
            "correlation nodes",
            format!("{}{}", s.nodes.len(), s.nodes.cell_km.map(|c| format!(" (grid of {c} km)")).unwrap_or_default()),
        ),
        ("truncation", s.options.truncation.map(|k| format!("{k} sd")).unwrap_or_else(|| "none".into())),
        ("fields, seed", format!("{}, {}", r.fields, s.options.seed)),
        ("limit states", r.limit_states.join(", ")),
    ];
    for (k, v) in rows {
        let _ = writeln!(o, "<tr><td>{k}</td><td>{}</td></tr>", esc(&v));
    }
    for a in &s.inventory.assumed {
        let _ = writeln!(o, "<tr><td>assumed</td><td>{}</td></tr>", esc(a));
    }
    o += "</tbody></table>\n<h2 id=\"files\">Files</h2>\n<p>Beside this page (damage_by_bridge.csv: mean state probabilities per bridge; damage_by_event.csv: expected numbers per field; comparison.csv: as built against retrofitted; retrofit/: the retrofitted system's files):</p>\n<ul>\n";
    for f in files {
        let _ = writeln!(o, "<li><a href=\"{0}\">{0}</a></li>", esc(f));
    }
    o += "</ul>\n";
    o += CHECK;
    o += "\n</body></html>\n";
    o
}
