//! Stages 1–4 on a bundled model: read the model file, derive the
//! Euler–Lagrange equations and their series in 1/μ, solve the perturbation
//! hierarchy, and print the documents.
//!
//! `cargo run --release --example derive_and_solve [MODEL.toml]`
//! (default: `derivations/elliptic_pendulum.toml`, the paper's model 1).
use pendula::report::{self, Format};
use pendula::{Model, derive, solve};
use std::path::PathBuf;

fn main() -> pendula::Result<()> {
    let file = std::env::args().nth(1).map_or_else(
        || PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("derivations/elliptic_pendulum.toml"),
        PathBuf::from,
    );
    // stage 1: the model file, validated
    let model = Model::load(&file)?;
    // stage 2: L = T − V, the Euler–Lagrange equations M q̈ = f, the scaled
    // accelerations and their series through μ⁻³, the quasilinear form
    let d = derive(&model, &model.default_variant, 3)?;
    print!("{}", report::render(&d, Format::Text));
    // stage 3: q = Σ μ⁻ᵏ qₖ(τ), each order solved harmonic by harmonic
    match solve(&d.series, &d.quasilinear) {
        Ok(sol) => {
            print!(
                "{}",
                report::solution::text(&sol, &model.name, &model.default_variant)
            );
            println!("resonant denominators: {}", sol.resonances.len());
        }
        Err(e) => println!("no closed-form periodic solution: {e}"),
    }
    Ok(())
}
