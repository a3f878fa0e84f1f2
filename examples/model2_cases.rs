//! Model 2's four cases of section 4.2 (parameters from
//! `derivations/paper/cases_model2.toml`): for each case and μ, the gap between
//! the closed-form series and the periodic orbit of the exact equations, and
//! the orbit's Floquet multipliers.
//!
//! `cargo run --release --example model2_cases`
use pendula::Model;
use pendula::paper::model2::{ClosedForm, ORDER, PARAMETRIC, exact_module, load_cases, run_case};
use std::path::PathBuf;

fn main() -> pendula::Result<()> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("derivations");
    let model = Model::load(&dir.join(pendula::paper::MODEL2_FILE))?;
    let cases = load_cases(&model)?.expect("derivations/paper holds the cases of model 2");
    let started = std::time::Instant::now();
    let mut cf = ClosedForm::new(&model, ORDER, PARAMETRIC)?;
    println!("closed form in {:.2} s", started.elapsed().as_secs_f64());
    let exact = exact_module(&model)?;
    let mu = &model.scaling.large_parameter;
    for case in &cases.list {
        for m in &cases.mu {
            let t = std::time::Instant::now();
            let run = run_case(&mut cf, exact, case, *m, mu)?;
            println!(
                "case ({}) {}, mu = {m}: |series - orbit| (beta, Theta, Phi) = {:.2e} {:.2e} {:.2e}; |RK4 - orbit| {:.2e} {:.2e} {:.2e}; |lambda|max = {:.9}, {} ({:.2} s)",
                run.name,
                run.shape,
                run.gap[0],
                run.gap[1],
                run.gap[2],
                run.rk4_gap[0],
                run.rk4_gap[1],
                run.rk4_gap[2],
                run.floquet.largest(),
                if run.floquet.stable(1e-6) {
                    "stable"
                } else {
                    "unstable"
                },
                t.elapsed().as_secs_f64()
            );
        }
    }
    Ok(())
}
