//! Extended XYZ (extxyz) reading and writing, following the conventions of ASE (`ase.io.extxyz`) and
//! OVITO: line 1 is the atom count, line 2 a list of `key=value` pairs (values may be double-quoted),
//! among them `Lattice="ax ay az bx by bz cx cy cz"` (Å), `Properties=name:T:n:...` (T is S string,
//! R real, I integer, L logical) and `pbc="T T F"`; then one line per atom with the columns that
//! `Properties` declares. Only orthogonal cells are accepted (this crate simulates orthogonal boxes);
//! OVITO's `Origin="x y z"` is honoured.
//!
//! Units: positions and cell in Å; other arrays as their producer wrote them (in this crate, `velo`
//! in Å/ps, `forces` in eV/Å, `energies` in eV).

use crate::error::{write_atomic, Error, Result};
use std::fmt::Write as _;
use std::path::Path;

/// Values of one per-atom array, stored flat (atom-major: atom i has `ncols` values starting at
/// `i*ncols`).
#[derive(Debug, Clone, PartialEq)]
pub enum Values {
    Real(Vec<f64>),
    Int(Vec<i64>),
    Str(Vec<String>),
    Bool(Vec<bool>),
}

/// A named per-atom array beyond `species` and `pos` (e.g. `velo`, `forces`, `energies`).
#[derive(Debug, Clone, PartialEq)]
pub struct PerAtom {
    pub name: String,
    pub ncols: usize,
    pub values: Values,
}

/// One extxyz frame of an orthogonal cell.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Frame {
    /// Positions, Å.
    pub positions: Vec<[f64; 3]>,
    /// Chemical symbols (the `species` column).
    pub species: Vec<String>,
    /// Orthogonal cell edge lengths, Å (zero along an axis without a lattice vector).
    pub cell: [f64; 3],
    /// Cell origin, Å (OVITO's `Origin=`; zero by default).
    pub origin: [f64; 3],
    /// Periodicity per axis.
    pub pbc: [bool; 3],
    /// Further per-atom arrays, in file order.
    pub arrays: Vec<PerAtom>,
    /// Further comment-line entries (key, raw value), in file order, e.g. `energy`, `virial`, `Time`.
    pub info: Vec<(String, String)>,
}

impl Frame {
    /// Number of atoms.
    pub fn len(&self) -> usize {
        self.positions.len()
    }
    /// True when the frame has no atoms.
    pub fn is_empty(&self) -> bool {
        self.positions.is_empty()
    }
    /// A per-atom array by name (case-sensitive).
    pub fn array(&self, name: &str) -> Option<&PerAtom> {
        self.arrays.iter().find(|a| a.name == name)
    }
    /// A real per-atom array with `ncols` columns, by name.
    pub fn real(&self, name: &str, ncols: usize) -> Option<&[f64]> {
        match self.array(name) {
            Some(PerAtom {
                ncols: n,
                values: Values::Real(v),
                ..
            }) if *n == ncols => Some(v),
            _ => None,
        }
    }
    /// A comment-line value by key (case-insensitive).
    pub fn info_value(&self, key: &str) -> Option<&str> {
        self.info
            .iter()
            .find(|(k, _)| k.eq_ignore_ascii_case(key))
            .map(|(_, v)| v.as_str())
    }
    /// Set (replace or append) a per-atom array.
    pub fn set_array(&mut self, name: &str, ncols: usize, values: Values) {
        let a = PerAtom {
            name: name.to_string(),
            ncols,
            values,
        };
        if let Some(slot) = self.arrays.iter_mut().find(|x| x.name == name) {
            *slot = a;
        } else {
            self.arrays.push(a);
        }
    }
    /// Set (replace or append) a real per-atom array given as rows.
    pub fn set_real<const N: usize>(&mut self, name: &str, rows: &[[f64; N]]) {
        let flat = rows.iter().flat_map(|r| r.iter().copied()).collect();
        self.set_array(name, N, Values::Real(flat));
    }
    /// Set (replace or append) a comment-line entry.
    pub fn set_info(&mut self, key: &str, value: String) {
        if let Some(slot) = self
            .info
            .iter_mut()
            .find(|(k, _)| k.eq_ignore_ascii_case(key))
        {
            slot.1 = value;
        } else {
            self.info.push((key.to_string(), value));
        }
    }
}

/// Read the first frame of an extxyz file.
pub fn read_extxyz(path: &Path) -> Result<Frame> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    let mut lines = text.lines().enumerate().peekable();
    match read_frame(path, &mut lines)? {
        Some(f) => Ok(f),
        None => Err(Error::file(
            path,
            "empty file: expected an atom count on line 1",
        )),
    }
}

/// Read every frame of an extxyz file (a trajectory).
pub fn read_extxyz_frames(path: &Path) -> Result<Vec<Frame>> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    let mut lines = text.lines().enumerate().peekable();
    let mut frames = Vec::new();
    while let Some(f) = read_frame(path, &mut lines)? {
        frames.push(f);
    }
    if frames.is_empty() {
        return Err(Error::file(
            path,
            "empty file: expected an atom count on line 1",
        ));
    }
    Ok(frames)
}

/// Write one frame to `path` (through a temporary file renamed into place).
pub fn write_extxyz(path: &Path, frame: &Frame) -> Result<()> {
    let s = format_frame(frame)?;
    write_atomic(path, s.as_bytes())
}

/// Write several frames (a trajectory) to `path` (through a temporary file renamed into place).
pub fn write_extxyz_frames(path: &Path, frames: &[Frame]) -> Result<()> {
    let mut s = String::new();
    for f in frames {
        s.push_str(&format_frame(f)?);
    }
    write_atomic(path, s.as_bytes())
}

type Lines<'a> = std::iter::Peekable<std::iter::Enumerate<std::str::Lines<'a>>>;

fn read_frame(path: &Path, lines: &mut Lines) -> Result<Option<Frame>> {
    // skip blank lines between frames
    while let Some((_, l)) = lines.peek() {
        if l.trim().is_empty() {
            lines.next();
        } else {
            break;
        }
    }
    let Some((i0, l0)) = lines.next() else {
        return Ok(None);
    };
    let n: usize = l0.trim().parse().map_err(|_| {
        Error::parse(
            path,
            i0 + 1,
            format!("expected the atom count, found '{}'", l0.trim()),
        )
    })?;
    if n == 0 {
        return Err(Error::parse(
            path,
            i0 + 1,
            "expected at least one atom, found an atom count of 0",
        ));
    }
    let Some((i1, comment)) = lines.next() else {
        return Err(Error::parse(
            path,
            i0 + 2,
            "file ends: expected the comment line",
        ));
    };
    let kv = parse_comment(comment).map_err(|m| Error::parse(path, i1 + 1, m))?;
    let mut frame = Frame::default();
    let mut props = "species:S:1:pos:R:3".to_string();
    let mut have_lattice = false;
    let mut pbc: Option<[bool; 3]> = None;
    for (k, v) in kv {
        if k.eq_ignore_ascii_case("lattice") {
            let nums =
                parse_reals(&v).map_err(|m| Error::parse(path, i1 + 1, format!("Lattice: {m}")))?;
            if nums.len() != 9 {
                return Err(Error::parse(
                    path,
                    i1 + 1,
                    format!("Lattice: expected 9 numbers, found {}", nums.len()),
                ));
            }
            let diag = [nums[0], nums[4], nums[8]];
            let off = [nums[1], nums[2], nums[3], nums[5], nums[6], nums[7]];
            let scale = diag.iter().fold(0.0f64, |a, &b| a.max(b.abs())).max(1.0);
            if off.iter().any(|x| x.abs() > 1e-12 * scale) {
                return Err(Error::parse(
                    path,
                    i1 + 1,
                    "Lattice: only orthogonal cells are supported (off-diagonal entries must be 0)",
                ));
            }
            frame.cell = diag;
            have_lattice = true;
        } else if k.eq_ignore_ascii_case("properties") {
            props = v;
        } else if k.eq_ignore_ascii_case("pbc") {
            let t: Vec<&str> = v.split_whitespace().collect();
            if t.len() != 3 {
                return Err(Error::parse(
                    path,
                    i1 + 1,
                    format!("pbc: expected 3 flags like \"T T F\", found \"{v}\""),
                ));
            }
            let mut p = [false; 3];
            for (d, s) in t.iter().enumerate() {
                p[d] = parse_bool(s).ok_or_else(|| {
                    Error::parse(path, i1 + 1, format!("pbc: expected T or F, found '{s}'"))
                })?;
            }
            pbc = Some(p);
        } else if k.eq_ignore_ascii_case("origin") {
            let nums =
                parse_reals(&v).map_err(|m| Error::parse(path, i1 + 1, format!("Origin: {m}")))?;
            if nums.len() != 3 {
                return Err(Error::parse(path, i1 + 1, "Origin: expected 3 numbers"));
            }
            frame.origin = [nums[0], nums[1], nums[2]];
        } else {
            frame.info.push((k, v));
        }
    }
    frame.pbc = pbc.unwrap_or([have_lattice; 3]);

    // columns
    let cols = parse_properties(&props)
        .map_err(|m| Error::parse(path, i1 + 1, format!("Properties: {m}")))?;
    let ncol_total: usize = cols.iter().map(|c| c.2).sum();
    let mut data: Vec<Values> = cols
        .iter()
        .map(|(_, t, c)| match t {
            // the header's count sizes nothing until that many lines are read
            'R' => Values::Real(Vec::with_capacity(
                n.saturating_mul(*c).min(super::PREALLOCATE_MAX),
            )),
            'I' => Values::Int(Vec::with_capacity(
                n.saturating_mul(*c).min(super::PREALLOCATE_MAX),
            )),
            'L' => Values::Bool(Vec::with_capacity(
                n.saturating_mul(*c).min(super::PREALLOCATE_MAX),
            )),
            _ => Values::Str(Vec::with_capacity(
                n.saturating_mul(*c).min(super::PREALLOCATE_MAX),
            )),
        })
        .collect();
    for a in 0..n {
        let Some((li, line)) = lines.next() else {
            return Err(Error::file(
                path,
                format!(
                    "file ends after {a} of {n} atom lines of the frame starting at line {}",
                    i0 + 1
                ),
            ));
        };
        let toks: Vec<&str> = line.split_whitespace().collect();
        if toks.len() != ncol_total {
            return Err(Error::parse(
                path,
                li + 1,
                format!(
                    "expected {ncol_total} columns ({props}), found {}",
                    toks.len()
                ),
            ));
        }
        let mut t = 0;
        for (ci, (name, _, c)) in cols.iter().enumerate() {
            for _ in 0..*c {
                let s = toks[t];
                let bad = |what: &str| {
                    Error::parse(
                        path,
                        li + 1,
                        format!("column {} ({name}): expected {what}, found '{s}'", t + 1),
                    )
                };
                match &mut data[ci] {
                    Values::Real(v) => v.push(
                        s.parse::<f64>()
                            .ok()
                            .filter(|x| x.is_finite())
                            .ok_or_else(|| bad("a finite real number"))?,
                    ),
                    Values::Int(v) => v.push(s.parse().map_err(|_| bad("an integer"))?),
                    Values::Bool(v) => v.push(parse_bool(s).ok_or_else(|| bad("T or F"))?),
                    Values::Str(v) => v.push(s.to_string()),
                }
                t += 1;
            }
        }
    }
    let mut species = None;
    let mut pos = None;
    for ((name, _, c), vals) in cols.into_iter().zip(data) {
        match (name.as_str(), vals) {
            ("species", Values::Str(v)) if c == 1 => species = Some(v),
            ("pos", Values::Real(v)) if c == 3 => pos = Some(v),
            (_, vals) => frame.arrays.push(PerAtom {
                name,
                ncols: c,
                values: vals,
            }),
        }
    }
    let species = species
        .ok_or_else(|| Error::parse(path, i1 + 1, "Properties: expected a species:S:1 column"))?;
    let pos =
        pos.ok_or_else(|| Error::parse(path, i1 + 1, "Properties: expected a pos:R:3 column"))?;
    frame.species = species;
    frame.positions = pos.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
    // what follows the frame is another frame (its atom count) or nothing: an atom line here
    // means the count declared fewer atoms than the frame holds
    while let Some((li, l)) = lines.peek() {
        if l.trim().is_empty() {
            lines.next();
            continue;
        }
        if l.trim().parse::<usize>().is_err() {
            return Err(Error::parse(
                path,
                li + 1,
                format!(
                    "expected the atom count of a next frame or the end of the file, found '{}' \
                     (the frame at line {} declares {n} atoms: are there more?)",
                    l.trim(),
                    i0 + 1
                ),
            ));
        }
        break;
    }
    Ok(Some(frame))
}

fn parse_bool(s: &str) -> Option<bool> {
    match s {
        "T" | "t" | "True" | "true" | "TRUE" | "1" => Some(true),
        "F" | "f" | "False" | "false" | "FALSE" | "0" => Some(false),
        _ => None,
    }
}

fn parse_reals(s: &str) -> std::result::Result<Vec<f64>, String> {
    s.split_whitespace()
        .map(|t| {
            t.parse::<f64>()
                .map_err(|_| format!("expected a number, found '{t}'"))
        })
        .collect()
}

/// Split the comment line into key=value pairs; a bare key means `key=T`.
fn parse_comment(line: &str) -> std::result::Result<Vec<(String, String)>, String> {
    let mut out = Vec::new();
    let mut chars = line.chars().peekable();
    loop {
        while chars.peek().is_some_and(|c| c.is_whitespace()) {
            chars.next();
        }
        if chars.peek().is_none() {
            break;
        }
        let mut key = String::new();
        while let Some(&c) = chars.peek() {
            if c == '=' || c.is_whitespace() {
                break;
            }
            key.push(c);
            chars.next();
        }
        while chars.peek().is_some_and(|c| c.is_whitespace()) {
            chars.next();
        }
        if chars.peek() != Some(&'=') {
            out.push((key, "T".to_string()));
            continue;
        }
        chars.next();
        while chars.peek().is_some_and(|c| c.is_whitespace()) {
            chars.next();
        }
        let mut val = String::new();
        match chars.peek() {
            Some('"') => {
                chars.next();
                let mut closed = false;
                while let Some(c) = chars.next() {
                    if c == '\\' {
                        if let Some(n) = chars.next() {
                            val.push(n);
                        }
                    } else if c == '"' {
                        closed = true;
                        break;
                    } else {
                        val.push(c);
                    }
                }
                if !closed {
                    return Err(format!("unterminated quoted value of key '{key}'"));
                }
            }
            _ => {
                while let Some(&c) = chars.peek() {
                    if c.is_whitespace() {
                        break;
                    }
                    val.push(c);
                    chars.next();
                }
            }
        }
        out.push((key, val));
    }
    Ok(out)
}

fn parse_properties(p: &str) -> std::result::Result<Vec<(String, char, usize)>, String> {
    let t: Vec<&str> = p.split(':').collect();
    if !t.len().is_multiple_of(3) || t.is_empty() {
        return Err(format!("expected name:type:count triples, found '{p}'"));
    }
    let mut out = Vec::new();
    for c in t.chunks(3) {
        let ty = match c[1] {
            "R" | "r" => 'R',
            "I" | "i" => 'I',
            "S" | "s" => 'S',
            "L" | "l" => 'L',
            other => {
                return Err(format!(
                    "type of '{}' must be R, I, S or L, found '{other}'",
                    c[0]
                ))
            }
        };
        let n: usize = c[2].parse().map_err(|_| {
            format!(
                "count of '{}' must be a positive integer, found '{}'",
                c[0], c[2]
            )
        })?;
        if n == 0 {
            return Err(format!("count of '{}' must be positive", c[0]));
        }
        out.push((c[0].to_string(), ty, n));
    }
    Ok(out)
}

fn quote_if_needed(v: &str) -> String {
    if v.is_empty() || v.contains(char::is_whitespace) || v.contains('"') || v.contains('=') {
        format!("\"{}\"", v.replace('\\', "\\\\").replace('"', "\\\""))
    } else {
        v.to_string()
    }
}

/// Format one frame as extxyz text (full `f64` round-trip precision).
pub fn format_frame(f: &Frame) -> Result<String> {
    let n = f.len();
    if f.species.len() != n {
        return Err(Error::Invalid(format!(
            "extxyz: {} species for {} positions",
            f.species.len(),
            n
        )));
    }
    let mut props = String::from("species:S:1:pos:R:3");
    for a in &f.arrays {
        let (t, len) = match &a.values {
            Values::Real(v) => ('R', v.len()),
            Values::Int(v) => ('I', v.len()),
            Values::Str(v) => ('S', v.len()),
            Values::Bool(v) => ('L', v.len()),
        };
        if len != n * a.ncols || a.ncols == 0 {
            return Err(Error::Invalid(format!(
                "extxyz: array '{}' has {len} values, expected {} x {}",
                a.name, n, a.ncols
            )));
        }
        let _ = write!(props, ":{}:{}:{}", a.name, t, a.ncols);
    }
    let mut s = String::with_capacity(64 + n * 24 * (4 + f.arrays.len() * 3));
    let _ = writeln!(s, "{n}");
    let b = |x: bool| if x { "T" } else { "F" };
    let _ = write!(
        s,
        "Lattice=\"{} 0 0 0 {} 0 0 0 {}\" Properties={} pbc=\"{} {} {}\"",
        f.cell[0],
        f.cell[1],
        f.cell[2],
        props,
        b(f.pbc[0]),
        b(f.pbc[1]),
        b(f.pbc[2])
    );
    if f.origin != [0.0; 3] {
        let _ = write!(
            s,
            " Origin=\"{} {} {}\"",
            f.origin[0], f.origin[1], f.origin[2]
        );
    }
    for (k, v) in &f.info {
        let _ = write!(s, " {}={}", k, quote_if_needed(v));
    }
    s.push('\n');
    for i in 0..n {
        let p = f.positions[i];
        let _ = write!(s, "{} {:?} {:?} {:?}", f.species[i], p[0], p[1], p[2]);
        for a in &f.arrays {
            let r = i * a.ncols..(i + 1) * a.ncols;
            match &a.values {
                Values::Real(v) => v[r].iter().for_each(|x| {
                    let _ = write!(s, " {x:?}");
                }),
                Values::Int(v) => v[r].iter().for_each(|x| {
                    let _ = write!(s, " {x}");
                }),
                Values::Str(v) => v[r].iter().for_each(|x| {
                    let _ = write!(s, " {x}");
                }),
                Values::Bool(v) => v[r].iter().for_each(|x| {
                    let _ = write!(s, " {}", b(*x));
                }),
            }
        }
        s.push('\n');
    }
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_and_errors() {
        let dir = std::env::temp_dir().join(format!("md_extxyz_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("a.extxyz");
        let mut f = Frame {
            positions: vec![[0.1, 0.2, 0.3], [1.0 / 3.0, 2.5, -1e-17]],
            species: vec!["Cu".into(), "Al".into()],
            cell: [3.6, 4.0, 5.0],
            pbc: [true, true, false],
            ..Default::default()
        };
        f.set_real(
            "forces",
            &[[1.0, 2.0, 3.0], [0.1, 0.7, std::f64::consts::PI]],
        );
        f.set_real("energies", &[[-3.5], [-3.25]]);
        f.set_info("energy", "-6.75".into());
        f.set_info("virial", "1 0 0 0 1 0 0 0 1".into());
        write_extxyz(&p, &f).unwrap();
        let g = read_extxyz(&p).unwrap();
        assert_eq!(f, g);
        assert_eq!(g.info_value("virial"), Some("1 0 0 0 1 0 0 0 1"));

        // truncated: names the frame and the count
        let text = std::fs::read_to_string(&p).unwrap();
        let cut: Vec<&str> = text.lines().take(3).collect();
        std::fs::write(&p, cut.join("\n")).unwrap();
        let e = read_extxyz(&p).unwrap_err().to_string();
        assert!(e.contains("1 of 2 atom lines"), "{e}");
        // bad number: names the line and column
        std::fs::write(&p, text.replace("2.5", "2.5x")).unwrap();
        let e = read_extxyz(&p).unwrap_err().to_string();
        assert!(
            e.contains("a.extxyz:4:") && e.contains("real number"),
            "{e}"
        );
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn ase_style_comment() {
        let kv = parse_comment(r#"Lattice="1 0 0 0 2 0 0 0 3" Properties=species:S:1:pos:R:3 pbc="T F T" flag energy=-1.5"#).unwrap();
        assert_eq!(kv.len(), 5);
        assert_eq!(kv[3], ("flag".to_string(), "T".to_string()));
        assert_eq!(kv[4].1, "-1.5");
    }
}
