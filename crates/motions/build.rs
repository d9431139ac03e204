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
    fs::write(Path::new(&env::var("OUT_DIR").expect("cargo sets it")).join("embedded.rs"), out)
        .expect("OUT_DIR is writable");
}
