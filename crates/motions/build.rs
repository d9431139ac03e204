//! Embeds the FEMA P695 record suite shipped in `data/fema-p695/` into the
//! library, so that `rockfrag ims` and the default study run anywhere.
use std::{env, fs, path::Path};

fn main() {
    let dir = Path::new(&env::var("CARGO_MANIFEST_DIR").expect("cargo sets it")).join("data/fema-p695");
    println!("cargo:rerun-if-changed={}", dir.display());
    let mut names: Vec<String> = fs::read_dir(&dir)
        .expect("data/fema-p695 exists")
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".AT2.gz"))
        .collect();
    names.sort();
    let mut out = String::from(
        "/// The embedded FEMA P695 suite: (file name without `.gz`, gzip bytes).\npub(crate) static EMBEDDED: &[(&str, &[u8])] = &[\n",
    );
    for n in &names {
        let path = dir.join(n);
        out.push_str(&format!(
            "    ({:?}, include_bytes!({:?})),\n",
            n.trim_end_matches(".gz"),
            path.display().to_string()
        ));
    }
    out.push_str("];\n");
    let csv = dir.join("records.csv");
    out.push_str(&format!(
        "/// `records.csv` of the embedded suite.\npub(crate) static EMBEDDED_METADATA: &str = include_str!({:?});\n",
        csv.display().to_string()
    ));
    // FNV-1a 64 of the crate's source: a study's stored motion set carries it, so that
    // a set simulated by other code is rebuilt (rockfrag_study::motion_store).
    let src = Path::new(&env::var("CARGO_MANIFEST_DIR").expect("cargo sets it")).join("src");
    println!("cargo:rerun-if-changed={}", src.display());
    out.push_str(&format!(
        "/// FNV-1a 64 of this crate's source files (written by build.rs).\npub const SOURCE_HASH: &str = {:?};\n",
        source_hash(&src)
    ));
    fs::write(Path::new(&env::var("OUT_DIR").expect("cargo sets it")).join("embedded.rs"), out)
        .expect("OUT_DIR is writable");
}

/// FNV-1a 64 over the relative paths and contents of every file under `dir`, in order.
fn source_hash(dir: &Path) -> String {
    fn walk(dir: &Path, files: &mut Vec<std::path::PathBuf>) {
        for e in fs::read_dir(dir).expect("src is readable").filter_map(|e| e.ok()) {
            let p = e.path();
            if p.is_dir() {
                walk(&p, files);
            } else {
                files.push(p);
            }
        }
    }
    let mut files = Vec::new();
    walk(dir, &mut files);
    files.sort();
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for f in files {
        let rel = f.strip_prefix(dir).expect("under src").to_string_lossy().into_owned();
        for b in rel.bytes().chain(fs::read(&f).expect("readable source")) {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    format!("{h:016x}")
}
