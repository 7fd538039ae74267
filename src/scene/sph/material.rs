//! `[material.NAME]`: a library material, a material card written by `splat bridge material`, or
//! a material given inline (density, elastic moduli, specific heat, conductivity, `eos`, and
//! `strength`, read by [`super::strength`]). Keys: `cases/README.md` ("`[material.NAME]`").

use super::strength::read_strength;
use crate::scene::reader::{Res, Table};
use crate::scene::units::Kind;
use sph::eos::{LinearPolynomial, MieGruneisen, Tait};
use sph::material::moduli_from_young;
use sph::{Eos, Material};

/// A material from the solver's built-in library.
pub fn library_material(name: &str) -> Option<Material> {
    sph::material::library::builtin(name)
}

/// Names in the solver's built-in library.
pub fn library_names() -> Vec<String> {
    sph::material::library::names()
        .iter()
        .map(|s| s.to_string())
        .collect()
}

/// The materials of a scene: those declared in `[material.*]`, in key order, then library
/// materials named directly by bodies, appended as they are met.
pub(super) struct MaterialSet {
    pub materials: Vec<Material>,
    /// The name each material is known by in the scene (its key, or the library name).
    pub keys: Vec<String>,
}

impl MaterialSet {
    /// The `[material.*]` tables of `root`.
    pub fn read(root: &Table) -> Res<MaterialSet> {
        let mut set = MaterialSet {
            materials: Vec::new(),
            keys: Vec::new(),
        };
        if let Some(mt) = root.opt_table("material")? {
            for (key, v) in mt.t.iter() {
                let toml::Value::Table(tt) = v else {
                    return Err(mt.err(key, "expected a table describing a material"));
                };
                mt.name_key(key, "material")?;
                let m = Table {
                    file: root.file,
                    path: mt.key_path(key),
                    t: tt,
                };
                set.materials.push(read_material(&m, key)?);
                set.keys.push(key.clone());
            }
        }
        Ok(set)
    }

    /// Index of the material a body names: one of the scene's, else a library material (then
    /// appended); None if it is neither.
    pub fn resolve(&mut self, name: &str) -> Option<usize> {
        if let Some(i) = self.keys.iter().position(|k| k == name) {
            return Some(i);
        }
        let m = library_material(name)?;
        self.materials.push(m);
        self.keys.push(name.to_string());
        Some(self.materials.len() - 1)
    }
}

/// One `[material.NAME]` table: a card file, a library material or an inline material.
fn read_material(m: &Table, key: &str) -> Res<Material> {
    if m.has("file") {
        return read_material_file(m, key);
    }
    if m.has("library") {
        m.allow(&["library"])?;
        let lib = m.str("library")?;
        return library_material(lib).ok_or_else(|| {
            m.err(
                "library",
                format!(
                    "unknown library material \"{lib}\"; known: {}",
                    library_names().join(", ")
                ),
            )
        });
    }
    read_inline_material(m, key)
}

/// `[material.NAME] file = "card.toml"`: the `[material]` table of a card written by `splat bridge
/// material` (path relative to the scene), with any other keys given here overriding the card's.
fn read_material_file(m: &Table, key: &str) -> Res<Material> {
    let f = m.str("file")?;
    let path = std::path::Path::new(m.file)
        .parent()
        .unwrap_or(std::path::Path::new(""))
        .join(f);
    let text = std::fs::read_to_string(&path).map_err(|e| {
        m.err(
            "file",
            format!("cannot read material card {}: {e}", path.display()),
        )
    })?;
    crate::scene::deps::record(&path, text.as_bytes());
    let label = path.display().to_string();
    let card = crate::scene::parse_toml(&label, &text)?;
    let Some(toml::Value::Table(base)) = card.get("material") else {
        return Err(m.err(
            "file",
            format!("{label}: no [material] table (not a material card)"),
        ));
    };
    let mut merged = base.clone();
    for (k, v) in m.t.iter().filter(|(k, _)| k.as_str() != "file") {
        merged.insert(k.clone(), v.clone());
    }
    let file = format!("{} with {label}", m.file);
    read_material(
        &Table {
            file: &file,
            path: m.path.clone(),
            t: &merged,
        },
        key,
    )
}

/// A material given key by key.
fn read_inline_material(m: &Table, key: &str) -> Res<Material> {
    m.allow(&[
        "source",
        "density",
        "shear_modulus",
        "youngs_modulus",
        "poisson_ratio",
        "specific_heat",
        "conductivity",
        "eos",
        "strength",
    ])?;
    let rho0 = m.positive("density", Kind::Density)?;
    let shear = read_shear_modulus(m)?;
    let cp = m.positive("specific_heat", Kind::SpecificHeat)?;
    let conductivity = m
        .opt_non_negative("conductivity", Kind::Conductivity)?
        .unwrap_or(0.0);
    let eos_t = m.table("eos")?;
    let eos = read_eos(&eos_t, m, rho0)?;
    let st = m.table("strength")?;
    let strength = read_strength(&st)?;
    Ok(Material {
        name: key.to_string(),
        source: m
            .opt_str("source")?
            .unwrap_or("given inline in the scene")
            .to_string(),
        rho0,
        shear_modulus: shear,
        cp,
        conductivity,
        eos,
        strength,
    })
}

/// The shear modulus G (Pa): `shear_modulus`, or from `youngs_modulus` and `poisson_ratio`.
fn read_shear_modulus(m: &Table) -> Res<f64> {
    if let Some(g) = m.opt_quantity("shear_modulus", Kind::Pressure)? {
        if m.has("youngs_modulus") {
            return Err(m.err(
                "youngs_modulus",
                "give either shear_modulus or youngs_modulus + poisson_ratio, not both",
            ));
        }
        if g.is_nan() || g < 0.0 {
            return Err(m.err("shear_modulus", "must not be negative"));
        }
        return Ok(g);
    }
    let e = m.positive("youngs_modulus", Kind::Pressure)?;
    let nu = poisson(m)?;
    Ok(moduli_from_young(e, nu).1)
}

/// `poisson_ratio` ν, in (-1, 0.5).
fn poisson(m: &Table) -> Res<f64> {
    let nu = m.quantity("poisson_ratio", Kind::Dimensionless)?;
    if !(-1.0 < nu && nu < 0.5) {
        return Err(m.err(
            "poisson_ratio",
            format!("expected a Poisson ratio in (-1, 0.5), got {nu}"),
        ));
    }
    Ok(nu)
}

/// `eos = { type = ... }` of material table `m` with reference density `rho0` (kg/m³):
/// Mie-Grüneisen, linear (bulk modulus given or from Young's modulus and Poisson's ratio) or Tait.
fn read_eos(e: &Table, m: &Table, rho0: f64) -> Res<Eos> {
    let kinds = ["mie_gruneisen", "linear", "tait"];
    let kind = e.opt_choice("type", &kinds)?.ok_or_else(|| {
        e.err(
            "type",
            format!("missing; expected one of {}", kinds.join(", ")),
        )
    })?;
    Ok(match kind {
        "mie_gruneisen" => {
            e.allow(&["type", "c0", "s", "gamma0"])?;
            Eos::MieGruneisen(MieGruneisen {
                rho0,
                c0: e.positive("c0", Kind::Velocity)?,
                s: {
                    let s = e.quantity("s", Kind::Dimensionless)?;
                    if s.is_nan() || s < 0.0 {
                        return Err(e.err("s", "must not be negative"));
                    }
                    s
                },
                gamma0: e.quantity("gamma0", Kind::Dimensionless)?,
            })
        }
        "linear" => {
            e.allow(&["type", "bulk_modulus"])?;
            let k = match e.opt_positive("bulk_modulus", Kind::Pressure)? {
                Some(k) => k,
                None => {
                    let ym = m
                        .opt_positive("youngs_modulus", Kind::Pressure)?
                        .ok_or_else(|| {
                            e.err(
                                "bulk_modulus",
                                "missing; expected a pressure like \"140 GPa\" (or give the \
                             material's youngs_modulus and poisson_ratio)",
                            )
                        })?;
                    moduli_from_young(ym, poisson(m)?).0
                }
            };
            Eos::LinearPolynomial(LinearPolynomial { rho0, k })
        }
        _ => {
            e.allow(&["type", "c0", "gamma"])?;
            Eos::Tait(Tait {
                rho0,
                c0: e.positive("c0", Kind::Velocity)?,
                gamma: e.opt_positive("gamma", Kind::Dimensionless)?.unwrap_or(7.0),
            })
        }
    })
}
