//! Output files that appear only when complete: written to a temporary name beside the target
//! and renamed over it at the end, so a failed or interrupted run never leaves a torn file.

use std::fs::{File, OpenOptions};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

/// Why an output file could not be written.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// The folder does not exist or is not writable: choose another path or create the folder.
    #[error("cannot write {path}")]
    Create {
        /// The requested output path.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: io::Error,
    },
    /// Two outputs of one run were given the same path: the second would overwrite the first.
    #[error("{path} is already an output of this run: give each output its own path")]
    Shared {
        /// The path asked for twice.
        path: PathBuf,
    },
    /// Writing or renaming failed (disk full, folder removed, ...).
    #[error("failed while writing {path}")]
    Write {
        /// The requested output path.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: io::Error,
    },
}

impl geardyn_core::error::Kinded for OutputError {
    fn kind(&self) -> geardyn_core::error::ErrorKind {
        match self {
            // The path cannot be written: the user chooses another.
            OutputError::Create { .. } | OutputError::Shared { .. } => {
                geardyn_core::error::ErrorKind::BadInput
            }
            OutputError::Write { .. } => geardyn_core::error::ErrorKind::Io,
        }
    }
}

/// The output paths reserved and not yet renamed into place or dropped, folder resolved: a
/// command reserves all its outputs before its run, so no two of them can share a path
/// (`--csv x --save x`, or `./x` and `x`).
static CLAIMED: std::sync::Mutex<Vec<PathBuf>> = std::sync::Mutex::new(Vec::new());

fn claimed() -> std::sync::MutexGuard<'static, Vec<PathBuf>> {
    CLAIMED
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// Claims `dir/name`, or says it is claimed already; returns the resolved path.
fn claim(dir: &Path, name: &str, target: &Path) -> Result<PathBuf, OutputError> {
    let resolved = dir
        .canonicalize()
        .map_err(|source| OutputError::Create {
            path: target.to_path_buf(),
            source,
        })?
        .join(name);
    let mut claimed = claimed();
    if claimed.contains(&resolved) {
        return Err(OutputError::Shared {
            path: target.to_path_buf(),
        });
    }
    claimed.push(resolved.clone());
    Ok(resolved)
}

/// A file being written under a temporary name; [`AtomicFile::commit`] renames it into place,
/// and dropping it uncommitted removes it.
#[derive(Debug)]
pub struct AtomicFile {
    target: PathBuf,
    temp: PathBuf,
    committed: bool,
    /// The target, folder resolved, as claimed.
    claimed: PathBuf,
}

impl AtomicFile {
    /// Reserves a temporary file beside `target` (fails early if the folder is not writable).
    pub fn create(target: &Path) -> Result<(Self, File), OutputError> {
        let name = target
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| "output".into());
        let dir = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        if target.is_dir() {
            return Err(OutputError::Create {
                path: target.to_path_buf(),
                source: io::Error::new(io::ErrorKind::IsADirectory, "the path is a directory"),
            });
        }
        let claimed = claim(&dir, &name, target)?;
        let temp = dir.join(format!(".{name}.partial-{}", std::process::id()));
        let opened = OpenOptions::new()
            .write(true)
            .create(true)
            .truncate(true)
            .open(&temp);
        // From here on the claim is released with the value (on commit or drop).
        let file = Self {
            target: target.to_path_buf(),
            temp,
            committed: false,
            claimed,
        };
        let opened = opened.map_err(|source| OutputError::Create {
            path: target.to_path_buf(),
            source,
        })?;
        Ok((file, opened))
    }

    /// The temporary path being written.
    pub fn temp_path(&self) -> &Path {
        &self.temp
    }

    /// The final path.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Renames the finished temporary file over the target.
    pub fn commit(mut self) -> Result<PathBuf, OutputError> {
        std::fs::rename(&self.temp, &self.target).map_err(|source| OutputError::Write {
            path: self.target.clone(),
            source,
        })?;
        self.committed = true;
        Ok(self.target.clone())
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        claimed().retain(|p| p != &self.claimed);
        if !self.committed {
            // Best effort: a temporary file that cannot be removed (already gone, folder
            // removed) is no reason to fail the error that dropped it.
            drop(std::fs::remove_file(&self.temp));
        }
    }
}

/// A buffered text file that appears at its path only when [`TextOutput::finish`] succeeds.
#[derive(Debug)]
pub struct TextOutput {
    file: AtomicFile,
    writer: BufWriter<File>,
}

impl TextOutput {
    /// Starts writing `target`.
    pub fn create(target: &Path) -> Result<Self, OutputError> {
        let (file, f) = AtomicFile::create(target)?;
        Ok(Self {
            file,
            writer: BufWriter::with_capacity(1 << 16, f),
        })
    }

    /// The writer.
    pub fn writer(&mut self) -> &mut BufWriter<File> {
        &mut self.writer
    }

    /// A write error with the target's name.
    pub fn error(&self, source: io::Error) -> OutputError {
        OutputError::Write {
            path: self.file.target().to_path_buf(),
            source,
        }
    }

    /// Flushes, syncs and renames into place.
    pub fn finish(mut self) -> Result<PathBuf, OutputError> {
        let res = self
            .writer
            .flush()
            .and_then(|()| self.writer.get_ref().sync_all());
        if let Err(e) = res {
            return Err(self.error(e));
        }
        self.file.commit()
    }
}

/// The memory available to a new allocation (Linux: `MemAvailable` of `/proc/meminfo`), if
/// this system says.
pub fn available_memory_bytes() -> Option<u64> {
    let info = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = info.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

/// The bytes free to this user in the file system holding `path` (a file or a folder), if this
/// system says.
pub fn free_disk_bytes(path: &Path) -> Option<u64> {
    #[cfg(unix)]
    {
        let dir = if path.is_dir() {
            path
        } else {
            path.parent()
                .filter(|p| !p.as_os_str().is_empty())
                .unwrap_or(Path::new("."))
        };
        let stat = rustix::fs::statvfs(dir).ok()?;
        Some(stat.f_bavail.saturating_mul(stat.f_frsize))
    }
    #[cfg(not(unix))]
    {
        drop(path);
        None
    }
}
