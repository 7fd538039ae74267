//! `checkpoint.md`: everything an MD scene run needs to continue bit-identically after it was
//! stopped (killed, out of time): the scene text it was started with, the dynamic state of the
//! simulation ([`MdState`]: step, positions, velocities, forces, the positions of the last neighbour
//! build), the thermo rows written so far, the length of the trajectory file at that step and the
//! state of the impact analysis.
//!
//! Layout: the 8 bytes `SPLATMD1`, a little-endian u64 header length, a JSON header, then the
//! arrays x, v, f, xhold as little-endian f64 triples (Å, Å/ps, eV/Å, Å), 3·N values each. Floating-point
//! numbers inside the header are written in their shortest round-trip form and read back exactly.
//! The file is written to a temporary name and renamed, so a kill never leaves half of one. It
//! ends with the CRC-32 of all the bytes before it (4 bytes, little-endian); a file whose
//! checksum does not match (damaged or edited) is refused.

use md::sim::MdState;
use md::{Error, Result};
use serde::{Deserialize, Serialize};
use std::io::Write;
use std::path::{Path, PathBuf};

const MAGIC: &[u8; 8] = b"SPLATMD2";
/// Bytes of the trailing checksum: the CRC-32 of everything before it, little-endian.
const TRAILER: usize = 4;
/// Bytes per atom: four f64 triples.
const ROW: usize = 96;
/// File name inside a run's output folder.
pub const FILE: &str = "checkpoint.md";

/// The non-array part of a checkpoint.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Header {
    /// Path of the scene file as given when the run started (potential paths resolve from it).
    pub scene_path: PathBuf,
    /// The scene file's text when the run started.
    pub scene_text: String,
    /// The files the scene read besides itself (the potential), with their checksums.
    #[serde(default)]
    pub depends: Vec<crate::scene::deps::Dependency>,
    pub step: u64,
    pub ago: u64,
    pub last_build: u64,
    pub builds: u64,
    pub atoms: usize,
    /// thermo.csv rows so far (with its header line).
    pub thermo_csv: String,
    /// Bytes of the trajectory file written so far.
    pub traj_bytes: u64,
    /// Impact analysis state (`null` without an `[analysis]` table).
    pub analysis: serde_json::Value,
    /// Wall time spent so far (s).
    pub wall_s: f64,
}

/// A checkpoint: header plus the state arrays.
#[derive(Debug, Clone, PartialEq)]
pub struct Checkpoint {
    pub header: Header,
    pub state: MdState,
}

fn put_vecs(buf: &mut Vec<u8>, v: &[[f64; 3]]) {
    for a in v {
        for x in a {
            buf.extend_from_slice(&x.to_le_bytes());
        }
    }
}

impl Checkpoint {
    /// Write into `dir` (temporary name, then rename).
    pub fn write(&self, dir: &Path) -> Result<PathBuf> {
        let path = dir.join(FILE);
        let tmp = dir.join(format!("{FILE}.tmp"));
        let head = serde_json::to_vec(&self.header)
            .map_err(|e| Error::Invalid(format!("checkpoint header: {e}")))?;
        let n = self.state.x.len();
        let mut buf = Vec::with_capacity(16 + head.len() + ROW * n);
        buf.extend_from_slice(MAGIC);
        buf.extend_from_slice(&(head.len() as u64).to_le_bytes());
        buf.extend_from_slice(&head);
        put_vecs(&mut buf, &self.state.x);
        put_vecs(&mut buf, &self.state.v);
        put_vecs(&mut buf, &self.state.f);
        put_vecs(&mut buf, &self.state.xhold);
        let crc = crc32fast::hash(&buf);
        buf.extend_from_slice(&crc.to_le_bytes());
        let mut f = std::fs::File::create(&tmp).map_err(|e| Error::io(&tmp, e))?;
        f.write_all(&buf).map_err(|e| Error::io(&tmp, e))?;
        f.sync_all().map_err(|e| Error::io(&tmp, e))?;
        std::fs::rename(&tmp, &path).map_err(|e| Error::io(&path, e))?;
        Ok(path)
    }

    /// Read the checkpoint of the run in `dir`; errors name the file and what is wrong.
    pub fn read(dir: &Path) -> Result<Checkpoint> {
        let path = dir.join(FILE);
        let bytes = std::fs::read(&path).map_err(|e| Error::io(&path, e))?;
        let bad = |what: String| Error::file(&path, format!("not a valid MD checkpoint: {what}"));
        if bytes.len() < 16 + TRAILER || &bytes[..8] != MAGIC {
            return Err(bad(
                "it does not start with SPLATMD2 (an older splat's, or not a checkpoint)".into(),
            ));
        }
        let (bytes, trailer) = bytes.split_at(bytes.len() - TRAILER);
        let stored = u32::from_le_bytes(trailer.try_into().unwrap_or([0; 4]));
        if crc32fast::hash(bytes) != stored {
            return Err(bad(
                "its checksum does not match its content: the file is damaged or was edited \
                 (start the run again)"
                    .into(),
            ));
        }
        let hl = u64::from_le_bytes(bytes[8..16].try_into().unwrap_or([0; 8])) as usize;
        let hend = 16usize
            .checked_add(hl)
            .filter(|&e| e <= bytes.len())
            .ok_or_else(|| bad(format!("header length {hl} exceeds the file")))?;
        let header: Header =
            serde_json::from_slice(&bytes[16..hend]).map_err(|e| bad(format!("header: {e}")))?;
        let n = header.atoms;
        let need = n
            .checked_mul(ROW)
            .and_then(|b| b.checked_add(hend))
            .ok_or_else(|| bad(format!("atom count {n} too large")))?;
        if bytes.len() != need {
            return Err(bad(format!(
                "{} bytes of arrays for {n} atoms, expected {}",
                bytes.len() - hend,
                ROW * n
            )));
        }
        let take = |k: usize| -> Vec<[f64; 3]> {
            let base = hend + 24 * n * k;
            (0..n)
                .map(|i| {
                    let mut a = [0.0; 3];
                    for (d, x) in a.iter_mut().enumerate() {
                        let o = base + 24 * i + 8 * d;
                        *x = f64::from_le_bytes(bytes[o..o + 8].try_into().unwrap_or([0; 8]));
                    }
                    a
                })
                .collect()
        };
        let state = MdState {
            step: header.step,
            ago: header.ago,
            last_build: header.last_build,
            builds: header.builds,
            x: take(0),
            v: take(1),
            f: take(2),
            xhold: take(3),
        };
        Ok(Checkpoint { header, state })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_is_exact_and_damage_is_reported() {
        let dir = std::env::temp_dir().join(format!("splat-md-ck-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let v = |k: f64| vec![[0.1 * k, -1.0 / 3.0, 1e-300], [f64::MAX, 2.5, -0.0]];
        let ck = Checkpoint {
            header: Header {
                depends: Vec::new(),
                scene_path: "cases/x.toml".into(),
                scene_text: "name = \"x\"\n".into(),
                step: 42,
                ago: 3,
                last_build: 39,
                builds: 7,
                atoms: 2,
                thermo_csv: "step\n0\n".into(),
                traj_bytes: 123,
                analysis: serde_json::json!({"a": 0.1 + 0.2}),
                wall_s: 1.5,
            },
            state: MdState {
                step: 42,
                ago: 3,
                last_build: 39,
                builds: 7,
                x: v(1.0),
                v: v(2.0),
                f: v(4.0),
                xhold: v(3.0),
            },
        };
        ck.write(&dir).unwrap();
        let back = Checkpoint::read(&dir).unwrap();
        assert_eq!(back, ck);
        assert_eq!(back.header.analysis["a"].as_f64().unwrap(), 0.1 + 0.2);
        // truncated file: a clear error naming the file
        let p = dir.join(FILE);
        let bytes = std::fs::read(&p).unwrap();
        std::fs::write(&p, &bytes[..bytes.len() - 8]).unwrap();
        let e = Checkpoint::read(&dir).unwrap_err().to_string();
        assert!(
            e.contains("checkpoint.md") && e.contains("checksum does not match"),
            "{e}"
        );
        std::fs::write(&p, b"hello").unwrap();
        let e = Checkpoint::read(&dir).unwrap_err().to_string();
        assert!(e.contains("SPLATMD2"), "{e}");
        std::fs::remove_dir_all(&dir).ok();
    }
}
