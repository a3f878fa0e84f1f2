//! The explicit Runge–Kutta method of Dormand and Prince of order 8 with
//! embedded 5th- and 3rd-order error estimates and a 7th-order continuous
//! extension (Hairer, Nørsett & Wanner, *Solving ODEs I*, §II.10; coefficients
//! as in Hairer's `dop853`).
//!
//! Error norm (Hairer): with sᵢ = atol + rtol·max(|yᵢ|, |ỹᵢ|), e₅ = h Σ E5ⱼ kⱼ,
//! e₃ = h Σ E3ⱼ kⱼ, err = ‖e₅/s‖² / √(N (‖e₅/s‖² + 0.01 ‖e₃/s‖²)); the step
//! is accepted when err ≤ 1 and the next one scaled by 0.9·err^(−1/8) within
//! [0.2, 10].

#![allow(clippy::excessive_precision, clippy::needless_range_loop)] // published coefficients, digit for digit; index loops over stages

use super::integrate::IntegrateError;

const C: [f64; 16] = [
    0.0,
    0.526001519587677318785587544488e-01,
    0.789002279381515978178381316732e-01,
    0.118350341907227396726757197510,
    0.281649658092772603273242802490,
    0.333333333333333333333333333333,
    0.25,
    0.307692307692307692307692307692,
    0.651282051282051282051282051282,
    0.6,
    0.857142857142857142857142857142,
    1.0,
    1.0,
    0.1,
    0.2,
    0.777777777777777777777777777778,
];

/// Nonzero entries (i, j, aᵢⱼ) of the Butcher matrix, stages 1..15.
const A: &[(usize, usize, f64)] = &[
    (1, 0, 5.26001519587677318785587544488e-2),
    (2, 0, 1.97250569845378994544595329183e-2),
    (2, 1, 5.91751709536136983633785987549e-2),
    (3, 0, 2.95875854768068491816892993775e-2),
    (3, 2, 8.87627564304205475450678981324e-2),
    (4, 0, 2.41365134159266685502369798665e-1),
    (4, 2, -8.84549479328286085344864962717e-1),
    (4, 3, 9.24834003261792003115737966543e-1),
    (5, 0, 3.7037037037037037037037037037e-2),
    (5, 3, 1.70828608729473871279604482173e-1),
    (5, 4, 1.25467687566822425016691814123e-1),
    (6, 0, 3.7109375e-2),
    (6, 3, 1.70252211019544039314978060272e-1),
    (6, 4, 6.02165389804559606850219397283e-2),
    (6, 5, -1.7578125e-2),
    (7, 0, 3.70920001185047927108779319836e-2),
    (7, 3, 1.70383925712239993810214054705e-1),
    (7, 4, 1.07262030446373284651809199168e-1),
    (7, 5, -1.53194377486244017527936158236e-2),
    (7, 6, 8.27378916381402288758473766002e-3),
    (8, 0, 6.24110958716075717114429577812e-1),
    (8, 3, -3.36089262944694129406857109825),
    (8, 4, -8.68219346841726006818189891453e-1),
    (8, 5, 2.75920996994467083049415600797e1),
    (8, 6, 2.01540675504778934086186788979e1),
    (8, 7, -4.34898841810699588477366255144e1),
    (9, 0, 4.77662536438264365890433908527e-1),
    (9, 3, -2.48811461997166764192642586468),
    (9, 4, -5.90290826836842996371446475743e-1),
    (9, 5, 2.12300514481811942347288949897e1),
    (9, 6, 1.52792336328824235832596922938e1),
    (9, 7, -3.32882109689848629194453265587e1),
    (9, 8, -2.03312017085086261358222928593e-2),
    (10, 0, -9.3714243008598732571704021658e-1),
    (10, 3, 5.18637242884406370830023853209),
    (10, 4, 1.09143734899672957818500254654),
    (10, 5, -8.14978701074692612513997267357),
    (10, 6, -1.85200656599969598641566180701e1),
    (10, 7, 2.27394870993505042818970056734e1),
    (10, 8, 2.49360555267965238987089396762),
    (10, 9, -3.0467644718982195003823669022),
    (11, 0, 2.27331014751653820792359768449),
    (11, 3, -1.05344954667372501984066689879e1),
    (11, 4, -2.00087205822486249909675718444),
    (11, 5, -1.79589318631187989172765950534e1),
    (11, 6, 2.79488845294199600508499808837e1),
    (11, 7, -2.85899827713502369474065508674),
    (11, 8, -8.87285693353062954433549289258),
    (11, 9, 1.23605671757943030647266201528e1),
    (11, 10, 6.43392746015763530355970484046e-1),
    // stage 12 gives the solution: its row is B
    (12, 0, 5.42937341165687622380535766363e-2),
    (12, 5, 4.45031289275240888144113950566),
    (12, 6, 1.89151789931450038304281599044),
    (12, 7, -5.8012039600105847814672114227),
    (12, 8, 3.1116436695781989440891606237e-1),
    (12, 9, -1.52160949662516078556178806805e-1),
    (12, 10, 2.01365400804030348374776537501e-1),
    (12, 11, 4.47106157277725905176885569043e-2),
    // stages 13..15: the continuous extension
    (13, 0, 5.61675022830479523392909219681e-2),
    (13, 6, 2.53500210216624811088794765333e-1),
    (13, 7, -2.46239037470802489917441475441e-1),
    (13, 8, -1.24191423263816360469010140626e-1),
    (13, 9, 1.5329179827876569731206322685e-1),
    (13, 10, 8.20105229563468988491666602057e-3),
    (13, 11, 7.56789766054569976138603589584e-3),
    (13, 12, -8.298e-3),
    (14, 0, 3.18346481635021405060768473261e-2),
    (14, 5, 2.83009096723667755288322961402e-2),
    (14, 6, 5.35419883074385676223797384372e-2),
    (14, 7, -5.49237485713909884646569340306e-2),
    (14, 10, -1.08347328697249322858509316994e-4),
    (14, 11, 3.82571090835658412954920192323e-4),
    (14, 12, -3.40465008687404560802977114492e-4),
    (14, 13, 1.41312443674632500278074618366e-1),
    (15, 0, -4.28896301583791923408573538692e-1),
    (15, 5, -4.69762141536116384314449447206),
    (15, 6, 7.68342119606259904184240953878),
    (15, 7, 4.06898981839711007970213554331),
    (15, 8, 3.56727187455281109270669543021e-1),
    (15, 12, -1.39902416515901462129418009734e-3),
    (15, 13, 2.9475147891527723389556272149),
    (15, 14, -9.15095847217987001081870187138),
];

/// `A[ROWS[s]..ROWS[s + 1]]` is row s of the Butcher matrix (A is sorted by row).
const ROWS: [usize; 17] = {
    let mut r = [0usize; 17];
    let mut s = 0;
    while s < 17 {
        let mut k = 0;
        while k < A.len() && A[k].0 < s {
            k += 1;
        }
        r[s] = k;
        s += 1;
    }
    r
};

/// 5th-order error weights (stages 0..11).
const E5: [(usize, f64); 8] = [
    (0, 0.1312004499419488073250102996e-1),
    (5, -0.1225156446376204440720569753e1),
    (6, -0.4957589496572501915214079952),
    (7, 0.1664377182454986536961530415e1),
    (8, -0.3503288487499736816886487290),
    (9, 0.3341791187130174790297318841),
    (10, 0.8192320648511571246570742613e-1),
    (11, -0.2235530786388629525884427845e-1),
];

/// 3rd-order error weights: B minus the embedded 3rd-order weights at stages 0, 8, 11.
const E3_SHIFT: [(usize, f64); 3] = [
    (0, 0.244094488188976377952755905512),
    (8, 0.733846688281611857341361741547),
    (11, 0.220588235294117647058823529412e-1),
];

/// Coefficients of the continuous extension, rows 4..7 of the interpolant.
const D: [[(usize, f64); 12]; 4] = [
    [
        (0, -0.84289382761090128651353491142e1),
        (5, 0.56671495351937776962531783590),
        (6, -0.30689499459498916912797304727e1),
        (7, 0.23846676565120698287728149680e1),
        (8, 0.21170345824450282767155149946e1),
        (9, -0.87139158377797299206789907490),
        (10, 0.22404374302607882758541771650e1),
        (11, 0.63157877876946881815570249290),
        (12, -0.88990336451333310820698117400e-1),
        (13, 0.18148505520854727256656404962e2),
        (14, -0.91946323924783554000451984436e1),
        (15, -0.44360363875948939664310572000e1),
    ],
    [
        (0, 0.10427508642579134603413151009e2),
        (5, 0.24228349177525818288430175319e3),
        (6, 0.16520045171727028198505394887e3),
        (7, -0.37454675472269020279518312152e3),
        (8, -0.22113666853125306036270938578e2),
        (9, 0.77334326684722638389603898808e1),
        (10, -0.30674084731089398182061213626e2),
        (11, -0.93321305264302278729567221706e1),
        (12, 0.15697238121770843886131091075e2),
        (13, -0.31139403219565177677282850411e2),
        (14, -0.93529243588444783865713862664e1),
        (15, 0.35816841486394083752465898540e2),
    ],
    [
        (0, 0.19985053242002433820987653617e2),
        (5, -0.38703730874935176555105901742e3),
        (6, -0.18917813819516756882830838328e3),
        (7, 0.52780815920542364900561016686e3),
        (8, -0.11573902539959630126141871134e2),
        (9, 0.68812326946963000169666922661e1),
        (10, -0.10006050966910838403183860980e1),
        (11, 0.77771377980534432092869265740),
        (12, -0.27782057523535084065932004339e1),
        (13, -0.60196695231264120758267380846e2),
        (14, 0.84320405506677161018159903784e2),
        (15, 0.11992291136182789328035130030e2),
    ],
    [
        (0, -0.25693933462703749003312586129e2),
        (5, -0.15418974869023643374053993627e3),
        (6, -0.23152937917604549567536039109e3),
        (7, 0.35763911791061412378285349910e3),
        (8, 0.93405324183624310003907691704e2),
        (9, -0.37458323136451633156875139351e2),
        (10, 0.10409964950896230045147246184e3),
        (11, 0.29840293426660503123344363579e2),
        (12, -0.43533456590011143754432175058e2),
        (13, 0.96324553959188282948394950600e2),
        (14, -0.39177261675615439165231486172e2),
        (15, -0.14972683625798562581422125276e3),
    ],
];

/// Tolerances and limits.
#[derive(Clone, Copy, Debug)]
pub struct Options {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// Largest step (`f64::INFINITY`: none).
    pub h_max: f64,
    /// Most steps.
    pub max_steps: usize,
    /// Whether accepted steps carry the 7th-order interpolant (3 more
    /// evaluations per step).
    pub dense: bool,
}

impl Default for Options {
    fn default() -> Options {
        Options {
            rtol: 1e-10,
            atol: 1e-12,
            h_max: f64::INFINITY,
            max_steps: 1_000_000,
            dense: true,
        }
    }
}

/// Counts of one integration.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    /// Accepted steps.
    pub accepted: usize,
    /// Rejected steps.
    pub rejected: usize,
    /// Right-hand-side evaluations.
    pub evaluations: usize,
}

/// An accepted step [t₀, t₁] with its continuous extension
/// y(t₀ + θh) = y₀ + θ(F₀ + (1−θ)(F₁ + θ(F₂ + (1−θ)(F₃ + θ(F₄ + (1−θ)(F₅ + θF₆)))))).
#[derive(Clone, Debug)]
pub struct DenseStep {
    /// Start of the step.
    pub t0: f64,
    /// End of the step.
    pub t1: f64,
    /// State at t₀.
    pub y0: Vec<f64>,
    /// State at t₁.
    pub y1: Vec<f64>,
    f: Vec<[f64; 7]>,
}

impl DenseStep {
    /// Component `i` of the interpolant at `t` (t₀ ≤ t ≤ t₁); without the
    /// continuous extension (`dense: false`) only the ends are exact.
    pub fn component(&self, i: usize, t: f64) -> f64 {
        let x = (t - self.t0) / (self.t1 - self.t0);
        let f = &self.f[i];
        let mut y = 0.0;
        for (k, fk) in f.iter().enumerate().rev() {
            y += fk;
            y *= if k % 2 == 0 { x } else { 1.0 - x };
        }
        self.y0[i] + y
    }

    /// The whole state at `t`.
    pub fn eval(&self, t: f64, out: &mut [f64]) {
        for (i, o) in out.iter_mut().enumerate() {
            *o = self.component(i, t);
        }
    }
}

/// The integrator's work space, reusable across integrations of one size.
pub struct Dop853 {
    k: Vec<Vec<f64>>,
    tmp: Vec<f64>,
    y_new: Vec<f64>,
}

impl Dop853 {
    /// Work space for systems of dimension `n`.
    pub fn new(n: usize) -> Dop853 {
        Dop853 {
            k: vec![vec![0.0; n]; 16],
            tmp: vec![0.0; n],
            y_new: vec![0.0; n],
        }
    }

    fn stage<F: FnMut(f64, &[f64], &mut [f64])>(
        &mut self,
        f: &mut F,
        s: usize,
        t: f64,
        h: f64,
        y: &[f64],
    ) {
        self.tmp.copy_from_slice(y);
        for &(_, j, a) in &A[ROWS[s]..ROWS[s + 1]] {
            let ha = h * a;
            for (t, kj) in self.tmp.iter_mut().zip(&self.k[j]) {
                *t += ha * kj;
            }
        }
        f(t + C[s] * h, &self.tmp, &mut self.k[s]);
    }

    /// Integrate from (t0, y0) to t1 (t1 > t0); `observe` sees every accepted
    /// step. Returns the final state and the counts.
    pub fn integrate<F, O>(
        &mut self,
        mut f: F,
        t0: f64,
        y0: &[f64],
        t1: f64,
        opts: &Options,
        mut observe: O,
    ) -> Result<(Vec<f64>, Stats), IntegrateError>
    where
        F: FnMut(f64, &[f64], &mut [f64]),
        O: FnMut(&DenseStep),
    {
        let n = y0.len();
        let mut stats = Stats::default();
        let mut y = y0.to_vec();
        let mut t = t0;
        f(t, &y, &mut self.k[0]);
        stats.evaluations += 1;
        let mut h = self.initial_step(&mut f, (t, &y), t1 - t0, opts);
        stats.evaluations += 1;
        let mut rejected_last = false;
        // one step value, updated in place (no allocation per step)
        let mut step = DenseStep {
            t0: t,
            t1: t,
            y0: y.clone(),
            y1: y.clone(),
            f: vec![[0.0; 7]; n],
        };
        while t < t1 {
            if stats.accepted + stats.rejected >= opts.max_steps {
                return Err(IntegrateError::TooManySteps {
                    max: opts.max_steps,
                    t,
                });
            }
            if h < 10.0 * f64::EPSILON * t.abs().max(1e-300) {
                return Err(IntegrateError::StepUnderflow { t, h });
            }
            let last = t + h >= t1;
            if last {
                h = t1 - t;
            }
            let err = self.trial(&mut f, t, h, &y, opts);
            stats.evaluations += 11;
            if !err.is_finite() || self.y_new.iter().any(|x| !x.is_finite()) {
                // a non-finite trial state: shrink, and give up when h underflows
                h *= 0.2;
                stats.rejected += 1;
                rejected_last = true;
                if h < 10.0 * f64::EPSILON * t.abs().max(1e-300) {
                    return Err(IntegrateError::NonFinite { t });
                }
                continue;
            }
            if err > 1.0 {
                h *= (0.9 * err.powf(-1.0 / 8.0)).max(0.2);
                stats.rejected += 1;
                rejected_last = true;
                continue;
            }
            // accepted: k[12] = f(t + h, y_new) is the next step's k[0]
            let t_new = if last { t1 } else { t + h };
            f(t_new, &self.y_new, &mut self.k[12]);
            stats.evaluations += 1;
            stats.accepted += 1;
            step.t0 = t;
            step.t1 = t_new;
            step.y0.copy_from_slice(&y);
            step.y1.copy_from_slice(&self.y_new);
            if opts.dense {
                self.dense(&mut f, (t, h), &y, &mut step);
                stats.evaluations += 3;
            } else {
                for i in 0..n {
                    step.f[i][0] = self.y_new[i] - y[i];
                }
            }
            observe(&step);
            t = t_new;
            y.copy_from_slice(&self.y_new);
            let k12 = std::mem::take(&mut self.k[12]);
            self.k[12] = std::mem::replace(&mut self.k[0], k12);
            let mut factor = (0.9 * err.max(1e-10).powf(-1.0 / 8.0)).clamp(0.2, 10.0);
            if rejected_last {
                factor = factor.min(1.0);
            }
            rejected_last = false;
            h = (h * factor).min(opts.h_max);
        }
        Ok((y, stats))
    }

    /// Hairer's initial step: h₀ = 0.01 ‖y‖/‖f‖, refined by an estimate of
    /// the second derivative from one Euler step (one evaluation, into k₁);
    /// k₀ = f(t, y) on entry.
    fn initial_step<F: FnMut(f64, &[f64], &mut [f64])>(
        &mut self,
        f: &mut F,
        (t, y): (f64, &[f64]),
        span: f64,
        opts: &Options,
    ) -> f64 {
        let n = y.len();
        let norm = |v: &[f64]| {
            (v.iter()
                .enumerate()
                .map(|(i, x)| (x / scale(opts, y, y, i)).powi(2))
                .sum::<f64>()
                / n.max(1) as f64)
                .sqrt()
        };
        let (d0, d1) = (norm(y), norm(&self.k[0]));
        let mut h = if d0 < 1e-5 || d1 < 1e-5 {
            1e-6
        } else {
            0.01 * d0 / d1
        };
        h = h.min(span).min(opts.h_max);
        for i in 0..n {
            self.tmp[i] = y[i] + h * self.k[0][i];
        }
        f(t + h, &self.tmp, &mut self.k[1]);
        let diff: Vec<f64> = (0..n).map(|i| (self.k[1][i] - self.k[0][i]) / h).collect();
        let d2 = norm(&diff);
        let h1 = if d1.max(d2) <= 1e-15 {
            (h * 1e-3).max(1e-6)
        } else {
            (0.01 / d1.max(d2)).powf(1.0 / 8.0)
        };
        (100.0 * h).min(h1).min(span).min(opts.h_max)
    }

    /// One trial step of size h from (t, y): stages 1–11, the 8th-order
    /// solution into `y_new` (row 12 of A is B), and the error norm of the
    /// 5th- and 3rd-order estimates combined (≤ 1 accepts).
    fn trial<F: FnMut(f64, &[f64], &mut [f64])>(
        &mut self,
        f: &mut F,
        t: f64,
        h: f64,
        y: &[f64],
        opts: &Options,
    ) -> f64 {
        let n = y.len();
        for s in 1..12 {
            self.stage(f, s, t, h, y);
        }
        self.y_new.copy_from_slice(y);
        for &(_, j, b) in &A[ROWS[12]..ROWS[13]] {
            for (yn, kj) in self.y_new.iter_mut().zip(&self.k[j]) {
                *yn += h * b * kj;
            }
        }
        let (mut e5, mut e3) = (0.0, 0.0);
        for i in 0..n {
            let sc = scale(opts, y, &self.y_new, i);
            let mut a5 = 0.0;
            for &(j, w) in &E5 {
                a5 += w * self.k[j][i];
            }
            let mut a3 = self.y_new[i] - y[i];
            a3 /= h;
            for &(j, w) in &E3_SHIFT {
                a3 -= w * self.k[j][i];
            }
            e5 += (a5 / sc).powi(2);
            e3 += (a3 / sc).powi(2);
        }
        let denom = e5 + 0.01 * e3;
        if denom > 0.0 {
            h.abs() * e5 / (denom * n as f64).sqrt()
        } else {
            0.0
        }
    }

    /// The accepted step's dense-output coefficients (stages 13–15).
    fn dense<F: FnMut(f64, &[f64], &mut [f64])>(
        &mut self,
        f: &mut F,
        (t, h): (f64, f64),
        y: &[f64],
        step: &mut DenseStep,
    ) {
        for s in 13..16 {
            self.stage(f, s, t, h, y);
        }
        for (i, fi) in step.f.iter_mut().enumerate() {
            let dy = self.y_new[i] - y[i];
            let (f0, f1) = (self.k[0][i], self.k[12][i]);
            fi[0] = dy;
            fi[1] = h * f0 - dy;
            fi[2] = 2.0 * dy - h * (f1 + f0);
            for (r, row) in D.iter().enumerate() {
                fi[3 + r] = h * row.iter().map(|&(j, d)| d * self.k[j][i]).sum::<f64>();
            }
        }
    }
}

/// The error scale of component i: atol + rtol max(|yᵢ|, |zᵢ|).
fn scale(opts: &Options, y: &[f64], z: &[f64], i: usize) -> f64 {
    opts.atol + opts.rtol * y[i].abs().max(z[i].abs())
}

/// Integrate y' = f(t, y) from (t0, y0) to t1 with DOP853 (see [`Dop853::integrate`]).
pub fn dop853<F, O>(
    f: F,
    t0: f64,
    y0: &[f64],
    t1: f64,
    opts: &Options,
    observe: O,
) -> Result<(Vec<f64>, Stats), IntegrateError>
where
    F: FnMut(f64, &[f64], &mut [f64]),
    O: FnMut(&DenseStep),
{
    Dop853::new(y0.len()).integrate(f, t0, y0, t1, opts, observe)
}
