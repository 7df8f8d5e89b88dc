//! Output files replaced whole, and standard output.
//!
//! [`write_atomic`] and [`AtomicFile`] write what the target is:
//!
//! - **A regular file, or none yet**: the bytes go into a temporary file `.lath-*.tmp` in the
//!   target's directory, which is flushed, synced and renamed over the target, so that the
//!   target is either as it was or whole, never half written. An existing file keeps its
//!   permission bits (the `rwx` of user, group and others; a `0600` file stays `0600`); a new
//!   one gets `0666` less the umask, as any new file.
//! - **A symbolic link**: followed (link after link) to the path that is not a link, and that
//!   path is written as above, its temporary file in *its* directory: the link stays a link
//!   and the file it points to is replaced. A dangling link creates the file it points to.
//! - **Anything else** (a character device such as `/dev/null` or a terminal, a FIFO, the pipe
//!   behind `/dev/stdout`): opened for writing and written in place, with no temporary file
//!   and no rename (a device is never replaced by a regular file). Such writes are not atomic:
//!   what was written before an error stays written.
//!
//! Each live temporary file is kept in a registry of this process until it is renamed into
//! place or removed. [`remove_temporary_files`] removes them all, for a signal handler that
//! ends the process (the `lath` command's, on SIGINT and SIGTERM): an interrupted write
//! leaves neither a temporary file nor a half-written target.
//!
//! Errors are [`Error::Io`] values naming the path given.

use std::collections::BTreeSet;
use std::fs::{File, OpenOptions};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard};

use crate::Error;

/// The bytes buffered before a write to the file.
const BUFFER: usize = 1 << 16;

/// The most symbolic links followed from one path (Linux's `MAXSYMLINKS`).
const MAX_LINKS: usize = 40;

/// Writes `contents` to `path` whole: a regular file (or a new one) by way of a temporary file
/// in its directory, renamed over it; through a symbolic link to the file it points to; a
/// device or a FIFO in place (see the [module](self)). On any error the temporary file is
/// removed and `path` is left as it was.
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

/// A file written whole piece by piece ([`write_atomic`] in parts), buffered. For a regular
/// target, a temporary file in the target's directory, which [`AtomicFile::commit`] flushes,
/// syncs and renames over the target; dropped without a commit (an error on the way), the
/// temporary file is removed and the target left as it was. A device or FIFO target is
/// written in place (see the [module](self)).
pub struct AtomicFile {
    /// The path as given, for the errors.
    path: PathBuf,
    file: BufWriter<File>,
    /// The temporary file and where it goes; `None` for a target written in place.
    temp: Option<Temp>,
}

impl AtomicFile {
    /// Opens `path` for writing: a temporary file beside the regular file `path` is or
    /// resolves to (created now; the target is not touched until the commit), or, for a
    /// device or a FIFO, `path` itself (a FIFO's open waits for a reader).
    pub fn create(path: &Path) -> Result<AtomicFile, Error> {
        let err = |e| Error::io(path, e);
        let (file, temp) = match resolve(path).map_err(err)? {
            Target::InPlace => {
                let file = OpenOptions::new().write(true).open(path).map_err(err)?;
                (file, None)
            }
            Target::Replace {
                path: target,
                permissions,
            } => {
                let (file, temp) = Temp::create(target).map_err(err)?;
                if let Some(permissions) = permissions {
                    // (on failure `temp` is dropped, which removes the file)
                    file.set_permissions(permissions).map_err(err)?;
                }
                (file, Some(temp))
            }
        };
        Ok(AtomicFile {
            path: path.to_path_buf(),
            file: BufWriter::with_capacity(BUFFER, file),
            temp,
        })
    }

    /// Appends `bytes`.
    pub fn write_all(&mut self, bytes: &[u8]) -> Result<(), Error> {
        self.file
            .write_all(bytes)
            .map_err(|e| Error::io(&self.path, e))
    }

    /// Flushes the buffer; for a regular target, syncs the temporary file and renames it over
    /// the target.
    pub fn commit(mut self) -> Result<(), Error> {
        let err = |e| Error::io(&self.path, e);
        self.file.flush().map_err(err)?;
        match self.temp.take() {
            // (a FIFO or a terminal cannot be synced)
            None => Ok(()),
            Some(temp) => {
                self.file.get_ref().sync_all().map_err(err)?;
                temp.persist().map_err(err)
            }
        }
    }
}

/// Removes every temporary file of [`write_atomic`] and [`AtomicFile`] in this process, and
/// refuses any further one: an [`AtomicFile`] not yet committed then fails to commit (its
/// target left as it was), and [`AtomicFile::create`] fails. A commit under way when this
/// is called is finished first (its target then whole). For a handler of SIGINT or SIGTERM
/// that then ends the process; it does not return to writing.
pub fn remove_temporary_files() {
    let mut live = live();
    live.closed = true;
    for path in std::mem::take(&mut live.paths) {
        // (one already gone is as good)
        let _ = std::fs::remove_file(path);
    }
}

/// The live temporary files of this process.
struct Live {
    paths: BTreeSet<PathBuf>,
    /// [`remove_temporary_files`] was called: no more temporary files.
    closed: bool,
}

static LIVE: Mutex<Live> = Mutex::new(Live {
    paths: BTreeSet::new(),
    closed: false,
});

/// The registry, locked. Every creation, rename and removal of a temporary file happens with
/// it held, so [`remove_temporary_files`] sees them all and none happens halfway.
fn live() -> MutexGuard<'static, Live> {
    // (a panic elsewhere while holding it leaves the set as good as ever)
    LIVE.lock().unwrap_or_else(|e| e.into_inner())
}

fn interrupted() -> io::Error {
    io::Error::other("interrupted: the temporary file was removed")
}

/// A temporary file in the registry, removed (and taken out of it) when dropped unless
/// [`Temp::persist`]ed.
struct Temp {
    path: Option<tempfile::TempPath>,
    /// The regular file it replaces (or creates), symbolic links resolved.
    target: PathBuf,
}

impl Temp {
    /// A new temporary file `.lath-*.tmp` beside `target`, registered.
    fn create(target: PathBuf) -> io::Result<(File, Temp)> {
        let dir = match target.parent() {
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
        let mut live = live();
        if live.closed {
            return Err(interrupted());
        }
        let (file, path) = builder.tempfile_in(dir)?.into_parts();
        live.paths.insert(path.to_path_buf());
        let path = Some(path);
        Ok((file, Temp { path, target }))
    }

    /// Renames the temporary file over the target (or, on failure, removes it).
    fn persist(mut self) -> io::Result<()> {
        let path = self.path.take().ok_or_else(interrupted)?;
        let mut live = live();
        let key = path.to_path_buf();
        let result = if live.closed {
            // (the file is gone already)
            Err(interrupted())
        } else {
            // On failure the PersistError owns the temporary file, removed when dropped.
            path.persist(&self.target).map_err(|e| e.error)
        };
        live.paths.remove(&key);
        result
    }
}

impl Drop for Temp {
    fn drop(&mut self) {
        if let Some(path) = self.path.take() {
            let mut live = live();
            live.paths.remove(&*path);
            let _ = path.close();
        }
    }
}

/// What a write to a path does.
pub(crate) enum Target {
    /// Replace (or create) the regular file at `path`, symbolic links resolved, with the
    /// existing file's permissions.
    Replace {
        path: PathBuf,
        permissions: Option<std::fs::Permissions>,
    },
    /// Write in place: a device, a FIFO, anything not a regular file.
    InPlace,
}

/// What a write to `path` does (the path's metadata read now).
pub(crate) fn resolve(path: &Path) -> io::Result<Target> {
    // `metadata` follows the links as `open` does, the kernel's own links too (`/dev/stdout`
    // on a pipe is a link to `pipe:[N]`, which names no file).
    match std::fs::metadata(path) {
        Ok(m) if m.is_file() => Ok(Target::Replace {
            path: follow_links(path)?,
            permissions: Some(permission_bits(m.permissions())),
        }),
        Ok(_) => Ok(Target::InPlace),
        Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(Target::Replace {
            path: follow_links(path)?,
            permissions: None,
        }),
        Err(e) => Err(e),
    }
}

/// The permissions a replacement takes: the `rwx` bits for user, group and others, not the
/// set-id bits (the new file may have another owner).
fn permission_bits(permissions: std::fs::Permissions) -> std::fs::Permissions {
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::Permissions::from_mode(permissions.mode() & 0o777)
    }
    #[cfg(not(unix))]
    {
        permissions
    }
}

/// `path` with its symbolic links followed, link after link, to a path that is not one (which
/// need not exist: the target of a dangling link). A relative link is taken from the
/// directory of the link, as the system does.
fn follow_links(path: &Path) -> io::Result<PathBuf> {
    let mut path = path.to_path_buf();
    for _ in 0..MAX_LINKS {
        match std::fs::symlink_metadata(&path) {
            Ok(m) if m.file_type().is_symlink() => {
                let link = std::fs::read_link(&path)?;
                // (an absolute link replaces the whole path)
                path = match path.parent() {
                    Some(dir) => dir.join(link),
                    None => link,
                };
            }
            Ok(_) => return Ok(path),
            Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(path),
            Err(e) => return Err(e),
        }
    }
    Err(io::Error::other("too many levels of symbolic links"))
}

/// Writes `contents` to standard output.
pub fn write_stdout(contents: &[u8]) -> Result<(), Error> {
    let mut out = std::io::stdout().lock();
    out.write_all(contents)
        .and_then(|()| out.flush())
        .map_err(|e| Error::io("-", e))
}
