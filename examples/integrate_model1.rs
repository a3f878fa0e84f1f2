//! Integrate the exact model-1 equation (generated module, no Symbolica) over
//! 100 periods with DOP853 and compare with the closed-form series.
//! `cargo run --release --example integrate_model1`
use pendula::generated::elliptic_pendulum_exact as m1;
use pendula::numeric::integrate::{Options, dop853};

fn main() {
    let params = [2.5, 0.8, 5.0]; // Omega, nu, mu
    let mut y0 = [0.0; 2];
    m1::solution(0.0, &params, &mut y0);
    // the initial state, for the SciPy peer (benches/peers/scipy_dop853.py)
    println!("y0 {:.17e} {:.17e}", y0[0], y0[1]);
    let t_end = 200.0 * std::f64::consts::PI;
    for rtol in [1e-8, 1e-12] {
        let opts = Options {
            rtol,
            atol: rtol,
            dense: false,
            ..Options::default()
        };
        let (y, stats) = dop853(
            |t, y, d| m1::rhs(t, y, &params, d),
            0.0,
            &y0,
            t_end,
            &opts,
            |_| {},
        )
        .expect("integration");
        let mut s = [0.0; 2];
        m1::solution(t_end, &params, &mut s);
        println!(
            "rtol {rtol:e}: {} steps ({} rejected), {} evaluations; phi(200 pi) = {:.12}, series {:.12}",
            stats.accepted, stats.rejected, stats.evaluations, y[0], s[0]
        );
    }
}
