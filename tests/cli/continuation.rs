//! `pendula continue` as a user runs it: the damped Duffing oscillator's
//! hysteresis loop against long integrations, the free pendulum's backbone
//! against its exact period, a period doubling of the driven pendulum and
//! its period-2 orbit, model 1 through its resonance against its chart and
//! its series, and the exit code of a run that stops early.

use super::{json_document, pendula};
use serde_json::Value;
use std::f64::consts::{PI, TAU};

fn points(doc: &Value, branch: usize) -> &Vec<Value> {
    doc["branches"][branch]["points"].as_array().unwrap()
}

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap()
}

fn tagged(doc: &Value, branch: usize, tag: &str) -> Vec<f64> {
    points(doc, branch)
        .iter()
        .filter(|p| p["tag"] == tag)
        .map(|p| num(&p["value"]))
        .collect()
}

fn state(p: &Value) -> Vec<f64> {
    p["state"].as_array().unwrap().iter().map(num).collect()
}

fn csv_list(v: &[f64]) -> String {
    v.iter()
        .map(|x| format!("{x:e}"))
        .collect::<Vec<_>>()
        .join(",")
}

/// |y(2π) − y₀| and |y(4π) − y₀| (max norm) from `y0` under `set`, by
/// `simulate` (DOP853, rtol 1e-12): one and two forcing periods.
fn gaps_after_one_and_two_periods(model: &str, set: &str, y0: &[f64]) -> (f64, f64) {
    let rows = flow(model, set, y0, 2.0 * TAU, 2);
    let gap = |r: &[f64]| (r[0] - y0[0]).abs().max((r[1] - y0[1]).abs());
    (gap(&rows[1]), gap(&rows[2]))
}

/// The states of a long integration (`simulate`, DOP853 at rtol 1e-12) from
/// `y0` at `samples` + 1 equally spaced times from 0 to `t_end`.
fn flow(model: &str, set: &str, y0: &[f64], t_end: f64, samples: usize) -> Vec<Vec<f64>> {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("sim.csv");
    let o = pendula(&[
        "simulate",
        model,
        "--set",
        set,
        "--initial",
        &csv_list(y0),
        "--t-end",
        &t_end.to_string(),
        "--samples",
        &samples.to_string(),
        "--rtol",
        "1e-12",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    std::fs::read_to_string(&out)
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| l.split(',').skip(1).map(|x| x.parse().unwrap()).collect())
        .collect()
}

/// |S y₀ − y₀| for the driven pendulum's symmetry S: θ → −θ, τ → τ + π,
/// S y₀ = −y(π): zero for an S-symmetric orbit (θ(τ + π) = −θ(τ)).
fn asymmetry(set_f: &str, y0: &[f64]) -> (f64, Vec<f64>) {
    let rows = flow(DRIVEN, set_f, y0, TAU / 2.0, 1);
    let image: Vec<f64> = rows[1].iter().map(|v| -v).collect();
    let gap = (image[0] - y0[0]).abs().max((image[1] - y0[1]).abs());
    (gap, image)
}

/// The damped driven pendulum of the doubling tests, Ω = 2, δ = 0.2.
const DRIVEN: &str = "derivations/damped_driven_pendulum.toml";
const DRIVEN_SET: &str = "Omega=2,delta=0.2,mu=1";

/// Its branch from rest at f = 0.5 to f = 8 (with `extra` options): the
/// process's output and the document it wrote.
fn driven_branch(extra: &[&str]) -> (std::process::Output, Value) {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("branch.json");
    let base = [
        "continue",
        DRIVEN,
        "--vary",
        "f=0.5:8",
        "--set",
        DRIVEN_SET,
        "--initial",
        "zero",
    ];
    let o = pendula(&[&base[..], extra, &["--out", out.to_str().unwrap()]].concat());
    let text = std::fs::read_to_string(&out)
        .unwrap_or_else(|_| panic!("no document: {}", String::from_utf8_lossy(&o.stderr)));
    (o, serde_json::from_str(&text).unwrap())
}

/// Its branch from rest with `--switch BP`: branch 0 the S-symmetric orbits,
/// complete at f = 8, branch 1 the orbits crossing them at the first branch
/// point, which turns back and forth between the branch points where it
/// meets the symmetric orbits shifted by 2π, never reaching f = 8: it stops
/// at its 400 points, incomplete (exit code 4).
fn asymmetric_branch() -> Value {
    let (o, doc) = driven_branch(&["--switch", "BP"]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(4), "{stderr}");
    assert!(stderr.contains("raise --max-points (now 400)"), "{stderr}");
    assert_eq!(doc["branches"][0]["complete"], true);
    assert_eq!(points(&doc, 1).len(), 400);
    doc
}

/// The first point of `branch` tagged `tag` with the parameter in `range`.
fn first_tagged(run: &[Value], tag: &str, range: std::ops::Range<f64>) -> usize {
    run.iter()
        .position(|p| p["tag"] == tag && range.contains(&num(&p["value"])))
        .unwrap_or_else(|| panic!("no {tag} in {range:?}"))
}

/// The damped driven pendulum is symmetric under S: θ → −θ, τ → τ + π. Its
/// branch from rest is of S-symmetric orbits; near f = 0.762 a multiplier
/// reaches +1 and the continuation locates a branch point there, staying on
/// the symmetric orbits (f grows through it; the orbits after it are
/// S-symmetric too). `--switch BP` follows the branch crossing there: its
/// orbits close after 2π, are not S-symmetric, and their S-images are other
/// orbits of the same f; its first period doubling is near f = 0.79 (a
/// multiplier −1), and it turns at the branch points where it meets the
/// symmetric orbits shifted by 2π, each located.
#[test]
fn the_driven_pendulum_breaks_its_symmetry_at_a_branch_point_switched_to() {
    let doc = asymmetric_branch();
    let run = points(&doc, 0);
    assert_eq!(
        tagged(&doc, 0, "BP").len(),
        1,
        "{:?}",
        tagged(&doc, 0, "BP")
    );
    let bp = first_tagged(run, "BP", 0.7..0.8);
    let value = |i: usize| num(&run[i]["value"]);
    assert!(value(bp - 1) < value(bp) && value(bp) < value(bp + 1));
    let m = &run[bp]["multipliers"];
    let one = (0..2).any(|k| (num(&m[k]["re"]) - 1.0).abs() < 1e-4 && num(&m[k]["im"]) == 0.0);
    assert!(one, "multipliers at the branch point: {m}");
    for i in [bp - 2, bp, bp + 2] {
        let set_f = format!("{DRIVEN_SET},f={}", value(i));
        let (gap, _) = asymmetry(&set_f, &state(&run[i]));
        assert!(
            gap < 1e-6,
            "the orbit at f = {} is not symmetric: {gap:e}",
            value(i)
        );
    }
    let crossing = points(&doc, 1);
    assert_eq!(doc["branches"][1]["multiple"], 1);
    assert!((num(&crossing[0]["value"]) - value(bp)).abs() < 1e-3);
    let p = &crossing[5];
    let set_f = format!("{DRIVEN_SET},f={}", num(&p["value"]));
    let y0 = state(p);
    let (gap, image) = asymmetry(&set_f, &y0);
    assert!(
        gap > 1e-3,
        "the crossing branch's orbit is symmetric: {gap:e}"
    );
    for y in [&y0, &image] {
        let (one, _) = gaps_after_one_and_two_periods(DRIVEN, &set_f, y);
        assert!(one < 1e-8, "{y:?} does not close after 2π: {one:e}");
    }
    let first = crossing
        .iter()
        .position(|p| p["tag"] != "")
        .expect("a bifurcation on the crossing branch");
    assert_eq!(crossing[first]["tag"], "PD", "{}", crossing[first]);
    assert!((0.78..0.80).contains(&num(&crossing[first]["value"])));
    let m = &crossing[first]["multipliers"];
    let minus_one = (0..2).any(|k| (num(&m[k]["re"]) + 1.0).abs() < 1e-6);
    assert!(minus_one, "{m}");
    // the crossing branch turns at the branch points where it meets the
    // symmetric orbits shifted by 2π (f ≈ 6.481 and 0.762), each pass
    // located there, none passed onto the other branch unseen (whose own
    // fold is at f ≈ 6.4875)
    let turns = tagged(&doc, 1, "BP");
    let near = |x: f64| turns.iter().filter(|b| (*b - x).abs() < 1e-3).count();
    assert!(near(6.481) >= 2 && near(0.7623) >= 1, "{turns:?}");
    let folds = tagged(&doc, 1, "fold");
    assert!(folds.iter().all(|f| (f - 6.4875).abs() > 1e-3), "{folds:?}");
}

/// max |X| over the last `periods` forcing periods of a long integration
/// (`simulate`, DOP853) from `start` at Ω.
fn late_amplitude(set: &str, start: &[f64], t_end: f64, periods: f64) -> f64 {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("sim.csv");
    let samples = (t_end / TAU * 64.0) as usize;
    let o = pendula(&[
        "simulate",
        "derivations/damped_duffing.toml",
        "--set",
        set,
        "--initial",
        &csv_list(start),
        "--t-end",
        &t_end.to_string(),
        "--samples",
        &samples.to_string(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&out).unwrap();
    let rows: Vec<Vec<f64>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    rows.iter()
        .filter(|r| r[0] >= t_end - periods * TAU)
        .map(|r| r[1].abs())
        .fold(0.0, f64::max)
}

/// max |X| of the stable points of `run` between its indices `range`, at Ω
/// by linear interpolation (the run monotone in Ω there).
fn branch_amplitude(run: &[Value], range: std::ops::Range<usize>, omega: f64) -> f64 {
    let pts: Vec<(f64, f64)> = run[range]
        .iter()
        .map(|p| (num(&p["value"]), num(&p["max"][0])))
        .collect();
    for w in pts.windows(2) {
        let ((a, fa), (b, fb)) = (w[0], w[1]);
        if (a - omega) * (b - omega) <= 0.0 {
            return fa + (fb - fa) * (omega - a) / (b - a);
        }
    }
    panic!("Ω = {omega} is not on the branch piece");
}

/// The damped Duffing oscillator X'' + δX' + Ω²X + β₃X³ = f cos τ through
/// its primary resonance: two folds bound the hysteresis loop, and long
/// integrations started on a branch just past each fold jump to the other
/// branch, while just before it they stay: the folds lie where the jumps
/// happen, to the sweep's resolution (0.01 in Ω).
#[test]
fn duffing_folds_are_where_long_integrations_jump_between_branches() {
    let set = "delta=0.1,beta3=1,f=0.1,mu=1";
    let doc = json_document(&[
        "continue",
        "derivations/damped_duffing.toml",
        "--vary",
        "Omega=1.6:0.2",
        "--set",
        set,
        "--initial",
        "zero",
    ]);
    assert_eq!(doc["complete"], true);
    let run = points(&doc, 0);
    let folds: Vec<usize> = (0..run.len())
        .filter(|&i| run[i]["tag"] == "fold")
        .collect();
    assert_eq!(folds.len(), 2, "the hysteresis loop has two folds");
    let (upper, lower) = (num(&run[folds[0]]["value"]), num(&run[folds[1]]["value"]));
    assert!(
        upper < lower,
        "the upper branch's fold {upper} lies left of the lower's {lower}"
    );
    // between the folds the branch is unstable, outside them stable
    for (i, p) in run.iter().enumerate() {
        if p["tag"] == "fold" {
            continue;
        }
        let middle = i > folds[0] && i < folds[1];
        assert_eq!(p["stable"] == false, middle, "point {i}: {p}");
    }
    let with = |omega: f64| format!("Omega={omega},{set}");
    let upper_branch = 0..folds[0] + 1;
    let lower_branch = folds[1]..run.len();
    // on the branch of `pieces[0]` (true) or of `pieces[1]` (false): nearer
    // one than the other by a factor 4 (the branches lie far apart, and the
    // interpolation between the points is good to a few %)
    let on_first = |omega: f64, amplitude: f64, pieces: [&std::ops::Range<usize>; 2]| {
        let a = branch_amplitude(run, pieces[0].clone(), omega);
        let b = branch_amplitude(run, pieces[1].clone(), omega);
        let (da, db) = ((amplitude - a).abs(), (amplitude - b).abs());
        assert!(
            da < db / 4.0 || db < da / 4.0,
            "Ω = {omega}: late amplitude {amplitude}, branches {a}, {b}"
        );
        da < db
    };
    let start_of = |i: usize| state(&run[i]);
    let (t_end, periods) = (3000.0, 5.0);
    let pieces = [&upper_branch, &lower_branch];
    // just inside the loop from each fold: the run started on the branch stays
    let a = late_amplitude(&with(upper + 0.01), &start_of(folds[0] - 1), t_end, periods);
    assert!(
        on_first(upper + 0.01, a, pieces),
        "stays on the upper branch"
    );
    let b = late_amplitude(&with(lower - 0.01), &start_of(folds[1] + 1), t_end, periods);
    assert!(
        !on_first(lower - 0.01, b, pieces),
        "stays on the lower branch"
    );
    // just past each fold the branch started on has no orbit: the run ends
    // on the other branch, to 5 % of its amplitude there
    let near = |omega: f64, amplitude: f64, piece: &std::ops::Range<usize>| {
        let x = branch_amplitude(run, piece.clone(), omega);
        let close = (amplitude - x).abs() < 0.05 * x;
        assert!(
            close,
            "Ω = {omega}: late amplitude {amplitude}, the branch's {x}"
        );
    };
    let a = late_amplitude(&with(upper - 0.01), &start_of(folds[0]), t_end, periods);
    near(upper - 0.01, a, &lower_branch);
    let b = late_amplitude(&with(lower + 0.01), &start_of(folds[1]), t_end, periods);
    near(lower + 0.01, b, &upper_branch);
}

/// K(m) by the arithmetic–geometric mean: K = π / (2 AGM(1, √(1 − m))).
fn elliptic_k(m: f64) -> f64 {
    let (mut a, mut b) = (1.0f64, (1.0 - m).sqrt());
    // quadratic convergence: 40 steps reach rounding from any m < 1
    for _ in 0..40 {
        (a, b) = (0.5 * (a + b), (a * b).sqrt());
    }
    PI / (2.0 * a)
}

/// The free pendulum q'' = −μ sin(q/μ) (μ = 1: q is the angle, τ = √(g/l) t):
/// its backbone from θ₀ = 0.05 to 3.0 has the exact period 4K(sin²(θ₀/2))
/// at every point, to 1e-9.
#[test]
fn the_pendulum_backbone_has_the_exact_period_from_0_05_to_3() {
    let doc = json_document(&[
        "continue",
        "derivations/simple_pendulum.toml",
        "--vary",
        "q=0.05:3.0",
        "--set",
        "mu=1",
    ]);
    assert_eq!(doc["header"]["family"], "backbone q");
    let run = points(&doc, 0);
    assert!(run.len() >= 20, "{} points", run.len());
    assert_eq!(num(&run[0]["value"]), 0.05);
    assert!((num(&run[run.len() - 1]["value"]) - 3.0).abs() < 1e-12);
    for p in run {
        let theta0 = num(&p["value"]);
        let exact = 4.0 * elliptic_k((theta0 / 2.0).sin().powi(2));
        let period = num(&p["period"]);
        assert!(
            (period - exact).abs() < 1e-9 * exact,
            "θ₀ = {theta0}: period {period}, 4K = {exact}"
        );
        // the amplitude is the turning point: q(0) = θ₀, q'(0) = 0
        assert!((state(p)[0] - theta0).abs() < 1e-12 && state(p)[1].abs() < 1e-9);
    }
}

/// A point of `run` before its doubling at `pd` by more than 0.02 in f.
fn before_the_doubling(run: &[Value], pd: usize) -> usize {
    (0..pd)
        .rev()
        .find(|&i| num(&run[i]["value"]) < num(&run[pd]["value"]) - 0.02)
        .expect("a point before the doubling")
}

/// From a point of the crossing branch before its doubling near f = 0.79,
/// toward f = 8 with `--switch`: the process's output and its document.
fn period_two_run() -> (std::process::Output, Value) {
    let whole = asymmetric_branch();
    let run = points(&whole, 1);
    let start = &run[before_the_doubling(run, first_tagged(run, "PD", 0.75..0.85))];
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("two.json");
    let o = pendula(&[
        "continue",
        DRIVEN,
        "--vary",
        &format!("f={}:8", num(&start["value"])),
        "--set",
        DRIVEN_SET,
        "--initial",
        &csv_list(&state(start)),
        "--switch",
        "--out",
        out.to_str().unwrap(),
    ]);
    let text = std::fs::read_to_string(&out)
        .unwrap_or_else(|_| panic!("no document: {}", String::from_utf8_lossy(&o.stderr)));
    (o, serde_json::from_str(&text).unwrap())
}

/// The damped driven pendulum θ'' + δθ' + Ω² sin θ = f cos τ (Ω = 2, δ =
/// 0.2) on the branch crossing its symmetric orbits at f ≈ 0.762 (max |θ| ≈
/// 3): a period doubling near f = 0.79 where a real multiplier is −1; `--switch`
/// finds the period-2 orbit, of period 4π, that closes after two forcing
/// periods and not after one, with the multipliers' product Liouville's
/// e^(−4πδ).
#[test]
fn a_period_doubling_of_the_driven_pendulum_switches_to_its_period_2_orbit() {
    let (model, set) = (DRIVEN, DRIVEN_SET);
    let whole = asymmetric_branch();
    let run = points(&whole, 1);
    let pd = first_tagged(run, "PD", 0.75..0.85);
    assert!(num(&run[pd]["max"][0]) > 2.5, "{}", run[pd]);
    let before = before_the_doubling(run, pd);
    let from = num(&run[before]["value"]);
    let doc = json_document(&[
        "continue",
        model,
        "--vary",
        &format!("f={from}:1.2"),
        "--set",
        set,
        "--initial",
        &csv_list(&state(&run[before])),
        "--switch",
    ]);
    let first = tagged(&doc, 0, "PD");
    assert!(
        (first[0] - num(&run[pd]["value"])).abs() < 1e-6,
        "{first:?}"
    );
    let at_pd = points(&doc, 0).iter().find(|p| p["tag"] == "PD").unwrap();
    let m = &at_pd["multipliers"];
    let minus_one =
        (0..2).any(|k| (num(&m[k]["re"]) + 1.0).abs() < 1e-6 && num(&m[k]["im"]) == 0.0);
    assert!(minus_one, "multipliers at the doubling: {m}");
    let doubled = &doc["branches"][1];
    assert_eq!(doubled["multiple"], 2);
    let delta = 0.2;
    for p in points(&doc, 1).iter().take(10) {
        assert!((num(&p["period"]) - 2.0 * TAU).abs() < 1e-12);
        let m = &p["multipliers"];
        let product = num(&m[0]["re"]) * num(&m[1]["re"]) - num(&m[0]["im"]) * num(&m[1]["im"]);
        let liouville = (-delta * 2.0 * TAU).exp();
        assert!(
            (product - liouville).abs() < 1e-6 * liouville,
            "{product} against {liouville}"
        );
    }
    // a point of the period-2 branch away from the doubling: it closes
    // after 4π, not after 2π
    let p = &points(&doc, 1)[5];
    let y0 = state(p);
    let f = num(&p["value"]);
    let (one, two) = gaps_after_one_and_two_periods(model, &format!("{set},f={f}"), &y0);
    assert!(one > 1e-3, "one period closes it: {one:e}");
    assert!(two < 1e-8, "two periods do not: {two:e}");
}

/// Model 1 (exact equation) at μ = 5, ν = 1.
const MODEL1: &str = "derivations/elliptic_pendulum.toml";

/// Its branch over Ω = `range` (FROM:TO), from the series.
fn model1_branch(range: &str) -> Value {
    let vary = format!("Omega={range}");
    json_document(&["continue", MODEL1, "--vary", &vary, "--set", "nu=1,mu=5"])
}

/// Model 1 at μ = 5, ν = 1: the continuation from Ω = 0.3 locates the
/// period doublings at the edges of the tongue the chart shows, each
/// between the chart's last stable and first unstable cell, and more
/// precisely: the orbit 1e-5 outside each is stable, 1e-5 inside unstable.
#[test]
fn model1_period_doublings_are_the_chart_tongue_edges_located() {
    let model = MODEL1;
    let doc = model1_branch("0.3:0.99");
    let pd = tagged(&doc, 0, "PD");
    assert_eq!(pd.len(), 2, "{pd:?}");
    let chart = json_document(&[
        "chart",
        model,
        "--x",
        "Omega=0.05:2.525:100",
        "--set",
        "nu=1,mu=5",
        "--initial",
        "0,1/(Omega^2-1)",
        "--max-state",
        "10*mu",
    ]);
    let cells: Vec<(f64, String)> = chart["cells"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| (num(&c["x"]), c["class"].as_str().unwrap().to_string()))
        .collect();
    for (k, edge) in pd.iter().enumerate() {
        let i = cells.iter().position(|c| c.0 > *edge).unwrap();
        let (left, right) = (&cells[i - 1], &cells[i]);
        let expect = if k == 0 {
            ("stable", "unstable")
        } else {
            ("unstable", "stable")
        };
        assert_eq!(
            (left.1.as_str(), right.1.as_str()),
            expect,
            "edge {edge} between {left:?} and {right:?}"
        );
        for (shift, stable) in [(-1e-5, k == 0), (1e-5, k == 1)] {
            let s = json_document(&[
                "stability",
                model,
                "--set",
                &format!("Omega={},nu=1,mu=5", edge + shift),
                "--format",
                "json",
            ]);
            assert_eq!(
                s["stable"],
                stable,
                "Ω = {} ({edge} {shift:+e})",
                edge + shift
            );
        }
    }
}

/// The branch from Ω = 1.9 at μ = 5, ν = 1 crosses the chart's one-cell
/// tongue at Ω = 1.5 (the third parametric resonance): its two period
/// doublings bracket the chart's unstable cell, within 10⁻³ of it, and the
/// orbit between them is unstable.
#[test]
fn model1_narrow_tongue_at_1_5_is_found_from_above() {
    let model = MODEL1;
    let doc = model1_branch("1.9:1.01");
    let pd = tagged(&doc, 0, "PD");
    assert_eq!(pd.len(), 2, "{pd:?}");
    let (lo, hi) = (pd[0].min(pd[1]), pd[0].max(pd[1]));
    assert!(lo < 1.5 && hi > 1.5 && hi - lo < 1e-3, "{pd:?}");
    let s = json_document(&[
        "stability",
        model,
        "--set",
        &format!("Omega={},nu=1,mu=5", 0.5 * (lo + hi)),
        "--format",
        "json",
    ]);
    assert_eq!(s["stable"], false);
    assert_eq!(tagged(&doc, 0, "fold").len(), 1);
}

/// Away from the resonances the branch is the closed-form series: at Ω =
/// 0.7, 1.3 and 1.5 (branches from Ω = 0.3 and from Ω = 1.9) the orbit's
/// φ'(0) differs from the series through μ⁻³ by about its first omitted
/// term μ⁻⁴ q₄'(0) (between half and twice it), and adding that term
/// brings it at least 2.5 times closer.
#[test]
fn model1_branches_are_the_closed_form_series_within_its_error() {
    let model = MODEL1;
    let mu: f64 = 5.0;
    for (range, omega) in [("0.3:0.7", 0.7), ("1.9:1.3", 1.3), ("1.9:1.5", 1.5)] {
        let doc = model1_branch(range);
        let run = points(&doc, 0);
        let end = &run[run.len() - 1];
        assert!((num(&end["value"]) - omega).abs() < 1e-12);
        let orbit = state(end)[1];
        let sol = json_document(&[
            "solve",
            model,
            "--order",
            "4",
            "--set",
            &format!("Omega={omega},nu=1,mu=5"),
            "--format",
            "json",
        ]);
        // φ'(0) of order k: Σ n s_n over its sine harmonics, times μ⁻ᵏ
        let terms: Vec<f64> = sol["values"]["solutions"][0]["orders"]
            .as_array()
            .unwrap()
            .iter()
            .enumerate()
            .map(|(k, o)| {
                let slope: f64 = o["harmonics"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .filter(|h| h["kind"] == "sin")
                    .map(|h| num(&h["n"]) * num(&h["value"]))
                    .sum();
                slope * mu.powi(-(k as i32))
            })
            .collect();
        assert_eq!(terms.len(), 5);
        let through3: f64 = terms[..4].iter().sum();
        let (error, omitted) = (orbit - through3, terms[4]);
        assert!(
            error.abs() > 0.5 * omitted.abs() && error.abs() < 2.0 * omitted.abs(),
            "Ω = {omega}: error {error:e}, first omitted term {omitted:e}"
        );
        assert!(
            (orbit - through3 - omitted).abs() < error.abs() / 2.5,
            "Ω = {omega}"
        );
    }
}

/// A run that cannot go on writes the points it found with "complete":
/// false and exits with code 4: the period-2 branch of the driven pendulum
/// from its doubling near f = 0.79, whose multipliers grow past 10⁴ where
/// single shooting loses the orbit.
#[test]
fn a_continuation_that_stops_early_writes_its_points_and_exits_4() {
    let (o, doc) = period_two_run();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(4), "{stderr}");
    assert!(
        stderr.contains("the continuation stopped before its end"),
        "{stderr}"
    );
    assert_eq!(doc["complete"], false);
    assert_eq!(doc["branches"][0]["complete"], true);
    let doubled = &doc["branches"][1];
    assert_eq!(doubled["complete"], false);
    assert!(
        doubled["reason"]
            .as_str()
            .unwrap()
            .contains("the step fell below its minimum")
    );
    let last = points(&doc, 1).last().unwrap();
    let largest = num(&last["multipliers"][0]["re"]).abs();
    assert!(largest > 1e3, "{last}");
}

/// A model nobody bundled (the Mathieu copy in `benches/models/`, on the
/// portable form): along the rest solution at q = 0.5 the continuation in a
/// finds the branch point at a₀(q) (a multiplier through +1: a family of
/// periodic solutions crosses) and the period doublings at b₁(q) and a₁(q)
/// (period 2π against the forcing's π), against DLMF 28.6.1–3 through q⁵
/// (the next terms below 10⁻⁵ at q = 0.5).
#[test]
fn a_user_models_continuation_locates_the_mathieu_characteristic_values() {
    let doc = json_document(&[
        "continue",
        "benches/models/mathieu.toml",
        "--vary",
        "a=-0.5:2",
        "--set",
        "q=0.5",
        "--initial",
        "zero",
    ]);
    let q: f64 = 0.5;
    let a0 = -q.powi(2) / 2.0 + 7.0 * q.powi(4) / 128.0 - 29.0 * q.powi(6) / 2304.0
        + 68687.0 * q.powi(8) / 18874368.0;
    let b1 = 1.0 - q - q.powi(2) / 8.0 + q.powi(3) / 64.0
        - q.powi(4) / 1536.0
        - 11.0 * q.powi(5) / 36864.0;
    let a1 = 1.0 + q - q.powi(2) / 8.0 - q.powi(3) / 64.0 - q.powi(4) / 1536.0
        + 11.0 * q.powi(5) / 36864.0;
    let bp = tagged(&doc, 0, "BP");
    let pd = tagged(&doc, 0, "PD");
    assert_eq!(bp.len(), 1, "{bp:?}");
    assert_eq!(pd.len(), 2, "{pd:?}");
    assert!((bp[0] - a0).abs() < 1e-5, "a0: {} against {a0}", bp[0]);
    assert!((pd[0] - b1).abs() < 1e-5, "b1: {} against {b1}", pd[0]);
    assert!((pd[1] - a1).abs() < 1e-5, "a1: {} against {a1}", pd[1]);
}

/// Where single shooting loses a strongly unstable orbit, multiple shooting
/// follows it: the driven pendulum's period-2 branch from f = 1.3 (a
/// multiplier near −6·10³) stops before f = 1.6 with one segment (exit 4)
/// and reaches f = 2.5 with 4 and with 8, where the two agree on the largest
/// multiplier (beyond 10⁵) to 1e-8, the product of the multipliers is
/// Liouville's e^(−4πδ) to 1e-4, and the state comes back after 4π (to 3e-7).
#[test]
fn multiple_shooting_follows_the_period_2_branch_where_single_shooting_stops() {
    let (model, set) = (DRIVEN, DRIVEN_SET);
    let tmp = tempfile::tempdir().unwrap();
    let run = |args: &[&str], out: &str| {
        let path = tmp.path().join(out);
        let o = pendula(&[args, &["--out", path.to_str().unwrap()]].concat());
        let doc: Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        (o.status.code(), doc)
    };
    let (_, whole) = period_two_run();
    let doubled = points(&whole, 1);
    let p = doubled
        .iter()
        .min_by(|a, b| {
            (num(&a["value"]) - 1.3)
                .abs()
                .total_cmp(&(num(&b["value"]) - 1.3).abs())
        })
        .unwrap();
    assert!(num(&p["multipliers"][0]["re"]).abs() > 1e3, "{p}");
    let from = num(&p["value"]);
    let start = csv_list(&state(p));
    let vary = format!("f={from}:2.5");
    let args = |k: &'static str| -> Vec<String> {
        [
            "continue",
            model,
            "--vary",
            &vary,
            "--set",
            set,
            "--period",
            "4*pi",
            "--initial",
            &start,
            "--segments",
            k,
        ]
        .map(str::to_string)
        .to_vec()
    };
    let call = |k: &'static str, out: &str| {
        let a = args(k);
        run(&a.iter().map(String::as_str).collect::<Vec<_>>(), out)
    };
    let (code, single) = call("1", "k1.json");
    assert_eq!(code, Some(4));
    let last = num(&points(&single, 0).last().unwrap()["value"]);
    assert!(last < 1.6, "single shooting went to f = {last}");
    let (c4, four) = call("4", "k4.json");
    let (c8, eight) = call("8", "k8.json");
    assert_eq!((c4, c8), (Some(0), Some(0)));
    let end = |d: &Value| points(d, 0).last().unwrap().clone();
    let (e4, e8) = (end(&four), end(&eight));
    assert!((num(&e4["value"]) - 2.5).abs() < 1e-12);
    let (m4, m8) = (
        num(&e4["multipliers"][0]["re"]),
        num(&e8["multipliers"][0]["re"]),
    );
    assert!(
        m4.abs() > 1e5 && (m4 - m8).abs() < 1e-8 * m4.abs(),
        "{m4} against {m8}"
    );
    let product = m4 * num(&e4["multipliers"][1]["re"]);
    let liouville = (-0.2 * 2.0 * TAU).exp();
    assert!(
        (product - liouville).abs() < 1e-4 * liouville,
        "{product} against {liouville}"
    );
    // the state at the end comes back after 4π
    let y0 = state(&e4);
    let (_, two) = gaps_after_one_and_two_periods(model, &format!("{set},f=2.5"), &y0);
    // measured 2026-12-23: 3.1e-8 (Liouville's product 1.6e-5 off, the
    // small multiplier 1e-5 beside one of 1e5)
    assert!(two < 3e-7, "after 4π the state is {two:e} away");
}

/// The driven pendulum's period doubling near f = 6.48, on an orbit that
/// swings over the top (max |θ| ≈ 5.2): single shooting finds no period-2
/// orbit next to it (the flow over 4π from near the orbit is too sensitive
/// for Newton), multiple shooting on 4 segments does: its period is 4π, the
/// product of its multipliers Liouville's e^(−4πδ), and it closes after 4π
/// and not after 2π.
#[test]
fn multiple_shooting_switches_at_the_doubling_single_shooting_cannot() {
    let (model, set) = (DRIVEN, DRIVEN_SET);
    let whole = asymmetric_branch();
    let run = points(&whole, 1);
    let pd = run
        .iter()
        .position(|p| p["tag"] == "PD" && num(&p["value"]) > 5.0)
        .expect("a period doubling near f = 6.48");
    assert!(num(&run[pd]["max"][0]) > 5.0, "{}", run[pd]);
    let before = (0..pd)
        .rev()
        .find(|&i| (num(&run[i]["value"]) - 6.2).abs() < 0.3)
        .expect("a point near f = 6.2 before the doubling");
    let vary = format!("f={}:7.5", num(&run[before]["value"]));
    let start = csv_list(&state(&run[before]));
    let args = |k: &'static str| {
        let a = [
            "continue",
            model,
            "--vary",
            &vary,
            "--set",
            set,
            "--initial",
            &start,
            "--switch",
            "--segments",
            k,
        ];
        a.map(str::to_string)
    };
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("one.json");
    let one: Vec<String> = args("1").to_vec();
    let o = pendula(
        &[
            one.iter().map(String::as_str).collect::<Vec<_>>(),
            vec!["--out", out.to_str().unwrap()],
        ]
        .concat(),
    );
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("no period-2 orbit found next to the period doubling at f = 6.479"),
        "{stderr}"
    );
    let four: Vec<String> = args("4").to_vec();
    let doc = json_document(&four.iter().map(String::as_str).collect::<Vec<_>>());
    let doubled = points(&doc, 1);
    assert_eq!(doc["branches"][1]["multiple"], 2);
    let p = &doubled[doubled.len() / 2];
    assert!((num(&p["period"]) - 2.0 * TAU).abs() < 1e-12);
    let m = &p["multipliers"];
    let product = num(&m[0]["re"]) * num(&m[1]["re"]) - num(&m[0]["im"]) * num(&m[1]["im"]);
    let liouville = (-0.2 * 2.0 * TAU).exp();
    assert!(
        (product - liouville).abs() < 1e-6 * liouville,
        "{product} against {liouville}"
    );
    let y0 = state(p);
    let set_f = format!("{set},f={}", num(&p["value"]));
    let (one, two) = gaps_after_one_and_two_periods(model, &set_f, &y0);
    assert!(one > 1e-3, "one period closes it: {one:e}");
    assert!(two < 1e-6, "two periods do not: {two:e}");
}

/// A conservative family's members at a fixed turning point as a parameter
/// varies (`--amplitude`): the undamped Duffing oscillator x'' + x + b x³ = 0
/// at x(0) = 1 from b = 0 to 2 has the period 4K(m)/√(1 + b), m = b/(2(1 +
/// b)), at every point, to 1e-9.
#[test]
fn duffing_periods_at_a_fixed_amplitude_follow_the_elliptic_law() {
    let doc = json_document(&[
        "continue",
        "derivations/duffing_free.toml",
        "--vary",
        "b=0:2",
        "--amplitude",
        "x=1",
    ]);
    assert_eq!(doc["header"]["family"], "amplitude x=1");
    let run = points(&doc, 0);
    assert!(run.len() >= 10, "{} points", run.len());
    assert!((num(&run[run.len() - 1]["value"]) - 2.0).abs() < 1e-12);
    for p in run {
        let b = num(&p["value"]);
        let exact = 4.0 * elliptic_k(b / (2.0 * (1.0 + b))) / (1.0 + b).sqrt();
        let period = num(&p["period"]);
        assert!(
            (period - exact).abs() < 1e-9 * exact,
            "b = {b}: {period} against {exact}"
        );
        assert!((state(p)[0] - 1.0).abs() < 1e-12);
    }
}

/// The free pendulum q'' = −μ sin(q/μ) at one energy, E = ½q'² +
/// μ²(1 − cos(q/μ)) = 1/2, as μ goes from 1 to 3: at every point the state
/// has that energy and turns (q'(0) = 0), its amplitude is μ θ₀ with
/// 1 − cos θ₀ = E/μ², and the period is the exact 4K(E/(2μ²)) to 1e-9.
#[test]
fn pendulum_orbits_of_one_energy_have_the_exact_period_as_mu_varies() {
    let energy = 0.5;
    let doc = json_document(&[
        "continue",
        "derivations/simple_pendulum.toml",
        "--vary",
        "mu=1:3",
        "--energy",
        &energy.to_string(),
    ]);
    assert_eq!(doc["header"]["family"], "energy E=0.5");
    assert_eq!(doc["complete"], true, "{}", doc["reason"]);
    let run = points(&doc, 0);
    assert!(run.len() >= 10, "{} points", run.len());
    assert_eq!(num(&run[0]["value"]), 1.0);
    assert!((num(&run[run.len() - 1]["value"]) - 3.0).abs() < 1e-12);
    for p in run {
        let mu = num(&p["value"]);
        let (q, q_t) = (state(p)[0], state(p)[1]);
        let e = 0.5 * q_t * q_t + mu * mu * (1.0 - (q / mu).cos());
        assert!((e - energy).abs() < 1e-10, "μ = {mu}: E = {e}");
        assert!(q_t.abs() < 1e-9, "μ = {mu}: q'(0) = {q_t}");
        let theta0 = (1.0 - energy / (mu * mu)).acos();
        assert!((q - mu * theta0).abs() < 1e-9, "μ = {mu}: q(0) = {q}");
        let exact = 4.0 * elliptic_k(energy / (2.0 * mu * mu));
        let period = num(&p["period"]);
        assert!(
            (period - exact).abs() < 1e-9 * exact,
            "μ = {mu}: period {period}, 4K = {exact}"
        );
    }
}

/// Multiple shooting of an autonomous orbit, its period an unknown: the Van
/// der Pol oscillator at ε < 0 is the time reversal of the one at −ε, its
/// limit cycle unstable (the multiplier about e^(2π|ε|) for small |ε|).
/// From ε = −0.5 toward −3, single shooting stops before ε = −2 (exit 4, a
/// multiplier beyond 10⁴); on 8 segments the branch reaches ε = −3. There and
/// at ε = −1.5 its period is that of the stable cycle at +|ε| (single
/// shooting of another orbit) to 1e-12, and so is its largest |x| to 1e-9;
/// at ±1.5 the two multipliers are each other's inverse to 1e-7.
#[test]
fn multiple_shooting_follows_an_unstable_limit_cycle_single_shooting_loses() {
    let vdp = "derivations/van_der_pol.toml";
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("single.json");
    let o = pendula(&[
        "continue",
        vdp,
        "--vary",
        "eps=-0.5:-3",
        "--initial",
        "2,0",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(
        o.status.code(),
        Some(4),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let single: Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let end = points(&single, 0).last().unwrap();
    assert!(num(&end["value"]) > -2.0, "{end}");
    assert!(num(&end["multipliers"][0]["re"]) > 1e4, "{end}");
    let last = |args: &[&str]| {
        let doc = json_document(args);
        assert_eq!(doc["complete"], true);
        points(&doc, 0).last().unwrap().clone()
    };
    for eps in [3.0, 1.5] {
        let unstable = last(&[
            "continue",
            vdp,
            "--vary",
            &format!("eps=-0.5:-{eps}"),
            "--initial",
            "2,0",
            "--segments",
            "8",
        ]);
        let stable = last(&[
            "continue",
            vdp,
            "--vary",
            &format!("eps=0.5:{eps}"),
            "--initial",
            "2,0",
        ]);
        assert_eq!(num(&unstable["value"]), -eps);
        assert_eq!(num(&stable["value"]), eps);
        let (tu, ts) = (num(&unstable["period"]), num(&stable["period"]));
        assert!((tu - ts).abs() < 1e-12 * ts, "{tu} against {ts}");
        // the extent over the orbit, segment by segment
        let (xu, xs) = (num(&unstable["max"][0]), num(&stable["max"][0]));
        assert!((xu - xs).abs() < 1e-9, "max |x| {xu} against {xs}");
        if eps == 1.5 {
            let product =
                num(&unstable["multipliers"][0]["re"]) * num(&stable["multipliers"][0]["re"]);
            assert!((product - 1.0).abs() < 1e-7, "{product}");
        }
    }
}

/// The folds of the weak damped Duffing oscillator's first-order response
/// a²(4(σ + 3β₃a²/8)² + δ²) = f² (multiple scales, Ω = 1 + σ/μ²), in σ:
/// the extremes of σ(a) = −3a²/8 − √(f²/a² − δ²)/2 over 0 < a < f/δ, at
/// β₃ = 1, δ = 0.5, f = 1, by golden-section search on each side of the peak.
fn weak_duffing_folds() -> [f64; 2] {
    let (delta, f) = (0.5f64, 1.0f64);
    let sigma = |a: f64| -3.0 * a * a / 8.0 - (f * f / (a * a) - delta * delta).sqrt() / 2.0;
    let extreme = |(mut lo, mut hi): (f64, f64), max: bool| {
        let g = (5f64.sqrt() - 1.0) / 2.0;
        let v = |a: f64| if max { -sigma(a) } else { sigma(a) };
        for _ in 0..200 {
            let (x1, x2) = (hi - g * (hi - lo), lo + g * (hi - lo));
            if v(x1) < v(x2) { hi = x2 } else { lo = x1 }
        }
        sigma(0.5 * (lo + hi))
    };
    // σ(a) rises to a local maximum, then falls to a minimum before f/δ
    [
        extreme((0.3, 1.4), true),
        extreme((1.4, f / delta - 1e-9), false),
    ]
}

const WEAK_DUFFING: [&str; 8] = [
    "continue",
    "derivations/damped_duffing.toml",
    "--variant",
    "weak",
    "--vary",
    "Omega=1.01:0.96",
    "--set",
    "delta=0.5,f=1,beta3=1,mu=10",
];

/// The default step is sized to the branch, state and parameter together:
/// a branch steep in the state (the weak Duffing oscillator near its
/// resonance at μ = 10, where 400 steps of |TO − FROM|/50 in arclength
/// stopped at Ω = 0.9906) reaches TO with both folds, each within the
/// first-order error of multiple scales (O(μ⁻⁴) in Ω; measured 1.3e-4).
#[test]
fn the_default_step_follows_a_branch_steep_in_the_state_through_both_folds() {
    let doc = json_document(&WEAK_DUFFING);
    assert_eq!(doc["complete"], true, "{}", doc["reason"]);
    let last = points(&doc, 0).last().unwrap();
    assert!((num(&last["value"]) - 0.96).abs() < 1e-12, "{last}");
    let mut folds = tagged(&doc, 0, "fold");
    folds.sort_by(f64::total_cmp);
    assert_eq!(folds.len(), 2, "{folds:?}");
    let mu: f64 = 10.0;
    let mut expected = weak_duffing_folds().map(|s| 1.0 + s / (mu * mu));
    expected.sort_by(f64::total_cmp);
    for (got, want) in folds.iter().zip(expected) {
        assert!(
            (got - want).abs() < 2.0 / mu.powi(4),
            "fold {got} against {want}"
        );
    }
}

/// A run that has `--max-points` points short of TO is not complete: exit
/// code 4, "complete": false, the points written, and a line naming where it
/// stopped and the options that go on.
#[test]
fn a_run_stopped_by_its_point_limit_short_of_to_is_incomplete() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("branch.json");
    let args = [
        &WEAK_DUFFING[..],
        &["--max-points", "50", "--out", out.to_str().unwrap()],
    ]
    .concat();
    let o = pendula(&args);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(4), "{stderr}");
    assert!(stderr.contains("raise --max-points (now 50)"), "{stderr}");
    let doc: Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(doc["complete"], false);
    assert_eq!(doc["branches"][0]["complete"], false);
    let run = points(&doc, 0);
    assert_eq!(run.len(), 50);
    let stopped = num(&run[49]["value"]);
    assert!(stopped > 0.96 + 1e-3, "{stopped}");
    assert!(
        stderr.contains(&format!("at Omega = {stopped}")),
        "{stderr}"
    );
}

/// The damped driven pendulum θ'' + δθ' + Ω² sin θ = f cos τ (Ω = 2,
/// δ = 0.2, μ = 1) by hand (tests/common/shooting.rs).
fn pendulum_rhs(f: f64) -> impl Fn(f64, &[f64; 2]) -> [f64; 2] {
    move |t, y| [y[1], -0.2 * y[1] - 4.0 * y[0].sin() + f * t.cos()]
}

/// The zero in f of `test` (a function of the monodromy matrix) between
/// two orbits of the branch, by bisection, each orbit by Newton from the
/// last one found: the bifurcation located without pendula.
fn hand_zero(
    (fa, ya): (f64, [f64; 2]),
    (fb, yb): (f64, [f64; 2]),
    test: impl Fn(&nalgebra::DMatrix<f64>) -> f64,
) -> f64 {
    let at = |f: f64, guess: &[f64; 2]| {
        let rhs = pendulum_rhs(f);
        super::shooting::orbit(&rhs, TAU, guess, (4000, 1e-8))
    };
    let ((mut lo, mut ylo), (mut hi, yhi)) = ((fa, at(fa, &ya).0), (fb, at(fb, &yb).0));
    let (_, m) = at(lo, &ylo);
    let (_, mh) = at(hi, &yhi);
    let sign = test(&m);
    assert!(
        sign * test(&mh) < 0.0,
        "no change of sign between f = {fa} and {fb}"
    );
    for _ in 0..30 {
        let mid = 0.5 * (lo + hi);
        let (y, m) = at(mid, &ylo);
        if test(&m) * sign > 0.0 {
            (lo, ylo) = (mid, y);
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The symmetry-breaking branch point and the first period doubling of the
/// driven pendulum, located by hand: a real multiplier through +1 on the
/// branch from rest (det(M − I) changes sign) and through −1 on the
/// crossing branch (det(M + I)), between the orbits next to the tagged
/// points; `continue` locates each where the hand computation does, to 1e-6.
#[test]
fn the_driven_pendulums_branch_point_and_doubling_are_where_a_hand_shooting_puts_them() {
    let doc = asymmetric_branch();
    let around = |run: &[Value], i: usize| {
        let y = |k: usize| {
            let s = state(&run[k]);
            (num(&run[k]["value"]), [s[0], s[1]])
        };
        (y(i - 1), y(i + 1))
    };
    let det_shifted = |shift: f64| {
        move |m: &nalgebra::DMatrix<f64>| {
            (m - shift * nalgebra::DMatrix::identity(2, 2)).determinant()
        }
    };
    let run = points(&doc, 0);
    let bp = first_tagged(run, "BP", 0.7..0.8);
    let (a, b) = around(run, bp);
    let by_hand = hand_zero(a, b, det_shifted(1.0));
    let tool = num(&run[bp]["value"]);
    assert!(
        (tool - by_hand).abs() < 1e-6,
        "BP: {tool} against {by_hand} by hand"
    );
    let crossing = points(&doc, 1);
    let pd = first_tagged(crossing, "PD", 0.75..0.85);
    let (a, b) = around(crossing, pd);
    let by_hand = hand_zero(a, b, det_shifted(-1.0));
    let tool = num(&crossing[pd]["value"]);
    assert!(
        (tool - by_hand).abs() < 1e-6,
        "PD: {tool} against {by_hand} by hand"
    );
    // where the crossing branch turns back near f = 6.481 it meets orbits
    // symmetric under θ → −θ + 2πk, τ → τ + π (θ is an angle: the symmetry
    // about θ = πk, here k = −1): on those, the half map P = S φ_π has an
    // eigenvalue −1 (a symmetry-breaking pitchfork), det(Dφ_π − I) = 0;
    // located by hand on such orbits alone (Newton on φ_π(y) + y = (2πk, 0))
    let turns: Vec<usize> = (0..crossing.len())
        .filter(|&i| {
            crossing[i]["tag"] == "BP" && (6.47..6.49).contains(&num(&crossing[i]["value"]))
        })
        .collect();
    assert!(turns.len() >= 2, "{turns:?}");
    for i in turns {
        let tool = num(&crossing[i]["value"]);
        let s = state(&crossing[i]);
        let by_hand = symmetric_pitchfork((tool - 5e-4, tool + 5e-4), [s[0], s[1]]);
        assert!(
            (tool - by_hand).abs() < 1e-6,
            "BP near 6.481: {tool} against {by_hand} by hand"
        );
    }
}

/// The orbit of [`pendulum_rhs`] at `f` near `guess` symmetric under θ →
/// 2πk − θ, τ → τ + π, k the guess's (Newton on φ_π(y) + y = (2πk, 0):
/// θ(π) = 2πk − θ(0), θ'(π) = −θ'(0)), and Dφ_π there.
fn symmetric_orbit(f: f64, guess: [f64; 2]) -> ([f64; 2], nalgebra::DMatrix<f64>) {
    let rhs = pendulum_rhs(f);
    let half = |y: &[f64; 2]| super::shooting::flow(&rhs, PI, y, 2000);
    let shift = ((half(&guess)[0] + guess[0]) / TAU).round() * TAU;
    let residual = |y: &[f64; 2]| {
        let end = half(y);
        nalgebra::DVector::from_vec(vec![end[0] + y[0] - shift, end[1] + y[1]])
    };
    let mut y = guess;
    for _ in 0..20 {
        let g = residual(&y);
        if g.amax() < 1e-12 {
            break;
        }
        let j = super::shooting::monodromy(&rhs, PI, &y, 2000) + nalgebra::DMatrix::identity(2, 2);
        let dy = j.lu().solve(&g).expect("a regular Newton step");
        y = [y[0] - dy[0], y[1] - dy[1]];
    }
    let closure = residual(&y).amax();
    assert!(closure < 1e-9, "no symmetric orbit at f = {f}: {closure:e}");
    (y, super::shooting::monodromy(&rhs, PI, &y, 2000))
}

/// The f in `(lo, hi)` where det(Dφ_π − I) of the symmetric orbits changes
/// sign, by bisection, each orbit by Newton from the last.
fn symmetric_pitchfork((mut lo, mut hi): (f64, f64), guess: [f64; 2]) -> f64 {
    let test = |m: &nalgebra::DMatrix<f64>| (m - nalgebra::DMatrix::identity(2, 2)).determinant();
    let (mut y, m) = symmetric_orbit(lo, guess);
    let sign = test(&m);
    let (_, mh) = symmetric_orbit(hi, guess);
    assert!(
        sign * test(&mh) < 0.0,
        "no change of sign between f = {lo} and {hi}"
    );
    for _ in 0..30 {
        let mid = 0.5 * (lo + hi);
        let (ym, m) = symmetric_orbit(mid, y);
        if test(&m) * sign > 0.0 {
            (lo, y) = (mid, ym);
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}
