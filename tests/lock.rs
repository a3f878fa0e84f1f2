//! The library never exits its host: a Symbolica lock that cannot be taken
//! (here: `HOME` is a file, so `~/.cache/pendula` cannot be made) is an
//! error value of `derive`, and the process goes on; the next call tries
//! again. Its own test binary: the lock is taken at most once per process.

#[test]
fn a_lock_that_cannot_be_taken_is_an_error_and_the_host_goes_on() {
    let home = tempfile::tempdir().unwrap();
    let file = home.path().join("not-a-folder");
    std::fs::write(&file, "").unwrap();
    let real = std::env::var_os("HOME");
    // SAFETY: the only test of this binary, before any thread reads HOME
    unsafe { std::env::set_var("HOME", &file) };
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let m = pendula::Model::load(&root.join("derivations/simple_pendulum.toml")).unwrap();
    let e = pendula::derive(&m, &m.default_variant, 2).unwrap_err();
    let pendula::derive::DeriveError::Lock(lock) = &e else {
        panic!("not a lock error: {e}");
    };
    assert!(lock.path.starts_with(&*file.to_string_lossy()), "{e}");
    assert!(
        e.to_string().starts_with("cannot take the Symbolica lock "),
        "{e}"
    );
    assert!(!pendula::symbolic::session::held());
    // the host is alive; once the lock can be taken (the user's own, shared
    // with every other pendula), the same call works
    match real {
        Some(h) => unsafe { std::env::set_var("HOME", h) },
        None => unsafe { std::env::remove_var("HOME") },
    }
    let d = pendula::derive(&m, &m.default_variant, 2).unwrap();
    assert!(pendula::symbolic::session::held());
    assert_eq!(d.scaled.coordinates.len(), 1);
}
