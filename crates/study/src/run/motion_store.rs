//! The motion set stored once in the study directory (`motion_set.bin.gz`) and reused
//! by `--resume`, every shard, `merge` and a re-run of the same motion configuration.
//!
//! Only simulated sources are stored (`PaperLike`, `Synthetic`): they are the expensive
//! ones (the paper-like pool is 1200 simulations), and recorded sources are read from
//! files that exist already. The file holds the selected unscaled records exactly
//! (simulated ones, rounded to f32 when simulated, as f32; recorded ones as f64; by
//! byte plane, gzip-compressed, so reuse changes no number), their IMs, their `motions.csv` rows and the
//! report notes, behind the hash of the motion part of the configuration
//! ([`motion_hash`]). A built set is encoded and decoded before use, so a run that built
//! the set and one that read it work on the same bytes.
//!
//! A file of another hash (the motion configuration or the rockfrag version changed) or
//! one that does not read back (truncated, corrupt: gzip's CRC-32 and the trailer are
//! checked) is rebuilt, and the report's motion notes say why. The file is written to a
//! temporary name and renamed, so an interrupted write never leaves half a file; shards
//! that build it at once write the same bytes.
//!
//! **The cache.** A study directory without a stored set first looks in the user's
//! motion-set cache ([`cache_dir`]: `$ROCKFRAG_CACHE_DIR`, else
//! `$XDG_CACHE_HOME/rockfrag`, else `~/.cache/rockfrag`; `ROCKFRAG_CACHE_DIR=` (empty)
//! turns it off) for `motion-sets/<hash>.bin.gz`, and copies it into the directory when
//! it decodes and carries this configuration's hash; a set that is built is also put
//! there. So the default study simulates its 1200 motions once per machine and
//! configuration (issue 43: 8.5 of its 46 s), and a run reads the same bytes whether it
//! built the set or read it. The cache keeps the [`CACHE_KEEP`] most recently written
//! sets; a cache that cannot be written is skipped (it is only a cache), and the
//! directory's own file is what every later step reads.

use crate::motion_set::{MotionSet, MotionSource};
use crate::{Context, Result, bail};
use rockfrag_motions::{IntensityMeasures, Record};
use std::io::{Read, Write};
use std::path::Path;

/// The stored motion set's file name in a study directory.
pub const STORE_FILE: &str = "motion_set.bin.gz";
const MAGIC: &[u8; 8] = b"RFMSET01";
const TRAILER: &[u8; 8] = b"RFMSEND1";

/// Sets kept in the motion-set cache (the most recently written).
pub const CACHE_KEEP: usize = 8;

/// What [`build_stored`] did.
#[derive(Debug, Clone, PartialEq)]
pub enum StoreOutcome {
    /// The stored set was read.
    Reused,
    /// The directory had no set: copied from the motion-set cache (this file).
    FromCache(std::path::PathBuf),
    /// No stored set: built and stored.
    Built,
    /// A stored set was stale or unreadable (why): rebuilt and stored.
    Rebuilt(String),
    /// The source is not stored (recorded motions).
    NotStored,
}

impl StoreOutcome {
    /// What happened to the motion set of the study in `dir`, for a progress line.
    pub fn describe(outcome: Option<&StoreOutcome>, dir: &Path) -> String {
        let file = dir.join(STORE_FILE);
        match outcome {
            Some(StoreOutcome::Reused) => format!("motion set read from {}", file.display()),
            Some(StoreOutcome::FromCache(c)) => {
                format!("motion set read from the cache {} and stored in {}", c.display(), file.display())
            }
            Some(StoreOutcome::Built) => format!("motion set built and stored in {}", file.display()),
            Some(StoreOutcome::Rebuilt(why)) => format!("motion set rebuilt ({why})"),
            Some(StoreOutcome::NotStored) | None => "recorded motion set read (recorded motions are not stored)".into(),
        }
    }
}

/// Whether a source is stored.
pub fn is_stored(src: &MotionSource) -> bool {
    matches!(src, MotionSource::PaperLike { .. } | MotionSource::Synthetic { .. })
}

/// FNV-1a 64 of what determines the motion set: the rockfrag version, the source code
/// that simulates and measures motions (the motions crate's [`SOURCE_HASH`] and this
/// crate's motion-set modules), the source (RON), the numbers of distinct and of all
/// motions, and the content of a scenario file.
///
/// [`SOURCE_HASH`]: rockfrag_motions::SOURCE_HASH
pub fn motion_hash(src: &MotionSource, n_distinct: usize, n_motions: usize) -> Result<String> {
    let own = [include_str!("../motion_set.rs"), include_str!("../motion_files.rs"), include_str!("motion_store.rs")];
    let mut text = format!(
        "{}\n{}\n{}\n{}\n{n_distinct}\n{n_motions}\n",
        env!("CARGO_PKG_VERSION"),
        rockfrag_motions::SOURCE_HASH,
        own.concat(),
        ron::ser::to_string(src).map_err(|e| crate::StudyError::Invalid(format!("motion source: {e}")))?
    );
    if let MotionSource::Synthetic { scenarios, .. } = src {
        text += &std::fs::read_to_string(scenarios).with_context(|| format!("reading {scenarios}"))?;
    }
    Ok(crate::io::fnv1a_hex(&text))
}

/// The motion set of `src`, read from `dir/motion_set.bin.gz` when it holds this
/// configuration's set, else built (see the module docs).
pub fn build_stored(
    src: &MotionSource,
    n_distinct: usize,
    n_motions: usize,
    dir: &Path,
) -> Result<(MotionSet, StoreOutcome)> {
    if !is_stored(src) {
        return Ok((crate::motion_set::build(src, n_distinct, n_motions)?, StoreOutcome::NotStored));
    }
    let hash = motion_hash(src, n_distinct, n_motions)?;
    let path = dir.join(STORE_FILE);
    let why = match std::fs::read(&path) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => None,
        Err(e) => Some(format!("{} could not be read ({e})", path.display())),
        Ok(bytes) => match decode(&bytes) {
            Ok((h, set)) if h == hash => return Ok((set, StoreOutcome::Reused)),
            Ok((h, _)) => {
                Some(format!("{} holds another motion configuration (hash {h}, this one {hash})", path.display()))
            }
            Err(e) => Some(format!("{} is unreadable ({e})", path.display())),
        },
    };
    let cached = cache_dir().map(|c| c.join("motion-sets").join(format!("{hash}.bin.gz")));
    if let (None, Some(c)) = (&why, &cached)
        && let Ok(bytes) = std::fs::read(c)
        && let Ok((h, set)) = decode(&bytes)
        && h == hash
    {
        crate::io::write_atomic(&path, &bytes)?;
        return Ok((set, StoreOutcome::FromCache(c.clone())));
    }
    let built = crate::motion_set::build(src, n_distinct, n_motions)?;
    let bytes = encode(&hash, &built)?;
    crate::io::write_atomic(&path, &bytes)?;
    if let Some(c) = &cached {
        put_in_cache(c, &bytes);
    }
    let (_, mut set) = decode(&bytes).with_context(|| format!("reading back {}", path.display()))?;
    let outcome = match why {
        None => StoreOutcome::Built,
        Some(w) => {
            set.notes.push(format!("the stored motion set was rebuilt: {w}"));
            StoreOutcome::Rebuilt(w)
        }
    };
    Ok((set, outcome))
}

/// The motion-set cache's directory (module docs); None when it is turned off or no
/// home directory is known.
pub fn cache_dir() -> Option<std::path::PathBuf> {
    match std::env::var_os("ROCKFRAG_CACHE_DIR") {
        Some(d) if d.is_empty() => None,
        Some(d) => Some(d.into()),
        None => std::env::var_os("XDG_CACHE_HOME")
            .filter(|d| !d.is_empty())
            .map(|d| std::path::PathBuf::from(d).join("rockfrag"))
            .or_else(|| {
                std::env::var_os("HOME").filter(|d| !d.is_empty()).map(|h| Path::new(&h).join(".cache/rockfrag"))
            }),
    }
}

/// Writes a built set into the cache (atomically) and keeps the [`CACHE_KEEP`] newest;
/// any failure leaves the cache as it was.
fn put_in_cache(file: &Path, bytes: &[u8]) {
    let Some(dir) = file.parent() else { return };
    if std::fs::create_dir_all(dir).is_err() || crate::io::write_atomic(file, bytes).is_err() {
        return;
    }
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    let mut sets: Vec<(std::time::SystemTime, std::path::PathBuf)> = entries
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| p.to_string_lossy().ends_with(".bin.gz"))
        .filter_map(|p| Some((std::fs::metadata(&p).ok()?.modified().ok()?, p)))
        .collect();
    sets.sort_by_key(|s| std::cmp::Reverse(s.0));
    for (_, old) in sets.iter().skip(CACHE_KEEP) {
        std::fs::remove_file(old).ok();
    }
}

/// The set as gzip-compressed bytes (see the module docs for the layout).
pub fn encode(hash: &str, set: &MotionSet) -> Result<Vec<u8>> {
    if set.explicit.is_some() {
        bail!("only sets without an explicit motion list are stored");
    }
    let mut raw = Vec::new();
    raw.extend_from_slice(MAGIC);
    put_str(&mut raw, hash);
    put_u64(&mut raw, set.records.len() as u64);
    for ((r, row), ims) in set.records.iter().zip(&set.rows).zip(&set.ims) {
        put_str(&mut raw, &r.name);
        put_str(&mut raw, &serde_json::to_string(&r.header)?);
        raw.extend_from_slice(&r.dt_s().to_le_bytes());
        put_samples(&mut raw, r.accel_m_s2());
        for v in ims.values() {
            raw.extend_from_slice(&v.to_le_bytes());
        }
        put_u64(&mut raw, row.len() as u64);
        for c in row {
            put_str(&mut raw, c);
        }
    }
    put_u64(&mut raw, set.notes.len() as u64);
    for n in &set.notes {
        put_str(&mut raw, n);
    }
    raw.extend_from_slice(TRAILER);
    let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::default());
    gz.write_all(&raw)?;
    Ok(gz.finish()?)
}

/// Reads [`encode`]'s bytes: the hash and the set.
pub fn decode(bytes: &[u8]) -> Result<(String, MotionSet)> {
    let mut raw = Vec::new();
    flate2::read::GzDecoder::new(bytes).read_to_end(&mut raw).context("gzip")?;
    let mut c = Cursor { b: &raw, at: 0 };
    if c.take(8)? != MAGIC {
        bail!("not a rockfrag motion set (bad magic)");
    }
    let hash = c.string()?;
    let n = c.len()?;
    let (mut records, mut rows, mut ims) = (Vec::with_capacity(n), Vec::with_capacity(n), Vec::with_capacity(n));
    for _ in 0..n {
        let name = c.string()?;
        let header = serde_json::from_str(&c.string()?).context("record header")?;
        let dt = c.f64()?;
        let acc = c.samples()?;
        let mut rec = Record::new(name, dt, acc)?;
        rec.header = header;
        let mut v = [0.0; 20];
        for x in &mut v {
            *x = c.f64()?;
        }
        ims.push(
            IntensityMeasures::from_values(&v)
                .with_context(|| format!("a sample count {} is not a whole number", v[0]))?,
        );
        let k = c.len()?;
        rows.push((0..k).map(|_| c.string()).collect::<Result<Vec<String>>>()?);
        records.push(rec);
    }
    let k = c.len()?;
    let notes = (0..k).map(|_| c.string()).collect::<Result<Vec<String>>>()?;
    if c.take(8)? != TRAILER || c.at != raw.len() {
        bail!("truncated or trailing bytes after {} records", records.len());
    }
    Ok((hash, MotionSet { records, rows, ims, explicit: None, notes }))
}

/// Samples as a width byte (4: every sample is an f32, 8: f64), a count, then the
/// little-endian bytes by plane (all first bytes, then all second bytes, ...): the
/// exponent bytes of a series vary little and compress well once grouped.
fn put_samples(b: &mut Vec<u8>, v: &[f64]) {
    let f32_exact = v.iter().all(|x| f64::from(*x as f32).to_bits() == x.to_bits());
    let width = if f32_exact { 4 } else { 8 };
    b.push(width as u8);
    put_u64(b, v.len() as u64);
    let start = b.len();
    b.resize(start + width * v.len(), 0);
    for (i, x) in v.iter().enumerate() {
        let bytes: Vec<u8> = if f32_exact { (*x as f32).to_le_bytes().to_vec() } else { x.to_le_bytes().to_vec() };
        for (k, byte) in bytes.into_iter().enumerate() {
            b[start + k * v.len() + i] = byte;
        }
    }
}

fn put_u64(b: &mut Vec<u8>, v: u64) {
    b.extend_from_slice(&v.to_le_bytes());
}

fn put_str(b: &mut Vec<u8>, s: &str) {
    put_u64(b, s.len() as u64);
    b.extend_from_slice(s.as_bytes());
}

struct Cursor<'a> {
    b: &'a [u8],
    at: usize,
}

impl Cursor<'_> {
    fn take(&mut self, n: usize) -> Result<&[u8]> {
        if self.b.len() - self.at < n {
            bail!("truncated at byte {} (need {n} more)", self.at);
        }
        self.at += n;
        Ok(&self.b[self.at - n..self.at])
    }
    fn u64(&mut self) -> Result<u64> {
        Ok(u64::from_le_bytes(self.take(8)?.try_into().expect("8 bytes")))
    }
    fn len(&mut self) -> Result<usize> {
        let v = self.u64()?;
        if v > (self.b.len() - self.at) as u64 {
            bail!("a length {v} at byte {} exceeds the file", self.at - 8);
        }
        Ok(v as usize)
    }
    fn f64(&mut self) -> Result<f64> {
        Ok(f64::from_le_bytes(self.take(8)?.try_into().expect("8 bytes")))
    }
    fn samples(&mut self) -> Result<Vec<f64>> {
        let width = self.take(1)?[0] as usize;
        if width != 4 && width != 8 {
            bail!("a sample width {width} at byte {} (4 or 8)", self.at - 1);
        }
        let n = self.u64()? as usize;
        let planes = self.take(n.checked_mul(width).context("sample count")?)?;
        Ok((0..n)
            .map(|i| {
                let mut bytes = [0u8; 8];
                for (k, byte) in bytes.iter_mut().enumerate().take(width) {
                    *byte = planes[k * n + i];
                }
                if width == 4 {
                    f64::from(f32::from_le_bytes(bytes[..4].try_into().expect("4 bytes")))
                } else {
                    f64::from_le_bytes(bytes)
                }
            })
            .collect())
    }

    fn string(&mut self) -> Result<String> {
        let n = self.len()?;
        String::from_utf8(self.take(n)?.to_vec()).map_err(|e| crate::StudyError::Invalid(format!("not UTF-8: {e}")))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn small_set() -> MotionSet {
        let mut r = Record::new("A.AT2", 0.01, vec![0.0, 0.1, -0.25, 1.0 / 3.0, 0.0]).unwrap();
        r.header.event = "Test".into();
        let ims = IntensityMeasures::compute(&r, &rockfrag_motions::ImOptions::default()).unwrap();
        MotionSet {
            records: vec![r],
            rows: vec![vec!["A.AT2".into(), "far-field".into(), String::new()]],
            ims: vec![ims],
            explicit: None,
            notes: vec!["a note".into()],
        }
    }

    #[test]
    fn round_trip_is_exact() {
        let s = small_set();
        let (h, back) = decode(&encode("abc", &s).unwrap()).unwrap();
        assert_eq!(h, "abc");
        assert_eq!(back.records, s.records);
        assert_eq!(back.ims, s.ims);
        assert_eq!(back.rows, s.rows);
        assert_eq!(back.notes, s.notes);
    }

    #[test]
    fn corrupt_and_truncated_files_are_errors() {
        let bytes = encode("abc", &small_set()).unwrap();
        for cut in [0, 10, bytes.len() / 2, bytes.len() - 1] {
            assert!(decode(&bytes[..cut]).is_err(), "cut at {cut}");
        }
        let mut flipped = bytes.clone();
        let k = flipped.len() / 2;
        flipped[k] ^= 0x40;
        assert!(decode(&flipped).is_err(), "a flipped byte is caught (CRC-32 or structure)");
        // Well-formed gzip of the wrong content.
        let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
        gz.write_all(b"RFMSET02 something else").unwrap();
        assert!(decode(&gz.finish().unwrap()).unwrap_err().to_string().contains("magic"));
    }
}
