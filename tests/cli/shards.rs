//! Sharded charts: a plan, shards run as separate processes at once without
//! Symbolica, and their merge, byte for byte the unsharded document; every
//! refusal one line, exit 2, nothing written.

use super::{check_error, root, schema_violation};
use std::path::Path;
use std::process::Command;

/// A chart of a model without a generated module (the portable form) whose
/// Hill operator has no `[solve] parametric` (the numeric leading order as
/// the series start): 5 rows of 6 cells.
const GRID: [&str; 6] = [
    "--x",
    "Omega=1.2:2.8:6",
    "--y",
    "alpha=0:0.8:5",
    "--set",
    "beta3=0.2,f=1,mu=5",
];

fn run_in(dir: &Path, args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_pendula"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap()
}

fn model(dir: &Path) -> String {
    let file = dir.join("forced_mathieu.toml");
    std::fs::copy(root().join("tests/models/forced_mathieu.toml"), &file).unwrap();
    file.display().to_string()
}

fn prepare(dir: &Path, model: &str, plan: &str) {
    let o = run_in(
        dir,
        &[&["chart", model], &GRID[..], &["--prepare", plan]].concat(),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn four_shards_at_once_merge_into_the_unsharded_chart_byte_for_byte() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let model = model(dir);
    prepare(dir, &model, "plan.json");
    let plan: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("plan.json")).unwrap()).unwrap();
    assert_eq!(schema_violation("plan.schema.json", &plan), None);
    // four shards as four processes at once, each with a HOME of its own:
    // none starts Symbolica (no notice on stdout) or takes its lock
    let children: Vec<_> = (1..=4)
        .map(|i| {
            let home = dir.join(format!("home{i}"));
            std::fs::create_dir(&home).unwrap();
            let child = Command::new(env!("CARGO_BIN_EXE_pendula"))
                .args([
                    "chart",
                    "--plan",
                    "plan.json",
                    "--shard",
                    &format!("{i}/4"),
                    "--threads",
                    "1",
                    "--out",
                    &format!("part{i}.json"),
                ])
                .current_dir(dir)
                .env("HOME", &home)
                .stdout(std::process::Stdio::piped())
                .stderr(std::process::Stdio::piped())
                .spawn()
                .unwrap();
            (home, child)
        })
        .collect();
    for (i, (home, child)) in children.into_iter().enumerate() {
        let o = child.wait_with_output().unwrap();
        assert!(
            o.status.success(),
            "shard {}: {}",
            i + 1,
            String::from_utf8_lossy(&o.stderr)
        );
        assert!(
            o.stdout.is_empty(),
            "shard {}: Symbolica's notice: {}",
            i + 1,
            String::from_utf8_lossy(&o.stdout)
        );
        assert!(
            !home.join(".cache/pendula/symbolica.lock").exists(),
            "shard {} took the lock",
            i + 1
        );
        let part: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(dir.join(format!("part{}.json", i + 1))).unwrap(),
        )
        .unwrap();
        assert_eq!(schema_violation("part.schema.json", &part), None);
        // rows i, i + 4, ... of the five: shard 1 has rows 0 and 4
        let rows: Vec<u64> = part["rows"]
            .as_array()
            .unwrap()
            .iter()
            .map(|r| r.as_u64().unwrap())
            .collect();
        let want: Vec<u64> = (i as u64..5).step_by(4).collect();
        assert_eq!(rows, want, "shard {}", i + 1);
    }
    // merged, in any order of the parts, against one unsharded run
    for (format, ext) in [("json", "json"), ("csv", "csv")] {
        let merged = format!("merged.{ext}");
        let o = run_in(
            dir,
            &[
                "merge",
                "part3.json",
                "part1.json",
                "part4.json",
                "part2.json",
                "--format",
                format,
                "--out",
                &merged,
            ],
        );
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let whole = format!("whole.{ext}");
        let o = run_in(
            dir,
            &[
                &["chart", &model],
                &GRID[..],
                &["--format", format, "--out", &whole],
            ]
            .concat(),
        );
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let (a, b) = (
            std::fs::read(dir.join(&merged)).unwrap(),
            std::fs::read(dir.join(&whole)).unwrap(),
        );
        assert!(
            a == b,
            "{format}: the merged chart differs from the unsharded one"
        );
    }
    // the whole chart from the plan, without shards, is the same document too
    let o = run_in(
        dir,
        &["chart", "--plan", "plan.json", "--out", "from_plan.json"],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(
        std::fs::read(dir.join("from_plan.json")).unwrap(),
        std::fs::read(dir.join("whole.json")).unwrap()
    );
    let chart: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("whole.json")).unwrap()).unwrap();
    assert_eq!(schema_violation("chart.schema.json", &chart), None);
    let cells = chart["cells"].as_array().unwrap();
    assert_eq!(cells.len(), 30);
    assert!(cells.iter().any(|c| c["class"] != "failed"));
}

#[test]
fn shards_refuse_bad_shards_other_plans_and_changed_models_and_write_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let model = model(dir);
    prepare(dir, &model, "plan.json");
    for i in 1..=2 {
        let o = run_in(
            dir,
            &[
                "chart",
                "--plan",
                "plan.json",
                "--shard",
                &format!("{i}/2"),
                "--out",
                &format!("p{i}.json"),
            ],
        );
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    // another plan of the same model (another grid)
    let o = run_in(
        dir,
        &[
            "chart",
            &model,
            "--x",
            "Omega=1.2:2.8:3",
            "--set",
            "alpha=0.1,beta3=0.2,f=1,mu=5",
            "--prepare",
            "other.json",
        ],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = run_in(
        dir,
        &[
            "chart",
            "--plan",
            "other.json",
            "--shard",
            "1/1",
            "--out",
            "q1.json",
        ],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // a plan from another pendula version
    let text = std::fs::read_to_string(dir.join("plan.json")).unwrap();
    let version = format!("\"version\": \"{}\"", env!("CARGO_PKG_VERSION"));
    assert!(text.contains(&version));
    std::fs::write(
        dir.join("old.json"),
        text.replace(&version, "\"version\": \"0.0.1\""),
    )
    .unwrap();
    let out = dir.join("out.json");
    let o_ = out.to_str().unwrap();
    let cases: Vec<(Vec<&str>, String)> = vec![
        (vec!["chart", "--plan", "plan.json", "--shard", "0/4", "--out", o_], "--shard: '0/4': shards are numbered 1 to N".into()),
        (vec!["chart", "--plan", "plan.json", "--shard", "5/4", "--out", o_], "--shard: '5/4': shards are numbered 1 to N".into()),
        (vec!["chart", "--plan", "plan.json", "--shard", "two", "--out", o_], "--shard: 'two' is not I/N (shard I of N, e.g. 2/8)".into()),
        (vec!["chart", &model, "--x", "Omega=1:2:3", "--shard", "1/2", "--out", o_], "--shard: needs --plan PLAN (written by `pendula chart MODEL ... --prepare PLAN`)".into()),
        (vec!["chart", &model, "--x", "Omega=1:2:3", "--set", "alpha=0.1,beta3=0.2,f=1,mu=5", "--prepare", "p.json", "--out", o_], "--prepare: writes the plan only: give --out and --plot to the shards or to `pendula merge`".into()),
        (vec!["chart", "--plan", "plan.json", "--x", "Omega=1:2:3", "--out", o_], "--plan: the plan holds the model, the grid and the values: give only --shard, --threads, --format, --out and --plot".into()),
        (vec!["chart", "--plan", "old.json", "--shard", "1/2", "--out", o_], format!("--plan: old.json: written by pendula 0.0.1, this is pendula {}: prepare it again", env!("CARGO_PKG_VERSION"))),
        (vec!["merge", "p1.json", "q1.json", "--out", o_], "PART: p1.json and q1.json are parts of different plans".into()),
        (vec!["merge", "p1.json", "p2.json", "p1.json", "--out", o_], "PART: shard 1/2 is given twice: p1.json and p1.json".into()),
        (vec!["merge", "p2.json", "--out", o_], "PART: missing shard 1/2".into()),
    ];
    for (args, expected) in &cases {
        let o = run_in(dir, args);
        check_error(args, &o, expected, &out);
    }
    // the model file edited after the plan was written
    std::fs::write(
        &model,
        std::fs::read_to_string(&model).unwrap() + "\n# edited\n",
    )
    .unwrap();
    let args = [
        "chart",
        "--plan",
        "plan.json",
        "--shard",
        "1/2",
        "--out",
        o_,
    ];
    let o = run_in(dir, &args);
    check_error(
        &args,
        &o,
        &format!(
            "--plan: plan.json: {model} has changed since the plan was written: prepare it again"
        ),
        &out,
    );
}

#[test]
fn the_slurm_script_runs_the_shards_of_a_job_array() {
    // scripts/chart-slurm.sh as SLURM runs it: one task per shard, the task's
    // index and count in the environment
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let model = model(dir);
    prepare(dir, &model, "plan.json");
    for i in 1..=3 {
        let o = Command::new("bash")
            .args([
                root().join("scripts/chart-slurm.sh").to_str().unwrap(),
                "plan.json",
                "parts",
            ])
            .current_dir(dir)
            .env("SLURM_ARRAY_TASK_ID", i.to_string())
            .env("SLURM_ARRAY_TASK_COUNT", "3")
            .env("PENDULA", env!("CARGO_BIN_EXE_pendula"))
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "task {i}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
    }
    assert_three_parts_merge_into_the_plans_chart(dir);
}

#[test]
fn the_gnu_parallel_script_runs_the_shards_and_they_merge() {
    // scripts/chart-parallel.sh on this machine (CI installs GNU parallel)
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let model = model(dir);
    prepare(dir, &model, "plan.json");
    let o = Command::new("bash")
        .args([
            root().join("scripts/chart-parallel.sh").to_str().unwrap(),
            "plan.json",
            "parts",
            "3",
        ])
        .current_dir(dir)
        .env("PENDULA", env!("CARGO_BIN_EXE_pendula"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_three_parts_merge_into_the_plans_chart(dir);
}

/// parts/part-0000{1,2,3}.json in `dir` merge into the chart of plan.json.
fn assert_three_parts_merge_into_the_plans_chart(dir: &Path) {
    let parts: Vec<String> = (1..=3).map(|i| format!("parts/part-{i:05}.json")).collect();
    let parts: Vec<&str> = parts.iter().map(String::as_str).collect();
    let o = run_in(
        dir,
        &[&["merge"], &parts[..], &["--out", "merged.json"]].concat(),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = run_in(
        dir,
        &["chart", "--plan", "plan.json", "--out", "whole.json"],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(
        std::fs::read(dir.join("merged.json")).unwrap(),
        std::fs::read(dir.join("whole.json")).unwrap()
    );
}
