//! Errors a user sees: one line naming the file, line, column and key where they apply.

use std::fmt;
use std::path::{Path, PathBuf};

/// A bad sweep file (or bad command-line input), located as precisely as possible.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct InputError {
    /// The file at fault.
    pub file: PathBuf,
    /// 1-based line and column, where known.
    pub position: Option<(usize, usize)>,
    /// The dotted key at fault (`rotor.radius_m`), where one applies.
    pub key: Option<String>,
    /// What is wrong, phrased for the user.
    pub message: String,
}

impl InputError {
    /// An error about the whole file.
    pub fn file(file: &Path, message: impl Into<String>) -> Self {
        InputError { file: file.to_path_buf(), position: None, key: None, message: message.into() }
    }

    /// An error at a byte offset of `text`, about `key` (if any).
    pub fn at(file: &Path, text: &str, offset: usize, key: Option<&str>, message: impl Into<String>) -> Self {
        InputError {
            file: file.to_path_buf(),
            position: Some(line_column(text, offset)),
            key: key.map(str::to_string),
            message: message.into(),
        }
    }
}

/// 1-based line and column (in characters) of byte `offset` in `text`.
pub fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    (line, before[line_start..].chars().count() + 1)
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file.display())?;
        if let Some((line, col)) = self.position {
            write!(f, ":{line}:{col}")?;
        }
        if let Some(key) = &self.key {
            write!(f, ": key `{key}`")?;
        }
        // Keep it to one line whatever the message holds.
        write!(f, ": {}", self.message.replace('\n', " "))
    }
}

impl std::error::Error for InputError {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn positions_are_one_based() {
        let t = "a = 1\nbb = 2\n";
        assert_eq!(line_column(t, 0), (1, 1));
        assert_eq!(line_column(t, 6), (2, 1));
        assert_eq!(line_column(t, 9), (2, 4));
    }

    #[test]
    fn display_is_one_line() {
        let e = InputError::at(Path::new("s.toml"), "x\ny", 2, Some("rotor.blades"), "must be\n>= 1");
        assert_eq!(e.to_string(), "s.toml:2:1: key `rotor.blades`: must be >= 1");
    }
}
