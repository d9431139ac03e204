//! The optimiser's answer and its files: `frontier.csv`, `frontier.svg`, `chosen.csv`,
//! `chosen_map.svg`, `summary.json` and `report.html` (the answer first).

use super::solve::{Choice, Metrics};
use super::{Evaluation, Objective};
use crate::error::{Result, write_text};
pub use crate::text::short;
use crate::text::{esc, num};
use std::fmt::Write as _;
use std::path::Path;

/// The methods compared, in the order of the outputs.
pub const METHODS: [&str; 4] = ["optimum", "year_built", "bcr", "hazard_x_vulnerability"];

/// The answer at one budget.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct BudgetAnswer {
    /// The budget.
    pub budget: f64,
    /// Per method ([`METHODS`]): its choice's metrics.
    pub methods: Vec<Metrics>,
    /// Per method: its choice.
    #[serde(skip)]
    pub choices: Vec<Choice>,
    /// The tail objective's solver: `lazy greedy` or `ds3_mean optimum` (whichever has
    /// the lower 90 % quantile), for `ds3_q90`.
    pub tail_solver: Option<String>,
}

/// The whole answer.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct OptimiseAnswer {
    /// The objective.
    pub objective: Objective,
    /// As built.
    pub as_built: Metrics,
    /// Per budget.
    pub budgets: Vec<BudgetAnswer>,
    /// The cost model.
    pub cost_model: String,
    /// Fields per rupture.
    pub fields: usize,
    /// Candidate bridges (with at least one retrofit option).
    pub candidates: usize,
    /// The knapsack's slot of budget (costs rounded up to it).
    pub knapsack_unit: f64,
}

fn pick(m: &Metrics, objective: Objective) -> f64 {
    super::solve::value(m, objective)
}

/// `frontier.csv`.
pub fn frontier_csv(a: &OptimiseAnswer) -> String {
    let mut s = String::from(
        "budget,method,bridges,spent,eal,eal_reduction,eal_reduction_per_budget_dollar,eal_reduction_per_spent_dollar,ds3_mean,ds3_q90\n",
    );
    for b in &a.budgets {
        for (name, m) in METHODS.iter().zip(&b.methods) {
            let red = a.as_built.eal - m.eal;
            let per_spent = if m.spent > 0.0 { num(red / m.spent) } else { String::new() };
            let _ = writeln!(
                s,
                "{},{name},{},{},{},{},{},{per_spent},{},{}",
                num(b.budget),
                m.bridges,
                num(m.spent),
                num(m.eal),
                num(red),
                num(red / b.budget),
                num(m.ds3_mean),
                num(m.ds3_q90)
            );
        }
    }
    s
}

/// `chosen.csv`: the optimum's bridges and alphas at each budget.
pub fn chosen_csv(a: &OptimiseAnswer, ev: &Evaluation, ids: &[String]) -> String {
    let mut s = String::from("budget,id,alpha_rad,taxonomy,cost,cost_optimal_alpha,eal_reduction\n");
    for b in &a.budgets {
        for (i, &o) in b.choices[0].iter().enumerate() {
            if o == 0 {
                continue;
            }
            let op = &ev.options[i][o];
            let _ = writeln!(
                s,
                "{},{},{},{},{},{},{}",
                num(b.budget),
                ids[i],
                op.alpha_rad.map(num).unwrap_or_default(),
                op.taxonomy,
                num(op.cost),
                op.cost_optimal,
                num(ev.eal[i][0] - ev.eal[i][o])
            );
        }
    }
    s
}

/// `frontier.svg`: budget against the objective, per method, with the as-built level.
pub fn frontier_svg(a: &OptimiseAnswer) -> String {
    let (w, h, l, r, t, bm) = (760.0, 460.0, 80.0, 200.0, 40.0, 50.0);
    let xs: Vec<f64> = a.budgets.iter().map(|b| b.budget).collect();
    let y0 = pick(&a.as_built, a.objective);
    let ys: Vec<f64> =
        a.budgets.iter().flat_map(|b| b.methods.iter().map(|m| pick(m, a.objective))).chain([y0]).collect();
    let (xmin, xmax) = (0.0, xs.iter().cloned().fold(0.0, f64::max));
    let lo = ys.iter().cloned().fold(f64::INFINITY, f64::min);
    let pad = ((y0 - lo) * 0.08).max(1e-9 * y0.abs().max(1e-300));
    let (ymin, ymax) = (lo - pad, y0 + pad);
    let px = |x: f64| l + (x - xmin) / (xmax - xmin).max(1e-300) * (w - l - r);
    let py = |y: f64| h - bm - (y - ymin) / (ymax - ymin).max(1e-300) * (h - t - bm);
    let label = match a.objective {
        Objective::Eal => "expected annual loss",
        Objective::Ds3Mean => "mean bridges at ds3 or worse per earthquake",
        Objective::Ds3Q90 => "90 % quantile of bridges at ds3 or worse",
    };
    let mut s = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 {w} {h}\" width=\"{w}\" height=\"{h}\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"{w}\" height=\"{h}\" fill=\"white\"/>\n<text x=\"{l}\" y=\"22\" font-size=\"15\">Budget against {label}</text>\n"
    );
    let _ = writeln!(s, "<line x1=\"{l}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"black\"/>", h - bm, w - r, h - bm);
    let _ = writeln!(s, "<line x1=\"{l}\" y1=\"{t}\" x2=\"{l}\" y2=\"{}\" stroke=\"black\"/>", h - bm);
    for k in 0..=4 {
        let x = xmin + (xmax - xmin) * k as f64 / 4.0;
        let y = ymin + (ymax - ymin) * k as f64 / 4.0;
        let _ =
            writeln!(s, "<text x=\"{:.1}\" y=\"{}\" text-anchor=\"middle\">{}</text>", px(x), h - bm + 16.0, short(x));
        let _ = writeln!(s, "<text x=\"{}\" y=\"{:.1}\" text-anchor=\"end\">{}</text>", l - 6.0, py(y) + 4.0, short(y));
    }
    let _ = writeln!(s, "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">budget</text>", (l + w - r) / 2.0, h - 12.0);
    let _ = writeln!(
        s,
        "<line x1=\"{l}\" y1=\"{0:.1}\" x2=\"{1}\" y2=\"{0:.1}\" stroke=\"#888\" stroke-dasharray=\"4 3\"/><text x=\"{2}\" y=\"{3:.1}\">as built</text>",
        py(y0),
        w - r,
        w - r + 8.0,
        py(y0) + 4.0
    );
    let colours = ["#0072B2", "#E69F00", "#009E73", "#CC79A7"];
    for (k, name) in METHODS.iter().enumerate() {
        let pts: Vec<String> = std::iter::once((0.0, y0))
            .chain(a.budgets.iter().map(|b| (b.budget, pick(&b.methods[k], a.objective))))
            .map(|(x, y)| format!("{:.1},{:.1}", px(x), py(y)))
            .collect();
        let width = if k == 0 { 3.0 } else { 1.6 };
        let _ = writeln!(
            s,
            "<polyline points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"{width}\"/>",
            pts.join(" "),
            colours[k]
        );
        let y = h - bm - 100.0 + 20.0 * k as f64;
        let _ = writeln!(
            s,
            "<line x1=\"{0}\" y1=\"{y}\" x2=\"{1}\" y2=\"{y}\" stroke=\"{2}\" stroke-width=\"{width}\"/><text x=\"{3}\" y=\"{4}\">{name}</text>",
            w - r + 8.0,
            w - r + 30.0,
            colours[k],
            w - r + 36.0,
            y + 4.0
        );
    }
    s + "</svg>\n"
}

/// The answer's first sentence at budget `b`.
pub fn headline(a: &OptimiseAnswer, b: &BudgetAnswer) -> String {
    let m = &b.methods[0];
    let best = (1..METHODS.len()).min_by(|&x, &y| b.methods[x].eal.total_cmp(&b.methods[y].eal)).unwrap_or(1);
    let red = |m: &Metrics| a.as_built.eal - m.eal;
    format!(
        "With {}, retrofit these {} bridges (cost {}): the expected annual loss falls by {} a year (from {} to {}), against {} for the best ranking ({}); the mean number of bridges at ds3 or worse per earthquake from {:.2} to {:.2}, its 90 % quantile from {:.2} to {:.2}.",
        short(b.budget),
        m.bridges,
        short(m.spent),
        short(red(m)),
        short(a.as_built.eal),
        short(m.eal),
        short(red(&b.methods[best])),
        METHODS[best],
        a.as_built.ds3_mean,
        m.ds3_mean,
        a.as_built.ds3_q90,
        m.ds3_q90
    )
}

/// The optimum's bridges at budget `b`: "ID (alpha pi/N)", in inventory order.
pub fn chosen_list(b: &BudgetAnswer, ev: &Evaluation, ids: &[String]) -> String {
    let items: Vec<String> = b.choices[0]
        .iter()
        .enumerate()
        .filter(|(_, o)| **o > 0)
        .map(|(i, &o)| {
            let alpha = ev.options[i][o].alpha_rad.unwrap_or(f64::NAN);
            format!("{} (pi/{:.1})", ids[i], std::f64::consts::PI / alpha)
        })
        .collect();
    items.join(", ")
}

/// `report.html` (module docs); `ev` and `ids` name the chosen bridges.
pub fn report_html(
    a: &OptimiseAnswer,
    (ev, ids): (&Evaluation, &[String]),
    figures: &[(&str, String)],
    notes: &[String],
) -> String {
    let mut s = String::from(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>rockfrag portfolio optimise</title>\n<style>body{font-family:sans-serif;max-width:60em;margin:2em auto;line-height:1.45}table{border-collapse:collapse}td,th{border:1px solid #bbb;padding:2px 6px;text-align:right}th{background:#eee}.answer{font-size:1.15em;background:#eef6ff;padding:0.6em 1em;border-left:4px solid #0072B2}</style></head><body>\n",
    );
    let _ = writeln!(s, "<h1>Which bridges to retrofit</h1>");
    for b in &a.budgets {
        let _ = writeln!(
            s,
            "<p class=\"answer\">{}<br><small>The bridges: {}.</small></p>",
            esc(&headline(a, b)),
            esc(&chosen_list(b, ev, ids))
        );
    }
    let _ = writeln!(
        s,
        "<p>Objective <b>{}</b>; retrofit cost: {}; {} candidate bridges; {} fields per rupture, the same fields for every choice.</p>",
        a.objective.name(),
        esc(&a.cost_model),
        a.candidates,
        a.fields
    );
    for (name, svg) in figures {
        let _ = writeln!(s, "<h2>{}</h2>\n{svg}", esc(name));
    }
    s += "<h2>The frontier</h2>\n<table><tr><th>budget</th><th>method</th><th>bridges</th><th>spent</th><th>EAL</th><th>EAL reduction per budget dollar</th><th>ds3 mean</th><th>ds3 90 %</th></tr>\n";
    for b in &a.budgets {
        for (name, m) in METHODS.iter().zip(&b.methods) {
            let _ = writeln!(
                s,
                "<tr><td>{}</td><td>{name}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{:.3}</td><td>{:.3}</td></tr>",
                short(b.budget),
                m.bridges,
                short(m.spent),
                short(m.eal),
                short((a.as_built.eal - m.eal) / b.budget),
                m.ds3_mean,
                m.ds3_q90
            );
        }
    }
    s += "</table>\n<h2>Notes</h2>\n<ul>\n";
    for n in notes {
        let _ = writeln!(s, "<li>{}</li>", esc(n));
    }
    s + "</ul>\n</body></html>\n"
}

/// Writes `(name, text)` files into `out`.
pub fn write_files(out: &Path, files: &[(&str, String)]) -> Result<Vec<String>> {
    for (name, text) in files {
        write_text(&out.join(name), text)?;
    }
    Ok(files.iter().map(|f| f.0.to_string()).collect())
}
