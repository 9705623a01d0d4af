//! Reading the files a user hands the program (models, scripts, settings) by the rules of docs/bad-input.md:
//! only regular files, at most [`MAX_TEXT_BYTES`], UTF-8 with the line of the first bad byte named. A FIFO
//! would block, `/dev/zero` would grow without end, a directory or a dangling link deserves its own words.
//!
//! And the one writer of every file the program writes ([`write_file`]): never through a symbolic link,
//! never over an existing file unless asked, never half a result (a temporary file in the same folder, then
//! renamed into place).
//!
//! With `catalog`, `prefs` and `headless`, this is where the library touches the file system.

use std::fmt;
use std::io::Read;
use std::path::{Path, PathBuf};

/// The largest text file read, bytes.
pub const MAX_TEXT_BYTES: u64 = 16 << 20;

/// Why a file could not be read as text: the file, the line when the problem has one, and what is wrong (its
/// details as data; the words are made once, by `Display`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FileError {
    /// The file.
    pub path: PathBuf,
    /// The line, when the problem has one (a byte that is not UTF-8).
    pub line: Option<usize>,
    /// What is wrong (for a program, and for tests to match).
    pub kind: FileProblem,
}

/// The kinds of [`FileError`], each with its details (docs/bad-input.md).
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub enum FileProblem {
    /// Nothing is there, or a symbolic link leads nowhere (to nothing, or round in a loop).
    Missing {
        /// The link's target as the link reads, when the name is a link that cannot be followed.
        link_to: Option<PathBuf>,
    },
    /// Something other than a regular file: a folder, a device, a FIFO, a socket, itself or at the end of a
    /// symbolic link.
    NotRegular {
        /// What is there.
        thing: Thing,
        /// Whether the name is a symbolic link to it.
        through_link: bool,
    },
    /// Larger than the reader takes ([`MAX_TEXT_BYTES`] for text).
    TooLarge {
        /// The most the reader takes, bytes.
        most_bytes: u64,
        /// What the reader reads, in a word with its article ("a file", "a track").
        what: &'static str,
    },
    /// A byte that is not UTF-8 (the error's line is where).
    NotUtf8 {
        /// The byte.
        byte: u8,
    },
    /// The system refused to read it (permissions, ...).
    Unreadable(IoCause),
}

/// What is at a name instead of a regular file (or a folder).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Thing {
    /// A folder.
    Folder,
    /// A named pipe (FIFO).
    Fifo,
    /// A character or block device.
    Device,
    /// A socket.
    Socket,
    /// Anything else that is not a regular file.
    Other,
}

/// Why the system refused, as data: its [`std::io::ErrorKind`], and the system's own error number when it
/// gave one (its words are the system's: "Permission denied (os error 13)").
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct IoCause {
    /// The kind of error.
    pub kind: std::io::ErrorKind,
    /// The system's error number, when the error came from the system.
    pub os_code: Option<i32>,
}

impl From<&std::io::Error> for IoCause {
    fn from(e: &std::io::Error) -> IoCause {
        IoCause { kind: e.kind(), os_code: e.raw_os_error() }
    }
}

impl fmt::Display for IoCause {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.os_code {
            Some(code) => std::io::Error::from_raw_os_error(code).fmt(f),
            None => self.kind.fmt(f),
        }
    }
}

impl Thing {
    fn of(m: &std::fs::Metadata) -> Thing {
        #[cfg(unix)]
        {
            use std::os::unix::fs::FileTypeExt;
            let t = m.file_type();
            if t.is_fifo() {
                return Thing::Fifo;
            }
            if t.is_char_device() || t.is_block_device() {
                return Thing::Device;
            }
            if t.is_socket() {
                return Thing::Socket;
            }
        }
        if m.is_dir() { Thing::Folder } else { Thing::Other }
    }
}

impl fmt::Display for Thing {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Thing::Fifo => "a named pipe (FIFO), not a regular file",
            Thing::Device => "a device, not a regular file",
            Thing::Socket => "a socket, not a regular file",
            Thing::Folder => "a directory, not a file",
            Thing::Other => "not a regular file",
        })
    }
}

impl fmt::Display for FileProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FileProblem::Missing { link_to: None } => f.write_str("no such file"),
            FileProblem::Missing { link_to: Some(target) } => {
                write!(f, "a symbolic link to {}, which does not exist", target.display())
            }
            FileProblem::NotRegular { thing, through_link: false } => thing.fmt(f),
            FileProblem::NotRegular { thing, through_link: true } => write!(f, "a symbolic link to {thing}"),
            FileProblem::TooLarge { most_bytes, what } => {
                write!(f, "larger than {} MB: not {what} this program reads", most_bytes >> 20)
            }
            FileProblem::NotUtf8 { byte } => write!(f, "byte {byte:#04x} is not UTF-8 text (save the file as UTF-8)"),
            FileProblem::Unreadable(cause) => write!(f, "cannot read: {cause}"),
        }
    }
}

impl fmt::Display for FileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(l) => write!(f, "{}:{l}: {}", self.path.display(), self.kind),
            None => write!(f, "{}: {}", self.path.display(), self.kind),
        }
    }
}

impl std::error::Error for FileError {}

impl FileError {
    /// A problem of the whole file (no line).
    pub fn new(path: &Path, kind: FileProblem) -> FileError {
        FileError { path: path.to_path_buf(), line: None, kind }
    }
}

/// What kind of thing is at `path`, in words, when it is not a regular file (`None` when it is one).
pub fn not_a_regular_file(path: &Path) -> Option<String> {
    regular_file_problem(path).map(|p| p.to_string())
}

/// What is at `path` when it is not a regular file or a link to one (`None` when it is one).
pub fn regular_file_problem(path: &Path) -> Option<FileProblem> {
    match std::fs::symlink_metadata(path) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Some(FileProblem::Missing { link_to: None }),
        Err(e) => Some(FileProblem::Unreadable(IoCause::from(&e))),
        Ok(m) if m.file_type().is_symlink() => match std::fs::metadata(path) {
            Err(_) => Some(FileProblem::Missing { link_to: std::fs::read_link(path).ok() }),
            Ok(t) if t.is_file() => None,
            Ok(t) => Some(FileProblem::NotRegular { thing: Thing::of(&t), through_link: true }),
        },
        Ok(m) if m.is_file() => None,
        Ok(m) => Some(FileProblem::NotRegular { thing: Thing::of(&m), through_link: false }),
    }
}

/// What is at `path`, in words, when it is not a folder that can be listed (`None` when it is one): no such
/// folder, a file, a link that leads nowhere or round in a loop.
pub fn not_a_folder(path: &Path) -> Option<String> {
    let link = std::fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_symlink());
    match std::fs::metadata(path) {
        Ok(m) if m.is_dir() => std::fs::read_dir(path).err().map(|e| format!("cannot be read: {e}")),
        Ok(m) if m.is_file() => Some("a file, not a folder".into()),
        Ok(m) => Some(kind(&m)),
        Err(e) if link && e.kind() == std::io::ErrorKind::NotFound => Some(format!(
            "a symbolic link to {}, which does not exist",
            std::fs::read_link(path).map_or_else(|_| "?".into(), |t| t.display().to_string())
        )),
        Err(e) if link => Some(format!("a symbolic link that cannot be followed ({e})")),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Some("no such folder".into()),
        Err(e) => Some(format!("cannot be read: {e}")),
    }
}

/// Whether `path` is a regular file or a link to one.
pub fn is_file(path: &Path) -> bool {
    path.is_file()
}

/// Whether anything is at `path`, following links (a link that leads nowhere is nothing).
pub fn exists(path: &Path) -> bool {
    path.exists()
}

fn kind(m: &std::fs::Metadata) -> String {
    Thing::of(m).to_string()
}

/// Reads at most `most_bytes` of a regular file (`what` says what it is to the user: "a track"), or says why
/// not.
pub fn read_bytes_at_most(path: &Path, most_bytes: u64, what: &'static str) -> Result<Vec<u8>, FileError> {
    let fail = |kind: FileProblem| FileError::new(path, kind);
    if let Some(kind) = regular_file_problem(path) {
        return Err(fail(kind));
    }
    let unreadable = |e: std::io::Error| fail(FileProblem::Unreadable(IoCause::from(&e)));
    let file = std::fs::File::open(path).map_err(unreadable)?;
    let mut bytes = Vec::new();
    file.take(most_bytes + 1).read_to_end(&mut bytes).map_err(unreadable)?;
    if bytes.len() as u64 > most_bytes {
        return Err(fail(FileProblem::TooLarge { most_bytes, what }));
    }
    Ok(bytes)
}

/// Reads a regular file of at most [`MAX_TEXT_BYTES`] as UTF-8 text (a BOM is kept for the caller).
pub fn read_text(path: &Path) -> Result<String, FileError> {
    let bytes = read_bytes_at_most(path, MAX_TEXT_BYTES, "a file")?;
    String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        let bytes = e.as_bytes();
        let line = bytes[..at].iter().filter(|&&b| b == b'\n').count() + 1;
        FileError { path: path.to_path_buf(), line: Some(line), kind: FileProblem::NotUtf8 { byte: bytes[at] } }
    })
}

/// Whether a file the program writes may replace one that is there.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Overwrite {
    /// Never (the default of every output: a report, a dump, a corrected table).
    Never,
    /// Yes: the user asked (`--force`), or the file is the program's own (the settings).
    Allowed,
}

/// Why a file was not written. Nothing is left behind: no temporary file, no half a result.
#[derive(Debug)]
pub enum WriteError {
    /// The path is a symbolic link: the program writes only real files.
    Symlink(PathBuf),
    /// A file is there and overwriting was not asked for.
    Exists(PathBuf),
    /// Something other than a regular file is there (a directory, a device ...).
    NotAFile(PathBuf, String),
    /// The folder to write into does not exist.
    NoFolder(PathBuf),
    /// The system refused (permissions, a full disk ...).
    Io(PathBuf, std::io::Error),
    /// The name's extension is not one of what the program writes there.
    Extension {
        /// The path given.
        path: PathBuf,
        /// What is written there, in words ("a screen").
        what: &'static str,
        /// The extensions allowed.
        allowed: &'static [&'static str],
    },
    /// A report's folder holds some of the report's files already (a report never overwrites).
    Holds(PathBuf, Vec<String>),
    /// Something other than a folder is where a folder is wanted.
    NotAFolder(PathBuf),
    /// Every one of the names tried is taken.
    NoFreeName(PathBuf),
}

impl fmt::Display for WriteError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            WriteError::Symlink(p) => {
                write!(
                    f,
                    "{}: is a symbolic link; the program writes only into real files and folders, never through a \
                        link (name a real file or folder instead)",
                    p.display()
                )
            }
            WriteError::Exists(p) => write!(f, "{}: exists already; it is not overwritten", p.display()),
            WriteError::NotAFile(p, what) => write!(f, "{}: is {what}; a file cannot be written there", p.display()),
            WriteError::NoFolder(p) => write!(f, "{}: the folder does not exist", p.display()),
            WriteError::Io(p, e) => write!(f, "{}: cannot write: {e}", p.display()),
            WriteError::Extension { path, what, allowed } => {
                let names: Vec<String> = allowed.iter().map(|e| format!("FILE.{e}")).collect();
                write!(f, "{}: {what} is written as {}", path.display(), names.join(" or "))
            }
            WriteError::Holds(dir, there) => write!(
                f,
                "{}: holds {} already; a report never overwrites (use a new or empty folder)",
                dir.display(),
                there.join(", ")
            ),
            WriteError::NotAFolder(p) => write!(f, "{}: is not a folder", p.display()),
            WriteError::NoFreeName(p) => write!(f, "{}: no free name found", p.display()),
        }
    }
}

impl std::error::Error for WriteError {}

/// Writes `bytes` to `path`: never through a symbolic link (the file's own name or any folder on the way to
/// it, however the path is spelt: `link/`, `link/sub/x.png`), never over an existing file unless `overwrite`
/// allows it, and never half a result. The bytes go to a temporary file in the same folder, which is then
/// linked into place without replacing anything (`Overwrite::Never`: a file that appeared meanwhile is not
/// clobbered) or renamed over the old file (`Overwrite::Allowed`: readers see the old file or the new one).
pub fn write_file(path: &Path, bytes: &[u8], overwrite: Overwrite) -> Result<(), WriteError> {
    check_writable(path, overwrite)?;
    place(path, bytes, overwrite)
}

/// Writes the program's own file (the settings) over the one that is there: as [`write_file`] with
/// `Overwrite::Allowed`, except that the folders on the way may be links (a settings folder kept elsewhere
/// and linked in is the user's own arrangement; the file itself is still never written through a link).
pub fn write_own_file(path: &Path, bytes: &[u8]) -> Result<(), WriteError> {
    check_target(path, Overwrite::Allowed)?;
    place(path, bytes, Overwrite::Allowed)
}

/// The temporary file, then into place (see [`write_file`]); the checks are the caller's.
fn place(path: &Path, bytes: &[u8], overwrite: Overwrite) -> Result<(), WriteError> {
    use std::io::Write;
    let folder = folder_of(path);
    if !folder.is_dir() {
        return Err(WriteError::NoFolder(folder));
    }
    let name = path.file_name().map_or_else(|| "out".into(), |n| n.to_string_lossy().into_owned());
    let io = |e: std::io::Error| WriteError::Io(path.to_path_buf(), e);
    let (tmp, mut file) = (0..1000)
        .find_map(|k| {
            let tmp = folder.join(format!(".{name}.{}-{k}.tmp", std::process::id()));
            match std::fs::OpenOptions::new().write(true).create_new(true).open(&tmp) {
                Ok(file) => Some(Ok((tmp, file))),
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => None,
                Err(e) => Some(Err(e)),
            }
        })
        .unwrap_or_else(|| Err(std::io::Error::other("no free temporary name")))
        .map_err(io)?;
    let written = file.write_all(bytes).and_then(|()| file.sync_all());
    drop(file);
    let placed = written.and_then(|()| match overwrite {
        Overwrite::Allowed => std::fs::rename(&tmp, path),
        // A hard link never replaces a name; where the file system has none, a checked rename.
        Overwrite::Never => match std::fs::hard_link(&tmp, path) {
            Ok(()) => std::fs::remove_file(&tmp),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => Err(e),
            Err(_) if !is_there(path) => std::fs::rename(&tmp, path),
            Err(e) => Err(e),
        },
    });
    if let Err(e) = placed {
        let _ = std::fs::remove_file(&tmp);
        return Err(if e.kind() == std::io::ErrorKind::AlreadyExists {
            WriteError::Exists(path.to_path_buf())
        } else {
            io(e)
        });
    }
    Ok(())
}

/// The folder a file at `path` is written into (`.` for a bare name).
fn folder_of(path: &Path) -> PathBuf {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// The first symbolic link on the way to `path` as it is written, `path` itself included: `link` of
/// `link/`, `link/sub` and `link/sub/x.png` (the system would follow it, so a folder spelt with a trailing
/// slash or a file below a link would be written into the link's target).
pub fn link_on_path(path: &Path) -> Option<PathBuf> {
    let mut prefix = PathBuf::new();
    for c in path.components() {
        prefix.push(c);
        if matches!(c, std::path::Component::Normal(_) | std::path::Component::ParentDir)
            && std::fs::symlink_metadata(&prefix).is_ok_and(|m| m.file_type().is_symlink())
        {
            return Some(prefix);
        }
    }
    None
}

/// What [`write_file`] would refuse at `path` before writing: a symbolic link on the way to it, something
/// that is not a file, an existing file unless `overwrite` allows it, a folder that is not there. A command
/// checks every output so before its first flight and its first write: a command that fails writes nothing.
pub fn check_writable(path: &Path, overwrite: Overwrite) -> Result<(), WriteError> {
    if let Some(link) = link_on_path(path) {
        return Err(WriteError::Symlink(link));
    }
    check_target(path, overwrite)
}

/// The checks of [`check_writable`] on the file itself and its folder, not on the folders above it.
fn check_target(path: &Path, overwrite: Overwrite) -> Result<(), WriteError> {
    if path.as_os_str().is_empty() {
        return Err(WriteError::NotAFile(path.to_path_buf(), "an empty name".into()));
    }
    // `out.png/` names a folder: the system would refuse it late, or make something else of it.
    if path.as_os_str().to_string_lossy().ends_with(std::path::is_separator) {
        return Err(WriteError::NotAFile(path.to_path_buf(), "a folder's name (it ends with a slash)".into()));
    }
    match std::fs::symlink_metadata(path) {
        Ok(m) if m.file_type().is_symlink() => return Err(WriteError::Symlink(path.to_path_buf())),
        Ok(m) if !m.is_file() => return Err(WriteError::NotAFile(path.to_path_buf(), kind(&m))),
        Ok(_) if overwrite == Overwrite::Never => return Err(WriteError::Exists(path.to_path_buf())),
        _ => {}
    }
    let folder = folder_of(path);
    match std::fs::metadata(&folder) {
        Ok(m) if m.is_dir() => Ok(()),
        Ok(_) => Err(WriteError::NotAFolder(folder)),
        Err(_) => Err(WriteError::NoFolder(folder)),
    }
}

/// What [`make_folder`] or [`report_folder`] would refuse at `dir`, without making anything: a symbolic
/// link on the way to it (`link/`, `link/sub`), something that is not a folder, a folder that holds any of
/// `files` already, or a missing folder below something that is not one.
pub fn check_folder(dir: &Path, files: &[&str]) -> Result<(), WriteError> {
    if dir.as_os_str().is_empty() {
        return Err(WriteError::NotAFolder(dir.to_path_buf()));
    }
    if let Some(link) = link_on_path(dir) {
        return Err(WriteError::Symlink(link));
    }
    match std::fs::symlink_metadata(dir) {
        Ok(m) if !m.is_dir() => Err(WriteError::NotAFolder(dir.to_path_buf())),
        Ok(_) => {
            let there: Vec<String> = files.iter().filter(|f| is_there(&dir.join(f))).map(|f| f.to_string()).collect();
            if there.is_empty() { Ok(()) } else { Err(WriteError::Holds(dir.to_path_buf(), there)) }
        }
        Err(_) => {
            // The folder is made with those above it that are missing: the nearest one there must be a folder.
            let mut up = dir.parent();
            while let Some(p) = up.filter(|p| !p.as_os_str().is_empty()) {
                match std::fs::symlink_metadata(p) {
                    Ok(m) if m.is_dir() => return Ok(()),
                    Ok(_) => return Err(WriteError::NotAFolder(p.to_path_buf())),
                    Err(_) => up = p.parent(),
                }
            }
            Ok(())
        }
    }
}

/// Refuses a path whose extension is not one of `allowed`; `what` names what the program writes there.
pub fn check_extension(path: &Path, allowed: &'static [&'static str], what: &'static str) -> Result<(), WriteError> {
    let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    if ext.as_deref().is_some_and(|e| allowed.contains(&e)) {
        return Ok(());
    }
    Err(WriteError::Extension { path: path.to_path_buf(), what, allowed })
}

/// Whether anything is at `path`: a file, a folder, or a link, even one that leads nowhere (the link itself
/// is not followed).
pub fn is_there(path: &Path) -> bool {
    std::fs::symlink_metadata(path).is_ok()
}

/// `path` with every link resolved and made absolute, or `path` as given when that cannot be done.
pub fn canonical(path: PathBuf) -> PathBuf {
    std::fs::canonicalize(&path).unwrap_or(path)
}

/// The whole of the file at `path`, as bytes (a model file to hash, a settings file to keep).
pub fn read_bytes(path: &Path) -> std::io::Result<Vec<u8>> {
    std::fs::read(path)
}

/// The size of the file at `path`, bytes.
pub fn size(path: &Path) -> std::io::Result<u64> {
    std::fs::metadata(path).map(|m| m.len())
}

/// The first `max` bytes of the file at `path` (a library's header).
pub fn read_head(path: &Path, max: u64) -> std::io::Result<Vec<u8>> {
    use std::io::Read;
    let mut head = Vec::new();
    std::fs::File::open(path)?.take(max).read_to_end(&mut head)?;
    Ok(head)
}

/// Makes the folder `dir` and any folder above it that is missing (the settings' folder), following links
/// as the system does.
pub fn create_folders(dir: &Path) -> Result<(), WriteError> {
    std::fs::create_dir_all(dir).map_err(|e| WriteError::Io(dir.to_path_buf(), e))
}

/// The entries of the folder `dir`, sorted; none when it cannot be read (a missing model folder is no
/// error).
pub fn entries(dir: &Path) -> Vec<PathBuf> {
    let Ok(rd) = std::fs::read_dir(dir) else { return Vec::new() };
    let mut out: Vec<PathBuf> = rd.filter_map(|e| e.ok().map(|e| e.path())).collect();
    out.sort();
    out
}

/// Makes the folder `dir` when missing, or takes the folder that is there: refused when a symbolic link is
/// on the way to it (it would send the files out of their folder) or it is not a folder. Dumps and reports
/// are written there.
pub fn make_folder(dir: &Path) -> Result<(), WriteError> {
    report_folder(dir, &[])
}

/// Makes the folder `dir` for a report (or takes one): refused as [`check_folder`] refuses it (checked
/// before the first file is written, so a refused report writes nothing).
pub fn report_folder(dir: &Path, files: &[&str]) -> Result<(), WriteError> {
    check_folder(dir, files)?;
    std::fs::create_dir_all(dir).map_err(|e| WriteError::Io(dir.to_path_buf(), e))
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
