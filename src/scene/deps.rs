//! The files a scene depends on besides itself (material cards, cohesive-law files, tool meshes,
//! MD potentials), each with the CRC-32 of its bytes as read when the scene was loaded. A run's
//! checkpoint keeps the list, and a resume refuses to continue when one of the files has changed
//! since, which would otherwise mix two versions of a law, a card or a mesh in one run.

use std::cell::RefCell;

/// A file a scene read: its path as the scene resolved it and the CRC-32 of its bytes.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Dependency {
    pub path: String,
    pub crc32: u32,
}

thread_local! {
    static READ: RefCell<Option<Vec<Dependency>>> = const { RefCell::new(None) };
}

/// Record that the scene being loaded read `path` with content `bytes` (a no-op outside
/// [`collect`]).
pub fn record(path: &std::path::Path, bytes: &[u8]) {
    READ.with(|r| {
        if let Some(v) = r.borrow_mut().as_mut() {
            // absolute, so a resume from another directory checks the same file
            let path = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf());
            let d = Dependency {
                path: path.display().to_string(),
                crc32: crc32fast::hash(bytes),
            };
            if !v.contains(&d) {
                v.push(d);
            }
        }
    });
}

/// Record `path` by reading it again (for readers that do not hand out their bytes); a file
/// that cannot be read is recorded with CRC 0, so that it reads as changed if it reappears.
pub fn record_file(path: &std::path::Path) {
    let bytes = std::fs::read(path).unwrap_or_default();
    record(path, &bytes);
}

/// Run `f` (loading a scene) and return its result with the files it read, in reading order.
pub fn collect<T>(f: impl FnOnce() -> T) -> (T, Vec<Dependency>) {
    let outer = READ.with(|r| r.borrow_mut().replace(Vec::new()));
    let out = f();
    let deps = READ
        .with(|r| std::mem::replace(&mut *r.borrow_mut(), outer))
        .unwrap_or_default();
    (out, deps)
}

/// The first dependency of `saved` whose file now differs (or is gone): (path, was, now).
pub fn changed(saved: &[Dependency]) -> Option<(String, u32, Option<u32>)> {
    saved.iter().find_map(|d| {
        let now = std::fs::read(&d.path).ok().map(|b| crc32fast::hash(&b));
        (now != Some(d.crc32)).then(|| (d.path.clone(), d.crc32, now))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_are_collected_and_a_changed_file_is_found() {
        let p = std::env::temp_dir().join(format!("splat-deps-{}.txt", std::process::id()));
        std::fs::write(&p, "a").unwrap();
        let ((), deps) = collect(|| record_file(&p));
        assert_eq!(deps.len(), 1);
        assert!(changed(&deps).is_none());
        record_file(&p); // outside collect: nothing happens
        std::fs::write(&p, "b").unwrap();
        let (path, _, now) = changed(&deps).unwrap();
        assert_eq!(path, p.display().to_string());
        assert!(now.is_some());
        std::fs::remove_file(&p).unwrap();
        assert_eq!(changed(&deps).unwrap().2, None);
    }
}
