//! Atomic file writes, and standard output.

use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use crate::Error;

/// Writes `contents` to `path` atomically: into a temporary file in the same directory,
/// which is then renamed over `path`. On any error the temporary file is removed and `path`
/// is left as it was.
///
/// ```
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// let dir = std::env::temp_dir().join(format!("lath-write-atomic-{}", std::process::id()));
/// std::fs::create_dir_all(&dir)?;
/// let path = dir.join("curve.csv");
/// lath_io::write_atomic(&path, b"s,x,y\n")?;
/// lath_io::write_atomic(&path, b"s,x,y\n0,0,0\n")?; // replaces the file whole
/// assert_eq!(std::fs::read(&path)?, b"s,x,y\n0,0,0\n");
/// assert_eq!(std::fs::read_dir(&dir)?.count(), 1); // no temporary file left beside it
/// std::fs::remove_dir_all(&dir)?;
/// assert!(lath_io::write_atomic(&path, b"").is_err()); // no directory: nothing written
/// assert!(!path.exists());
/// # Ok(())
/// # }
/// ```
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<(), Error> {
    let mut file = AtomicFile::create(path)?;
    file.write_all(contents)?;
    file.commit()
}

/// A file written atomically piece by piece ([`write_atomic`] in parts): a temporary file in
/// the target's directory, buffered, which [`AtomicFile::commit`] flushes, syncs and renames
/// over the target. Dropped without a commit (an error on the way), the temporary file is
/// removed and the target left as it was.
pub struct AtomicFile {
    path: PathBuf,
    file: BufWriter<tempfile::NamedTempFile>,
}

impl AtomicFile {
    /// A temporary file beside `path` (created now; `path` is not touched until the commit).
    pub fn create(path: &Path) -> Result<AtomicFile, Error> {
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        let mut builder = tempfile::Builder::new();
        builder.prefix(".lath-").suffix(".tmp");
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            // As for a plain new file: read-write for all, less the umask.
            builder.permissions(std::fs::Permissions::from_mode(0o666));
        }
        let tmp = builder.tempfile_in(dir).map_err(|e| Error::io(path, e))?;
        Ok(AtomicFile {
            path: path.to_path_buf(),
            file: BufWriter::with_capacity(1 << 16, tmp),
        })
    }

    /// Appends `bytes`.
    pub fn write_all(&mut self, bytes: &[u8]) -> Result<(), Error> {
        self.file
            .write_all(bytes)
            .map_err(|e| Error::io(&self.path, e))
    }

    /// Flushes and syncs the temporary file and renames it over the target.
    pub fn commit(self) -> Result<(), Error> {
        let path = self.path;
        let tmp = self
            .file
            .into_inner()
            .map_err(|e| Error::io(&path, e.into_error()))?;
        tmp.as_file().sync_all().map_err(|e| Error::io(&path, e))?;
        // On failure the PersistError owns the temporary file, which is removed when dropped.
        tmp.persist(&path).map_err(|e| Error::io(&path, e.error))?;
        Ok(())
    }
}

/// Writes `contents` to standard output.
pub fn write_stdout(contents: &[u8]) -> Result<(), Error> {
    let mut out = std::io::stdout().lock();
    out.write_all(contents)
        .and_then(|()| out.flush())
        .map_err(|e| Error::io("-", e))
}
