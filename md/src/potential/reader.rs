//! Line-aware number reader shared by the EAM file readers: values are read as LAMMPS 2021's
//! `TextFileReader::next_dvector` reads them (whole lines, as many values per line as there are;
//! values left on a line after an array is complete are ignored), and every error names the file,
//! the line and what was expected.

use crate::error::{Error, Result};
use std::path::{Path, PathBuf};

pub(crate) struct Reader {
    file: PathBuf,
    lines: Vec<String>,
    /// Index of the next unread line (0-based).
    next: usize,
}

impl Reader {
    pub fn open(path: &Path) -> Result<Self> {
        let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
        let text = String::from_utf8_lossy(&bytes);
        Ok(Reader {
            file: path.to_path_buf(),
            lines: text.lines().map(str::to_string).collect(),
            next: 0,
        })
    }

    pub fn path(&self) -> &Path {
        &self.file
    }

    /// The next line and its 1-based number; error if the file ends (`what` says what was expected).
    pub fn line(&mut self, what: &str) -> Result<(usize, String)> {
        if self.next >= self.lines.len() {
            return Err(Error::file(
                &self.file,
                format!("file ends after line {}: expected {what}", self.lines.len()),
            ));
        }
        let l = self.lines[self.next].clone();
        self.next += 1;
        Ok((self.next, l))
    }

    /// Parse a token as f64 with an error naming the line.
    pub fn real(&self, line: usize, tok: Option<&str>, what: &str) -> Result<f64> {
        match tok {
            None => Err(Error::parse(
                &self.file,
                line,
                format!("expected {what}, found end of line"),
            )),
            Some(t) => parse_real(t).ok_or_else(|| {
                Error::parse(
                    &self.file,
                    line,
                    format!("expected {what} (a number), found '{t}'"),
                )
            }),
        }
    }

    /// Parse a token as a positive integer with an error naming the line.
    pub fn count(&self, line: usize, tok: Option<&str>, what: &str) -> Result<usize> {
        match tok {
            None => Err(Error::parse(
                &self.file,
                line,
                format!("expected {what}, found end of line"),
            )),
            Some(t) => match t.parse::<i64>() {
                Ok(v) if v > 0 => Ok(v as usize),
                _ => Err(Error::parse(
                    &self.file,
                    line,
                    format!("expected {what} (a positive integer), found '{t}'"),
                )),
            },
        }
    }

    /// Read `n` numbers spread over the following lines (see the module doc).
    pub fn values(&mut self, n: usize, what: &str) -> Result<Vec<f64>> {
        // a count from the file's header is not trusted for the allocation: the vector grows
        // with the values actually read, so a header asking for 1e15 values fails at the end of
        // the file, not in the allocator
        let mut out = Vec::with_capacity(n.min(crate::io::PREALLOCATE_MAX));
        while out.len() < n {
            let have = out.len();
            let (ln, l) = self.line(&format!("{n} values of {what}, got {have}"))?;
            for t in l.split_whitespace() {
                if out.len() == n {
                    break;
                }
                let v = parse_real(t).ok_or_else(|| {
                    Error::parse(
                        &self.file,
                        ln,
                        format!(
                            "expected value {} of {n} of {what} (a number), found '{t}'",
                            out.len() + 1
                        ),
                    )
                })?;
                out.push(v);
            }
        }
        Ok(out)
    }
}

/// Parse a number as C's strtod would for the files LAMMPS ships (also Fortran `D` exponents).
pub(crate) fn parse_real(t: &str) -> Option<f64> {
    t.parse::<f64>()
        .ok()
        .or_else(|| t.replace(['D', 'd'], "e").parse().ok())
        .filter(|v: &f64| v.is_finite())
}
