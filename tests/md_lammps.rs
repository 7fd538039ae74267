//! splat's EAM against LAMMPS (Debian 12 `lmp`, 29 Sep 2021): for each potential, a thermalised, a
//! strained and a partly free-surface configuration; total energy within 1e-10 relative, every
//! force component within 1e-8 eV/Å, and 100 NVE steps of 1 fs within 1e-8 relative in total energy.
//! Needs `lmp` (scripts/setup.sh installs the Debian package `lammps`); fails if it is missing.

use md::build::build;
use md::potential::Eam;
use std::path::{Path, PathBuf};

fn potential(name: &str) -> PathBuf {
    let p = Path::new("/usr/share/lammps/potentials").join(name);
    assert!(
        p.exists(),
        "{} missing: install the Debian package lammps-data (scripts/setup.sh)",
        p.display()
    );
    p
}

fn require_lmp() {
    assert!(
        md::io::lammps::lmp_available(),
        "LAMMPS `lmp` not found: install the Debian package `lammps` (scripts/setup.sh) or set SPLAT_LMP"
    );
}

/// The three configurations of the issue (`md::compare::standard_configs`, also run by
/// `splat validate`).
fn configs(a: f64, species: &[(String, f64, f64)]) -> Vec<(&'static str, md::build::Recipe)> {
    md::compare::standard_configs(a, species)
}

fn check_potential(file: &str, a: f64, fractions: &[f64]) {
    require_lmp();
    let eam = Eam::read(&potential(file)).unwrap();
    let species: Vec<(String, f64, f64)> = eam
        .elements
        .iter()
        .zip(&eam.masses)
        .zip(fractions)
        .map(|((e, m), x)| (e.clone(), *m, *x))
        .collect();
    for (name, r) in configs(a, &species) {
        let sys = build(&r).unwrap();
        if species.len() > 1 {
            for (t, sp) in species.iter().enumerate() {
                assert!(
                    sys.types.iter().filter(|&&x| x == t).count() > sys.len() / 4,
                    "alloy has too few {}",
                    sp.0
                );
            }
        }
        let rep = md::compare::check(&eam, &sys, 100, 0.001).unwrap();
        println!(
            "{file} {name}: {} atoms, dPE/PE {:.2e}, max dF {:.2e} eV/A, max dE_atom {:.2e} eV, 100 steps dE/E {:.2e}, max dx {:.2e} A",
            rep.atoms, rep.pe_rel, rep.max_df, rep.max_de_atom, rep.etotal_rel_max, rep.max_dx
        );
        assert!(
            rep.pe_rel < 1e-10,
            "{file} {name}: energy differs from LAMMPS by {:.3e} relative",
            rep.pe_rel
        );
        assert!(
            rep.max_df < 1e-8,
            "{file} {name}: force differs from LAMMPS by {:.3e} eV/A",
            rep.max_df
        );
        assert!(
            rep.max_de_atom < 1e-8,
            "{file} {name}: per-atom energy differs by {:.3e} eV",
            rep.max_de_atom
        );
        assert!(
            rep.max_dstress_rel < 1e-10,
            "{file} {name}: stress/atom differs by {:.3e} relative",
            rep.max_dstress_rel
        );
        assert!(
            rep.etotal_rel_max < 1e-8,
            "{file} {name}: NVE total energy differs by {:.3e} relative",
            rep.etotal_rel_max
        );
        assert!(
            rep.max_df_last < 1e-8,
            "{file} {name}: forces after 100 steps differ by {:.3e}",
            rep.max_df_last
        );
        assert!(rep.dir.is_none(), "check() kept its LAMMPS folder");
    }
}

#[test]
fn cu_u3_funcfl_matches_lammps() {
    check_potential("Cu_u3.eam", 3.615, &[1.0]);
}

#[test]
fn cu_mishin1_setfl_matches_lammps() {
    check_potential("Cu_mishin1.eam.alloy", 3.615, &[1.0]);
}

#[test]
fn al_zhou_setfl_matches_lammps() {
    // cutoff 10.1 Å > half the 20 Å box: several periodic images of one atom interact
    check_potential("Al_zhou.eam.alloy", 4.05, &[1.0]);
}

#[test]
fn alcu_random_alloy_matches_lammps() {
    check_potential("AlCu.eam.alloy", 3.9, &[0.5, 0.5]);
}

#[test]
fn al_mm_finnis_sinclair_matches_lammps() {
    check_potential("Al_mm.eam.fs", 4.05, &[1.0]);
}

/// A potential file whose path has a space, `#`, `$`, `;`, a backtick and a single quote is
/// written quoted into LAMMPS's deck, and LAMMPS reads that same file (the energies match splat's);
/// a path with a newline, which would end the `pair_coeff` line and start a command of its own, is
/// refused before LAMMPS is started.
#[test]
fn potential_paths_with_deck_syntax_reach_lammps_as_one_word_and_a_newline_is_refused() {
    require_lmp();
    let base = std::env::temp_dir().join(format!("splat-deck-{}", std::process::id()));
    let dir = base.join("a b #1 $x;`y` it's");
    std::fs::create_dir_all(&dir).unwrap();
    let pot = dir.join("Cu u3 $HOME.eam");
    std::fs::copy(potential("Cu_u3.eam"), &pot).unwrap();
    let eam = Eam::read(&pot).unwrap();
    let species = vec![(eam.elements[0].clone(), eam.masses[0], 1.0)];
    let (_, r) = configs(3.615, &species).remove(0);
    let sys = build(&r).unwrap();
    let rep = md::compare::check(&eam, &sys, 0, 0.001).unwrap();
    assert!(rep.pe_rel < 1e-10, "dPE/PE {:.2e}", rep.pe_rel);

    let evil = base.join("x\nshell touch pwned");
    std::fs::create_dir_all(&evil).unwrap();
    let pot2 = evil.join("Cu_u3.eam");
    std::fs::copy(potential("Cu_u3.eam"), &pot2).unwrap();
    let eam2 = Eam::read(&pot2).unwrap();
    let e = md::compare::check(&eam2, &sys, 0, 0.001)
        .unwrap_err()
        .to_string();
    assert!(e.contains("control character"), "{e}");
    std::fs::remove_dir_all(&base).unwrap();
}
