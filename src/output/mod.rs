//! What a run writes into its output folder. Every file is written to a temporary name and renamed
//! into place, so a reader never sees half a file: `summary.json`, `timeseries.csv`,
//! `fields.h5` + `fields.xdmf`, `checkpoint.h5` and `figures/*.png`.

pub mod checkpoint;
pub mod colormap;
pub mod fields;
pub mod figures;
pub mod impact;
pub mod json;
pub mod lock;
pub mod md_checkpoint;
pub mod md_figures;
pub mod md_lammps;
pub mod probes;
pub mod process;
pub mod schedule;
pub mod style;
pub mod summary;
pub mod table;
pub mod timeseries;

use anyhow::{Context, Result};
use std::io::Write;
use std::path::Path;

/// Write `bytes` to `path` through `path.tmp` and a rename.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let tmp = tmp_name(path);
    {
        let mut f =
            std::fs::File::create(&tmp).with_context(|| format!("creating {}", tmp.display()))?;
        f.write_all(bytes)
            .with_context(|| format!("writing {}", tmp.display()))?;
        f.sync_all().ok();
    }
    std::fs::rename(&tmp, path)
        .with_context(|| format!("renaming {} to {}", tmp.display(), path.display()))
}

/// The temporary name used for `path` while it is being written: `path.tmp`.
pub fn tmp_name(path: &Path) -> std::path::PathBuf {
    let mut s = path.as_os_str().to_owned();
    s.push(".tmp");
    s.into()
}
