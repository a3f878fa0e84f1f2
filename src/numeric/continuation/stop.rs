//! Why a continuation run stopped.

/// Why a continuation run stopped. [`Stop::complete`] where it got where it
/// was asked; `Display` says it in words (λ the varied parameter).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Stop {
    /// It reached λ = `to` (at `lambda`): complete.
    Reached {
        /// λ there.
        lambda: f64,
    },
    /// It turned back to the start's λ: complete.
    TurnedBack {
        /// λ there.
        lambda: f64,
    },
    /// It had the most points asked for short of `to`: the branch goes on.
    PointLimit {
        /// How many.
        points: usize,
        /// λ of the last.
        at: f64,
        /// λ asked for.
        to: f64,
    },
    /// The step fell below its minimum: no orbit near the prediction.
    NoOrbit {
        /// The minimum step.
        min_step: f64,
        /// λ of the last point.
        at: f64,
    },
    /// A bifurcation between two points could not be located before the
    /// step fell below its minimum.
    Unlocated {
        /// λ of the point before.
        from: f64,
        /// λ of the point after.
        to: f64,
        /// The minimum step.
        min_step: f64,
    },
    /// The point at λ = `at` left the region the caller follows the branch
    /// in ([`Branch::outside`](super::Branch::outside)): complete, as a
    /// bound reached.
    Left {
        /// λ there.
        at: f64,
    },
    /// The caller asked it to stop ([`Branch::interrupted`](super::Branch::interrupted)).
    Interrupted {
        /// λ of the last point.
        at: f64,
    },
}

impl Stop {
    /// Whether the run got where it was asked (λ = to, or the start's λ
    /// again); a run stopped by its point limit short of them did not.
    pub fn complete(&self) -> bool {
        matches!(
            self,
            Stop::Reached { .. } | Stop::TurnedBack { .. } | Stop::Left { .. }
        )
    }

    /// The words of `Display` with λ called `name`.
    pub fn describe(&self, name: &str) -> String {
        match *self {
            Stop::Reached { lambda } => format!("reached {name} = {lambda}"),
            Stop::TurnedBack { lambda } => {
                format!("the branch turned back to the start's {name} = {lambda}")
            }
            Stop::PointLimit { points, at, to } => format!(
                "it reached the most points asked for ({points}) at {name} = {at}, short of {name} = {to} (more points or a longer step go on)"
            ),
            Stop::NoOrbit { min_step, at } => format!(
                "the step fell below its minimum {min_step:e} at {name} = {at} (no orbit near the prediction)"
            ),
            Stop::Unlocated { from, to, min_step } => format!(
                "a bifurcation between {name} = {from} and {name} = {to} could not be located (the step fell below its minimum {min_step:e})"
            ),
            Stop::Interrupted { at } => format!("interrupted at {name} = {at}"),
            Stop::Left { at } => format!("left the range asked at {name} = {at}"),
        }
    }
}

impl std::fmt::Display for Stop {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.describe("λ"))
    }
}
