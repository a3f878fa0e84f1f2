//! The document of `pendula simulate`: the state at equally spaced times, as
//! CSV (`time,state...`, numbers in `{:e}` notation) or JSON (this struct).

use serde::Serialize;

/// A sampled trajectory.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct Trajectory {
    /// Column names: the time, then the state variables.
    pub columns: Vec<String>,
    /// One row per sample: the time, then the state.
    pub rows: Vec<Vec<f64>>,
}

impl Trajectory {
    /// From `(t, y)` samples.
    pub fn new(time: &str, state: &[String], samples: Vec<(f64, Vec<f64>)>) -> Trajectory {
        Trajectory {
            columns: std::iter::once(time.to_string())
                .chain(state.iter().cloned())
                .collect(),
            rows: samples
                .into_iter()
                .map(|(t, y)| std::iter::once(t).chain(y).collect())
                .collect(),
        }
    }

    /// CSV with a header line.
    pub fn csv(&self) -> String {
        let mut w = csv::Writer::from_writer(Vec::new());
        let written = w.write_record(&self.columns).and_then(|_| {
            self.rows
                .iter()
                .try_for_each(|r| w.write_record(r.iter().map(|v| format!("{v:e}"))))
        });
        written.expect("CSV into memory");
        String::from_utf8(w.into_inner().expect("CSV into memory")).expect("CSV is UTF-8")
    }
}
