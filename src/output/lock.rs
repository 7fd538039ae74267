//! One writer per output folder: a run (SPH or MD, fresh or resumed) and a study take an
//! exclusive advisory lock on `DIR/.splat.lock` before they touch anything else in the folder,
//! and hold it until they end (the kernel drops it when the process exits, however it exits). A
//! second process pointed at the same folder is refused at once and changes nothing there.

use anyhow::{bail, Context, Result};
use std::fs::File;
use std::io::Write;
use std::os::fd::AsRawFd;
use std::path::Path;

/// Name of the lock file inside an output folder.
pub const LOCK_FILE: &str = ".splat.lock";

/// The held lock of a folder (released when dropped).
#[derive(Debug)]
pub struct FolderLock {
    _file: File,
}

/// Create `dir` if needed and take its lock, or refuse when another process holds it.
pub fn lock(dir: &Path) -> Result<FolderLock> {
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let path = dir.join(LOCK_FILE);
    let mut file = std::fs::OpenOptions::new()
        .create(true)
        .truncate(false)
        .read(true)
        .write(true)
        .open(&path)
        .with_context(|| format!("opening {}", path.display()))?;
    // SAFETY: flock(2) on a descriptor this function owns; no memory is passed
    let r = unsafe { libc::flock(file.as_raw_fd(), libc::LOCK_EX | libc::LOCK_NB) };
    if r != 0 {
        let holder = std::fs::read_to_string(&path).unwrap_or_default();
        let holder = holder.trim();
        bail!(
            "{}: the folder is in use by another splat process{}; choose another --out or wait \
             for it to end",
            dir.display(),
            if holder.is_empty() {
                String::new()
            } else {
                format!(" (pid {holder})")
            }
        );
    }
    file.set_len(0).ok();
    let _ = write!(file, "{}", std::process::id());
    Ok(FolderLock { _file: file })
}

/// Remove what an earlier run left in `dir` under the names a run writes (`names`, files or
/// folders), so that a fresh run in an old run's folder cannot be read together with the old
/// run's files (an `fields.xdmf` pointing at an old `fields.h5`, an old checkpoint). Call with the
/// folder's lock held.
pub fn clear_outputs(dir: &Path, names: &[&str]) -> Result<()> {
    for n in names {
        let p = dir.join(n);
        let r = if p.is_dir() {
            std::fs::remove_dir_all(&p)
        } else if p.exists() {
            std::fs::remove_file(&p)
        } else {
            Ok(())
        };
        r.with_context(|| format!("removing the earlier run's {}", p.display()))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_second_lock_on_a_folder_is_refused_until_the_first_is_dropped() {
        let d = std::env::temp_dir().join(format!("splat-lock-{}", std::process::id()));
        let a = lock(&d).unwrap();
        let e = lock(&d).unwrap_err().to_string();
        assert!(e.contains("in use by another splat process"), "{e}");
        drop(a);
        let _b = lock(&d).unwrap();
        std::fs::write(d.join("old.txt"), "x").unwrap();
        std::fs::create_dir_all(d.join("figs")).unwrap();
        clear_outputs(&d, &["old.txt", "figs", "absent"]).unwrap();
        assert!(!d.join("old.txt").exists() && !d.join("figs").exists());
        let _ = std::fs::remove_dir_all(&d);
    }
}
