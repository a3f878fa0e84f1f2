//! One Symbolica user at a time on this machine, waiting instead of aborting.
//!
//! An unlicensed Symbolica allows one active instance per user: a second
//! process that starts it while another holds it aborts. [`ensure`] is called
//! by the library just before its first Symbolica call; it takes an advisory
//! lock (`~/.cache/pendula/symbolica.lock`) and keeps it until the process
//! exits (the file is never closed: the kernel lets go of it at exit).
//!
//! A lock released at exit is not enough by itself: the kernel closes a
//! process's files in no particular order, so a waiter could get the lock
//! while the previous holder still holds Symbolica's own instance. So the
//! holder writes its process id (and start time) into the lock file, and a
//! waiter that takes the lock over waits until that process has exited
//! (gone, or a zombie: every resource released) before it goes on.
//!
//! Processes that never call Symbolica (a test binary that only spawns
//! `pendula`) never take the lock. Symbolica's own limit is left as it is.
//! The library never exits the process: a lock that cannot be taken is a
//! [`LockError`].

use std::fs::File;
use std::io::{Read, Seek, SeekFrom, Write};
use std::path::PathBuf;
use std::sync::{Mutex, OnceLock};
use std::time::Duration;

static LOCK: OnceLock<File> = OnceLock::new();

/// The lock file.
pub fn lock_path() -> PathBuf {
    std::env::var_os("HOME")
        .map(PathBuf::from)
        .unwrap_or_else(std::env::temp_dir)
        .join(".cache/pendula/symbolica.lock")
}

/// Why the lock could not be taken.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("cannot take the Symbolica lock {path}: {reason}")]
pub struct LockError {
    /// The lock file.
    pub path: String,
    /// What the file system said.
    pub reason: String,
}

/// Serialises the first acquisition: two threads must not open the lock
/// file twice (a second descriptor of this process would wait on the first).
static INIT: Mutex<()> = Mutex::new(());

/// Take the lock for the rest of the process's life (idempotent, cheap after
/// the first call); a failure is returned, and the next call tries again.
/// `derive` calls it first, so its failure reaches the caller as the
/// derivation's error `DeriveError::Lock`.
pub fn acquire_lock() -> Result<(), LockError> {
    if LOCK.get().is_some() {
        return Ok(());
    }
    let _first = INIT.lock().unwrap_or_else(|e| e.into_inner());
    if LOCK.get().is_none() {
        let f = acquire().map_err(|e| LockError {
            path: lock_path().display().to_string(),
            reason: e.to_string(),
        })?;
        let _ = LOCK.set(f);
    }
    Ok(())
}

/// [`acquire_lock`] where no error can be returned (the symbol and parse
/// helpers): a failure panics, which an embedding host can catch; it never
/// exits the process. Starting Symbolica without the lock could abort this
/// or another process.
pub fn ensure() {
    if let Err(e) = acquire_lock() {
        panic!("pendula: {e}");
    }
}

/// Whether this process holds the lock.
pub fn held() -> bool {
    LOCK.get().is_some()
}

fn acquire() -> std::io::Result<File> {
    use fs2::FileExt;
    let path = lock_path();
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir)?;
    }
    let mut f = std::fs::OpenOptions::new()
        .create(true)
        .truncate(false)
        .read(true)
        .write(true)
        .open(&path)?;
    if f.try_lock_exclusive().is_err() {
        eprintln!(
            "pendula: another process is using Symbolica (lock {}); waiting for it to finish",
            path.display()
        );
        f.lock_exclusive()?;
    }
    let mut previous = String::new();
    f.read_to_string(&mut previous)?;
    if let Some(holder) = Holder::parse(&previous) {
        holder.wait_until_exited();
    }
    let me = Holder::current();
    f.set_len(0)?;
    f.seek(SeekFrom::Start(0))?;
    writeln!(f, "{} {}", me.pid, me.start)?;
    f.flush()?;
    Ok(f)
}

/// A process, named by its id and its start time (so that a reused id is not
/// mistaken for the holder).
#[derive(Debug, PartialEq, Eq)]
struct Holder {
    pid: u32,
    start: u64,
}

impl Holder {
    fn parse(s: &str) -> Option<Holder> {
        let mut it = s.split_whitespace();
        let pid = it.next()?.parse().ok()?;
        let start = it.next()?.parse().ok()?;
        Some(Holder { pid, start })
    }

    fn current() -> Holder {
        let pid = std::process::id();
        let start = proc_stat(pid).map_or(0, |s| s.1);
        Holder { pid, start }
    }

    /// Wait until the process is gone or a zombie (exited, not yet reaped: it
    /// holds no file, socket or memory any more, and no Symbolica instance —
    /// observed: a run started while the previous holder is a zombie finishes).
    fn wait_until_exited(&self) {
        if self.pid == std::process::id() {
            return;
        }
        while let Some((state, start)) = proc_stat(self.pid) {
            if start != self.start || state == 'Z' || state == 'X' {
                return;
            }
            std::thread::sleep(Duration::from_millis(2));
        }
    }
}

/// State and start time (clock ticks since boot) of a process, from
/// `/proc/PID/stat`; `None` when there is no such process.
fn proc_stat(pid: u32) -> Option<(char, u64)> {
    let s = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    // the command name is in parentheses and may contain spaces
    let rest = &s[s.rfind(')')? + 1..];
    let mut f = rest.split_whitespace();
    let state = f.next()?.chars().next()?;
    // fields after the state: ppid pgrp session tty tpgid flags minflt cminflt
    // majflt cmajflt utime stime cutime cstime priority nice threads itrealvalue starttime
    let start = f.nth(18)?.parse().ok()?;
    Some((state, start))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn holder_round_trips_and_reads_this_process() {
        let me = Holder::current();
        assert!(me.start > 0, "no start time read from /proc");
        let again = Holder::parse(&format!("{} {}\n", me.pid, me.start)).unwrap();
        assert_eq!(again, me);
        assert_ne!(proc_stat(me.pid).unwrap().0, 'Z');
        assert!(Holder::parse("garbage").is_none());
    }

    #[test]
    fn a_finished_holder_is_not_waited_for() {
        let mut child = std::process::Command::new("true").spawn().unwrap();
        let pid = child.id();
        child.wait().unwrap();
        let t = std::time::Instant::now();
        Holder { pid, start: 1 }.wait_until_exited();
        assert!(t.elapsed() < Duration::from_secs(1));
    }
}
