//! `lath_io::remove_temporary_files`, as a signal handler calls it. A test binary of its own:
//! the call refuses every later temporary file of the process.

use std::path::Path;

fn entries(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn removing_the_temporary_files_leaves_the_targets_as_they_were() {
    let dir = tempfile::tempdir().unwrap();
    let old = dir.path().join("old.json");
    std::fs::write(&old, "old").unwrap();
    let new = dir.path().join("new.json");
    let done = dir.path().join("done.json");

    let mut a = lath_io::AtomicFile::create(&old).unwrap();
    a.write_all(b"half").unwrap();
    let mut b = lath_io::AtomicFile::create(&new).unwrap();
    b.write_all(&vec![b'x'; 1 << 20]).unwrap();
    lath_io::write_atomic(&done, b"done").unwrap();
    let temporary = entries(dir.path())
        .into_iter()
        .filter(|n| n.starts_with(".lath-") && n.ends_with(".tmp"))
        .count();
    assert_eq!(temporary, 2);

    lath_io::remove_temporary_files();
    assert_eq!(entries(dir.path()), ["done.json", "old.json"]);
    // The writes under way fail, naming their paths, and change nothing.
    let e = a.commit().unwrap_err();
    assert!(e.to_string().starts_with(&old.display().to_string()), "{e}");
    assert!(b.commit().is_err());
    // No new temporary file.
    assert!(lath_io::write_atomic(&new, b"late").is_err());
    assert_eq!(entries(dir.path()), ["done.json", "old.json"]);
    assert_eq!(std::fs::read_to_string(&old).unwrap(), "old");
    assert_eq!(std::fs::read_to_string(&done).unwrap(), "done");
}
