//! `files`'s own tests.

use javelin::files::*;
use std::path::Path;

#[test]
fn only_regular_files_of_a_sane_size_are_read() {
    let dir = crate::common::tmp().join(format!("javelin-files-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    assert_eq!(read_text(&dir).unwrap_err().kind, FileProblem::NotRegular);
    assert_eq!(read_text(&dir.join("none")).unwrap_err().kind, FileProblem::Missing);
    #[cfg(unix)]
    {
        let link = dir.join("dangling");
        let _ = std::fs::remove_file(&link);
        std::os::unix::fs::symlink(dir.join("gone"), &link).unwrap();
        assert_eq!(read_text(&link).unwrap_err().kind, FileProblem::Missing);
        assert_eq!(read_text(Path::new("/dev/zero")).unwrap_err().kind, FileProblem::NotRegular);
        // The words of docs/bad-input.md: what is there instead.
        assert!(read_text(&link).unwrap_err().message.contains("does not exist"));
        assert!(read_text(Path::new("/dev/zero")).unwrap_err().message.contains("a device"));
    }
    let bad = dir.join("latin1.txt");
    std::fs::write(&bad, b"ok\nstill ok\nl\xe9g\xe8re\n").unwrap();
    let e = read_text(&bad).unwrap_err();
    assert_eq!((e.kind, e.line), (FileProblem::NotUtf8, Some(3)), "{e}");
    assert!(e.to_string().contains("latin1.txt:3: byte 0xe9 is not UTF-8"), "{e}");
    std::fs::remove_dir_all(&dir).ok();
}
