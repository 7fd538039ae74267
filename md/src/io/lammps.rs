//! LAMMPS files: `atomic`-style data files, input decks, custom dumps and thermo tables of a log,
//! and running `lmp` as a subprocess (argv, never a shell).
//!
//! Units: LAMMPS `metal` (Å, Å/ps, g/mol, eV, eV/Å, bar).

use crate::error::{write_atomic, Error, Result};
use crate::potential::{Eam, Format};
use crate::system::System;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

/// One argument of a LAMMPS input command (a file name, a species name), written so that LAMMPS
/// reads it back as that single word and nothing else. LAMMPS splits a line at whitespace, starts
/// a comment at `#` and substitutes variables at `$`, except between quotes, where both are
/// literal and the quotes are removed (LAMMPS manual, "Parsing rules"). So a word made only of
/// letters, digits and `_ - . / + = : , @ %` is written bare; any other is put between double
/// quotes, or single quotes when it contains a double quote. What no quoting can carry is
/// refused: an empty word, a control character (a newline would end the command and start
/// another, e.g. `shell ...`), or both quote characters.
pub fn word(w: &str) -> Result<String> {
    let what = |why: &str| {
        Error::Invalid(format!(
            "cannot write {w:?} into a LAMMPS input deck: {why}"
        ))
    };
    if w.is_empty() {
        return Err(what("it is empty"));
    }
    if w.chars().any(char::is_control) {
        return Err(what("it contains a control character (newline, tab, ...)"));
    }
    let bare = |c: char| c.is_ascii_alphanumeric() || "_-./+=:,@%".contains(c);
    if w.chars().all(bare) {
        Ok(w.to_string())
    } else if !w.contains('"') {
        Ok(format!("\"{w}\""))
    } else if !w.contains('\'') {
        Ok(format!("'{w}'"))
    } else {
        Err(what("it contains both a single and a double quote"))
    }
}

/// Free text (a scene's name or description) for a `#` comment line of a deck: control characters
/// become spaces, so the text cannot end the comment and start a command.
pub fn comment(text: &str) -> String {
    text.chars()
        .map(|c| if c.is_control() { ' ' } else { c })
        .collect()
}

/// LAMMPS `boundary` letters for a system: `p` periodic, `s` shrink-wrapped (free).
pub fn boundary(sys: &System) -> String {
    sys.pbc
        .iter()
        .map(|&p| if p { "p" } else { "s" })
        .collect::<Vec<_>>()
        .join(" ")
}

/// Write an `atom_style atomic` data file with all digits (types numbered from 1 in the system's type
/// order; velocities in Å/ps). Along free axes the box is widened to contain every atom.
pub fn write_data(path: &Path, sys: &System) -> Result<()> {
    let mut s = String::new();
    let _ = writeln!(s, "LAMMPS data file written by splat (metal units)\n");
    let _ = writeln!(s, "{} atoms\n{} atom types\n", sys.len(), sys.species.len());
    let axes = ["x", "y", "z"];
    for d in 0..3 {
        let (mut lo, mut hi) = (sys.lo[d], sys.hi[d]);
        if !sys.pbc[d] {
            for x in &sys.x {
                lo = lo.min(x[d] - 1.0);
                hi = hi.max(x[d] + 1.0);
            }
        }
        let _ = writeln!(s, "{lo:?} {hi:?} {a}lo {a}hi", a = axes[d]);
    }
    let _ = writeln!(s, "\nMasses\n");
    for (t, m) in sys.masses.iter().enumerate() {
        let _ = writeln!(s, "{} {m:?} # {}", t + 1, comment(&sys.species[t]));
    }
    let _ = writeln!(s, "\nAtoms # atomic\n");
    for (i, x) in sys.x.iter().enumerate() {
        let _ = writeln!(
            s,
            "{} {} {:?} {:?} {:?}",
            i + 1,
            sys.types[i] + 1,
            x[0],
            x[1],
            x[2]
        );
    }
    let _ = writeln!(s, "\nVelocities\n");
    for (i, v) in sys.v.iter().enumerate() {
        let _ = writeln!(s, "{} {:?} {:?} {:?}", i + 1, v[0], v[1], v[2]);
    }
    write_atomic(path, s.as_bytes())
}

/// The `pair_style` and `pair_coeff` lines for a potential and the system's species.
pub fn pair_lines(eam: &Eam, sys: &System) -> Result<String> {
    let file = |p: &PathBuf| {
        let p = std::fs::canonicalize(p).unwrap_or_else(|_| p.clone());
        match p.to_str() {
            Some(s) => word(s),
            None => Err(Error::Invalid(format!(
                "cannot write {} into a LAMMPS input deck: the path is not UTF-8",
                p.display()
            ))),
        }
    };
    let mut s = format!("pair_style {}\n", eam.format.pair_style());
    match eam.format {
        Format::Funcfl => {
            for (t, sp) in sys.species.iter().enumerate() {
                let e = eam.element_index(sp).ok_or_else(|| {
                    Error::Invalid(format!("species '{sp}' is not in the potential"))
                })?;
                let _ = writeln!(s, "pair_coeff {0} {0} {1}", t + 1, file(&eam.files[e])?);
            }
        }
        Format::Setfl | Format::Fs => {
            let species = sys
                .species
                .iter()
                .map(|sp| word(sp))
                .collect::<Result<Vec<_>>>()?;
            let _ = writeln!(
                s,
                "pair_coeff * * {} {}",
                file(&eam.files[0])?,
                species.join(" ")
            );
        }
    }
    Ok(s)
}

/// Options for [`nve_deck`].
#[derive(Debug, Clone)]
pub struct DeckOptions {
    /// Time step, ps.
    pub dt: f64,
    /// Number of NVE steps (0: evaluate only).
    pub steps: u64,
    /// Dump every this many steps (and at step 0).
    pub dump_every: u64,
    /// Neighbour skin, Å.
    pub skin: f64,
    /// `neigh_modify every`, `delay`.
    pub every: u64,
    pub delay: u64,
}

impl Default for DeckOptions {
    fn default() -> Self {
        DeckOptions {
            dt: 0.001,
            steps: 0,
            dump_every: 1,
            skin: 1.0,
            every: 1,
            delay: 0,
        }
    }
}

/// Input deck: read `data.lmp`, the EAM potential, NVE for `steps`, a full-precision custom dump
/// (`dump.txt`: id type x y z vx vy vz fx fy fz c_pe c_sa[1..6]) and thermo every dump step.
pub fn nve_deck(eam: &Eam, sys: &System, o: &DeckOptions) -> Result<String> {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# written by splat: same system, potential and integrator settings as splat"
    );
    let _ = writeln!(
        s,
        "units metal\natom_style atomic\natom_modify map array\nboundary {}",
        boundary(sys)
    );
    let _ = writeln!(s, "read_data data.lmp");
    s.push_str(&pair_lines(eam, sys)?);
    let _ = writeln!(
        s,
        "neighbor {:?} bin\nneigh_modify every {} delay {} check yes",
        o.skin, o.every, o.delay
    );
    let _ = writeln!(s, "timestep {:?}", o.dt);
    let _ = writeln!(s, "compute pe all pe/atom\ncompute sa all stress/atom NULL");
    let _ = writeln!(s, "thermo_style custom step pe ke etotal temp press");
    let _ = writeln!(s, "thermo_modify format float %.17g norm no");
    let _ = writeln!(s, "thermo {}", o.dump_every.max(1));
    let _ = writeln!(
        s,
        "dump d all custom {} dump.txt id type x y z vx vy vz fx fy fz c_pe c_sa[1] c_sa[2] c_sa[3] c_sa[4] c_sa[5] c_sa[6]",
        o.dump_every.max(1)
    );
    let _ = writeln!(s, "dump_modify d format float %.17g sort id");
    let _ = writeln!(s, "fix integrate all nve\nrun {}", o.steps);
    Ok(s)
}

/// One dump snapshot: column names and rows sorted by atom id.
#[derive(Debug, Clone)]
pub struct DumpFrame {
    pub step: u64,
    pub columns: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

impl DumpFrame {
    /// A column by name.
    pub fn col(&self, name: &str) -> Option<Vec<f64>> {
        let k = self.columns.iter().position(|c| c == name)?;
        Some(self.rows.iter().map(|r| r[k]).collect())
    }
}

/// Parse a LAMMPS text dump (`dump custom`).
pub fn read_dump(path: &Path) -> Result<Vec<DumpFrame>> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    let lines: Vec<&str> = text.lines().collect();
    let mut out = Vec::new();
    let mut i = 0;
    let get = |k: usize, what: &str| -> Result<&str> {
        lines
            .get(k)
            .copied()
            .ok_or_else(|| Error::file(path, format!("file ends: expected {what}")))
    };
    while i < lines.len() {
        if lines[i].trim().is_empty() {
            i += 1;
            continue;
        }
        if !lines[i].starts_with("ITEM: TIMESTEP") {
            return Err(Error::parse(path, i + 1, "expected 'ITEM: TIMESTEP'"));
        }
        let step: u64 = get(i + 1, "a time step")?
            .trim()
            .parse()
            .map_err(|_| Error::parse(path, i + 2, "expected a step number"))?;
        let n: usize = get(i + 3, "an atom count")?
            .trim()
            .parse()
            .map_err(|_| Error::parse(path, i + 4, "expected an atom count"))?;
        let hdr = get(i + 8, "'ITEM: ATOMS ...'")?;
        let columns: Vec<String> = hdr
            .strip_prefix("ITEM: ATOMS")
            .ok_or_else(|| Error::parse(path, i + 9, "expected 'ITEM: ATOMS ...'"))?
            .split_whitespace()
            .map(str::to_string)
            .collect();
        let mut rows = Vec::with_capacity(n.min(super::PREALLOCATE_MAX));
        for k in 0..n {
            let l = get(i + 9 + k, "an atom line")?;
            let r: Vec<f64> = l
                .split_whitespace()
                .map(|t| t.parse::<f64>())
                .collect::<std::result::Result<_, _>>()
                .map_err(|_| Error::parse(path, i + 10 + k, "expected numbers"))?;
            if r.len() != columns.len() {
                return Err(Error::parse(
                    path,
                    i + 10 + k,
                    format!("expected {} columns", columns.len()),
                ));
            }
            rows.push(r);
        }
        if let Some(idc) = columns.iter().position(|c| c == "id") {
            rows.sort_by(|a, b| a[idc].total_cmp(&b[idc]));
        }
        out.push(DumpFrame {
            step,
            columns,
            rows,
        });
        i += 9 + n;
    }
    Ok(out)
}

/// The thermo table(s) of a LAMMPS log: header names and numeric rows.
pub fn read_log_thermo(path: &Path) -> Result<(Vec<String>, Vec<Vec<f64>>)> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    let mut header = Vec::new();
    let mut rows = Vec::new();
    let mut inside = false;
    for l in text.lines() {
        let t: Vec<&str> = l.split_whitespace().collect();
        if t.first() == Some(&"Step") {
            header = t.iter().map(|s| s.to_string()).collect();
            inside = true;
            continue;
        }
        if inside {
            match t
                .iter()
                .map(|s| s.parse::<f64>())
                .collect::<std::result::Result<Vec<_>, _>>()
            {
                Ok(r) if r.len() == header.len() => rows.push(r),
                _ => inside = false,
            }
        }
    }
    if header.is_empty() {
        return Err(Error::file(
            path,
            "no thermo table (a line starting with 'Step') in the LAMMPS log",
        ));
    }
    Ok((header, rows))
}

/// The LAMMPS executable: `$SPLAT_LMP` or `lmp`.
pub fn lmp_program() -> String {
    std::env::var("SPLAT_LMP").unwrap_or_else(|_| "lmp".to_string())
}

/// True when `lmp` can be started.
pub fn lmp_available() -> bool {
    Command::new(lmp_program())
        .arg("-h")
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false)
}

/// Run `lmp -in in.lmp -log log.lammps -screen none` in `dir` (with `prefix` program and arguments
/// before it, e.g. `mpirun -np 2`). Errors carry the tail of the log.
pub fn run_lmp(dir: &Path, prefix: &[String], extra: &[&str]) -> Result<()> {
    let lmp = lmp_program();
    let mut cmd = if prefix.is_empty() {
        Command::new(&lmp)
    } else {
        let mut c = Command::new(&prefix[0]);
        c.args(&prefix[1..]).arg(&lmp);
        c
    };
    cmd.args(["-in", "in.lmp", "-log", "log.lammps", "-screen", "none"])
        .args(extra)
        .current_dir(dir);
    let out = cmd.output().map_err(|e| {
        Error::Invalid(format!(
            "cannot start LAMMPS ('{lmp}'): {e}; install the Debian package `lammps` (scripts/setup.sh) or set SPLAT_LMP"
        ))
    })?;
    if !out.status.success() {
        let log = std::fs::read_to_string(dir.join("log.lammps")).unwrap_or_default();
        let tail: Vec<&str> = log.lines().rev().take(15).collect();
        return Err(Error::Invalid(format!(
            "LAMMPS failed in {} ({}):\n{}\n{}",
            dir.display(),
            out.status,
            tail.into_iter().rev().collect::<Vec<_>>().join("\n"),
            String::from_utf8_lossy(&out.stderr)
        )));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plain_words_stay_bare_and_the_rest_is_quoted_so_lammps_reads_one_literal_word() {
        assert_eq!(
            word("/usr/share/lammps/potentials/Cu_u3.eam").unwrap(),
            "/usr/share/lammps/potentials/Cu_u3.eam"
        );
        assert_eq!(word("Al").unwrap(), "Al");
        // whitespace, comment, variable and shell characters: double quotes
        assert_eq!(word("/a b/#1 $x;`y`&").unwrap(), "\"/a b/#1 $x;`y`&\"");
        assert_eq!(word("it's").unwrap(), "\"it's\"");
        // a double quote inside: single quotes
        assert_eq!(word("a\"b").unwrap(), "'a\"b'");
    }

    #[test]
    fn what_no_quoting_can_carry_is_refused() {
        for bad in [
            "",
            "x\nshell touch pwned",
            "a\rb",
            "tab\there",
            "nul\0",
            "both'\"",
        ] {
            let e = word(bad).unwrap_err().to_string();
            assert!(
                e.contains("cannot write") && e.contains("LAMMPS input deck"),
                "{e}"
            );
        }
        assert_eq!(comment("name\nshell touch x\r"), "name shell touch x ");
    }
}
