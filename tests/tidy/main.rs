//! The tidy test: the workspace's structure held to what ARCHITECTURE.md says of it, in
//! the spirit of rust-analyzer's `tidy.rs`. It reads the sources and manifests as text
//! (no build of the crates it checks) and fails, naming the file, when
//! - a Rust source file does not open with a `//!` header;
//! - a crate's rockfrag dependencies (`[dependencies]` of its Cargo.toml) differ from
//!   the graph drawn under "Direction of dependencies" in ARCHITECTURE.md;
//! - a crate lists a rockfrag dependency (normal or dev) that its sources never name;
//! - a module of a crate imports, directly or through other modules, a module that
//!   imports it (a circle), or uses an item defined in its crate's `lib.rs` (which
//!   holds only module declarations and re-exports);
//! - a report or plan template indexes a value by position (`x[0]`) or unpacks a tuple
//!   in a loop (`for a, b in ...`): every value a template reads has a field name;
//! - a source file of the workspace (tests excepted) is longer than 800 lines, or a
//!   function anywhere is longer than 150 lines.
//!
//! The module graph is built from the paths a file names (`crate::a::b`, `super::x`,
//! a child module's name in a `use`), each resolved to the module that defines the item
//! (through `pub use` re-exports, globs included). Test modules (`#[cfg(test)] mod`) are
//! left out: they may import what they test from anywhere.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// The workspace checked: this one, or `ROCKFRAG_TIDY_ROOT` (to run the checks on
/// another checkout, e.g. an older commit).
fn root() -> PathBuf {
    match std::env::var_os("ROCKFRAG_TIDY_ROOT") {
        Some(r) => PathBuf::from(r),
        None => Path::new(env!("CARGO_MANIFEST_DIR")).join(".."),
    }
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("reading {}: {e}", p.display()))
}

/// Every `.rs` file under `dir`, sorted.
fn rust_files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let Ok(entries) = std::fs::read_dir(dir) else { return out };
    for e in entries.flatten() {
        let p = e.path();
        if p.is_dir() {
            out.extend(rust_files(&p));
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
    out.sort();
    out
}

/// The workspace's packages: (short name, directory), e.g. ("study", crates/study).
fn packages() -> Vec<(String, PathBuf)> {
    let r = root();
    let manifest = read(&r.join("Cargo.toml"));
    let members = manifest.split("members = [").nth(1).and_then(|s| s.split(']').next()).expect("workspace members");
    members
        .split(',')
        .map(|m| m.trim().trim_matches('"'))
        .filter(|m| !m.is_empty())
        .map(|m| (m.rsplit('/').next().unwrap_or(m).to_string(), r.join(m)))
        .collect()
}

/// The `rockfrag-*` packages a manifest lists in `section` (`dependencies` or
/// `dev-dependencies`), by short name.
fn rockfrag_deps(manifest: &str, section: &str) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    let mut inside = false;
    for line in manifest.lines() {
        let l = line.trim();
        if l.starts_with('[') {
            inside = l == format!("[{section}]");
            continue;
        }
        if inside && let Some(rest) = l.strip_prefix("rockfrag-") {
            let name: String = rest.chars().take_while(|c| c.is_ascii_alphanumeric() || *c == '_').collect();
            out.insert(name);
        }
    }
    out
}

/// The dependency graph drawn in ARCHITECTURE.md: `crate -> dep, dep` lines in the
/// fenced block under "## Direction of dependencies" (`(none)` for no dependency).
fn documented_graph() -> BTreeMap<String, BTreeSet<String>> {
    let text = read(&root().join("ARCHITECTURE.md"));
    let section = text.split("## Direction of dependencies").nth(1).expect("ARCHITECTURE.md: no dependency section");
    let block = section.split("```").nth(1).expect("ARCHITECTURE.md: no fenced graph in the dependency section");
    let mut g = BTreeMap::new();
    for line in block.lines().map(str::trim).filter(|l| !l.is_empty()) {
        let (name, deps) =
            line.split_once("->").unwrap_or_else(|| panic!("ARCHITECTURE.md graph line {line:?}: no ->"));
        let deps: BTreeSet<String> =
            deps.split(',').map(|d| d.trim().to_string()).filter(|d| !d.is_empty() && d != "(none)").collect();
        assert!(g.insert(name.trim().to_string(), deps).is_none(), "ARCHITECTURE.md: {name} drawn twice");
    }
    g
}

/// The text of a source file without comments, string contents and `#[cfg(test)]`
/// modules (line count kept: removed text becomes spaces).
fn code_of(src: &str) -> String {
    let b = src.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'/' && b.get(i + 1) == Some(&b'/') {
            while i < b.len() && b[i] != b'\n' {
                out.push(b' ');
                i += 1;
            }
        } else if b[i] == b'"' {
            out.push(b'"');
            i += 1;
            while i < b.len() && b[i] != b'"' {
                if b[i] == b'\\' {
                    out.push(b' ');
                    i += 1;
                }
                if i < b.len() {
                    out.push(if b[i] == b'\n' { b'\n' } else { b' ' });
                    i += 1;
                }
            }
            out.push(b'"');
            i += 1;
        } else if b[i] == b'\'' && b.get(i + 2) == Some(&b'\'') {
            out.extend_from_slice(b"' '");
            i += 3;
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    let mut code = String::from_utf8_lossy(&out).into_owned();
    // Drop every test module: `#[cfg(test)] mod NAME { ... }`, or a `cfg` naming `test`
    // among others (`#[cfg(all(test, feature = "parquet"))]`).
    let mut from = 0;
    while let Some(k) = code[from..].find("#[cfg(") {
        let at = from + k;
        let Some(close) = code[at..].find(")]").map(|c| at + c + 2) else { break };
        let attr = &code[at..close];
        let names_test = attr.split(|c: char| !is_ident(c)).any(|w| w == "test");
        let rest = &code[close..];
        let t = rest.trim_start();
        let is_mod = t.starts_with("mod ") || t.starts_with("pub mod ") || t.starts_with("pub(crate) mod ");
        let open = rest.find('{');
        let (true, true, Some(open)) = (names_test, is_mod, open) else {
            from = close;
            continue;
        };
        let mut depth = 0usize;
        let mut end = code.len();
        for (k, ch) in code[close + open..].char_indices() {
            match ch {
                '{' => depth += 1,
                '}' => {
                    depth -= 1;
                    if depth == 0 {
                        end = close + open + k + 1;
                        break;
                    }
                }
                _ => {}
            }
        }
        let blank: String = code[at..end].chars().map(|c| if c == '\n' { '\n' } else { ' ' }).collect();
        code.replace_range(at..end, &blank);
        from = at;
    }
    code
}

/// A crate's modules: module path (e.g. ["analysis", "curves"]; [] for the crate root)
/// to its file.
fn modules(src: &Path) -> BTreeMap<Vec<String>, PathBuf> {
    let mut m = BTreeMap::new();
    for f in rust_files(src) {
        let rel = f.strip_prefix(src).expect("under src");
        let mut parts: Vec<String> = rel.iter().map(|c| c.to_string_lossy().to_string()).collect();
        let last = parts.pop().expect("a file");
        let stem = last.trim_end_matches(".rs").to_string();
        if !(stem == "lib" || stem == "main" || stem == "mod") {
            parts.push(stem);
        }
        if parts.first().is_some_and(|p| p == "bin") {
            continue;
        }
        m.insert(parts, f);
    }
    m
}

fn is_ident(c: char) -> bool {
    c.is_ascii_alphanumeric() || c == '_'
}

/// The items a module file defines at its top level (fn, struct, enum, trait, type,
/// const, static, macro_rules, mod).
fn defined_items(code: &str) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    for line in code.lines() {
        let mut l = line;
        for p in ["pub(crate) ", "pub(super) ", "pub "] {
            if let Some(r) = l.strip_prefix(p) {
                l = r;
            }
        }
        for kw in ["fn ", "struct ", "enum ", "trait ", "type ", "const ", "static ", "macro_rules! ", "mod "] {
            if let Some(r) = l.strip_prefix(kw) {
                let name: String = r.chars().take_while(|c| is_ident(*c)).collect();
                if !name.is_empty() {
                    out.insert(name);
                }
            }
        }
    }
    out
}

/// The use declarations of a module, anywhere in it: (re-exported, the use tree).
fn use_statements(code: &str) -> Vec<(bool, String)> {
    let mut out = Vec::new();
    let mut lines = code.lines();
    while let Some(line) = lines.next() {
        let t = line.trim_start();
        let (public, body) = if let Some(b) = t.strip_prefix("pub use ").or_else(|| t.strip_prefix("pub(crate) use ")) {
            (true, b)
        } else if let Some(b) = t.strip_prefix("use ") {
            (false, b)
        } else {
            continue;
        };
        let mut stmt = body.to_string();
        while !stmt.contains(';') {
            match lines.next() {
                Some(l) => stmt.push_str(l),
                None => break,
            }
        }
        out.push((public, stmt.split(';').next().unwrap_or("").to_string()));
    }
    out
}

/// The `pub use` re-exports of a module: (path of the re-exported item's module as
/// written, the item's name or `*`).
fn reexports(code: &str) -> Vec<(Vec<String>, String)> {
    use_statements(code).into_iter().filter(|(p, _)| *p).flat_map(|(_, body)| expand_use(&body)).collect()
}

/// A use tree `a::b::{c, d::e, f as g}` as (path to the item's module, item name) pairs.
fn expand_use(tree: &str) -> Vec<(Vec<String>, String)> {
    // `x as y` becomes `x@y` before the whitespace goes.
    let tree: String = tree
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ")
        .replace(" as ", "@")
        .chars()
        .filter(|c| !c.is_whitespace())
        .collect();
    let mut out = Vec::new();
    expand_into(&tree, &mut Vec::new(), &mut out);
    out
}

fn expand_into(tree: &str, prefix: &mut Vec<String>, out: &mut Vec<(Vec<String>, String)>) {
    if let Some(open) = tree.find('{') {
        let head: Vec<String> = tree[..open].split("::").filter(|s| !s.is_empty()).map(String::from).collect();
        let inner = &tree[open + 1..tree.rfind('}').unwrap_or(tree.len())];
        let n = prefix.len();
        prefix.extend(head);
        // Split the inner list at top-level commas.
        let (mut depth, mut start) = (0, 0);
        let bytes: Vec<char> = inner.chars().collect();
        for (k, c) in bytes.iter().enumerate() {
            match c {
                '{' => depth += 1,
                '}' => depth -= 1,
                ',' if depth == 0 => {
                    let part: String = bytes[start..k].iter().collect();
                    expand_into(&part, prefix, out);
                    start = k + 1;
                }
                _ => {}
            }
        }
        let part: String = bytes[start..].iter().collect();
        if !part.is_empty() {
            expand_into(&part, prefix, out);
        }
        prefix.truncate(n);
    } else {
        let item = tree.split('@').next().unwrap_or(tree);
        let mut segs: Vec<String> = prefix.clone();
        segs.extend(item.split("::").filter(|s| !s.is_empty()).map(String::from));
        if let Some(name) = segs.pop() {
            if name == "self" {
                if let Some(m) = segs.pop() {
                    out.push((segs, m));
                }
            } else {
                out.push((segs, name));
            }
        }
    }
}

/// Which modules each module imports.
type Graph = BTreeMap<Vec<String>, BTreeSet<Vec<String>>>;

/// One crate's module graph.
struct Crate {
    /// `#[macro_export]` macros (at the crate root whatever module defines them).
    macros: BTreeMap<String, Vec<String>>,
    mods: BTreeMap<Vec<String>, PathBuf>,
    code: BTreeMap<Vec<String>, String>,
    items: BTreeMap<Vec<String>, BTreeSet<String>>,
    reexports: BTreeMap<Vec<String>, Vec<(Vec<String>, String)>>,
}

impl Crate {
    fn load(src: &Path) -> Crate {
        let mods = modules(src);
        let code: BTreeMap<_, _> = mods.iter().map(|(k, f)| (k.clone(), code_of(&read(f)))).collect();
        let items = code.iter().map(|(k, c)| (k.clone(), defined_items(c))).collect();
        let reexports = code.iter().map(|(k, c)| (k.clone(), reexports(c))).collect();
        let mut macros = BTreeMap::new();
        for (k, c) in &code {
            for part in c.split("#[macro_export]").skip(1) {
                if let Some(rest) = part.trim_start().strip_prefix("macro_rules!") {
                    let name: String = rest.trim_start().chars().take_while(|c| is_ident(*c)).collect();
                    macros.insert(name, k.clone());
                }
            }
        }
        Crate { macros, mods, code, items, reexports }
    }

    /// An absolute path from `segs` written in module `at` (`crate::`, `super::`,
    /// `self::`, or a child module's name).
    fn absolute(&self, at: &[String], segs: &[String]) -> Option<Vec<String>> {
        let (first, rest) = segs.split_first()?;
        let mut base: Vec<String> = match first.as_str() {
            "crate" => Vec::new(),
            "self" => at.to_vec(),
            "super" => at[..at.len().saturating_sub(1)].to_vec(),
            child => {
                let mut p = at.to_vec();
                p.push(child.to_string());
                if !self.mods.contains_key(&p) {
                    return None;
                }
                return Some(p.into_iter().chain(rest.iter().cloned()).collect());
            }
        };
        let mut rest = rest;
        while let Some(("super", r)) = rest.split_first().map(|(a, r)| (a.as_str(), r)) {
            base.pop();
            rest = r;
        }
        base.extend(rest.iter().cloned());
        Some(base)
    }

    /// The module that defines the item an absolute path names (`depth` bounds the
    /// re-export chase).
    fn defining(&self, path: &[String], depth: usize) -> Option<Vec<String>> {
        // The longest module prefix.
        let mut k = path.len();
        while k > 0 && !self.mods.contains_key(&path[..k]) {
            k -= 1;
        }
        let module = path[..k].to_vec();
        let Some(item) = path.get(k) else { return Some(module) };
        if module.is_empty()
            && let Some(m) = self.macros.get(item)
        {
            return Some(m.clone());
        }
        if self.items[&module].contains(item) || depth == 0 {
            return Some(module);
        }
        for (p, name) in &self.reexports[&module] {
            let target = self.absolute(&module, p)?;
            if name == item {
                let mut full = target.clone();
                full.push(item.clone());
                return self.defining(&full, depth - 1);
            }
            if name == "*" {
                let mut full = target.clone();
                full.push(item.clone());
                if let Some(d) = self.defining(&full, depth - 1)
                    && self.items[&d].contains(item)
                {
                    return Some(d);
                }
            }
        }
        Some(module)
    }

    /// The modules each module imports (edges to the defining modules; `pub use` lines
    /// and module declarations are not imports).
    fn edges(&self) -> (Graph, Vec<String>) {
        let mut g: Graph = BTreeMap::new();
        let mut lib_uses = Vec::new();
        for (m, code) in &self.code {
            // Every path the module names: its use trees, then the paths in expressions
            // and types (crate::a::b, super::a).
            let mut named: Vec<Vec<String>> = Vec::new();
            for (_, body) in use_statements(code).into_iter().filter(|(p, _)| !*p) {
                for (mut segs, item) in expand_use(&body) {
                    if item != "*" {
                        segs.push(item);
                    }
                    named.push(segs);
                }
            }
            for start in ["crate::", "super::"] {
                let mut from = 0;
                while let Some(i) = code[from..].find(start) {
                    let at = from + i;
                    from = at + start.len();
                    if at > 0 && code[..at].ends_with(|c: char| is_ident(c) || c == ':') {
                        continue;
                    }
                    let path: String = code[at..].chars().take_while(|c| is_ident(*c) || *c == ':').collect();
                    named.push(path.split("::").filter(|s| !s.is_empty()).map(String::from).collect());
                }
            }
            // Each resolved to the module that defines it.
            let mut targets = BTreeSet::new();
            for abs in named.iter().filter_map(|segs| self.absolute(m, segs)) {
                let d = self.defining(&abs, 8);
                if d.as_deref() == Some(&[][..]) && !m.is_empty() && !abs.is_empty() {
                    lib_uses.push(format!("{} uses {}, defined in lib.rs", name(m), abs.join("::")));
                }
                targets.extend(d);
            }
            targets.remove(m);
            g.insert(m.clone(), targets);
        }
        lib_uses.sort();
        lib_uses.dedup();
        (g, lib_uses)
    }
}

fn name(m: &[String]) -> String {
    if m.is_empty() { "lib".into() } else { m.join("::") }
}

/// Every circle of the graph, as module names.
fn circles(g: &Graph) -> Vec<String> {
    fn visit(
        u: &Vec<String>,
        g: &Graph,
        state: &mut BTreeMap<Vec<String>, u8>,
        stack: &mut Vec<Vec<String>>,
        out: &mut Vec<String>,
    ) {
        state.insert(u.clone(), 1);
        stack.push(u.clone());
        for v in g.get(u).into_iter().flatten() {
            match state.get(v).copied().unwrap_or(0) {
                1 => {
                    let from = stack.iter().position(|x| x == v).unwrap_or(0);
                    let names: Vec<String> = stack[from..].iter().chain([v]).map(|m| name(m)).collect();
                    out.push(names.join(" -> "));
                }
                0 => visit(v, g, state, stack, out),
                _ => {}
            }
        }
        stack.pop();
        state.insert(u.clone(), 2);
    }
    let mut state = BTreeMap::new();
    let mut out = Vec::new();
    for u in g.keys() {
        if state.get(u).copied().unwrap_or(0) == 0 {
            visit(u, g, &mut state, &mut Vec::new(), &mut out);
        }
    }
    out
}

#[test]
fn every_source_file_opens_with_a_module_header() {
    let mut missing = Vec::new();
    for (_, dir) in packages() {
        for f in rust_files(&dir) {
            if f.components().any(|c| c.as_os_str() == "target") {
                continue;
            }
            let text = read(&f);
            if !text.trim_start().starts_with("//!") {
                missing.push(f.display().to_string());
            }
        }
    }
    assert!(missing.is_empty(), "files without a //! header:\n{}", missing.join("\n"));
}

#[test]
fn crate_dependencies_are_the_documented_graph() {
    let graph = documented_graph();
    let mut problems = Vec::new();
    for (name, dir) in packages() {
        let actual = rockfrag_deps(&read(&dir.join("Cargo.toml")), "dependencies");
        match graph.get(&name) {
            None => problems.push(format!("{name}: not drawn in ARCHITECTURE.md")),
            Some(drawn) if *drawn != actual => {
                problems.push(format!("{name}: Cargo.toml depends on {actual:?}, ARCHITECTURE.md draws {drawn:?}"))
            }
            _ => {}
        }
    }
    let names: BTreeSet<String> = packages().into_iter().map(|p| p.0).collect();
    for drawn in graph.keys().filter(|k| !names.contains(*k)) {
        problems.push(format!("{drawn}: drawn in ARCHITECTURE.md but not a workspace member"));
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn every_listed_rockfrag_dependency_is_used() {
    let mut problems = Vec::new();
    for (name, dir) in packages() {
        let manifest = read(&dir.join("Cargo.toml"));
        let all_sources = |subdirs: &[&str]| -> String {
            let mut text = String::new();
            for s in subdirs {
                for f in rust_files(&dir.join(s)) {
                    text.push_str(&read(&f));
                }
            }
            if let Ok(b) = std::fs::read_to_string(dir.join("build.rs")) {
                text.push_str(&b);
            }
            text
        };
        let lib = all_sources(&["src"]);
        let dev = all_sources(&["src", "tests", "benches", "examples", "integration", "tidy"]);
        for (section, text) in [("dependencies", &lib), ("dev-dependencies", &dev)] {
            for dep in rockfrag_deps(&manifest, section) {
                if !text.contains(&format!("rockfrag_{dep}")) {
                    problems.push(format!("{name}: [{section}] lists rockfrag-{dep}, which its sources never use"));
                }
            }
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn no_module_imports_a_module_that_imports_it_nor_an_item_of_lib_rs() {
    let mut problems = Vec::new();
    for (name, dir) in packages() {
        let src = dir.join("src");
        if !src.join("lib.rs").exists() && !src.join("main.rs").exists() {
            continue;
        }
        let c = Crate::load(&src);
        let (g, lib_uses) = c.edges();
        for circle in circles(&g) {
            problems.push(format!("{name}: circle {circle}"));
        }
        for u in lib_uses {
            problems.push(format!("{name}: {u}"));
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn templates_read_values_by_name() {
    let r = root();
    let mut problems = Vec::new();
    for dir in ["crates/report/templates", "crates/study/templates/plan"] {
        let Ok(entries) = std::fs::read_dir(r.join(dir)) else { continue };
        let mut files: Vec<PathBuf> = entries.flatten().map(|e| e.path()).collect();
        files.sort();
        for f in files.iter().filter(|f| f.extension().is_some_and(|x| x == "j2")) {
            let text = read(f);
            for (k, line) in text.lines().enumerate() {
                // Only inside template tags: the scripts' own text (a shell's ${a[0]}) is not
                // the template's reading.
                for tag in line.split("{{").skip(1).chain(line.split("{%").skip(1)) {
                    let tag = tag.split("}}").next().unwrap_or("").split("%}").next().unwrap_or("");
                    let b = tag.as_bytes();
                    let indexed = (1..b.len()).any(|i| {
                        b[i] == b'[' && b.get(i + 1).is_some_and(u8::is_ascii_digit) && {
                            let j = (i + 1..b.len()).find(|&j| !b[j].is_ascii_digit()).unwrap_or(b.len());
                            b.get(j) == Some(&b']')
                        }
                    });
                    let unpacked = tag.trim_start().starts_with("for ")
                        && tag.split(" in ").next().is_some_and(|lhs| lhs.contains(','));
                    let entry = format!("{}:{}: {}", f.display(), k + 1, line.trim());
                    if (indexed || unpacked) && problems.last() != Some(&entry) {
                        problems.push(entry);
                    }
                }
            }
        }
    }
    assert!(problems.is_empty(), "values read by position, not by name:\n{}", problems.join("\n"));
}

#[test]
fn files_and_functions_stay_short() {
    let mut problems = Vec::new();
    for (name, dir) in packages() {
        for f in rust_files(&dir) {
            let text = read(&f);
            let lines: Vec<&str> = text.lines().collect();
            // Every source file of the workspace (issue 43); tests excepted (the `tests`
            // package and each crate's `tests/` folder).
            let is_test = name == "tests" || f.strip_prefix(&dir).is_ok_and(|r| r.starts_with("tests"));
            if !is_test && lines.len() > 800 {
                problems.push(format!("{}: {} lines (at most 800 a file)", f.display(), lines.len()));
            }
            for (i, l) in lines.iter().enumerate() {
                let t = l.trim_start();
                let indent = &l[..l.len() - t.len()];
                let t = t.trim_start_matches("pub(crate) ").trim_start_matches("pub ").trim_start_matches("const ");
                // A function whose body spans lines (a declaration in a trait ends in
                // `;`, a one-line function closes on its own line).
                if !t.starts_with("fn ") || l.contains(';') || l.trim_end().ends_with('}') {
                    continue;
                }
                let end = lines[i + 1..].iter().position(|x| *x == format!("{indent}}}")).map(|p| i + 1 + p);
                if let Some(end) = end
                    && end - i + 1 > 150
                {
                    let fname: String = t[3..].chars().take_while(|c| is_ident(*c)).collect();
                    problems.push(format!(
                        "{}:{}: fn {fname} is {} lines (at most 150)",
                        f.display(),
                        i + 1,
                        end - i + 1
                    ));
                }
            }
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

/// The checks themselves, on small hand-made inputs: each finds what it must.
mod checks {
    use super::*;

    #[test]
    fn use_trees_expand_to_every_item() {
        let got = expand_use("crate::a::{b, c::d as e, f::{self, g}}");
        let want: Vec<(Vec<String>, String)> = [
            (vec!["crate", "a"], "b"),
            (vec!["crate", "a", "c"], "d"),
            (vec!["crate", "a"], "f"),
            (vec!["crate", "a", "f"], "g"),
        ]
        .into_iter()
        .map(|(p, n)| (p.into_iter().map(String::from).collect(), n.to_string()))
        .collect();
        assert_eq!(got, want);
    }

    #[test]
    fn test_modules_comments_and_strings_are_not_code() {
        let src = "use crate::a; // crate::b\nfn f() { \"crate::c\"; }\n#[cfg(all(test, feature = \"x\"))]\nmod tests { use crate::d; }\n";
        let code = code_of(src);
        assert!(code.contains("crate::a") && !code.contains("crate::b") && !code.contains("crate::c"));
        assert!(!code.contains("crate::d"), "{code}");
        assert_eq!(code.lines().count(), src.lines().count());
    }

    #[test]
    fn a_circle_and_a_use_of_lib_rs_are_found() {
        let dir = std::env::temp_dir().join(format!("rockfrag-tidy-{}", std::process::id()));
        let src = dir.join("src");
        std::fs::create_dir_all(src.join("m")).unwrap();
        let files = [
            ("lib.rs", "//! x\nmod a;\nmod m;\npub const X: u8 = 1;\npub use m::Y;\n"),
            ("a.rs", "//! x\nuse crate::m::b::f;\nuse crate::Y;\npub fn g() {}\n"),
            ("m/mod.rs", "//! x\npub mod b;\npub struct Y;\n"),
            ("m/b.rs", "//! x\npub fn f() { crate::a::g(); let _ = crate::X; }\n"),
        ];
        for (f, text) in files {
            std::fs::write(src.join(f), text).unwrap();
        }
        let c = Crate::load(&src);
        let (g, lib_uses) = c.edges();
        std::fs::remove_dir_all(&dir).ok();
        assert_eq!(circles(&g), vec!["a -> m::b -> a".to_string()]);
        // Y is re-exported from m (not a use of lib.rs); X is defined there.
        assert_eq!(lib_uses, vec!["m::b uses X, defined in lib.rs".to_string()]);
    }

    #[test]
    fn manifests_and_the_drawn_graph_are_read() {
        let m = "[dependencies]\nrockfrag-motions.workspace = true\nserde = 1\n[dev-dependencies]\nrockfrag-learn = { path = \"x\" }\n";
        assert_eq!(rockfrag_deps(m, "dependencies"), BTreeSet::from(["motions".to_string()]));
        assert_eq!(rockfrag_deps(m, "dev-dependencies"), BTreeSet::from(["learn".to_string()]));
        let g = documented_graph();
        assert_eq!(g["dynamics"], BTreeSet::from(["motions".to_string()]));
        assert!(g["learn"].is_empty());
    }
}

mod readme;
