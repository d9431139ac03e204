//! Files written whole or not at all, and the FNV-1a hash that keys the study's
//! configuration and stored motion set.

use crate::Result;
use std::path::Path;

/// Writes `bytes` to `path` whole or not at all (the assess crate's
/// [`rockfrag_assess::io::write_atomic`]: a temporary file and a rename).
pub fn write_atomic(path: &Path, bytes: impl AsRef<[u8]>) -> Result<()> {
    Ok(rockfrag_assess::io::write_atomic(path, bytes)?)
}

/// FNV-1a 64 of a text, as 16 hex digits: the configuration and motion-set hashes.
pub(crate) fn fnv1a_hex(text: &str) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{h:016x}")
}
