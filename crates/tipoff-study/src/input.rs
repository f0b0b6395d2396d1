//! Input files read within bounds: the one reader of study, parameter and motor files.
//!
//! Only a regular file is read (a symlink is followed to what it names): a FIFO would block
//! the reader forever, `/dev/zero` or `/dev/urandom` never end, a directory has no text. The
//! type is checked before the file is opened, so a FIFO is refused without opening it (an
//! open of a FIFO waits for a writer), and again on the opened file. The file is read to at
//! most its cap plus one byte, so a file that grows while it is read is refused as well: the
//! memory a read takes is bounded by the cap whatever the file is.
//!
//! The refusals are [`std::io::Error`]s of kind `InvalidInput` carrying an [`InputError`]
//! (its numbers, for a caller that downcasts), so every caller's "cannot read FILE" error
//! names the rule.
//!
//! What remains: a path swapped for a FIFO between the check and the open still blocks the
//! open (closing that race needs a non-blocking open, outside the standard library).

use std::fs::File;
use std::io::{self, Read};
use std::path::Path;

/// The largest study or parameter file read (bytes): 8 MiB, five hundred times the largest
/// shipped study, room for an explicit `values` array of 200 000 numbers of 17 digits
/// (the most points one process launches), and a bound on what parsing costs: the TOML of
/// a 10 MB `values` array takes ~0.5 GB and ~3 s to parse (measured, issue 23), so 8 MiB
/// keeps a study file's parse under ~0.4 GB whatever it holds.
pub const MAX_STUDY_BYTES: u64 = 8 << 20;

/// Why a file is not read.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum InputError {
    /// Not a regular file.
    #[error("not a regular file ({kind}): only regular files are read")]
    NotRegular {
        /// What it is (`a FIFO`, `a character device`, `a directory`, ...).
        kind: &'static str,
    },
    /// Larger than the cap.
    #[error("{size} bytes, above the cap of {max} bytes for this file")]
    TooLarge {
        /// The size found (bytes; for a file that grew while read, the cap plus one).
        size: u64,
        /// The cap (bytes).
        max: u64,
    },
}

impl From<InputError> for io::Error {
    fn from(e: InputError) -> Self {
        io::Error::new(io::ErrorKind::InvalidInput, e)
    }
}

/// What a file type is, for [`InputError::NotRegular`]; `None` for a regular file.
fn not_regular(t: std::fs::FileType) -> Option<&'static str> {
    if t.is_file() {
        return None;
    }
    if t.is_dir() {
        return Some("a directory");
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return Some("a FIFO");
        }
        if t.is_char_device() {
            return Some("a character device");
        }
        if t.is_block_device() {
            return Some("a block device");
        }
        if t.is_socket() {
            return Some("a socket");
        }
    }
    Some("not a file")
}

/// The bytes of the regular file at `path` (symlinks followed), at most `max` of them.
///
/// # Errors
///
/// The I/O error of a missing or unreadable file; [`InputError`] (as an `InvalidInput`
/// I/O error) for a file that is not regular or holds more than `max` bytes.
pub fn read_bytes(path: &Path, max: u64) -> io::Result<Vec<u8>> {
    if let Some(kind) = not_regular(std::fs::metadata(path)?.file_type()) {
        return Err(InputError::NotRegular { kind }.into());
    }
    let file = File::open(path)?;
    let meta = file.metadata()?;
    if let Some(kind) = not_regular(meta.file_type()) {
        return Err(InputError::NotRegular { kind }.into());
    }
    if meta.len() > max {
        return Err(InputError::TooLarge {
            size: meta.len(),
            max,
        }
        .into());
    }
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    file.take(max + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > max {
        return Err(InputError::TooLarge {
            size: bytes.len() as u64,
            max,
        }
        .into());
    }
    Ok(bytes)
}

/// The UTF-8 text of the regular file at `path`, at most `max` bytes ([`read_bytes`]).
///
/// # Errors
///
/// As [`read_bytes`], and `InvalidData` for text that is not UTF-8.
pub fn read_text(path: &Path, max: u64) -> io::Result<String> {
    String::from_utf8(read_bytes(path, max)?)
        .map_err(|e| io::Error::new(io::ErrorKind::InvalidData, e))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reason(e: io::Error) -> InputError {
        assert_eq!(e.kind(), io::ErrorKind::InvalidInput, "{e}");
        e.into_inner()
            .and_then(|e| e.downcast::<InputError>().ok())
            .map(|b| *b)
            .expect("an InputError")
    }

    #[test]
    fn regular_files_within_the_cap_only() {
        let dir = tempfile::TempDir::new().unwrap();
        let f = dir.path().join("a.toml");
        std::fs::write(&f, "x = 1\n").unwrap();
        assert_eq!(read_text(&f, 6).unwrap(), "x = 1\n");
        // 6 bytes against a cap of 5.
        assert_eq!(
            reason(read_text(&f, 5).unwrap_err()),
            InputError::TooLarge { size: 6, max: 5 }
        );
        assert_eq!(
            reason(read_text(dir.path(), 100).unwrap_err()),
            InputError::NotRegular {
                kind: "a directory"
            }
        );
        assert_eq!(
            read_text(&dir.path().join("none"), 100).unwrap_err().kind(),
            io::ErrorKind::NotFound
        );
    }

    #[cfg(unix)]
    #[test]
    fn devices_behind_symlinks_are_refused() {
        let dir = tempfile::TempDir::new().unwrap();
        let link = dir.path().join("zero.eng");
        std::os::unix::fs::symlink("/dev/zero", &link).unwrap();
        assert_eq!(
            reason(read_bytes(&link, 1 << 20).unwrap_err()),
            InputError::NotRegular {
                kind: "a character device"
            }
        );
    }
}
