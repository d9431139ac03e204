//! `rockfrag-config`: reading the project's RON files (the study, the population, a
//! bridge, a section, a model set) so that a typo never passes unnoticed. Every struct
//! read through [`from_ron`] carries `#[serde(deny_unknown_fields)]`; a misspelled key
//! is refused with its line and column and the nearest valid key ("unknown field
//! `bootstrapp` at line 47, column 5; did you mean `bootstrap`?"), a missing field is
//! named with the line where the structure that lacks it opens, and any other error
//! keeps RON's line and column. The file's name (or `<default>`, `config`) leads every
//! message.
//!
//! ```
//! #[derive(Debug, serde::Deserialize)]
//! #[serde(deny_unknown_fields)]
//! struct Study { bootstrap: usize, n_bridges: usize }
//! let e = rockfrag_config::from_ron::<Study>("(\n  bootstrapp: 50,\n  n_bridges: 4,\n)", "my.ron").unwrap_err();
//! assert_eq!(e.to_string(), "my.ron: unknown field `bootstrapp` of Study at line 2, column 3; did you mean `bootstrap`?");
//! ```

use serde::de::DeserializeOwned;

/// A RON file that does not read as its type; the message names the file, the line and
/// the key or value.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct ConfigError(pub String);

/// Parses `text` (from the file `name`) as a `T`.
pub fn from_ron<T: DeserializeOwned>(text: &str, name: &str) -> Result<T, ConfigError> {
    ron::from_str(text).map_err(|e| ConfigError(describe(&e, text, name)))
}

/// Parses `text` (from the file `name`) as a `T` whose top-level fields left out take
/// their values from `defaults` (the text of the default file, e.g. what
/// `--print-default-config` prints): the one source of defaults. Nested structures are
/// read as written.
pub fn from_ron_with_defaults<T: DeserializeOwned>(text: &str, defaults: &str, name: &str) -> Result<T, ConfigError> {
    from_ron(&with_defaults(text, defaults), name)
}

/// `text` with every top-level field of `defaults` that it lacks appended, as written
/// in `defaults`. The added fields come after the file's own, so every line and column
/// of the file stays where it was (errors point into the file). A text that is not a
/// structure is returned as it is.
pub fn with_defaults(text: &str, defaults: &str) -> String {
    let (Some(user), Some(dflt)) = (top_level(text), top_level(defaults)) else { return text.to_string() };
    let have: Vec<&str> = user.fields.iter().map(|f| f.key.as_str()).collect();
    let mut added = String::new();
    for f in dflt.fields.iter().filter(|f| !have.contains(&f.key.as_str())) {
        added.push_str(&format!("{}: {},\n", f.key, defaults[f.value.0..f.value.1].trim()));
    }
    if added.is_empty() {
        return text.to_string();
    }
    // A comma on a line of its own ends the file's last field even when a comment
    // follows its value.
    let comma = if user.fields.is_empty() || user.trailing_comma { "" } else { "," };
    format!("{}\n{comma}{added}{}", &text[..user.close], &text[user.close..])
}

/// A top-level field of a structure: its key and the byte range of its value.
struct Field {
    key: String,
    value: (usize, usize),
}

/// The top-level structure of a RON text: its parentheses and fields.
struct TopLevel {
    close: usize,
    fields: Vec<Field>,
    /// The last field is followed by a comma.
    trailing_comma: bool,
}

/// The outer structure `Name( key: value, ... )` of `text`, found by a scan that skips
/// strings, characters and comments and tracks the nesting of (), [] and {}.
fn top_level(text: &str) -> Option<TopLevel> {
    let b = text.as_bytes();
    let mut i = 0;
    let mut depth = 0usize;
    let mut open = None;
    let mut fields = Vec::new();
    let mut entry_start: Option<usize> = None;
    let mut current: Option<(String, usize)> = None;
    while i < b.len() {
        let c = b[i];
        if c == b'/' && b.get(i + 1) == Some(&b'/') {
            while i < b.len() && b[i] != b'\n' {
                i += 1;
            }
            continue;
        }
        if c == b'/' && b.get(i + 1) == Some(&b'*') {
            i += 2;
            while i + 1 < b.len() && !(b[i] == b'*' && b[i + 1] == b'/') {
                i += 1;
            }
            i += 2;
            continue;
        }
        if c == b'"' {
            i += 1;
            while i < b.len() && b[i] != b'"' {
                i += if b[i] == b'\\' { 2 } else { 1 };
            }
            i += 1;
            continue;
        }
        match c {
            b'(' | b'[' | b'{' => {
                depth += 1;
                if depth == 1 {
                    if c != b'(' {
                        return None;
                    }
                    open = Some(i);
                    entry_start = Some(i + 1);
                }
            }
            b')' | b']' | b'}' => {
                if depth == 1 {
                    open?;
                    let trailing_comma = current.is_none();
                    if let Some((key, start)) = current.take() {
                        fields.push(Field { key, value: (start, i) });
                    }
                    return Some(TopLevel { close: i, fields, trailing_comma });
                }
                depth = depth.checked_sub(1)?;
            }
            b',' if depth == 1 => {
                if let Some((key, start)) = current.take() {
                    fields.push(Field { key, value: (start, i) });
                }
                entry_start = Some(i + 1);
            }
            b':' if depth == 1 && current.is_none() => {
                // Comments between entries were skipped by the scan, not by the slice:
                // the key is the slice's last word.
                let key = text[entry_start?..i].trim();
                let key = key.rsplit(char::is_whitespace).next().unwrap_or(key);
                if !key.is_empty() && key.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
                    current = Some((key.to_string(), i + 1));
                }
            }
            _ => {}
        }
        i += 1;
    }
    None
}

/// The message of a RON error, as [`from_ron`] gives it.
pub fn describe(e: &ron::error::SpannedError, text: &str, name: &str) -> String {
    use ron::error::Error;
    let at = format!("line {}, column {}", e.span.start.line, e.span.start.col);
    match &e.code {
        Error::NoSuchStructField { expected, found, outer } => {
            let what = outer.as_deref().map(|o| format!(" of {o}")).unwrap_or_default();
            format!("{name}: unknown field `{found}`{what} at {at}; {}", hint(found, expected, "fields"))
        }
        Error::NoSuchEnumVariant { expected, found, outer } => {
            let what = outer.as_deref().map(|o| format!(" of {o}")).unwrap_or_default();
            format!("{name}: unknown variant `{found}`{what} at {at}; {}", hint(found, expected, "variants"))
        }
        Error::MissingStructField { field, outer } => {
            let what = outer.as_deref().map(|o| format!(" {o}")).unwrap_or_default();
            let line = opening_line(text, e.span.start.line, e.span.start.col);
            format!("{name}: missing field `{field}` in the structure{what} that opens at line {line}")
        }
        Error::DuplicateStructField { field, .. } => format!("{name}: field `{field}` given twice (at {at})"),
        other => format!("{name}: {at}: {other}"),
    }
}

/// "did you mean `x`?" for the nearest of `expected`, or the list of them.
fn hint(found: &str, expected: &[&str], what: &str) -> String {
    match nearest(found, expected) {
        Some(n) => format!("did you mean `{n}`?"),
        None if expected.is_empty() => format!("this structure has no {what}"),
        None => format!("the {what} are {}", expected.iter().map(|x| format!("`{x}`")).collect::<Vec<_>>().join(", ")),
    }
}

/// The name of `expected` nearest to `found` by edit distance (insertions, deletions,
/// substitutions and transpositions of neighbours), if it is near enough to be a typo:
/// at most 2 edits, or a third of the name's length for long names.
pub fn nearest<'a>(found: &str, expected: &[&'a str]) -> Option<&'a str> {
    let limit = (found.chars().count() / 3).max(2);
    expected
        .iter()
        .map(|e| (edit_distance(found, e), *e))
        .filter(|(d, _)| *d <= limit)
        .min_by_key(|(d, _)| *d)
        .map(|(_, e)| e)
}

/// Optimal string alignment distance between `a` and `b`.
pub fn edit_distance(a: &str, b: &str) -> usize {
    let (a, b): (Vec<char>, Vec<char>) = (a.chars().collect(), b.chars().collect());
    let (n, m) = (a.len(), b.len());
    let mut d = vec![vec![0usize; m + 1]; n + 1];
    for (i, row) in d.iter_mut().enumerate() {
        row[0] = i;
    }
    for (j, cell) in d[0].iter_mut().enumerate() {
        *cell = j;
    }
    for i in 1..=n {
        for j in 1..=m {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            d[i][j] = (d[i - 1][j] + 1).min(d[i][j - 1] + 1).min(d[i - 1][j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                d[i][j] = d[i][j].min(d[i - 2][j - 2] + 1);
            }
        }
    }
    d[n][m]
}

/// The line (1-based) of the `(` that opens the structure enclosing line `line`,
/// column `col` (1-based) of `text`: the nearest unmatched `(` before it, strings and
/// comments skipped.
fn opening_line(text: &str, line: usize, col: usize) -> usize {
    // The byte offset of (line, col).
    let mut offset = text.len();
    let mut start = 0usize;
    for (k, l) in text.split_inclusive('\n').enumerate() {
        if k + 1 == line {
            offset = (start + l.char_indices().nth(col.saturating_sub(1)).map(|(c, _)| c).unwrap_or(l.len()))
                .min(text.len());
            break;
        }
        start += l.len();
    }
    // Opening parentheses before the offset, innermost last.
    let mut open: Vec<usize> = Vec::new();
    let b = text.as_bytes();
    let mut i = 0;
    while i < offset.min(b.len()) {
        match b[i] {
            b'"' => {
                i += 1;
                while i < b.len() && b[i] != b'"' {
                    i += if b[i] == b'\\' { 2 } else { 1 };
                }
            }
            b'/' if b.get(i + 1) == Some(&b'/') => {
                while i < b.len() && b[i] != b'\n' {
                    i += 1;
                }
            }
            b'(' => open.push(i),
            b')' => {
                open.pop();
            }
            _ => {}
        }
        i += 1;
    }
    // The error points at the structure's closing parenthesis: that one is still open.
    let at = open.last().copied().unwrap_or(0);
    text[..at].matches('\n').count() + 1
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, serde::Deserialize, PartialEq)]
    #[serde(deny_unknown_fields)]
    struct Group {
        count: usize,
        low: f64,
    }

    #[derive(Debug, serde::Deserialize, PartialEq)]
    #[serde(deny_unknown_fields)]
    enum Source {
        FemaP695,
        Dir(String),
    }

    #[derive(Debug, serde::Deserialize, PartialEq)]
    #[serde(deny_unknown_fields)]
    struct Study {
        n_bridges: usize,
        motions: Source,
        groups: Vec<Group>,
    }

    /// Edit distances by hand: a transposition is one edit.
    #[test]
    fn edit_distances_by_hand() {
        assert_eq!(edit_distance("bootstrapp", "bootstrap"), 1);
        assert_eq!(edit_distance("n_bridge", "n_bridges"), 1);
        assert_eq!(edit_distance("motoins", "motions"), 1);
        assert_eq!(edit_distance("", "abc"), 3);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(nearest("seed", &["design_seed", "cv_seed"]), None);
        assert_eq!(nearest("motion", &["motions", "footing"]), Some("motions"));
    }

    #[test]
    fn an_unknown_key_is_named_with_its_line_and_the_nearest_key() {
        let text = "(\n    n_bridges: 4,\n    motion: FemaP695,\n    groups: [],\n)";
        let e = from_ron::<Study>(text, "s.ron").unwrap_err().0;
        assert_eq!(e, "s.ron: unknown field `motion` of Study at line 3, column 5; did you mean `motions`?");
        // Far from every key: the keys are listed.
        let text = "(n_bridges: 4, zzz: 1, motions: FemaP695, groups: [])";
        let e = from_ron::<Study>(text, "s.ron").unwrap_err().0;
        assert!(
            e.contains("unknown field `zzz`") && e.contains("the fields are `n_bridges`, `motions`, `groups`"),
            "{e}"
        );
        // In a nested structure too.
        let text = "(n_bridges: 4, motions: FemaP695,\n groups: [\n  (count: 1, lwo: 0.8),\n ])";
        let e = from_ron::<Study>(text, "s.ron").unwrap_err().0;
        assert_eq!(e, "s.ron: unknown field `lwo` of Group at line 3, column 14; did you mean `low`?");
    }

    #[test]
    fn an_unknown_variant_is_named_with_the_nearest_variant() {
        let e = from_ron::<Study>("(n_bridges: 4, motions: FemaP965, groups: [])", "s.ron").unwrap_err().0;
        assert!(e.starts_with("s.ron: unknown variant `FemaP965`"), "{e}");
        assert!(e.ends_with("did you mean `FemaP695`?"), "{e}");
    }

    #[test]
    fn a_missing_field_names_the_line_where_its_structure_opens() {
        let text = "(\n    n_bridges: 4,\n    motions: Dir(\"x\"),\n    groups: [\n        (\n            count: 3,\n        ),\n    ],\n)";
        let e = from_ron::<Study>(text, "s.ron").unwrap_err().0;
        assert_eq!(e, "s.ron: missing field `low` in the structure Group that opens at line 5");
        let e = from_ron::<Study>("(\n  n_bridges: 4,\n  groups: [],\n)\n", "s.ron").unwrap_err().0;
        assert_eq!(e, "s.ron: missing field `motions` in the structure Study that opens at line 1");
    }

    #[test]
    fn other_errors_keep_the_line_and_column() {
        let e = from_ron::<Study>("(n_bridges: -4, motions: FemaP695, groups: [])", "s.ron").unwrap_err().0;
        assert!(e.starts_with("s.ron: line 1, column "), "{e}");
        let ok = from_ron::<Study>("(n_bridges: 4, motions: Dir(\"a\"), groups: [(count: 1, low: 0.5)])", "s.ron");
        assert_eq!(
            ok.unwrap(),
            Study { n_bridges: 4, motions: Source::Dir("a".into()), groups: vec![Group { count: 1, low: 0.5 }] }
        );
    }

    #[test]
    fn left_out_fields_take_the_default_files_values() {
        let defaults = "// the default\nStudy(\n    n_bridges: 320, // bridges\n    motions: Dir(\"a, b\"),\n    groups: [(count: 1, low: 0.8)],\n)\n";
        let s: Study = from_ron_with_defaults("Study(n_bridges: 4)", defaults, "s.ron").unwrap();
        assert_eq!(
            s,
            Study { n_bridges: 4, motions: Source::Dir("a, b".into()), groups: vec![Group { count: 1, low: 0.8 }] }
        );
        // Nothing left out: the file as it is; an empty structure: all defaults.
        assert_eq!(
            with_defaults("(n_bridges: 4, motions: FemaP695, groups: [])", defaults),
            "(n_bridges: 4, motions: FemaP695, groups: [])"
        );
        let s: Study = from_ron_with_defaults("()", defaults, "s.ron").unwrap();
        assert_eq!(s.n_bridges, 320);
        // A comment after the last value, with or without its comma, or before a key.
        for text in
            ["Study(\n n_bridges: 4 // four\n)", "Study(\n n_bridges: 4, // four\n)", "Study(/* c */ n_bridges: 4)"]
        {
            let s: Study = from_ron_with_defaults(text, defaults, "s.ron").unwrap();
            assert_eq!((s.n_bridges, s.groups.len()), (4, 1), "{text}");
        }
        // The file's own lines keep their numbers in errors.
        let e =
            from_ron_with_defaults::<Study>("(\n  n_bridges: 4,\n  bootstrapp: 5,\n)", defaults, "s.ron").unwrap_err();
        assert_eq!(
            e.0,
            "s.ron: unknown field `bootstrapp` of Study at line 3, column 3; the fields are `n_bridges`, `motions`, `groups`"
        );
    }
}
