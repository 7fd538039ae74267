//! `splat lammps export`: an MD scene as a LAMMPS data file (`data.lmp`) and input deck
//! (`in.lmp`), its fixes translated to LAMMPS fixes, so LAMMPS runs the same system (metal units).

use crate::scene::md::{load, out_dir, FixSpec};
use md::error::write_atomic;
use md::fix::{Berendsen, Freeze, Langevin, SetVelocity, ZeroMomentum};
use md::io::lammps;
use md::Result;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The group a fix acts on (none: all atoms).
fn group_mask(f: &FixSpec) -> Option<&[bool]> {
    match f {
        FixSpec::Freeze(Freeze { mask })
        | FixSpec::SetVelocity(SetVelocity { mask, .. })
        | FixSpec::Langevin(Langevin { mask, .. })
        | FixSpec::Berendsen(Berendsen { mask, .. }) => Some(mask),
        FixSpec::ZeroMomentum(_) => None,
    }
}

/// The atoms of `mask` as LAMMPS id ranges (ids are 1-based): `"7"` or `"a:b"` per run.
fn id_ranges(mask: &[bool]) -> Vec<String> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < mask.len() {
        if !mask[i] {
            i += 1;
            continue;
        }
        let a = i;
        while i < mask.len() && mask[i] {
            i += 1;
        }
        out.push(if i - a == 1 {
            (a + 1).to_string()
        } else {
            format!("{}:{}", a + 1, i)
        });
    }
    out
}

/// Export an MD scene as a LAMMPS data file and input deck (fixes translated to LAMMPS fixes);
/// returns the output folder.
pub fn export(path: &Path, out: Option<&Path>) -> Result<PathBuf> {
    let sc = load(path)?;
    let dir = out_dir(&sc.name, out, "-lammps")?;
    lammps::write_data(&dir.join("data.lmp"), &sc.sys)?;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# {}: {}\n# written by splat lammps export (run: mpirun -np N lmp -in in.lmp)",
        lammps::comment(&sc.name),
        lammps::comment(&sc.description)
    );
    let _ = writeln!(
        s,
        "units metal\natom_style atomic\natom_modify map array\nboundary {}",
        lammps::boundary(&sc.sys)
    );
    let _ = writeln!(s, "read_data data.lmp");
    s.push_str(&lammps::pair_lines(&sc.eam, &sc.sys)?);
    let _ = writeln!(
        s,
        "neighbor {:?} bin\nneigh_modify every {} delay {} check yes",
        sc.nset.skin, sc.nset.every, sc.nset.delay
    );
    let _ = writeln!(s, "timestep {:?}", sc.dt);
    // groups as id ranges `a:b` (regions were evaluated at the start, as in splat, so the groups
    // are the atoms splat selected, not a LAMMPS region with its own boundary rule)
    let mut excluded = Vec::new();
    let mut lines = String::new();
    for (k, f) in sc.fixes.iter().enumerate() {
        let g = format!("g{k}");
        if let Some(mask) = group_mask(f) {
            for chunk in id_ranges(mask).chunks(200) {
                let _ = writeln!(s, "group {g} id {}", chunk.join(" "));
            }
        }
        match f {
            FixSpec::Freeze(_) => {
                let _ = writeln!(lines, "velocity {g} set 0 0 0\nfix f{k} {g} setforce 0 0 0");
                excluded.push(g.clone());
            }
            FixSpec::SetVelocity(SetVelocity { v, .. }) => {
                let _ = writeln!(
                    lines,
                    "velocity {g} set {:?} {:?} {:?} units box\nfix f{k} {g} setforce 0 0 0\nfix m{k} {g} nve",
                    v[0], v[1], v[2]
                );
                excluded.push(g.clone());
            }
            FixSpec::Langevin(Langevin { t, damp, seed, .. }) => {
                let _ = writeln!(
                    lines,
                    "compute t{k} {g} temp/com\nfix f{k} {g} langevin {:?} {:?} {:?} {}\nfix_modify f{k} temp t{k}",
                    t,
                    t,
                    damp,
                    (seed % 900_000_000) + 1
                );
            }
            FixSpec::Berendsen(Berendsen { t, tau, .. }) => {
                let _ = writeln!(
                    lines,
                    "compute t{k} {g} temp/com\nfix f{k} {g} temp/berendsen {:?} {:?} {:?}\nfix_modify f{k} temp t{k}",
                    t, t, tau
                );
            }
            FixSpec::ZeroMomentum(ZeroMomentum { every }) => {
                let _ = writeln!(lines, "fix f{k} all momentum {every} linear 1 1 1");
            }
        }
    }
    if excluded.is_empty() {
        let _ = writeln!(s, "group mobile union all");
    } else {
        let _ = writeln!(s, "group mobile subtract all {}", excluded.join(" "));
    }
    let _ = writeln!(s, "fix integrate mobile nve");
    s.push_str(&lines);
    let _ = writeln!(
        s,
        "thermo_style custom step time temp pe ke etotal press\nthermo_modify format float %.16g\nthermo {}",
        sc.thermo_every
    );
    let _ = writeln!(
        s,
        "dump d all custom {} traj.lammpstrj id type x y z vx vy vz fx fy fz\ndump_modify d sort id",
        sc.dump_every
    );
    let _ = writeln!(s, "run {}", sc.steps);
    write_atomic(&dir.join("in.lmp"), s.as_bytes())?;
    Ok(dir)
}
