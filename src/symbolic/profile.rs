//! Where a derivation and its hierarchy spend their time: with profiling on
//! ([`enable`]; the command line turns it on when `PENDULA_PROFILE` is set),
//! each stage's wall time on stderr, one line each (`profile: <stage>
//! <seconds>`), for measuring, never for output a test reads.

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

static ON: AtomicBool = AtomicBool::new(false);

/// Turn profiling on or off for the rest of the process.
pub fn enable(on: bool) {
    ON.store(on, Ordering::Relaxed);
}

/// Whether profiling is on.
pub fn enabled() -> bool {
    ON.load(Ordering::Relaxed)
}

/// `f()`, its wall time reported under `stage()` when profiling.
pub fn timed<T>(stage: impl FnOnce() -> String, f: impl FnOnce() -> T) -> T {
    if !enabled() {
        return f();
    }
    let t = Instant::now();
    let out = f();
    eprintln!("profile: {} {:.3}", stage(), t.elapsed().as_secs_f64());
    out
}

/// Wall time summed per named section of a loop, reported at its end when
/// profiling (a no-op otherwise).
pub struct Clock {
    last: Option<Instant>,
    sums: Vec<(&'static str, f64, usize)>,
}

impl Clock {
    /// A clock started now.
    pub fn new() -> Clock {
        Clock {
            last: enabled().then(Instant::now),
            sums: Vec::new(),
        }
    }

    /// The time since the last lap is `section`'s.
    pub fn lap(&mut self, section: &'static str) {
        let Some(last) = self.last else { return };
        let dt = last.elapsed().as_secs_f64();
        match self.sums.iter_mut().find(|s| s.0 == section) {
            Some(s) => {
                s.1 += dt;
                s.2 += 1;
            }
            None => self.sums.push((section, dt, 1)),
        }
        self.last = Some(Instant::now());
    }

    /// Each section's total and count under `what()` (built only when
    /// profiling).
    pub fn report(&self, what: impl FnOnce() -> String) {
        if self.sums.is_empty() {
            return;
        }
        let what = what();
        for (section, dt, n) in &self.sums {
            eprintln!("profile: {what}: {section} ({n}x) {dt:.3}");
        }
    }
}

impl Default for Clock {
    fn default() -> Clock {
        Clock::new()
    }
}
