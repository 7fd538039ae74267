//! Scene files (TOML): units at the edge, a typed schema per kind of run, and errors that name the
//! file, the key path and what was expected. Every key is documented in `cases/README.md`.

pub mod bezier;
pub mod deps;
pub mod elongated;
pub mod irregular;
pub mod md;
pub mod potential;
pub mod reader;
pub mod shape;
pub mod size;
pub mod sph;
pub mod units;

pub use reader::SceneError;

/// Which engine a scene is for: top-level `kind = "sph"` (the default) or `"md"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SceneKind {
    Sph,
    Md,
}

/// Read the top-level `kind` of a scene text without interpreting the rest.
pub fn scene_kind(file: &str, text: &str) -> Result<SceneKind, SceneError> {
    let t = parse_toml(file, text)?;
    match t.get("kind") {
        None => Ok(SceneKind::Sph),
        Some(toml::Value::String(s)) if s == "sph" => Ok(SceneKind::Sph),
        Some(toml::Value::String(s)) if s == "md" => Ok(SceneKind::Md),
        Some(v) => Err(SceneError {
            file: file.to_string(),
            key: "kind".into(),
            message: format!("expected \"sph\" or \"md\", got {v}"),
        }),
    }
}

/// Parse TOML text, turning a syntax error into a one-line message with its line and column.
pub fn parse_toml(file: &str, text: &str) -> Result<toml::Table, SceneError> {
    text.parse::<toml::Table>().map_err(|e| {
        let (line, col) = match e.span() {
            Some(sp) => {
                let before = &text[..sp.start.min(text.len())];
                let line = before.matches('\n').count() + 1;
                let col = before.len() - before.rfind('\n').map(|i| i + 1).unwrap_or(0) + 1;
                (line, col)
            }
            None => (0, 0),
        };
        SceneError {
            file: format!("{file}:{line}:{col}"),
            key: String::new(),
            message: format!(
                "TOML syntax error: {}",
                e.message().trim().replace('\n', " ")
            ),
        }
    })
}

/// Apply `key.path=value` overrides (value in TOML syntax; a bare word is taken as a string) to a
/// parsed scene.
pub fn apply_overrides(
    file: &str,
    table: &mut toml::Table,
    overrides: &[String],
) -> Result<(), SceneError> {
    for o in overrides {
        let err = |key: &str, m: &str| SceneError {
            file: format!("{file} (--set {o})"),
            key: key.to_string(),
            message: m.to_string(),
        };
        let Some((path, val)) = o.split_once('=') else {
            return Err(err("", "expected KEY.PATH=VALUE"));
        };
        let path = path.trim();
        let val = val.trim();
        let value = match format!("v = {val}").parse::<toml::Table>() {
            Ok(mut t) => t.remove("v").unwrap_or(toml::Value::String(val.into())),
            Err(_) => toml::Value::String(val.into()),
        };
        let keys: Vec<&str> = path.split('.').collect();
        if keys.iter().any(|k| k.is_empty()) {
            return Err(err(path, "empty key in the path"));
        }
        let mut cur = &mut *table;
        for (i, k) in keys.iter().enumerate() {
            if i + 1 == keys.len() {
                cur.insert(k.to_string(), value.clone());
                break;
            }
            let entry = cur
                .entry(k.to_string())
                .or_insert_with(|| toml::Value::Table(toml::Table::new()));
            match entry {
                toml::Value::Table(t) => cur = t,
                _ => return Err(err(&keys[..=i].join("."), "is not a table")),
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn overrides_set_nested_keys() {
        let mut t = parse_toml("s.toml", "[body.p]\nvelocity = [\"0 m/s\"]\n").unwrap();
        apply_overrides(
            "s.toml",
            &mut t,
            &[
                "body.p.velocity=[\"1 m/s\"]".into(),
                "solver.spacing=2 um".into(),
            ],
        )
        .unwrap();
        assert_eq!(t["body"]["p"]["velocity"][0].as_str(), Some("1 m/s"));
        assert_eq!(t["solver"]["spacing"].as_str(), Some("2 um"));
        let e = apply_overrides("s.toml", &mut t, &["body.p.velocity.x=1".into()]).unwrap_err();
        assert!(
            e.to_string().contains("body.p.velocity: is not a table"),
            "{e}"
        );
    }

    #[test]
    fn syntax_errors_give_line_and_column() {
        let e = parse_toml("s.toml", "a = 1\nb = = 2\n")
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("s.toml:2:"), "{e}");
        assert_eq!(e.lines().count(), 1);
    }
}
