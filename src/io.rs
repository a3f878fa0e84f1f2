//! Files: atomic writes (a temporary file renamed over the target, so a killed
//! run leaves no half-written output), the checkout that holds the bundled
//! models and data, and the listing of model files. Below every stage that
//! writes or finds files; no Symbolica.

use std::io::Write;
use std::path::{Path, PathBuf};

/// A file could not be written, or a bundled file or folder was not found.
#[derive(Clone, Debug, thiserror::Error)]
pub enum IoError {
    /// Writing failed.
    #[error("{path}: cannot write: {message}")]
    Write {
        /// The target.
        path: String,
        /// What went wrong, as the failing stage says it.
        message: String,
    },
    /// A bundled model, data file or folder is missing.
    #[error("{path}: {message}")]
    Locate {
        /// The path looked for.
        path: String,
        /// What is missing and how to give it.
        message: String,
    },
}

/// Fail early, before any work, when files cannot be written under `dir`:
/// its first existing ancestor must be a folder we can create files in.
pub fn check_writable(dir: &Path) -> Result<(), IoError> {
    let err = |m: String| IoError::Write {
        path: dir.display().to_string(),
        message: m,
    };
    let base = dir
        .ancestors()
        .find(|a| a.as_os_str().is_empty() || a.exists())
        .filter(|a| !a.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    if !base.is_dir() {
        return Err(err(format!("{} is a file, not a folder", base.display())));
    }
    tempfile::tempfile_in(base).map_err(|e| err(e.to_string()))?;
    Ok(())
}

/// Temporary files of [`write_atomic`] are named `.pendula-tmp-PID-XXXXXX`.
pub const TEMP_PREFIX: &str = ".pendula-tmp-";

/// Remove temporary files in `dir` left by a pendula process that no longer
/// runs (killed while writing); those of live processes are left alone.
pub fn remove_stale_temporaries(dir: &Path) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let name = e.file_name();
        let Some(rest) = name.to_str().and_then(|n| n.strip_prefix(TEMP_PREFIX)) else {
            continue;
        };
        let Some(pid) = rest.split('-').next().and_then(|p| p.parse::<u32>().ok()) else {
            continue;
        };
        if pid != std::process::id() && !running(pid) {
            // best effort: a file another cleaner removed first is fine
            let _ = std::fs::remove_file(e.path());
        }
    }
}

/// Whether process `pid` runs: its `/proc` entry exists and it is not a
/// zombie (a killed process its parent has not reaped yet keeps its entry,
/// in state `Z`, but writes nothing more).
fn running(pid: u32) -> bool {
    match std::fs::read_to_string(format!("/proc/{pid}/stat")) {
        // "PID (COMM) STATE ...": COMM may hold spaces and parentheses
        Ok(stat) => stat
            .rsplit_once(')')
            .and_then(|(_, rest)| rest.split_whitespace().next())
            .is_none_or(|state| state != "Z" && state != "X"),
        Err(_) => Path::new(&format!("/proc/{pid}")).exists(),
    }
}

/// Write `contents` to `path` atomically: a temporary file in the same
/// directory, renamed over the target when complete. Missing folders are
/// created; stale temporaries of killed runs in that folder are removed.
pub fn write_atomic(path: &Path, contents: &str) -> Result<(), IoError> {
    write_atomic_bytes(path, contents.as_bytes())
}

/// [`write_atomic`] for bytes.
pub fn write_atomic_bytes(path: &Path, contents: &[u8]) -> Result<(), IoError> {
    let mut f = AtomicFile::create(path)?;
    f.write(contents)?;
    f.commit()
}

/// A file written piece by piece and put in place atomically: a temporary
/// file in the target's folder, renamed over the target by
/// [`AtomicFile::commit`]; dropped without a commit, it is removed and the
/// target is untouched. Documents too large to hold in memory (a chart of
/// 10⁶ cells) stream through it.
pub struct AtomicFile {
    path: PathBuf,
    tmp: tempfile::NamedTempFile,
    buffer: Vec<u8>,
}

impl AtomicFile {
    /// Start writing `path` (missing folders are created; stale
    /// temporaries of killed runs in that folder are removed).
    pub fn create(path: &Path) -> Result<AtomicFile, IoError> {
        let err = |m: String| IoError::Write {
            path: path.display().to_string(),
            message: m,
        };
        if path.is_dir() {
            return Err(err("is a directory".into()));
        }
        let dir = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        std::fs::create_dir_all(&dir).map_err(|e| err(e.to_string()))?;
        remove_stale_temporaries(&dir);
        let tmp = tempfile::Builder::new()
            .prefix(&format!("{TEMP_PREFIX}{}-", std::process::id()))
            .tempfile_in(&dir)
            .map_err(|e| err(e.to_string()))?;
        Ok(AtomicFile {
            path: path.to_path_buf(),
            tmp,
            buffer: Vec::new(),
        })
    }

    fn error(&self, e: std::io::Error) -> IoError {
        IoError::Write {
            path: self.path.display().to_string(),
            message: e.to_string(),
        }
    }

    /// Append `bytes` (buffered; written out in blocks of 1 MiB).
    pub fn write(&mut self, bytes: &[u8]) -> Result<(), IoError> {
        self.buffer.extend_from_slice(bytes);
        if self.buffer.len() >= 1 << 20 {
            self.flush()?;
        }
        Ok(())
    }

    fn flush(&mut self) -> Result<(), IoError> {
        let buffer = std::mem::take(&mut self.buffer);
        self.tmp.write_all(&buffer).map_err(|e| self.error(e))
    }

    /// Put the file in place under its name.
    pub fn commit(mut self) -> Result<(), IoError> {
        self.flush()?;
        pause_for_tests();
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            self.tmp
                .as_file()
                .set_permissions(std::fs::Permissions::from_mode(0o644))
                .map_err(|e| self.error(e))?;
        }
        let path = self.path.clone();
        self.tmp.persist(&path).map_err(|e| IoError::Write {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        Ok(())
    }
}

static WRITE_PAUSE_MS: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);

/// Fault injection for the tests: pause every write for `ms` milliseconds
/// while its temporary file exists (complete, not yet renamed), so that a
/// test can kill a run at that moment; 0 (the default) does not pause. The
/// command line sets it from `PENDULA_TEST_PAUSE_IN_WRITE_MS`; the library
/// reads no environment.
pub fn pause_in_write(ms: u64) {
    WRITE_PAUSE_MS.store(ms, std::sync::atomic::Ordering::Relaxed);
}

fn pause_for_tests() {
    let ms = WRITE_PAUSE_MS.load(std::sync::atomic::Ordering::Relaxed);
    if ms > 0 {
        std::thread::sleep(std::time::Duration::from_millis(ms));
    }
}

/// The checkout this binary belongs to: the folder above the executable (as in
/// `target/release/pendula`) that holds `Cargo.toml` and `derivations/`, else
/// the folder it was built from, when that still exists.
pub fn checkout_root() -> Option<PathBuf> {
    let is_root = |d: &Path| d.join("Cargo.toml").is_file() && d.join("derivations").is_dir();
    let exe = std::env::current_exe()
        .ok()
        .and_then(|e| e.canonicalize().ok());
    if let Some(root) = exe
        .as_deref()
        .and_then(|e| e.ancestors().skip(1).find(|d| is_root(d)))
    {
        return Some(root.to_path_buf());
    }
    let built = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    is_root(&built).then_some(built)
}

/// The `.toml` files of a directory (not recursive), sorted by name.
pub fn toml_files(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|rd| {
            rd.filter_map(|e| e.ok())
                .map(|e| e.path())
                .filter(|p| p.extension().is_some_and(|x| x == "toml"))
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

#[cfg(test)]
mod tests {
    use super::{TEMP_PREFIX, remove_stale_temporaries};
    use std::process::Command;

    #[test]
    fn a_killed_unreaped_writer_counts_as_dead_and_a_live_one_does_not() {
        let dir = tempfile::tempdir().unwrap();
        let mut zombie = Command::new("sleep").arg("60").spawn().unwrap();
        let mut live = Command::new("sleep").arg("60").spawn().unwrap();
        zombie.kill().unwrap();
        // not reaped: its /proc entry stays, in state Z
        let stat = format!("/proc/{}/stat", zombie.id());
        let deadline = std::time::Instant::now() + std::time::Duration::from_secs(10);
        while !std::fs::read_to_string(&stat).unwrap().contains(") Z") {
            assert!(std::time::Instant::now() < deadline, "no zombie in 10 s");
            std::thread::sleep(std::time::Duration::from_millis(10));
        }
        let of = |pid: u32| dir.path().join(format!("{TEMP_PREFIX}{pid}-x"));
        std::fs::write(of(zombie.id()), "half").unwrap();
        std::fs::write(of(live.id()), "half").unwrap();
        remove_stale_temporaries(dir.path());
        assert!(!of(zombie.id()).exists(), "the zombie's temporary stayed");
        assert!(of(live.id()).exists(), "the live writer's temporary went");
        live.kill().unwrap();
        live.wait().unwrap();
        zombie.wait().unwrap();
    }
}
