//! Reading the files a user hands the program (models, scripts, settings) by the rules of SPEC.md section 13:
//! only regular files, at most [`MAX_TEXT_BYTES`], UTF-8 with the line of the first bad byte named. A FIFO
//! would block, `/dev/zero` would grow without end, a directory or a dangling link deserves its own words.
//!
//! With `catalog`, `prefs` and `script`, this is where the library touches the file system.

use std::fmt;
use std::io::Read;
use std::path::{Path, PathBuf};

/// The largest text file read, bytes.
pub const MAX_TEXT_BYTES: u64 = 16 << 20;

/// Why a file could not be read as text.
#[derive(Debug, Clone, PartialEq)]
pub struct FileError {
    /// The file.
    pub path: PathBuf,
    /// The line, when the problem has one (a byte that is not UTF-8).
    pub line: Option<usize>,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for FileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(l) => write!(f, "{}:{l}: {}", self.path.display(), self.message),
            None => write!(f, "{}: {}", self.path.display(), self.message),
        }
    }
}

impl std::error::Error for FileError {}

/// What kind of thing is at `path`, in words, when it is not a regular file (`None` when it is one).
pub fn not_a_regular_file(path: &Path) -> Option<String> {
    match std::fs::symlink_metadata(path) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Some("no such file".into()),
        Err(e) => Some(format!("cannot read: {e}")),
        Ok(m) if m.file_type().is_symlink() => match std::fs::metadata(path) {
            Err(_) => Some(format!(
                "a symbolic link to {}, which does not exist",
                std::fs::read_link(path).map_or_else(|_| "?".into(), |t| t.display().to_string())
            )),
            Ok(t) if t.is_file() => None,
            Ok(t) => Some(format!("a symbolic link to {}", kind(&t))),
        },
        Ok(m) if m.is_file() => None,
        Ok(m) => Some(kind(&m)),
    }
}

fn kind(m: &std::fs::Metadata) -> String {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        let t = m.file_type();
        if t.is_fifo() {
            return "a named pipe (FIFO), not a regular file".into();
        }
        if t.is_char_device() || t.is_block_device() {
            return "a device, not a regular file".into();
        }
        if t.is_socket() {
            return "a socket, not a regular file".into();
        }
    }
    if m.is_dir() { "a directory, not a file".into() } else { "not a regular file".into() }
}

/// Reads a regular file of at most [`MAX_TEXT_BYTES`] as UTF-8 text (a BOM is kept for the caller).
pub fn read_text(path: &Path) -> Result<String, FileError> {
    let fail = |line: Option<usize>, message: String| FileError { path: path.to_path_buf(), line, message };
    if let Some(why) = not_a_regular_file(path) {
        return Err(fail(None, why));
    }
    let file = std::fs::File::open(path).map_err(|e| fail(None, format!("cannot read: {e}")))?;
    let mut bytes = Vec::new();
    file.take(MAX_TEXT_BYTES + 1).read_to_end(&mut bytes).map_err(|e| fail(None, format!("cannot read: {e}")))?;
    if bytes.len() as u64 > MAX_TEXT_BYTES {
        return Err(fail(None, format!("larger than {} MB: not a file this program reads", MAX_TEXT_BYTES >> 20)));
    }
    String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        let bytes = e.as_bytes();
        let line = bytes[..at].iter().filter(|&&b| b == b'\n').count() + 1;
        fail(Some(line), format!("byte {:#04x} is not UTF-8 text (save the file as UTF-8)", bytes[at]))
    })
}

/// Writes `bytes` to the first of `names` that does not exist yet, with an exclusive create: never over an
/// existing file and never through a symbolic link (a link is an existing name). `Ok(None)` when every name
/// is taken; on a failure, the file it was writing and why. Dumps and the copy of a bad settings file use it.
pub fn write_first_free(
    names: impl IntoIterator<Item = PathBuf>,
    bytes: &[u8],
) -> Result<Option<PathBuf>, (PathBuf, std::io::Error)> {
    use std::io::Write;
    for path in names {
        match std::fs::OpenOptions::new().write(true).create_new(true).open(&path) {
            Ok(mut file) => return file.write_all(bytes).map(|()| Some(path.clone())).map_err(|e| (path, e)),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err((path, e)),
        }
    }
    Ok(None)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_regular_files_of_a_sane_size_are_read() {
        let dir = std::env::temp_dir().join(format!("javelin-files-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        assert!(read_text(&dir).unwrap_err().message.contains("a directory"));
        assert!(read_text(&dir.join("none")).unwrap_err().message.contains("no such file"));
        #[cfg(unix)]
        {
            let link = dir.join("dangling");
            let _ = std::fs::remove_file(&link);
            std::os::unix::fs::symlink(dir.join("gone"), &link).unwrap();
            assert!(read_text(&link).unwrap_err().message.contains("does not exist"));
            assert!(read_text(Path::new("/dev/zero")).unwrap_err().message.contains("a device"));
        }
        let bad = dir.join("latin1.txt");
        std::fs::write(&bad, b"ok\nstill ok\nl\xe9g\xe8re\n").unwrap();
        let e = read_text(&bad).unwrap_err();
        assert_eq!(e.line, Some(3), "{e}");
        assert!(e.to_string().contains("latin1.txt:3: byte 0xe9 is not UTF-8"), "{e}");
        std::fs::remove_dir_all(&dir).ok();
    }
}
