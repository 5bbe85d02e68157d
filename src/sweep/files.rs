//! Reading the files a sweep names (the sweep file, its polar and blade tables): what
//! they are (a folder, a FIFO, missing), how large, their text, told in one line, and the
//! records of the CSV ones.

use ::csv::{ReaderBuilder, StringRecord, Trim};
use sha2::{Digest, Sha256};
use std::io::Read;
use std::path::Path;

/// Largest sweep file read [bytes].
pub const MAX_SWEEP_BYTES: u64 = 16 << 20;
/// Largest polar table read [bytes].
pub const MAX_TABLE_BYTES: u64 = 64 << 20;

/// What is wrong with `path` as a file to read, when something is: missing, a folder, a
/// FIFO, socket or device (`pipes`: a FIFO or pipe is read, as the sweep file may be).
fn kind_problem(path: &Path, pipes: bool) -> Option<String> {
    use std::os::unix::fs::FileTypeExt;
    let meta = match std::fs::metadata(path) {
        Ok(m) => m,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Some("no such file".into()),
        Err(e) => return Some(e.to_string()),
    };
    let t = meta.file_type();
    if t.is_file() || (pipes && t.is_fifo()) {
        None
    } else if t.is_dir() {
        Some("it is a folder, not a file".into())
    } else if t.is_fifo() {
        Some("it is a FIFO (named pipe), not a regular file".into())
    } else if t.is_socket() {
        Some("it is a socket, not a regular file".into())
    } else {
        Some("it is a device, not a regular file".into())
    }
}

/// Reads `path`, refusing more than `limit` bytes (`pipes`: a FIFO is read as well).
/// Errors are phrased for the user, without the path (the caller names it).
pub fn read_limited(path: &Path, limit: u64, pipes: bool) -> Result<Vec<u8>, String> {
    if let Some(problem) = kind_problem(path, pipes) {
        return Err(problem);
    }
    let file = std::fs::File::open(path).map_err(|e| e.to_string())?;
    let mut bytes = Vec::new();
    file.take(limit + 1).read_to_end(&mut bytes).map_err(|e| e.to_string())?;
    if bytes.len() as u64 > limit {
        return Err(if limit >= 1 << 20 {
            format!("larger than {} MiB", limit >> 20)
        } else {
            format!("larger than {limit} bytes")
        });
    }
    Ok(bytes)
}

/// The UTF-8 text of `bytes`, without a leading byte-order mark.
pub fn text(bytes: Vec<u8>) -> Option<String> {
    let mut t = String::from_utf8(bytes).ok()?;
    if t.starts_with('\u{feff}') {
        t.drain(..'\u{feff}'.len_utf8());
    }
    Some(t)
}

/// Re-reads a file the sweep read (`what`: "sweep file", "polar table") and checks that
/// it is unchanged since (SHA-256 `sha256`): what an output folder copies.
pub fn reread(path: &Path, sha256: &str, what: &str) -> anyhow::Result<Vec<u8>> {
    let bytes =
        std::fs::read(path).map_err(|e| anyhow::anyhow!("re-reading the {what} {}: {e}", path.display()))?;
    if sha256_hex(&bytes) != sha256 {
        anyhow::bail!("{}: the {what} changed during the run", path.display());
    }
    Ok(bytes)
}

/// SHA-256 of `bytes`, hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes).iter().map(|b| format!("{b:02x}")).collect()
}

/// The non-empty CSV records of `text` (read with the `csv` crate: `#` lines are comments,
/// fields trimmed, rows of any length), each with its 1-based line; an error gives its
/// line and what is wrong.
pub fn csv_records(text: &str) -> Result<Vec<(usize, StringRecord)>, (usize, String)> {
    let mut rdr = ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .comment(Some(b'#'))
        .trim(Trim::All)
        .from_reader(text.as_bytes());
    let line = |p: Option<&::csv::Position>| p.map_or(1, |p| p.line() as usize);
    let mut out = Vec::new();
    for rec in rdr.records() {
        let rec = rec.map_err(|e| (line(e.position()), format!("not CSV: {e}")))?;
        if !rec.iter().all(str::is_empty) {
            out.push((line(rec.position()), rec));
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn folders_fifos_and_missing_files_are_named() {
        let dir = std::env::temp_dir().join(format!("rotorsweep-files-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        assert_eq!(read_limited(&dir, 10, false).unwrap_err(), "it is a folder, not a file");
        assert_eq!(read_limited(&dir.join("nope"), 10, false).unwrap_err(), "no such file");
        let fifo = dir.join("fifo");
        let made = std::process::Command::new("mkfifo").arg(&fifo).status().unwrap();
        assert!(made.success());
        assert!(read_limited(&fifo, 10, false).unwrap_err().contains("FIFO"));
        let big = dir.join("big");
        std::fs::write(&big, vec![b'x'; 11]).unwrap();
        assert!(read_limited(&big, 10, false).unwrap_err().starts_with("larger than"));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_byte_order_mark_is_dropped() {
        assert_eq!(text(b"\xef\xbb\xbfalpha".to_vec()).as_deref(), Some("alpha"));
        assert_eq!(text(b"\xff".to_vec()), None);
    }
}
