//! Typed reading of a TOML scene with one-line errors that name the file, the key path and what
//! was expected. Every table declares its allowed keys up front, so a misspelt key is reported
//! (with the nearest allowed spelling) before anything else is read.

use super::units::{parse_quantity, Kind, UnitError};
use std::fmt;

/// A scene error: file, key path (e.g. `body.particle.velocity`) and what was expected.
#[derive(Debug, Clone)]
pub struct SceneError {
    pub file: String,
    pub key: String,
    pub message: String,
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        // the message is one line whatever the file holds: control characters of a file name,
        // a key or a value are shown escaped
        let one_line = |s: &str| -> String {
            if s.chars().any(char::is_control) {
                s.chars().flat_map(char::escape_default).collect()
            } else {
                s.to_string()
            }
        };
        let (file, message) = (one_line(&self.file), one_line(&self.message));
        if self.key.is_empty() {
            write!(f, "{file}: {message}")
        } else {
            write!(f, "{file}: {}: {message}", one_line(&self.key))
        }
    }
}

impl std::error::Error for SceneError {}

/// Result of reading part of a scene.
pub type Res<T> = Result<T, SceneError>;

/// A view of one TOML table at a key path.
#[derive(Clone)]
pub struct Table<'a> {
    pub file: &'a str,
    pub path: String,
    pub t: &'a toml::Table,
}

/// The TOML type of a value, for messages.
pub fn type_name(v: &toml::Value) -> &'static str {
    match v {
        toml::Value::String(_) => "a string",
        toml::Value::Integer(_) => "an integer",
        toml::Value::Float(_) => "a number",
        toml::Value::Boolean(_) => "a boolean",
        toml::Value::Datetime(_) => "a date",
        toml::Value::Array(_) => "an array",
        toml::Value::Table(_) => "a table",
    }
}

fn show(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => format!("\"{s}\""),
        other => other.to_string(),
    }
}

impl<'a> Table<'a> {
    /// The root table of a file.
    pub fn root(file: &'a str, t: &'a toml::Table) -> Self {
        Table {
            file,
            path: String::new(),
            t,
        }
    }

    /// Full key path of `key` inside this table.
    pub fn key_path(&self, key: &str) -> String {
        if self.path.is_empty() {
            key.to_string()
        } else {
            format!("{}.{}", self.path, key)
        }
    }

    /// An error at `key` of this table.
    /// Check the name `key` of a `[what.NAME]` table (a body, tool, material or probe): 1 to 64
    /// letters, digits, '-' or '_'. Names become CSV columns, figure titles and JSON keys, so a
    /// comma, quote, newline, '/' or '..' in one would break those files or point outside the run
    /// folder.
    pub fn name_key(&self, key: &str, what: &str) -> Res<()> {
        let ok = !key.is_empty()
            && key.len() <= 64
            && key
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || "-_".contains(c));
        if ok {
            Ok(())
        } else {
            Err(self.err(
                key,
                format!(
                    "a {what} name must be 1 to 64 letters, digits, '-' or '_' (it names columns \
                     and keys of the outputs)"
                ),
            ))
        }
    }

    pub fn err(&self, key: &str, message: impl Into<String>) -> SceneError {
        SceneError {
            file: self.file.to_string(),
            key: self.key_path(key),
            message: message.into(),
        }
    }

    /// Reject any key not in `allowed`, suggesting the nearest allowed one.
    pub fn allow(&self, allowed: &[&str]) -> Res<()> {
        for k in self.t.keys() {
            if !allowed.contains(&k.as_str()) {
                // nearest by Levenshtein distance (edits of single characters)
                let best = allowed
                    .iter()
                    .map(|a| (strsim::levenshtein(k, a), *a))
                    .min()
                    .filter(|(d, _)| *d <= 2.max(k.len() / 3));
                let hint = match best {
                    Some((_, a)) => format!(" (did you mean `{a}`?)"),
                    None => format!(" (allowed here: {})", allowed.join(", ")),
                };
                return Err(self.err(k, format!("unknown key{hint}")));
            }
        }
        Ok(())
    }

    pub fn get(&self, key: &str) -> Option<&'a toml::Value> {
        self.t.get(key)
    }

    pub fn has(&self, key: &str) -> bool {
        self.t.contains_key(key)
    }

    fn missing(&self, key: &str, what: &str) -> SceneError {
        self.err(key, format!("missing; expected {what}"))
    }

    /// A sub-table at `key`, if present.
    pub fn opt_table(&self, key: &str) -> Res<Option<Table<'a>>> {
        match self.t.get(key) {
            None => Ok(None),
            Some(toml::Value::Table(t)) => Ok(Some(Table {
                file: self.file,
                path: self.key_path(key),
                t,
            })),
            Some(v) => Err(self.err(key, format!("expected a table, got {}", type_name(v)))),
        }
    }

    /// A required sub-table.
    pub fn table(&self, key: &str) -> Res<Table<'a>> {
        self.opt_table(key)?
            .ok_or_else(|| self.missing(key, "a table"))
    }

    /// Convert a value to a quantity of `kind` (strings with units; bare numbers if dimensionless).
    pub fn value_quantity(&self, key: &str, v: &toml::Value, kind: Kind) -> Res<f64> {
        let expected = kind.describe();
        match v {
            toml::Value::String(s) => parse_quantity(s, kind).map_err(|e| {
                let why = match e {
                    UnitError::MissingUnit => "the unit is missing".to_string(),
                    other => other.to_string(),
                };
                self.err(key, format!("expected {expected}, got \"{s}\" ({why})"))
            }),
            toml::Value::Integer(i) if kind == Kind::Dimensionless => Ok(*i as f64),
            toml::Value::Float(x) if kind == Kind::Dimensionless => Ok(*x),
            toml::Value::Integer(_) | toml::Value::Float(_) => Err(self.err(
                key,
                format!("expected {expected}, got {} (the unit is missing)", show(v)),
            )),
            other => Err(self.err(
                key,
                format!("expected {expected}, got {}", type_name(other)),
            )),
        }
    }

    /// An optional quantity of the given kind, in SI.
    pub fn opt_quantity(&self, key: &str, kind: Kind) -> Res<Option<f64>> {
        match self.t.get(key) {
            None => Ok(None),
            Some(v) => self.value_quantity(key, v, kind).map(Some),
        }
    }

    /// A required quantity of the given kind, in SI.
    pub fn quantity(&self, key: &str, kind: Kind) -> Res<f64> {
        self.opt_quantity(key, kind)?
            .ok_or_else(|| self.missing(key, kind.describe()))
    }

    /// A required quantity that must be > 0.
    pub fn positive(&self, key: &str, kind: Kind) -> Res<f64> {
        let v = self.quantity(key, kind)?;
        self.check_positive(key, v, kind)
    }

    /// An optional quantity that must be > 0 if present.
    pub fn opt_positive(&self, key: &str, kind: Kind) -> Res<Option<f64>> {
        match self.opt_quantity(key, kind)? {
            None => Ok(None),
            Some(v) => self.check_positive(key, v, kind).map(Some),
        }
    }

    /// An optional quantity that must be >= 0 if present.
    pub fn opt_non_negative(&self, key: &str, kind: Kind) -> Res<Option<f64>> {
        match self.opt_quantity(key, kind)? {
            Some(v) if v.is_nan() || v < 0.0 => Err(self.err(
                key,
                format!(
                    "must not be negative; expected {}, got {}",
                    kind.describe(),
                    show(&self.t[key])
                ),
            )),
            other => Ok(other),
        }
    }

    fn check_positive(&self, key: &str, v: f64, kind: Kind) -> Res<f64> {
        if v > 0.0 && v.is_finite() {
            Ok(v)
        } else {
            Err(self.err(
                key,
                format!(
                    "must be positive; expected {}, got {}",
                    kind.describe(),
                    show(&self.t[key])
                ),
            ))
        }
    }

    /// A fixed-length vector of quantities, e.g. `["0 m/s", "0 m/s", "-500 m/s"]`.
    pub fn opt_vector(&self, key: &str, kind: Kind, n: usize) -> Res<Option<Vec<f64>>> {
        let Some(v) = self.t.get(key) else {
            return Ok(None);
        };
        let what = format!("an array of {n} values, each {}", kind.describe());
        let toml::Value::Array(a) = v else {
            return Err(self.err(key, format!("expected {what}, got {}", type_name(v))));
        };
        if a.len() != n {
            return Err(self.err(key, format!("expected {what}, got {} values", a.len())));
        }
        a.iter()
            .enumerate()
            .map(|(i, x)| self.value_quantity(&format!("{key}[{i}]"), x, kind))
            .collect::<Res<Vec<f64>>>()
            .map(Some)
    }

    /// A required vector of quantities.
    pub fn vector(&self, key: &str, kind: Kind, n: usize) -> Res<Vec<f64>> {
        self.opt_vector(key, kind, n)?.ok_or_else(|| {
            self.missing(
                key,
                &format!("an array of {n} values, each {}", kind.describe()),
            )
        })
    }

    /// An optional string.
    pub fn opt_str(&self, key: &str) -> Res<Option<&'a str>> {
        match self.t.get(key) {
            None => Ok(None),
            Some(toml::Value::String(s)) => Ok(Some(s.as_str())),
            Some(v) => Err(self.err(key, format!("expected a string, got {}", type_name(v)))),
        }
    }

    /// A required string.
    pub fn str(&self, key: &str) -> Res<&'a str> {
        self.opt_str(key)?
            .ok_or_else(|| self.missing(key, "a string"))
    }

    /// An optional string that must be one of `choices`.
    pub fn opt_choice(&self, key: &str, choices: &[&str]) -> Res<Option<&'a str>> {
        match self.opt_str(key)? {
            None => Ok(None),
            Some(s) if choices.contains(&s) => Ok(Some(s)),
            Some(s) => Err(self.err(
                key,
                format!(
                    "expected one of {}, got \"{s}\"",
                    choices
                        .iter()
                        .map(|c| format!("\"{c}\""))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            )),
        }
    }

    /// An optional boolean.
    pub fn opt_bool(&self, key: &str) -> Res<Option<bool>> {
        match self.t.get(key) {
            None => Ok(None),
            Some(toml::Value::Boolean(b)) => Ok(Some(*b)),
            Some(v) => Err(self.err(key, format!("expected true or false, got {}", type_name(v)))),
        }
    }

    /// An optional non-negative integer.
    pub fn opt_u64(&self, key: &str) -> Res<Option<u64>> {
        match self.t.get(key) {
            None => Ok(None),
            Some(toml::Value::Integer(i)) if *i >= 0 => Ok(Some(*i as u64)),
            Some(v) => Err(self.err(
                key,
                format!("expected a non-negative integer, got {}", show(v)),
            )),
        }
    }

    /// An optional list of strings, each one of `choices` (if given).
    pub fn opt_str_list(&self, key: &str, choices: Option<&[&str]>) -> Res<Option<Vec<String>>> {
        let Some(v) = self.t.get(key) else {
            return Ok(None);
        };
        let toml::Value::Array(a) = v else {
            return Err(self.err(
                key,
                format!("expected an array of strings, got {}", type_name(v)),
            ));
        };
        let mut out = Vec::new();
        for (i, x) in a.iter().enumerate() {
            let k = format!("{key}[{i}]");
            let toml::Value::String(s) = x else {
                return Err(self.err(&k, format!("expected a string, got {}", type_name(x))));
            };
            if let Some(c) = choices {
                if !c.contains(&s.as_str()) {
                    return Err(
                        self.err(&k, format!("expected one of {}, got \"{s}\"", c.join(", ")))
                    );
                }
            }
            out.push(s.clone());
        }
        Ok(Some(out))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(src: &str) -> toml::Table {
        src.parse().unwrap()
    }

    #[test]
    fn unknown_key_suggests_the_nearest() {
        let t = table("velocty = \"1 m/s\"");
        let r = Table::root("f.toml", &t);
        let e = r.allow(&["velocity", "material"]).unwrap_err().to_string();
        assert_eq!(e, "f.toml: velocty: unknown key (did you mean `velocity`?)");
    }

    #[test]
    fn quantities_report_key_and_expectation() {
        let t = table("[body.p]\nv = 500\nr = \"-1 um\"\nw = [\"1 m/s\", 2]");
        let root = Table::root("f.toml", &t);
        let b = root.table("body").unwrap().table("p").unwrap();
        let e = b.quantity("v", Kind::Velocity).unwrap_err().to_string();
        assert_eq!(
            e,
            "f.toml: body.p.v: expected a velocity like \"500 m/s\", got 500 (the unit is missing)"
        );
        let e = b.positive("r", Kind::Length).unwrap_err().to_string();
        assert!(e.starts_with("f.toml: body.p.r: must be positive"), "{e}");
        let e = b.vector("w", Kind::Velocity, 2).unwrap_err().to_string();
        assert!(
            e.starts_with("f.toml: body.p.w[1]: expected a velocity"),
            "{e}"
        );
        let e = b.vector("w", Kind::Velocity, 3).unwrap_err().to_string();
        assert!(e.contains("got 2 values"), "{e}");
    }
}
