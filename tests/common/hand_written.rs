//! Right-hand sides written by hand from the coordinate definitions, as a
//! researcher would: the baseline of `benches/evaluate.rs` and an independent
//! check of the derived equations (tests/pipeline/evaluate.rs).
#![allow(dead_code)]

/// Model 1, variant `paper` (eq. 6 as derived): with y = (φ, φ'), params = (Ω, ν, μ),
/// φ'' = −Ω²φ + sin τ − ν cos τ φ/μ − sin τ φ²/(2μ²) + ν cos τ φ³/(6μ³).
pub fn model1_paper_rhs(tau: f64, y: &[f64], p: &[f64], dy: &mut [f64]) {
    let (om, nu, mu) = (p[0], p[1], p[2]);
    let (s, c) = tau.sin_cos();
    let phi = y[0];
    let r = 1.0 / mu;
    dy[0] = y[1];
    dy[1] = -om * om * phi + s
        - r * phi * (nu * c + r * phi * (0.5 * s - r * phi * nu * c * (1.0 / 6.0)));
}

/// Model 1, exact: ℓΦ̈ = −g sin Φ − ω²(a cos ωt sin Φ − b sin ωt cos Φ), scaled
/// (τ = ωt, Φ = φ/μ, b = ℓ/μ, a = νb, g = Ω²ℓω²):
/// φ'' = −μΩ² sin(φ/μ) − ν cos τ sin(φ/μ) + sin τ cos(φ/μ).
pub fn model1_exact_rhs(tau: f64, y: &[f64], p: &[f64], dy: &mut [f64]) {
    let (om, nu, mu) = (p[0], p[1], p[2]);
    let (s, c) = tau.sin_cos();
    let (sp, cp) = (y[0] / mu).sin_cos();
    dy[0] = y[1];
    dy[1] = -mu * om * om * sp - nu * c * sp + s * cp;
}

/// Model 2, exact, scaled (τ = ωt, θ = Θ/μ, φ = Φ/μ, d = μh), params
/// (a, b, h, G, ωₙ, γ, σ, μ), y = (β, Θ, Φ, β', Θ', Φ'). The body's centre is
/// r = (a cos τ + ρ sin θ + h sin φ, b sin τ + ρ cos θ + h cos φ), ρ = μh + β;
/// with J = ∂r/∂(β, Θ, Φ) the equations are (JᵀJ + diag(0, 0, I/μ²)) q'' =
/// Jᵀ((0, G) − s'' − κ) − (ωₙ²β + G + γ, 0, 0), κ the velocity-quadratic part
/// of r'', I = h(G + γ)/σ² the scaled moment of inertia; solved by Cramer's rule.
pub fn model2_exact_rhs(tau: f64, y: &[f64], p: &[f64], dy: &mut [f64]) {
    let (a, b, h, g, wn, gamma, sigma, mu) = (p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7]);
    let (beta, th, ph) = (y[0], y[1] / mu, y[2] / mu);
    let (bt, tht, pht) = (y[3], y[4] / mu, y[5] / mu);
    let rho = mu * h + beta;
    let (s1, c1) = th.sin_cos();
    let (s2, c2) = ph.sin_cos();
    let (st, ct) = tau.sin_cos();
    // columns of J: ∂r/∂β, ∂r/∂Θ, ∂r/∂Φ
    let j = [
        [s1, c1],
        [rho * c1 / mu, -rho * s1 / mu],
        [h * c2 / mu, -h * s2 / mu],
    ];
    // κ: velocity-quadratic part of r''; s'' = (−a cos τ, −b sin τ)
    let kx = 2.0 * bt * c1 * tht - rho * s1 * tht * tht - h * s2 * pht * pht;
    let ky = -2.0 * bt * s1 * tht - rho * c1 * tht * tht - h * c2 * pht * pht;
    let fx = a * ct - kx;
    let fy = g + b * st - ky;
    let inertia = h * (g + gamma) / (sigma * sigma);
    let mut m = [[0.0; 3]; 3];
    let mut f = [0.0; 3];
    for i in 0..3 {
        for k in 0..3 {
            m[i][k] = j[i][0] * j[k][0] + j[i][1] * j[k][1];
        }
        f[i] = j[i][0] * fx + j[i][1] * fy;
    }
    m[2][2] += inertia / (mu * mu);
    f[0] -= wn * wn * beta + g + gamma;
    let det3 = |m: &[[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det3(&m);
    dy[0] = y[3];
    dy[1] = y[4];
    dy[2] = y[5];
    for c in 0..3 {
        let mut mc = m;
        for r in 0..3 {
            mc[r][c] = f[r];
        }
        dy[3 + c] = det3(&mc) / d;
    }
}
