//! Files written whole or not at all.

use crate::{Context, Result};
use std::io::Write;
use std::path::Path;

/// Writes `text` to `path` through a temporary file and a rename, so a killed run never
/// leaves a half-written file.
pub fn write_atomic(path: &Path, bytes: impl AsRef<[u8]>) -> Result<()> {
    // The process id in the temporary name: shards running at once in one directory
    // never share a temporary file.
    let name = path.file_name().map(|n| n.to_string_lossy().to_string()).unwrap_or_default();
    let tmp = path.with_file_name(format!(".{name}.{}.tmp", std::process::id()));
    {
        let mut f = std::fs::File::create(&tmp).with_context(|| format!("writing {}", tmp.display()))?;
        f.write_all(bytes.as_ref())?;
        f.sync_all().ok();
    }
    std::fs::rename(&tmp, path).with_context(|| format!("renaming to {}", path.display()))?;
    Ok(())
}
