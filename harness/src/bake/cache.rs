//! The bake cache: each bake's result on disk under a hash of everything it depends on.

use crate::Error;
use std::path::PathBuf;
use wgsl_cpu::texture::cubemap::Cubemap;

/// Where bakes are kept: $PBRCHECK_CACHE, else ~/.cache/pbrcheck, else the system's temp dir.
pub fn cache_dir() -> PathBuf {
    if let Some(d) = std::env::var_os("PBRCHECK_CACHE") {
        return PathBuf::from(d);
    }
    match std::env::var_os("HOME") {
        Some(h) => PathBuf::from(h).join(".cache").join("pbrcheck"),
        None => std::env::temp_dir().join("pbrcheck-cache"),
    }
}

/// FNV-1a, 64 bits, over everything a bake depends on.
pub struct Hash(u64);

impl Hash {
    pub fn new(kind: &str) -> Hash {
        let mut h = Hash(0xcbf2_9ce4_8422_2325);
        h.bytes(kind.as_bytes());
        h
    }
    pub fn bytes(&mut self, b: &[u8]) -> &mut Hash {
        for &x in b {
            self.0 = (self.0 ^ x as u64).wrapping_mul(0x0100_0000_01b3);
        }
        self
    }
    pub fn cube(&mut self, c: &Cubemap) -> &mut Hash {
        for l in &c.levels {
            self.bytes(&(l.width as u64).to_le_bytes());
            for f in &l.faces {
                self.bytes(bytemuck::cast_slice(f));
            }
        }
        self
    }
    pub fn hex(&self) -> String {
        format!("{:016x}", self.0)
    }
}

/// The `len` f32s stored under `key`, or `compute`'s, stored there for next time (written to a
/// temporary name and renamed, so that an interrupted bake leaves nothing half-written). A file
/// of another length (truncated, or damaged) is computed again. The flag says whether the cache
/// had it.
pub fn cached(
    kind: &str,
    key: &Hash,
    len: usize,
    compute: impl FnOnce() -> Result<Vec<f32>, Error>,
) -> Result<(Vec<f32>, bool), Error> {
    cached_in(&cache_dir(), kind, key, len, compute)
}

fn cached_in(
    dir: &std::path::Path,
    kind: &str,
    key: &Hash,
    len: usize,
    compute: impl FnOnce() -> Result<Vec<f32>, Error>,
) -> Result<(Vec<f32>, bool), Error> {
    let path = dir.join(format!("{kind}-{}.f32", key.hex()));
    if let Ok(bytes) = std::fs::read(&path) {
        if bytes.len() == 4 * len {
            return Ok((bytemuck::pod_collect_to_vec(&bytes), true));
        }
    }
    let values = compute()?;
    if values.len() != len {
        return Err(Error::Internal(format!(
            "the {kind} bake gave {} values for {len}",
            values.len()
        )));
    }
    // A cache that cannot be written only costs the next run its time.
    if std::fs::create_dir_all(dir).is_ok() {
        let tmp = path.with_extension(format!("tmp{}", std::process::id()));
        if std::fs::write(&tmp, bytemuck::cast_slice::<f32, u8>(&values)).is_ok() {
            let _ = std::fs::rename(&tmp, &path);
        }
    }
    Ok((values, false))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_truncated_cache_file_is_computed_again() {
        let dir = std::env::temp_dir().join(format!("pbrcheck-cache-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let key = Hash::new("test");
        let value = || Ok(vec![1.0f32, 2.0, 3.0]);
        assert_eq!(
            cached_in(&dir, "t", &key, 3, value).unwrap(),
            (vec![1.0, 2.0, 3.0], false)
        );
        assert!(cached_in(&dir, "t", &key, 3, value).unwrap().1);
        // cut to two values: the file is not the bake's, and it is baked again
        let path = dir.join(format!("t-{}.f32", key.hex()));
        std::fs::write(&path, bytemuck::cast_slice::<f32, u8>(&[1.0, 2.0])).unwrap();
        assert_eq!(
            cached_in(&dir, "t", &key, 3, value).unwrap(),
            (vec![1.0, 2.0, 3.0], false)
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
