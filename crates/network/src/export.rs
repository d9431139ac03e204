//! The files of `rockfrag portfolio fragility`: `fragility.xml` (NRML 0.5
//! `fragilityModel`, one taxonomy per in-class bridge and system, and the HAZUS classes
//! used; PGV in cm/s and SA in g, OpenQuake's units, with the mean and standard
//! deviation of the IML as OpenQuake's `logncdf` reads them), `fragility_pelicun.csv`
//! (pelicun's DLML columns, PGV in m/s), `inventory.csv` (the inventory with its
//! taxonomy column filled), `designs.csv`, `curves.csv` (the sample-mean curves and the
//! 5-95 % band of every in-class bridge), `design_map.svg` and `summary.json`.

use crate::design::{BridgeDesign, Lognormal, NetworkDesign, rocking_taxonomy};
use crate::error::{Result, write_text};
use crate::surrogate::curve_levels;
use crate::text::cell;
pub use crate::text::num;
use rockfrag_portfolio::Imt;
use std::fmt::Write as _;
use std::path::Path;

fn opt(x: Option<f64>) -> String {
    x.map(num).unwrap_or_default()
}

/// One exported function: taxonomy, IMT and (median, beta) per state.
struct Function<'a> {
    id: String,
    imt: Imt,
    states: &'a [(f64, f64)],
}

fn functions(d: &NetworkDesign) -> Vec<Function<'_>> {
    let mut out = Vec::new();
    for b in d.bridges.iter().filter(|b| b.in_class) {
        out.push(Function { id: b.taxonomy.clone(), imt: Imt::Pgv, states: &b.asbuilt });
        for (a, f) in d.options.alphas.iter().zip(&b.rocking) {
            out.push(Function { id: rocking_taxonomy(&b.id, *a), imt: Imt::Pgv, states: f });
        }
    }
    out
}

/// The NRML model's description (what the states mean, module docs of `surrogate`).
pub const DESCRIPTION: &str = "rockfrag portfolio fragility: every in-class bridge as built ({id}_asbuilt: ds1-ds4 = \
     column drift past 0.7 / 1.5 / 2.5 / 5 %) and rocking at each alpha ({id}_rocking_aXpXXXX: ds1 = column damage, impact \
     damage or overturning, ds2-ds4 = column drift past 1.5 / 2.5 / 5 % or overturning), lognormals fitted to the mean of \
     the study's surrogates over the bridge's samples; the other bridges by their HAZUS class (HWB..)";

/// `fragility.xml` text.
pub fn nrml(d: &NetworkDesign) -> String {
    let mut s = String::from(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<nrml xmlns=\"http://openquake.org/xmlns/nrml/0.5\">\n",
    );
    s += "  <fragilityModel id=\"rockfrag_network\" assetCategory=\"buildings\" lossCategory=\"structural\">\n";
    let _ = writeln!(s, "    <description>{DESCRIPTION}</description>");
    s += "    <limitStates>ds1 ds2 ds3 ds4</limitStates>\n";
    let hazus: Vec<(String, Imt, Vec<Lognormal>)> = d
        .hazus
        .iter()
        .map(|h| (h.class.clone(), h.function.imt, h.function.states.iter().map(|l| (l.median, l.beta)).collect()))
        .collect();
    let mut all: Vec<(String, Imt, &[Lognormal])> = functions(d).into_iter().map(|f| (f.id, f.imt, f.states)).collect();
    all.extend(hazus.iter().map(|(id, imt, st)| (id.clone(), *imt, st.as_slice())));
    for (id, imt, states) in all {
        s += &nrml_function(&id, imt, states);
    }
    s += "  </fragilityModel>\n</nrml>\n";
    s
}

/// One `<fragilityFunction>` of `fragility.xml`: the lognormal `states` (median in
/// rockfrag's units, beta) as OpenQuake's `logncdf` reads them, the mean and standard
/// deviation of the IML in OpenQuake's units (PGV in cm/s).
pub fn nrml_function(id: &str, imt: Imt, states: &[Lognormal]) -> String {
    let k = if imt == Imt::Pgv { 100.0 } else { 1.0 };
    let (lo, hi) = if imt == Imt::Pgv { (0.001, 1000.0) } else { (1e-4, 10.0) };
    let mut s = format!("    <fragilityFunction id=\"{id}\" format=\"continuous\" shape=\"logncdf\">\n");
    let _ = writeln!(s, "      <imls imt=\"{}\" minIML=\"{}\" maxIML=\"{}\"/>", imt.name(), num(lo), num(hi));
    for (i, (m, b)) in states.iter().enumerate() {
        let mean = m * k * (b * b / 2.0).exp();
        let sd = mean * ((b * b).exp() - 1.0).sqrt();
        let _ = writeln!(s, "      <params ls=\"ds{}\" mean=\"{}\" stddev=\"{}\"/>", i + 1, num(mean), num(sd));
    }
    s + "    </fragilityFunction>\n"
}

/// `fragility_pelicun.csv` text.
pub fn pelicun(d: &NetworkDesign) -> String {
    let mut h: Vec<String> = ["ID", "Incomplete", "Demand-Type", "Demand-Unit", "Demand-Offset", "Demand-Directional"]
        .map(String::from)
        .to_vec();
    for k in 1..=4 {
        for c in ["Family", "Theta_0", "Theta_1", "DamageStateWeights"] {
            h.push(format!("LS{k}-{c}"));
        }
    }
    let mut s = h.join(",") + "\n";
    let mut row = |id: &str, imt: Imt, states: &[(f64, f64)]| {
        let (kind, unit) = match imt {
            Imt::Pgv => ("Peak Ground Velocity".to_string(), "mps"),
            Imt::Pga => ("Peak Ground Acceleration".to_string(), "g"),
            Imt::Sa { period_s } => (format!("Spectral Acceleration|{period_s:?}"), "g"),
        };
        let mut cells = vec![id.to_string(), "0".into(), kind, unit.into(), "0".into(), "1".into()];
        for (m, b) in states {
            cells.extend(["lognormal".to_string(), num(*m), num(*b), String::new()]);
        }
        s += &(cells.join(",") + "\n");
    };
    for f in functions(d) {
        row(&f.id, f.imt, f.states);
    }
    for h in &d.hazus {
        let st: Vec<(f64, f64)> = h.function.states.iter().map(|l| (l.median, l.beta)).collect();
        row(&h.class, h.function.imt, &st);
    }
    s
}

/// `inventory.csv`: the inventory with the taxonomy column filled.
pub fn inventory(d: &NetworkDesign) -> String {
    let inv = &d.inventory;
    let mut s = String::from(
        "# taxonomy: filled by rockfrag portfolio fragility ({id}_asbuilt in the class, the HAZUS class otherwise)\n",
    );
    for a in &inv.assumed {
        let _ = writeln!(s, "# assumption: {}", a.trim_start_matches("assumption: "));
    }
    let mut head = vec!["id", "lon", "lat", "vs30_m_s", "taxonomy", "replacement_cost"];
    head.extend(inv.extra_columns.iter().map(String::as_str));
    s += &(head.join(",") + "\n");
    for ((b, r), x) in inv.bridges.iter().zip(&d.bridges).zip(&inv.extra_values) {
        let mut cells = vec![
            cell(&b.id),
            num(b.lon_deg),
            num(b.lat_deg),
            num(b.vs30_m_s),
            cell(&r.taxonomy),
            opt(b.replacement_cost),
        ];
        cells.extend(x.iter().map(|v| cell(v)));
        s += &(cells.join(",") + "\n");
    }
    s
}

fn alphas_cell(x: &[f64]) -> String {
    x.iter().map(|a| num(*a)).collect::<Vec<_>>().join(";")
}

/// `designs.csv` columns.
pub const DESIGN_COLUMNS: [&str; 22] = [
    "id",
    "in_class",
    "reason",
    "taxonomy",
    "admissible_low",
    "admissible_high",
    "cost_optimal_alpha",
    "admissible_alphas",
    "asbuilt_ds1_median",
    "asbuilt_ds2_median",
    "asbuilt_ds3_median",
    "asbuilt_ds4_median",
    "asbuilt_beta_ds3",
    "retrofit_ds1_median",
    "retrofit_ds2_median",
    "retrofit_ds3_median",
    "retrofit_ds4_median",
    "retrofit_beta_ds3",
    "deck_area_m2",
    "footing_volumes_m3",
    "omega_n_rad_s",
    "fit_error",
];

/// `designs.csv`: one row per bridge (medians in m/s of PGV, or g of SA(1.0) for a
/// HAZUS class; retrofit at the cost-optimal alpha).
pub fn designs(d: &NetworkDesign) -> String {
    let mut s = DESIGN_COLUMNS.join(",") + "\n";
    for b in &d.bridges {
        let adm = |f: fn(&[f64]) -> Option<&f64>| f(&b.admissible).map(|x| num(*x)).unwrap_or_default();
        let retro: Option<&Vec<(f64, f64)>> =
            b.cost_optimal_alpha.and_then(|a| d.options.alphas.iter().position(|x| *x == a)).map(|k| &b.rocking[k]);
        let mut c = vec![
            cell(&b.id),
            b.in_class.to_string(),
            cell(b.reason.as_deref().unwrap_or("")),
            cell(&b.taxonomy),
            adm(<[f64]>::first),
            adm(<[f64]>::last),
            opt(b.cost_optimal_alpha),
            alphas_cell(&b.admissible),
        ];
        c.extend((0..4).map(|k| num(b.asbuilt[k].0)));
        c.push(num(b.asbuilt[2].1));
        match retro {
            Some(r) => {
                c.extend((0..4).map(|k| num(r[k].0)));
                c.push(num(r[2].1));
            }
            None => c.extend((0..5).map(|_| String::new())),
        }
        // The footing volumes of the admissible alphas, in their order.
        let vols: Vec<f64> = b
            .admissible
            .iter()
            .filter_map(|a| d.options.alphas.iter().position(|x| x == a).map(|k| b.footing_volume_m3[k]))
            .collect();
        c.extend([opt(b.deck_area_m2), alphas_cell(&vols), opt(b.omega_n_rad_s), num(b.fit_error)]);
        s += &(c.join(",") + "\n");
    }
    s
}

/// `curves.csv`: id, system (asbuilt or the alpha), state, PGV (every other level of
/// the curves), mean, 5 % and 95 % over the samples.
pub fn curves(d: &NetworkDesign) -> String {
    let levels = curve_levels();
    let mut s = String::from("id,system,ds,pgv_m_s,mean,p05,p95\n");
    for b in &d.bridges {
        let Some(band) = &b.band else { continue };
        for (k, sys) in band.mean.iter().enumerate() {
            let name = if k == 0 { "asbuilt".to_string() } else { num(d.options.alphas[k - 1]) };
            for (l, x) in levels.iter().enumerate().step_by(2) {
                for (ds, mean) in sys[l].iter().enumerate() {
                    let _ = writeln!(
                        s,
                        "{},{name},ds{},{},{:.5},{:.5},{:.5}",
                        b.id,
                        ds + 1,
                        num(*x),
                        mean,
                        band.p05[k][l][ds],
                        band.p95[k][l][ds]
                    );
                }
            }
        }
    }
    s
}

/// `summary.json`.
pub fn summary(d: &NetworkDesign, seconds: f64, files: &[String]) -> serde_json::Value {
    let inc: Vec<&BridgeDesign> = d.bridges.iter().filter(|b| b.in_class).collect();
    let with = inc.iter().filter(|b| b.cost_optimal_alpha.is_some()).count();
    let mut by_class = std::collections::BTreeMap::<String, usize>::new();
    for b in d.bridges.iter().filter(|b| !b.in_class) {
        *by_class.entry(b.taxonomy.clone()).or_default() += 1;
    }
    let mut alphas = std::collections::BTreeMap::<String, usize>::new();
    for a in inc.iter().filter_map(|b| b.cost_optimal_alpha) {
        *alphas.entry(format!("{a:.4}")).or_default() += 1;
    }
    let o = &d.options;
    serde_json::json!({
        "bridges": d.bridges.len(),
        "in_class": inc.len(),
        "in_class_with_an_admissible_alpha": with,
        "hazus_classes": by_class,
        "cost_optimal_alphas": alphas,
        "class_rule": o.class,
        "mapping": crate::known::COLUMNS.iter().map(|(q, names)| (q.to_string(), names.to_vec())).collect::<std::collections::BTreeMap<_, _>>(),
        "mapping_notes": "Known values are used as given; every other population parameter (f'c, f_y, rho_long, zeta, the footing ratio, and whatever the inventory leaves out) is drawn from Table 1's distributions, M Latin-hypercube samples per bridge (rockfrag_sampling::sample_given). L1 = L/2 (two spans) or L/(1 + 2 L2/L1) (three). A bridge without a columns_per_bent column is taken as single-column.",
        "samples_per_bridge": o.samples,
        "seed": o.seed,
        "alphas_rad": o.alphas,
        "models": o.models.name,
        "column": o.column,
        "hysteretic_over_cracked": crate::surrogate::HYSTERETIC_OVER_CRACKED,
        "secondary_ims": {"omega_p_rad_s": 20.0, "omega_v": "5 f_r", "cav2_m_s": 3.0},
        "decision": {"tolerance": o.tolerance, "levels_m_s": crate::surrogate::decision_levels()},
        "hazard": {"ruptures": o.ruptures_file, "gmm": o.gmm},
        "largest_fit_error": inc.iter().map(|b| b.fit_error).fold(0.0, f64::max),
        "seconds": seconds,
        "files": files,
    })
}

/// Writes every file into `out`; returns their names.
pub fn write_all(d: &NetworkDesign, out: &Path, seconds: f64) -> Result<Vec<String>> {
    let files: Vec<(&str, String)> = vec![
        ("fragility.xml", nrml(d)),
        ("fragility_pelicun.csv", pelicun(d)),
        ("inventory.csv", inventory(d)),
        ("designs.csv", designs(d)),
        ("curves.csv", curves(d)),
        ("design_map.svg", crate::map::design_map(d)),
    ];
    let mut names: Vec<String> = files.iter().map(|f| f.0.to_string()).collect();
    names.push("summary.json".into());
    for (name, text) in &files {
        write_text(&out.join(name), text)?;
    }
    let s = serde_json::to_string_pretty(&summary(d, seconds, &names)).unwrap_or_default();
    write_text(&out.join("summary.json"), &(s + "\n"))?;
    Ok(names)
}
