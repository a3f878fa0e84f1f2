//! The damped Duffing oscillator's response through its primary resonance,
//! followed by pseudo-arclength continuation in Ω: the hysteresis loop's
//! two folds, each located, and the stable and unstable parts of the branch.
//!
//! `cargo run --release --example response_curve [FROM TO]` (default Ω from
//! 1.6 down to 0.2 at δ = 0.1, β₃ = 1, f = 0.1, μ = 1).
use pendula::analysis::{ContinuationRequest, Family, OrbitProblem, Period, Start, continuation};
use pendula::{Model, derive};
use std::path::PathBuf;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1).map(|a| a.parse::<f64>());
    let from = args.next().transpose()?.unwrap_or(1.6);
    let to = args.next().transpose()?.unwrap_or(0.2);
    let file = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("derivations/damped_duffing.toml");
    let model = Model::load(&file)?;
    let problem = OrbitProblem::new(&derive(&model, "exact", 0)?)?;
    let fixed = [("delta", 0.1), ("beta3", 1.0), ("f", 0.1), ("mu", 1.0)]
        .map(|(k, v)| (k.to_string(), v))
        .into();
    let request = ContinuationRequest {
        start: Start::Zero,
        rtol: 1e-10,
        ..ContinuationRequest::new("Omega", (from, to), fixed, Family::Forced(Period::Forcing))
    };
    let branch = continuation(&problem, &request)?;
    println!("Omega          max|X|        stable  tag");
    for p in &branch.points {
        let tag = p.tag.map_or("", |t| t.name());
        println!("{:<14.8} {:<13.6} {:<7} {tag}", p.value, p.max[0], p.stable);
    }
    println!("{} points; {}", branch.points.len(), branch.reason());
    Ok(())
}
