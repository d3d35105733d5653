//! A report folder written whole or not at all.
//!
//! Its files are written into a fresh sibling folder, which then takes the report folder's name
//! by renames: a full disk, an interrupted run or a second run on the same folder leaves either
//! the old report or the new one, never a mix, and no file of an earlier report (a worst-case CSV
//! of a kernel that now passes) outlives it.

use std::path::{Path, PathBuf};

/// Whether pbrcheck writes files of this name into its folders: a folder that holds anything
/// else is not replaced (`--report .` must not take the user's files with it).
fn ours(name: &str) -> bool {
    matches!(
        name,
        "index.html"
            | "summary.json"
            | "junit.xml"
            | "sh9.json"
            | "scene.wgsl"
            | "compute.wgsl"
            | "scenes"
    ) || (name.starts_with("worst-") && name.ends_with(".csv"))
        || [".png", ".exr", ".html", ".json", ".js"]
            .iter()
            .any(|e| name.ends_with(e))
}

/// `dir` may be replaced: it does not exist, or it is a folder of pbrcheck's files only.
fn replaceable(dir: &Path) -> std::io::Result<()> {
    if !dir.exists() {
        return Ok(());
    }
    if !dir.is_dir() {
        return Err(std::io::Error::other("exists and is not a folder"));
    }
    for entry in std::fs::read_dir(dir)? {
        let name = entry?.file_name().to_string_lossy().into_owned();
        if !ours(&name) {
            return Err(std::io::Error::other(format!(
                "holds {name:?}, which pbrcheck does not write: give a new or empty folder \
                 (pbrcheck replaces its output folder whole)"
            )));
        }
    }
    Ok(())
}

/// Refuse, before any work, a report folder that cannot be written: its parent must be a folder
/// pbrcheck can create files in, and the folder itself, if it exists, a folder of pbrcheck's
/// files only.
pub fn check_writable(dir: &Path) -> std::io::Result<()> {
    replaceable(dir)?;
    let probe = sibling(dir, "probe")?;
    std::fs::create_dir(&probe)?;
    std::fs::remove_dir(&probe)
}

/// Write `files` (name, contents) as the folder `dir`, replacing what was there.
pub fn write_folder(dir: &Path, files: &[(String, Vec<u8>)]) -> std::io::Result<()> {
    write_folder_with(dir, |fresh| {
        for (name, contents) in files {
            std::fs::write(fresh.join(name), contents)?;
        }
        Ok(())
    })
}

/// The folder `dir`, replacing what was there, as `fill` writes it into an empty folder.
pub fn write_folder_with(
    dir: &Path,
    fill: impl FnOnce(&Path) -> std::io::Result<()>,
) -> std::io::Result<()> {
    replaceable(dir)?;
    let fresh = sibling(dir, "partial")?;
    let result = (|| {
        std::fs::create_dir(&fresh)?;
        fill(&fresh)?;
        if dir.is_dir() {
            // rename(2) replaces only an empty folder: the old report steps aside first
            let old = sibling(dir, "old")?;
            std::fs::rename(dir, &old)?;
            std::fs::rename(&fresh, dir)?;
            std::fs::remove_dir_all(&old)
        } else {
            std::fs::rename(&fresh, dir)
        }
    })();
    if result.is_err() {
        let _ = std::fs::remove_dir_all(&fresh);
    }
    result
}

/// `parent/.name.what-pid`, beside `dir` (on its file system, so that renames are atomic).
fn sibling(dir: &Path, what: &str) -> std::io::Result<PathBuf> {
    let name = dir
        .file_name()
        .ok_or_else(|| std::io::Error::other("not a folder name"))?
        .to_string_lossy();
    let parent = dir
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(parent)?;
    Ok(parent.join(format!(".{name}.{what}-{}", std::process::id())))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn files(names: &[&str]) -> Vec<(String, Vec<u8>)> {
        names
            .iter()
            .map(|n| (n.to_string(), n.as_bytes().to_vec()))
            .collect()
    }

    fn listing(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn a_second_report_replaces_the_first_whole() {
        let root = std::env::temp_dir().join(format!("pbrcheck-folder-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&root);
        let dir = root.join("report");
        write_folder(&dir, &files(&["index.html", "worst-D_GGX.csv"])).unwrap();
        write_folder(&dir, &files(&["index.html", "summary.json"])).unwrap();
        // the stale worst-case file is gone, and no temporary is left beside the folder
        assert_eq!(listing(&dir), ["index.html", "summary.json"]);
        assert_eq!(listing(&root), ["report"]);
        // a write that fails half way (a name that is not a file) leaves the old report as it was
        let bad = files(&["index.html", "no/such/folder.csv"]);
        assert!(write_folder(&dir, &bad).is_err());
        assert_eq!(listing(&dir), ["index.html", "summary.json"]);
        assert_eq!(listing(&root), ["report"]);
        // a file where the folder should be is refused before any work
        let file = root.join("a-file");
        std::fs::write(&file, b"x").unwrap();
        assert!(check_writable(&file).is_err());
        assert!(check_writable(&root.join("new")).is_ok());
        assert_eq!(listing(&root), ["a-file", "report"]);
        // a folder with files pbrcheck does not write is never replaced: `--report .`
        let project = root.join("project");
        std::fs::create_dir(&project).unwrap();
        std::fs::write(project.join("Cargo.toml"), b"[package]").unwrap();
        assert!(check_writable(&project).is_err());
        assert!(write_folder(&project, &files(&["index.html"])).is_err());
        assert_eq!(listing(&project), ["Cargo.toml"]);
        std::fs::remove_dir_all(&root).unwrap();
    }
}
