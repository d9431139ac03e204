//! Bridge files as a user writes them (issue 42): a RON [`BridgeSpec`] whose `column`
//! is either a section written inline or the path of a section file (relative to the
//! bridge file, as in `examples/bridges/`), the default bridge printed as a file to
//! start from ([`default_bridge_ron`], `rockfrag assess --print-default-bridge`), and a
//! plausibility check of what the file describes ([`plausibility`]).
//!
//! ```ron
//! BridgeSpec(
//!     name: "my bridge",
//!     column: "../sections/rectangular_1p2x1p8m.ron",
//!     column_height_m: 7.0,
//!     he_m: 7.9,
//!     deck_mass_kg: 5.0e5,
//!     zeta: 0.05,
//!     footing: Block(height_m: 1.0, unit_weight_kn_m3: 23.6),
//! )
//! ```
//!
//! **Plausibility** (warnings; errors with `--strict`). Two checks that catch a unit or
//! a digit gone wrong, each against a stated range:
//! - the axial load ratio P / (f'c A_g) of the deck's weight on the column, within
//!   0.01 to 0.30. Single-column bents of pre-1971 California box-girder bridges carry
//!   about 0.05 to 0.15 (the population's Table 1 gives 0.04-0.16 at its 5-95 %); below
//!   0.01 the deck weighs less than a car per span (a `deck_mass_kg` in tonnes, say),
//!   above 0.30 the column is near its balance point and no longer the flexural column
//!   the study models;
//! - the natural period T_n = 2 pi / w_n within 0.1 to 3 s (the paper's Fig. 6: mostly
//!   0.3-1.2 s).

use crate::bridge::{AssessBridge, BridgeSpec, FootingSpec};
use crate::{Context, Result, bail};
use rockfrag_sampling::{ColumnSection, PopulationConfig};
use std::path::Path;

/// The stated range of the axial load ratio (module docs).
pub const AXIAL_LOAD_RATIO_RANGE: (f64, f64) = (0.01, 0.30);
/// The stated range of T_n, s (module docs).
pub const PERIOD_RANGE_S: (f64, f64) = (0.1, 3.0);

/// A bridge's column as the file gives it: inline, or a section file's path.
#[derive(Debug, Clone, PartialEq)]
enum ColumnRef {
    Inline(ColumnSection),
    File(String),
}

impl<'de> serde::Deserialize<'de> for ColumnRef {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        struct V;
        impl<'de> serde::de::Visitor<'de> for V {
            type Value = ColumnRef;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a column section `(shape: ..., ...)` or the path of a section file in quotes")
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> std::result::Result<ColumnRef, E> {
                Ok(ColumnRef::File(v.to_string()))
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(self, m: A) -> std::result::Result<ColumnRef, A::Error> {
                let s = serde::Deserialize::deserialize(serde::de::value::MapAccessDeserializer::new(m))?;
                Ok(ColumnRef::Inline(s))
            }
        }
        d.deserialize_any(V)
    }
}

/// What a bridge file holds (a [`BridgeSpec`] whose column may be a path).
#[derive(Debug, serde::Deserialize)]
#[serde(rename = "BridgeSpec", deny_unknown_fields)]
struct BridgeFile {
    name: String,
    column: ColumnRef,
    column_height_m: f64,
    he_m: f64,
    deck_mass_kg: f64,
    zeta: f64,
    footing: FootingSpec,
}

/// Reads a bridge from RON text strictly; a `column` given as a path is read relative
/// to `base_dir` (the bridge file's folder).
pub fn bridge_from_ron(text: &str, source_name: &str, base_dir: &Path) -> Result<BridgeSpec> {
    let f: BridgeFile = rockfrag_config::from_ron(text, source_name).map_err(|e| {
        // The positional form of a footing variant is the mistake RON names worst.
        let positional = ["Block(", "Given("].iter().any(|v| {
            text.split(v).skip(1).any(|rest| rest.trim_start().starts_with(|c: char| c.is_ascii_digit() || c == '.'))
        });
        let hint = if positional {
            "; write the footing with its field names, e.g. Block(height_m: 1.0, unit_weight_kn_m3: 23.6) or \
             Given(mass_kg: 2e5, inertia_kg_m2: 1e6, height_m: 1.0)"
        } else {
            ""
        };
        crate::AssessError::Invalid(format!("{e}{hint}"))
    })?;
    let column = match f.column {
        ColumnRef::Inline(c) => c,
        ColumnRef::File(p) => {
            let path = base_dir.join(&p);
            let t = std::fs::read_to_string(&path)
                .with_context(|| format!("bridge file {source_name}: reading its column section {}", path.display()))?;
            ColumnSection::from_ron(&t, &path.to_string_lossy())
                .with_context(|| format!("bridge file {source_name}: its column section"))?
        }
    };
    let spec = BridgeSpec {
        name: f.name,
        column,
        column_height_m: f.column_height_m,
        he_m: f.he_m,
        deck_mass_kg: f.deck_mass_kg,
        zeta: f.zeta,
        footing: f.footing,
    };
    spec.validate().with_context(|| format!("bridge file {source_name}"))?;
    Ok(spec)
}

/// Reads the bridge file at `path` ([`bridge_from_ron`]).
pub fn read_bridge_file(path: &Path) -> Result<BridgeSpec> {
    let name = path.to_string_lossy();
    let text = std::fs::read_to_string(path).with_context(|| format!("reading bridge file {name}"))?;
    bridge_from_ron(&text, &name, path.parent().unwrap_or(Path::new(".")))
}

/// `--bridge`: `fig21`, `population:ID` (bridge ID of `population`) or a RON file. The
/// Fig. 21 bridge's deck mass gives w_n = 10 rad/s with the rocking column `column`
/// (integrated as `integration`; [`BridgeSpec::fig21_for`]).
pub fn parse_bridge(
    flag: &str,
    population: &PopulationConfig,
    column: crate::spec::RockingColumn,
    integration: crate::spec::FibreIntegration,
) -> Result<BridgeSpec> {
    if flag == "fig21" {
        return BridgeSpec::fig21_for(column, integration);
    }
    if let Some(id) = flag.strip_prefix("population:") {
        let id: usize = id.parse().map_err(|_| {
            crate::AssessError::Invalid(format!("--bridge {flag:?}: {id:?} is not a bridge id (population:ID)"))
        })?;
        return BridgeSpec::from_population(population, id);
    }
    let path = std::path::Path::new(flag);
    if !path.is_file() {
        let hint =
            rockfrag_config::nearest(flag, &["fig21"]).map(|n| format!("; did you mean `{n}`?")).unwrap_or_default();
        bail!("--bridge {flag:?}: not `fig21`, `population:ID` nor an existing RON file{hint}");
    }
    read_bridge_file(path)
}

/// The Fig. 21 bridge as a bridge file, with a header that says what each field is
/// (`rockfrag assess --print-default-bridge`).
pub fn default_bridge_ron() -> Result<String> {
    let b = BridgeSpec::fig21()?;
    let cfg = ron::ser::PrettyConfig::new().struct_names(true);
    let body = ron::ser::to_string_pretty(&b, cfg).map_err(|e| crate::AssessError::Invalid(e.to_string()))?;
    Ok(format!(
        "// The paper's Fig. 21 bridge as a rockfrag bridge file (rockfrag assess --bridge FILE).\n\
         // name: a label for the outputs; column: the section inline, or a section file's path\n\
         // in quotes, relative to this file (e.g. \"../sections/rectangular_1p2x1p8m.ron\");\n\
         // column_height_m: clear height H, m; he_m: the deck's centroid above the footing's\n\
         // base pivot, m; deck_mass_kg: the deck mass the column carries, kg (its weight is the\n\
         // column's axial load); zeta: damping ratio; footing: Massless,\n\
         // Block(height_m: .., unit_weight_kn_m3: ..) or Given(mass_kg: .., inertia_kg_m2: ..,\n\
         // height_m: ..). w_n comes from the column itself: w_n = sqrt(k / deck_mass_kg).\n\
         {body}\n"
    ))
}

/// The plausibility warnings of a prepared bridge (module docs); empty when it is
/// plausible.
pub fn plausibility(b: &AssessBridge) -> Vec<String> {
    let mut out = Vec::new();
    let c = &b.spec.column;
    let ratio = b.axial_load_n / (c.fc_pa * c.gross_area_m2());
    let (lo, hi) = AXIAL_LOAD_RATIO_RANGE;
    if !(lo..=hi).contains(&ratio) {
        out.push(format!(
            "bridge {:?}: the deck's weight ({:.4e} N from deck_mass_kg = {}) is {ratio:.4} of f'c A_g, outside \
             {lo}-{hi} (pre-1971 single-column bents carry about 0.05-0.15): is deck_mass_kg in kg?",
            b.spec.name, b.axial_load_n, b.spec.deck_mass_kg
        ));
    }
    let tn = 2.0 * std::f64::consts::PI / b.omega_n_rad_s;
    let (lo, hi) = PERIOD_RANGE_S;
    if !(lo..=hi).contains(&tn) {
        out.push(format!(
            "bridge {:?}: w_n = {:.3} rad/s (T_n = {tn:.3} s) is outside T_n {lo}-{hi} s (the paper's bridges: mostly \
             0.3-1.2 s); check deck_mass_kg, he_m and the column",
            b.spec.name, b.omega_n_rad_s
        ));
    }
    out
}

/// [`plausibility`] as an error when `strict` and a warning is found; else the warnings.
pub fn check_plausible(b: &AssessBridge, strict: bool) -> Result<Vec<String>> {
    let w = plausibility(b);
    if strict && !w.is_empty() {
        bail!("{} (--strict makes this an error)", w.join("; "));
    }
    Ok(w)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn examples() -> std::path::PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples")
    }

    #[test]
    fn the_printed_default_bridge_reads_back_as_the_fig21_bridge() {
        let text = default_bridge_ron().unwrap();
        let b = bridge_from_ron(&text, "printed", Path::new(".")).unwrap();
        assert_eq!(b, BridgeSpec::fig21().unwrap());
        assert!(text.contains("footing: Block(\n        height_m:"), "{text}");
    }

    #[test]
    fn every_example_bridge_reads_prepares_and_is_plausible() {
        let dir = examples().join("bridges");
        let mut shapes = std::collections::BTreeSet::new();
        for e in std::fs::read_dir(&dir).unwrap() {
            let p = e.unwrap().path();
            let b = read_bridge_file(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
            shapes.insert(format!("{:?}", b.column.shape));
            let prepared = b.prepare().unwrap();
            assert_eq!(plausibility(&prepared), Vec::<String>::new(), "{}", p.display());
        }
        assert_eq!(shapes.len(), 3, "one example per column shape: {shapes:?}");
    }

    #[test]
    fn a_column_path_is_read_relative_to_the_bridge_file_and_errors_name_it() {
        let sections = examples().join("sections");
        let text = |col: &str| {
            format!(
                "BridgeSpec(name: \"x\", column: {col}, column_height_m: 7.0, he_m: 7.9, deck_mass_kg: 5e5, zeta: 0.05, \
                 footing: Block(height_m: 1.0, unit_weight_kn_m3: 23.6))"
            )
        };
        let b = bridge_from_ron(&text("\"rectangular_1p2x1p8m.ron\""), "b.ron", &sections).unwrap();
        assert_eq!(b.column.depth_m, 1.8);
        let e = bridge_from_ron(&text("\"nope.ron\""), "b.ron", &sections).unwrap_err().to_string();
        assert!(e.contains("bridge file b.ron: reading its column section") && e.contains("nope.ron"), "{e}");
        // A typo inside an inline column is named with its key.
        let e = bridge_from_ron(&text("(shap: circular)"), "b.ron", &sections).unwrap_err().to_string();
        assert!(e.contains("shap"), "{e}");
        // The positional footing is refused with RON's message (the README gives names).
        let bad = text("\"rectangular_1p2x1p8m.ron\"")
            .replace("Block(height_m: 1.0, unit_weight_kn_m3: 23.6)", "Block(1.0, 23.6)");
        let e = bridge_from_ron(&bad, "b.ron", &sections).unwrap_err().to_string();
        assert!(e.contains("write the footing with its field names"), "{e}");
    }

    #[test]
    fn an_implausible_deck_mass_is_a_warning_or_with_strict_an_error() {
        let mut b = BridgeSpec::fig21().unwrap();
        assert!(plausibility(&b.clone().prepare().unwrap()).is_empty());
        b.deck_mass_kg = 600.0;
        let p = b.prepare().unwrap();
        let w = plausibility(&p);
        assert_eq!(w.len(), 2, "{w:?}");
        assert!(w[0].contains("is deck_mass_kg in kg?") && w[1].contains("T_n"), "{w:?}");
        assert!(check_plausible(&p, false).is_ok());
        assert!(check_plausible(&p, true).unwrap_err().to_string().contains("--strict"));
    }
}
