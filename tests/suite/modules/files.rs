//! `files`'s own tests.

use javelin::files::*;
use std::path::Path;

#[test]
fn only_regular_files_of_a_sane_size_are_read() {
    let dir = crate::common::tmp().join(format!("javelin-files-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    assert_eq!(
        read_text(&dir).unwrap_err().kind,
        FileProblem::NotRegular { thing: Thing::Folder, through_link: false }
    );
    assert_eq!(read_text(&dir.join("none")).unwrap_err().kind, FileProblem::Missing { link_to: None });
    #[cfg(unix)]
    {
        let link = dir.join("dangling");
        let _ = std::fs::remove_file(&link);
        std::os::unix::fs::symlink(dir.join("gone"), &link).unwrap();
        // What is there instead (docs/bad-input.md words it).
        assert_eq!(read_text(&link).unwrap_err().kind, FileProblem::Missing { link_to: Some(dir.join("gone")) });
        let device = FileProblem::NotRegular { thing: Thing::Device, through_link: false };
        assert_eq!(read_text(Path::new("/dev/zero")).unwrap_err().kind, device);
    }
    let bad = dir.join("latin1.txt");
    std::fs::write(&bad, b"ok\nstill ok\nl\xe9g\xe8re\n").unwrap();
    let e = read_text(&bad).unwrap_err();
    assert_eq!((&e.kind, e.line), (&FileProblem::NotUtf8 { byte: 0xe9 }, Some(3)), "{e}");
    assert!(e.to_string().contains("latin1.txt:3: byte 0xe9 is not UTF-8"), "{e}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn each_kind_of_problem_is_worded_as_the_user_reads_it() {
    let say = |kind: FileProblem| FileError::new(Path::new("m.toml"), kind).to_string();
    assert_eq!(say(FileProblem::Missing { link_to: None }), "m.toml: no such file");
    assert_eq!(
        say(FileProblem::Missing { link_to: Some("gone.toml".into()) }),
        "m.toml: a symbolic link to gone.toml, which does not exist"
    );
    assert_eq!(
        say(FileProblem::NotRegular { thing: Thing::Folder, through_link: true }),
        "m.toml: a symbolic link to a directory, not a file"
    );
    assert_eq!(
        say(FileProblem::NotRegular { thing: Thing::Fifo, through_link: false }),
        "m.toml: a named pipe (FIFO), not a regular file"
    );
    assert_eq!(
        say(FileProblem::TooLarge { most_bytes: MAX_TEXT_BYTES, what: "a file" }),
        "m.toml: larger than 16 MB: not a file this program reads"
    );
    // The system's own words, as std::io::Error says them.
    let denied = std::io::Error::from_raw_os_error(13);
    assert_eq!(say(FileProblem::Unreadable(IoCause::from(&denied))), format!("m.toml: cannot read: {denied}"));
    let other = std::io::Error::from(std::io::ErrorKind::UnexpectedEof);
    assert_eq!(IoCause::from(&other).to_string(), other.to_string());
}
