//! Fragility functions of the inventory's taxonomies, read from OpenQuake NRML 0.5
//! `fragilityModel` files (continuous `logncdf`) or pelicun's DamageAndLossModelLibrary
//! CSV (lognormal limit states), and evaluated at a ground-motion value.
//!
//! **NRML.** OpenQuake's `mean` and `stddev` are the mean and standard deviation of the
//! lognormal IML itself, so the median is theta = mean / sqrt(1 + (stddev/mean)^2) and
//! beta = sqrt(ln(1 + (stddev/mean)^2)) (OpenQuake's `FragilityFunctionContinuous`).
//! Units are OpenQuake's: PGV in cm/s, PGA and SA in g. As OpenQuake does, the IML is
//! clipped to [minIML, maxIML] before the lognormal CDF and the probability is 0 at or
//! below `noDamageLimit`.
//!
//! **pelicun CSV.** `ID,Incomplete,Demand-Type,Demand-Unit,Demand-Offset,
//! Demand-Directional,LS1-Family,LS1-Theta_0,LS1-Theta_1,...`: `lognormal` limit states
//! with Theta_0 the median and Theta_1 beta. Demand types `Peak Ground Velocity`,
//! `Peak Ground Acceleration`, `Spectral Acceleration|T` (T in s); units `g`, `mps`,
//! `cmps`, `inps`. No clipping.
//!
//! Internally medians are in rockfrag's units: PGA and SA in g, PGV in m/s. Limit
//! states must have increasing medians; where two lognormal curves with different betas
//! cross, the probability of each limit state is capped by the one before it (the
//! state probabilities are never negative; OpenQuake takes the differences as they are).

use crate::error::{Result, invalid, parse_err};
use rockfrag_motions::gmm::Im;
use std::collections::BTreeMap;
use std::path::Path;

/// An intensity measure type of a fragility function.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub enum Imt {
    /// Peak ground acceleration (g).
    Pga,
    /// Peak ground velocity (m/s).
    Pgv,
    /// 5 %-damped spectral acceleration at a period (g).
    Sa {
        /// Period, s.
        period_s: f64,
    },
}

impl Imt {
    /// OpenQuake's name: `PGA`, `PGV`, `SA(1.0)`.
    pub fn name(&self) -> String {
        match self {
            Imt::Pga => "PGA".into(),
            Imt::Pgv => "PGV".into(),
            Imt::Sa { period_s } => format!("SA({period_s:?})"),
        }
    }

    /// The ground-motion model's IM.
    pub fn gmm_im(&self) -> Im {
        match self {
            Imt::Pga => Im::Pga,
            Imt::Pgv => Im::Pgv,
            Imt::Sa { period_s } => Im::Sa(*period_s),
        }
    }

    /// The period of the spatial and cross-IMT correlation models, s (PGA: 0; PGV: 1 s,
    /// as OpenQuake's JB2009 treats it).
    pub fn correlation_period_s(&self) -> f64 {
        match self {
            Imt::Pga => 0.0,
            Imt::Pgv => 1.0,
            Imt::Sa { period_s } => *period_s,
        }
    }

    /// rockfrag's unit: `g` or `m/s`.
    pub fn unit(&self) -> &'static str {
        match self {
            Imt::Pgv => "m/s",
            _ => "g",
        }
    }

    fn parse_oq(s: &str) -> Option<Imt> {
        match s.trim() {
            "PGA" => Some(Imt::Pga),
            "PGV" => Some(Imt::Pgv),
            t if t.starts_with("SA(") && t.ends_with(')') => {
                let p: f64 = t[3..t.len() - 1].trim().parse().ok()?;
                (p.is_finite() && p > 0.0).then_some(Imt::Sa { period_s: p })
            }
            _ => None,
        }
    }

    /// Same IMT (periods equal to 1e-9 relative).
    pub fn same(&self, o: &Imt) -> bool {
        match (self, o) {
            (Imt::Sa { period_s: a }, Imt::Sa { period_s: b }) => (a - b).abs() <= 1e-9 * a.abs(),
            _ => self == o,
        }
    }
}

/// One lognormal limit state.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct LimitState {
    /// Median, rockfrag's units (g, m/s).
    pub median: f64,
    /// Logarithmic standard deviation.
    pub beta: f64,
}

/// A fragility function: one taxonomy's limit states on one IMT.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FragilityFunction {
    /// The id (the taxonomy that names it).
    pub id: String,
    /// The IMT.
    pub imt: Imt,
    /// Limit states, by increasing median.
    pub states: Vec<LimitState>,
    /// Below or at this IML (rockfrag's units) no damage (OpenQuake's noDamageLimit).
    pub no_damage_limit: Option<f64>,
    /// The IML is clipped to this range before the CDF (OpenQuake's minIML, maxIML).
    pub clip: Option<(f64, f64)>,
    /// Where it was read ("file:line").
    pub source: String,
}

/// The fragility functions of a run, by id, and the names of their limit states.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FragilitySet {
    /// Functions by id.
    pub functions: BTreeMap<String, FragilityFunction>,
    /// Names of the limit states (from the first file; every file must have as many).
    pub limit_states: Vec<String>,
    /// What each file says of itself, by file name: an NRML model's `<description>`
    /// (rockfrag's exports define their damage states there), a CSV's `# assumption:`
    /// lines (issue 42).
    pub stated: Vec<(String, String)>,
}

impl FragilityFunction {
    fn check(&self) -> Result<()> {
        if self.states.is_empty() {
            return Err(invalid!("{}: fragility function {} has no limit states", self.source, self.id));
        }
        for (k, s) in self.states.iter().enumerate() {
            if !(s.median.is_finite() && s.median > 0.0 && s.beta.is_finite() && s.beta > 0.0) {
                return Err(invalid!(
                    "{}: fragility function {} limit state {}: median {} and beta {} must be positive and finite",
                    self.source,
                    self.id,
                    k + 1,
                    s.median,
                    s.beta
                ));
            }
            // Equal medians are a state of zero probability (HAZUS's HWB11 has DS1 = DS2).
            if k > 0 && s.median < self.states[k - 1].median {
                return Err(invalid!(
                    "{}: fragility function {}: the medians of the limit states decrease (state {} has {} {}, state {} has {})",
                    self.source,
                    self.id,
                    k,
                    self.states[k - 1].median,
                    self.imt.unit(),
                    k + 1,
                    s.median
                ));
            }
        }
        Ok(())
    }

    /// ln of the medians, 1/beta, and the clipping and no-damage bounds in ln units: the
    /// form the inner loop evaluates.
    pub fn compiled(&self) -> CompiledFunction {
        CompiledFunction {
            ln_median: self.states.iter().map(|s| s.median.ln()).collect(),
            inv_beta: self.states.iter().map(|s| 1.0 / s.beta).collect(),
            ln_no_damage: self.no_damage_limit.map(f64::ln).unwrap_or(f64::NEG_INFINITY),
            ln_clip: self.clip.map(|(a, b)| (a.ln(), b.ln())).unwrap_or((f64::NEG_INFINITY, f64::INFINITY)),
        }
    }

    /// Probabilities of reaching or passing each limit state at an IML (rockfrag's
    /// units).
    pub fn exceedance(&self, iml: f64, out: &mut [f64]) {
        self.compiled().exceedance(iml.ln(), out)
    }
}

/// A fragility function ready for the inner loop ([`FragilityFunction::compiled`]).
#[derive(Debug, Clone, PartialEq)]
pub struct CompiledFunction {
    ln_median: Vec<f64>,
    inv_beta: Vec<f64>,
    ln_no_damage: f64,
    ln_clip: (f64, f64),
}

impl CompiledFunction {
    /// P(LS >= k) at ln IML, written to `out` (one per limit state), non-increasing.
    #[inline]
    pub fn exceedance(&self, ln_iml: f64, out: &mut [f64]) {
        let x = ln_iml.clamp(self.ln_clip.0, self.ln_clip.1);
        if x <= self.ln_no_damage {
            out.iter_mut().for_each(|o| *o = 0.0);
            return;
        }
        let mut cap = 1.0f64;
        for ((o, m), ib) in out.iter_mut().zip(&self.ln_median).zip(&self.inv_beta) {
            let z = (x - m) * ib;
            // Below z = -8.5, Phi < 1e-17 (under the 2^-52 of the sums): 0, and so every
            // higher state (capped by this one).
            let p = if z < -8.5 { 0.0 } else { crate::normal::phi(z).min(cap) };
            *o = p;
            cap = p;
        }
    }

    /// Number of limit states.
    pub fn len(&self) -> usize {
        self.ln_median.len()
    }

    /// Whether it has no limit states (never, once read).
    pub fn is_empty(&self) -> bool {
        self.ln_median.is_empty()
    }
}

impl FragilitySet {
    /// Reads one file (NRML `.xml` or pelicun `.csv`, by extension) into the set.
    pub fn add_file(&mut self, path: &Path) -> Result<()> {
        let text = crate::error::read_text(path)?;
        let src = path.display().to_string();
        let is_xml = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("xml"));
        let file = crate::text::file_name(path);
        let parsed = if is_xml { parse_nrml(&text, &src)? } else { parse_pelicun(&text, &src)? };
        self.add(parsed, &src, &file)
    }

    fn add(&mut self, (funcs, names, stated): Parsed, src: &str, file: &str) -> Result<()> {
        self.stated.extend(stated.into_iter().map(|t| (file.to_string(), t)));
        if self.limit_states.is_empty() {
            self.limit_states = names;
        } else if names.len() != self.limit_states.len() {
            return Err(invalid!(
                "{src}: {} limit states ({}), but the first fragility file has {} ({}): every function of a run needs the same damage states",
                names.len(),
                names.join(" "),
                self.limit_states.len(),
                self.limit_states.join(" ")
            ));
        }
        for f in funcs {
            f.check()?;
            if f.states.len() != self.limit_states.len() {
                return Err(invalid!(
                    "{}: fragility function {} has {} limit states, the model has {}",
                    f.source,
                    f.id,
                    f.states.len(),
                    self.limit_states.len()
                ));
            }
            if let Some(old) = self.functions.get(&f.id) {
                return Err(invalid!("fragility function {} is defined twice: {} and {}", f.id, old.source, f.source));
            }
            self.functions.insert(f.id.clone(), f);
        }
        Ok(())
    }

    /// Parses NRML text (tests, Python).
    pub fn add_nrml(&mut self, text: &str, src: &str) -> Result<()> {
        self.add(parse_nrml(text, src)?, src, src)
    }

    /// Parses pelicun CSV text.
    pub fn add_pelicun(&mut self, text: &str, src: &str) -> Result<()> {
        self.add(parse_pelicun(text, src)?, src, src)
    }
}

/// A parsed fragility file: its functions, the names of its limit states, and what it
/// states of itself ([`FragilitySet::stated`]).
type Parsed = (Vec<FragilityFunction>, Vec<String>, Vec<String>);

fn parse_nrml(text: &str, src: &str) -> Result<Parsed> {
    let doc = roxmltree::Document::parse(text)
        .map_err(|e| parse_err(src, e.pos().row as usize, format!("not well-formed XML: {e}")))?;
    let line = |n: roxmltree::Node| doc.text_pos_at(n.range().start).row as usize;
    let root = doc.root_element();
    let Some(model) = root.descendants().find(|n| n.tag_name().name() == "fragilityModel") else {
        return Err(parse_err(src, line(root), "no <fragilityModel> element"));
    };
    let Some(ls) = el(model, "limitStates") else {
        return Err(parse_err(src, line(model), "<fragilityModel> has no <limitStates>"));
    };
    let names: Vec<String> = ls.text().unwrap_or("").split_whitespace().map(String::from).collect();
    if names.is_empty() {
        return Err(parse_err(src, line(ls), "<limitStates> is empty"));
    }
    // The model's <description>, white space folded.
    let stated: Vec<String> = el(model, "description")
        .and_then(|d| d.text())
        .map(|t| t.split_whitespace().collect::<Vec<_>>().join(" "))
        .filter(|t| !t.is_empty())
        .into_iter()
        .collect();
    let num = |n: roxmltree::Node, a: &str, need: bool| -> Result<Option<f64>> {
        match n.attribute(a) {
            None if need => Err(parse_err(src, line(n), format!("<{}> has no attribute {a}", n.tag_name().name()))),
            None => Ok(None),
            Some(s) => {
                let v: f64 = s.trim().parse().map_err(|_| {
                    parse_err(src, line(n), format!("<{}> {a}={s:?} is not a number", n.tag_name().name()))
                })?;
                if !v.is_finite() {
                    return Err(parse_err(src, line(n), format!("<{}> {a}={s} is not finite", n.tag_name().name())));
                }
                Ok(Some(v))
            }
        }
    };
    let mut out = Vec::new();
    for f in model.children().filter(|n| n.is_element() && n.tag_name().name() == "fragilityFunction") {
        let at = line(f);
        let Some(id) = f.attribute("id") else {
            return Err(parse_err(src, at, "<fragilityFunction> has no id"));
        };
        let format = f.attribute("format").unwrap_or("");
        if format != "continuous" {
            return Err(parse_err(
                src,
                at,
                format!("<fragilityFunction id={id:?}> format={format:?}: rockfrag reads continuous logncdf functions"),
            ));
        }
        if let Some(sh) = f.attribute("shape")
            && sh != "logncdf"
        {
            return Err(parse_err(
                src,
                at,
                format!("<fragilityFunction id={id:?}> shape={sh:?}: only logncdf is read"),
            ));
        }
        let Some(imls) = el(f, "imls") else {
            return Err(parse_err(src, at, format!("<fragilityFunction id={id:?}> has no <imls>")));
        };
        let imt_s = imls.attribute("imt").unwrap_or("");
        let Some(imt) = Imt::parse_oq(imt_s) else {
            return Err(parse_err(src, line(imls), format!("<imls> imt={imt_s:?}: known are PGA, PGV and SA(T)")));
        };
        // OpenQuake's units to rockfrag's: PGV cm/s to m/s.
        let k = if imt == Imt::Pgv { 0.01 } else { 1.0 };
        let ndl = num(imls, "noDamageLimit", false)?.filter(|v| *v > 0.0).map(|v| v * k);
        let (lo, hi) = (num(imls, "minIML", false)?, num(imls, "maxIML", false)?);
        let clip = match (lo, hi) {
            (None, None) => None,
            (a, b) => {
                let (a, b) = (a.unwrap_or(0.0) * k, b.map(|v| v * k).unwrap_or(f64::INFINITY));
                if a.partial_cmp(&b) != Some(std::cmp::Ordering::Less) {
                    return Err(parse_err(src, line(imls), format!("<imls> minIML must be below maxIML ({a} / {b})")));
                }
                Some((a, b))
            }
        };
        let mut by_ls: Vec<Option<LimitState>> = vec![None; names.len()];
        for p in f.children().filter(|n| n.is_element() && n.tag_name().name() == "params") {
            let ls_name = p.attribute("ls").unwrap_or("");
            let Some(i) = names.iter().position(|n| n == ls_name) else {
                return Err(parse_err(
                    src,
                    line(p),
                    format!("<params ls={ls_name:?}>: not one of the limit states {}", names.join(" ")),
                ));
            };
            let mean = num(p, "mean", true)?.unwrap_or_default();
            let sd = num(p, "stddev", true)?.unwrap_or_default();
            if !(mean > 0.0 && sd > 0.0) {
                return Err(parse_err(
                    src,
                    line(p),
                    format!("<params ls={ls_name:?}>: mean {mean} and stddev {sd} must be positive"),
                ));
            }
            let cv2 = (sd / mean).powi(2);
            by_ls[i] = Some(LimitState { median: k * mean / (1.0 + cv2).sqrt(), beta: (1.0 + cv2).ln().sqrt() });
        }
        let mut states = Vec::new();
        for (i, s) in by_ls.into_iter().enumerate() {
            match s {
                Some(s) => states.push(s),
                None => {
                    return Err(parse_err(
                        src,
                        at,
                        format!("<fragilityFunction id={id:?}> has no <params ls={:?}>", names[i]),
                    ));
                }
            }
        }
        out.push(FragilityFunction {
            id: id.to_string(),
            imt,
            states,
            no_damage_limit: ndl,
            clip,
            source: format!("{src}:{at}"),
        });
    }
    if out.is_empty() {
        return Err(parse_err(src, line(model), "<fragilityModel> has no <fragilityFunction>"));
    }
    Ok((out, names, stated))
}

/// The first child element of `parent` named `name`.
pub(crate) fn el<'a, 'i>(parent: roxmltree::Node<'a, 'i>, name: &str) -> Option<roxmltree::Node<'a, 'i>> {
    parent.children().find(|n| n.is_element() && n.tag_name().name() == name)
}

fn parse_pelicun(text: &str, src: &str) -> Result<Parsed> {
    // Leading `# assumption: ...` lines (crate::text::split_assumptions); line numbers
    // in messages count them.
    let (stated, text, skipped) = crate::text::split_assumptions(text);
    let mut rdr = csv::ReaderBuilder::new().trim(csv::Trim::All).from_reader(text.as_bytes());
    let h = rdr.headers().map_err(|e| parse_err(src, skipped + 1, e.to_string()))?.clone();
    let col = |n: &str| h.iter().position(|c| c == n);
    let need = |n: &str| {
        col(n).ok_or_else(|| {
            parse_err(src, skipped + 1, format!("no column `{n}` (pelicun's DamageAndLossModelLibrary format)"))
        })
    };
    let (i_id, i_type, i_unit) = (need("ID")?, need("Demand-Type")?, need("Demand-Unit")?);
    let mut n_ls = 0;
    while col(&format!("LS{}-Theta_0", n_ls + 1)).is_some() {
        n_ls += 1;
    }
    if n_ls == 0 {
        return Err(parse_err(src, skipped + 1, "no limit-state columns (LS1-Family, LS1-Theta_0, LS1-Theta_1)"));
    }
    let names: Vec<String> = (1..=n_ls).map(|k| format!("LS{k}")).collect();
    let mut out = Vec::new();
    for (r, rec) in rdr.records().enumerate() {
        let line = skipped + r + 2;
        let rec = rec.map_err(|e| parse_err(src, line, e.to_string()))?;
        let get = |i: usize| rec.get(i).unwrap_or("").trim();
        let id = get(i_id).to_string();
        if id.is_empty() {
            return Err(parse_err(src, line, "empty ID"));
        }
        let dtype = get(i_type);
        let imt = if dtype == "Peak Ground Velocity" {
            Imt::Pgv
        } else if dtype == "Peak Ground Acceleration" {
            Imt::Pga
        } else if let Some(t) = dtype.strip_prefix("Spectral Acceleration|") {
            match t.trim().parse::<f64>() {
                Ok(p) if p.is_finite() && p > 0.0 => Imt::Sa { period_s: p },
                _ => {
                    return Err(parse_err(
                        src,
                        line,
                        format!("{id}: Demand-Type {dtype:?}: the period is not a positive number"),
                    ));
                }
            }
        } else {
            return Err(parse_err(
                src,
                line,
                format!(
                    "{id}: Demand-Type {dtype:?}: known are Peak Ground Velocity, Peak Ground Acceleration, Spectral Acceleration|T"
                ),
            ));
        };
        let unit = get(i_unit);
        let k = match (imt, unit) {
            (Imt::Pgv, "mps") => 1.0,
            (Imt::Pgv, "cmps") => 0.01,
            (Imt::Pgv, "inps") => 0.0254,
            (Imt::Pga | Imt::Sa { .. }, "g") => 1.0,
            _ => return Err(parse_err(src, line, format!("{id}: Demand-Unit {unit:?} does not fit {}", imt.name()))),
        };
        let mut states = Vec::new();
        for ls in 1..=n_ls {
            let fam = col(&format!("LS{ls}-Family")).map(get).unwrap_or("lognormal");
            if fam != "lognormal" {
                return Err(parse_err(src, line, format!("{id}: LS{ls}-Family {fam:?}: only lognormal is read")));
            }
            let num = |c: String| -> Result<f64> {
                let s = col(&c).map(get).unwrap_or("");
                s.parse::<f64>().map_err(|_| parse_err(src, line, format!("{id}: {c} = {s:?} is not a number")))
            };
            states.push(LimitState {
                median: k * num(format!("LS{ls}-Theta_0"))?,
                beta: num(format!("LS{ls}-Theta_1"))?,
            });
        }
        out.push(FragilityFunction {
            id,
            imt,
            states,
            no_damage_limit: None,
            clip: None,
            source: format!("{src}:{line}"),
        });
    }
    if out.is_empty() {
        return Err(parse_err(src, 0, "no fragility functions"));
    }
    Ok((out, names, stated))
}

#[cfg(test)]
mod tests {
    use super::*;

    const NRML: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<nrml xmlns="http://openquake.org/xmlns/nrml/0.5">
  <fragilityModel id="m" assetCategory="buildings" lossCategory="structural">
    <description>t</description>
    <limitStates>ds1 ds2</limitStates>
    <fragilityFunction id="a" format="continuous" shape="logncdf">
      <imls imt="PGV" minIML="0.1" maxIML="500"/>
      <params ls="ds1" mean="40" stddev="20"/>
      <params ls="ds2" mean="80" stddev="30"/>
    </fragilityFunction>
  </fragilityModel>
</nrml>"#;

    /// OpenQuake's conversion (scientific.py FragilityFunctionContinuous) by hand:
    /// median = mean^2 / sqrt(sd^2 + mean^2), beta = sqrt(ln(1 + sd^2/mean^2)); cm/s to m/s.
    #[test]
    fn nrml_moments_to_median_and_beta() {
        let mut s = FragilitySet::default();
        s.add_nrml(NRML, "f.xml").unwrap();
        let f = &s.functions["a"];
        assert_eq!(s.stated, [("f.xml".to_string(), "t".to_string())], "the model's description");
        assert_eq!(f.imt, Imt::Pgv);
        let m = 40.0f64 * 40.0 / (20.0f64 * 20.0 + 40.0 * 40.0).sqrt() / 100.0;
        assert!((f.states[0].median - m).abs() < 1e-15);
        assert!((f.states[0].beta - (1.25f64).ln().sqrt()).abs() < 1e-15);
        assert_eq!(f.clip, Some((0.001, 5.0)));
        let mut p = [0.0; 2];
        f.exceedance(f.states[0].median, &mut p);
        assert!((p[0] - 0.5).abs() < 1e-15 && p[1] < 0.5);
        // Clipped at maxIML: the same as at 5 m/s.
        let mut q = [0.0; 2];
        f.exceedance(50.0, &mut q);
        f.exceedance(5.0, &mut p);
        assert_eq!(p, q);
    }

    #[test]
    fn decreasing_medians_and_bad_elements_are_named() {
        let bad = NRML.replace(r#"mean="80""#, r#"mean="30""#);
        let mut s = FragilitySet::default();
        let e = s.add_nrml(&bad, "f.xml").unwrap_err().to_string();
        assert!(e.contains("medians of the limit states decrease") && e.contains("f.xml:6"), "{e}");
        let bad = NRML.replace(r#"stddev="30""#, r#"stddev="x""#);
        let e = FragilitySet::default().add_nrml(&bad, "f.xml").unwrap_err().to_string();
        assert!(e.starts_with("f.xml:9:") && e.contains("stddev"), "{e}");
        let bad = NRML.replace(r#"imt="PGV""#, r#"imt="MMI""#);
        let e = FragilitySet::default().add_nrml(&bad, "f.xml").unwrap_err().to_string();
        assert!(e.starts_with("f.xml:7:") && e.contains("MMI"), "{e}");
    }

    /// A HAZUS-style bridge entry in pelicun's DLML form (Sa(1.0 s) in g; illustrative
    /// values, not copied from the library): the values pass through.
    #[test]
    fn pelicun_csv() {
        let t = "ID,Incomplete,Demand-Type,Demand-Unit,Demand-Offset,Demand-Directional,LS1-Family,LS1-Theta_0,LS1-Theta_1,LS1-DamageStateWeights,LS2-Family,LS2-Theta_0,LS2-Theta_1,LS2-DamageStateWeights,LS3-Family,LS3-Theta_0,LS3-Theta_1,LS3-DamageStateWeights,LS4-Family,LS4-Theta_0,LS4-Theta_1,LS4-DamageStateWeights\n\
HWB.GS.8,0,Spectral Acceleration|1.0,g,0,1,lognormal,0.35,0.6,,lognormal,0.45,0.6,,lognormal,0.55,0.6,,lognormal,0.8,0.6,\n";
        let mut s = FragilitySet::default();
        s.add_pelicun(t, "h.csv").unwrap();
        let f = &s.functions["HWB.GS.8"];
        assert_eq!(f.imt, Imt::Sa { period_s: 1.0 });
        assert_eq!(f.states[3], LimitState { median: 0.8, beta: 0.6 });
        assert_eq!(s.limit_states, ["LS1", "LS2", "LS3", "LS4"]);
        // Leading `# assumption:` lines are what the file states, and the line numbers of
        // messages count them: the bad theta is on line 4 of the file.
        let stated = format!("# assumption: HAZUS class, illustrative\n# a note\n{t}");
        let mut s = FragilitySet::default();
        s.add_pelicun(&stated, "h.csv").unwrap();
        assert_eq!(s.stated, [("h.csv".to_string(), "HAZUS class, illustrative".to_string())]);
        let bad = stated.replace(",0.8,0.6,", ",x,0.6,");
        let e = FragilitySet::default().add_pelicun(&bad, "h.csv").unwrap_err().to_string();
        assert!(e.starts_with("h.csv:4:"), "{e}");
    }
}
