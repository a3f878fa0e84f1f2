//! The Symbolica lock and atomic output: runs wait for the lock, a lock
//! that cannot be taken stops with one line, a killed run leaves no partial
//! file.

use super::*;

/// `pendula derive` of the simple pendulum through mu^-2 as JSON into `out`,
/// started in the background with its stderr piped.
fn spawn_derive(out: &Path) -> std::process::Child {
    Command::new(env!("CARGO_BIN_EXE_pendula"))
        .args([
            "derive",
            "derivations/simple_pendulum.toml",
            "--order",
            "2",
            "--format",
            "json",
            "--out",
        ])
        .arg(out)
        .current_dir(root())
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap()
}

/// The lock as a user's other process holds it: a run started then says
/// that it waits, writes nothing while it waits, and finishes once the lock
/// is let go.
#[test]
fn a_run_waits_while_the_lock_is_held_and_finishes_once_it_is_free() {
    use fs2::FileExt;
    use std::io::BufRead;
    let path = pendula::symbolic::session::lock_path();
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    let lock = std::fs::OpenOptions::new()
        .create(true)
        .truncate(false)
        .read(true)
        .write(true)
        .open(&path)
        .unwrap();
    lock.lock_exclusive().unwrap();
    // the holder's line names no live process: the run need not wait for an exit
    lock.set_len(0).unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("d.json");
    let mut child = spawn_derive(&out);
    let mut stderr = std::io::BufReader::new(child.stderr.take().unwrap());
    let mut first = String::new();
    stderr.read_line(&mut first).unwrap();
    assert!(
        first.starts_with("pendula: another process is using Symbolica")
            && first.contains("waiting for it to finish"),
        "{first}"
    );
    std::thread::sleep(std::time::Duration::from_millis(300));
    assert!(child.try_wait().unwrap().is_none(), "it did not wait");
    assert!(!out.exists(), "it wrote while waiting");
    lock.unlock().unwrap();
    let mut rest = String::new();
    std::io::Read::read_to_string(&mut stderr, &mut rest).unwrap();
    let status = child.wait().unwrap();
    assert!(status.success(), "{rest}");
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(v["accelerations"][0]["series"][0]["expr"], "-q");
}

#[test]
fn runs_started_together_all_finish_with_complete_output() {
    // eight processes at the same instant, several rounds: each waits for the
    // Symbolica lock as long as it needs; none may abort, whatever the order
    let tmp = tempfile::tempdir().unwrap();
    let reference = tmp.path().join("reference.json");
    let o = pendula(&[
        "derive",
        "derivations/simple_pendulum.toml",
        "--order",
        "2",
        "--format",
        "json",
        "--out",
        reference.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let want = std::fs::read_to_string(&reference).unwrap();
    let v: serde_json::Value = serde_json::from_str(&want).unwrap();
    assert_eq!(v["accelerations"][0]["series"].as_array().unwrap().len(), 2);
    for round in 0..4 {
        let children: Vec<(PathBuf, std::process::Child)> = (0..8)
            .map(|i| {
                let out = tmp.path().join(format!("r{round}_{i}.json"));
                let child = spawn_derive(&out);
                (out, child)
            })
            .collect();
        for (out, child) in children {
            let o = child.wait_with_output().unwrap();
            assert!(
                o.status.success(),
                "round {round}: {:?} {}",
                o.status,
                String::from_utf8_lossy(&o.stderr)
            );
            assert_eq!(
                std::fs::read_to_string(&out).unwrap(),
                want,
                "round {round}"
            );
        }
    }
}

/// A Symbolica lock that cannot be taken: one line naming the lock file,
/// exit code 2, nothing written (the library returns the error; the
/// binary prints it).
#[test]
fn a_lock_that_cannot_be_taken_stops_with_one_line_and_code_2() {
    let tmp = tempfile::tempdir().unwrap();
    let (home, out) = (tmp.path().join("home-file"), tmp.path().join("d.txt"));
    std::fs::write(&home, "").unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_pendula"))
        .args(["derive", "derivations/simple_pendulum.toml", "--out"])
        .arg(&out)
        .current_dir(root())
        .env("HOME", &home)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    let lock = home.join(".cache/pendula/symbolica.lock");
    assert!(
        stderr.starts_with(&format!(
            "pendula: cannot take the Symbolica lock {}: ",
            lock.display()
        )),
        "{stderr}"
    );
    assert!(!out.exists());
}

#[test]
fn a_killed_reproduce_leaves_no_partial_file_and_the_next_run_cleans_up() {
    let tmp = tempfile::tempdir().unwrap();
    let models = small_model_folder(tmp.path());
    let out = tmp.path().join("out");
    let args = [
        "reproduce",
        "--derivations",
        models.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    // every write pauses while its temporary exists, so the kill lands then
    let mut child = Command::new(env!("CARGO_BIN_EXE_pendula"))
        .args(args)
        .current_dir(root())
        .env("PENDULA_TEST_PAUSE_IN_WRITE_MS", "400")
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let started = std::time::Instant::now();
    // wait for the third file's temporary: two files are final by then
    let temporary = loop {
        let files = walk_if_exists(&out);
        let finals = files.iter().filter(|p| !is_temporary(p)).count();
        if let Some(t) = files.iter().find(|p| is_temporary(p))
            && finals >= 2
        {
            break t.clone();
        }
        assert!(
            child.try_wait().unwrap().is_none(),
            "finished before it was killed"
        );
        assert!(
            started.elapsed().as_secs() < 300,
            "no temporary seen in 300 s"
        );
        std::thread::sleep(std::time::Duration::from_millis(5));
    };
    // SIGKILL while the temporary exists: no chance to clean up
    child.kill().unwrap();
    let status = child.wait().unwrap();
    assert!(!status.success());
    assert!(temporary.is_file(), "the killed run left its temporary");
    let before: Vec<(PathBuf, Vec<u8>)> = walk(&out)
        .into_iter()
        .map(|p| {
            let b = std::fs::read(&p).unwrap();
            (p, b)
        })
        .collect();
    let finals: Vec<&(PathBuf, Vec<u8>)> =
        before.iter().filter(|(p, _)| !is_temporary(p)).collect();
    assert!(finals.len() >= 2);
    // a temporary of another dead process, planted where the next run writes
    let mut gone = Command::new("true").spawn().unwrap();
    let dead = gone.id();
    gone.wait().unwrap();
    let planted = out
        .join("derivations")
        .join(format!("{}{dead}-planted", pendula::io::TEMP_PREFIX));
    std::fs::create_dir_all(planted.parent().unwrap()).unwrap();
    std::fs::write(&planted, "half a file").unwrap();
    // the next run completes, removes both temporaries, and every file the
    // killed run had put under its final name is complete: byte for byte
    // what the finished run writes
    let o = pendula(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(!temporary.exists(), "{} left", temporary.display());
    assert!(!planted.exists(), "{} left", planted.display());
    let after = walk(&out);
    assert!(after.iter().all(|p| !is_temporary(p)), "{after:?}");
    assert!(
        after.len() > finals.len(),
        "the killed run had written everything"
    );
    for (p, bytes) in finals {
        assert_eq!(
            &std::fs::read(p).unwrap(),
            bytes,
            "{} was partial",
            p.display()
        );
    }
}

pub(crate) fn is_temporary(p: &Path) -> bool {
    p.file_name()
        .unwrap()
        .to_string_lossy()
        .starts_with(pendula::io::TEMP_PREFIX)
}

fn walk_if_exists(dir: &Path) -> Vec<PathBuf> {
    if dir.is_dir() { walk(dir) } else { Vec::new() }
}
