//! The source tree's layout: stages in pipeline order, each importing only
//! the stages below it (the command line, above them all, imported by
//! none), files of at most 600 lines and hand-written functions of at most
//! 150, every module with its doc paragraph.

use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Every `.rs` file under `dir`, sorted.
fn rust_files(dir: &Path) -> Vec<PathBuf> {
    let mut files = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "rs") {
                files.push(p);
            }
        }
    }
    files.sort();
    files
}

/// The tree reads as the pipeline: every module opens with a doc paragraph,
/// no hand-written file exceeds 600 lines, and no stage imports a stage
/// above it (folders ranked in pipeline order; `generated/` depends on nothing).
#[test]
fn stages_import_only_stages_below_them() {
    const ORDER: &[&str] = &[
        "io",
        "expr",
        "generated",
        "symbolic",
        "model",
        "derive",
        "solve",
        "linear",
        "compile",
        "numeric",
        "analysis",
        "report",
        "export",
        "paper",
        "error",
        "cli",
        "lib",
    ];
    let src = root().join("src");
    let files = rust_files(&src);
    assert!(files.len() > 40, "only {} source files", files.len());
    let stage = |p: &Path| -> String {
        let rel = p.strip_prefix(&src).unwrap();
        let first = rel
            .components()
            .next()
            .unwrap()
            .as_os_str()
            .to_string_lossy();
        first.trim_end_matches(".rs").to_string()
    };
    let rank = |s: &str| ORDER.iter().position(|x| *x == s);
    let mut problems = Vec::new();
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap();
        let me = stage(f);
        if me == "main" {
            continue;
        }
        let Some(mine) = rank(&me) else {
            problems.push(format!("{}: stage '{me}' has no rank", f.display()));
            continue;
        };
        if !text.starts_with("//!") {
            problems.push(format!("{}: no module doc", f.display()));
        }
        let lines = text.lines().count();
        if lines > 600 && me != "generated" {
            problems.push(format!("{}: {lines} lines", f.display()));
        }
        for (i, _) in text.match_indices("crate::") {
            let rest = &text[i + 7..];
            let name: String = rest
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                .collect();
            if let Some(theirs) = rank(&name)
                && theirs > mine
            {
                problems.push(format!("{}: {me} imports {name}", f.display()));
            }
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

/// The lines of each function in `text` (its name, first line, length): from
/// the line that opens it with `fn` to the closing brace at its indentation;
/// declarations without a body are skipped, one-line functions count 1.
fn functions(text: &str) -> Vec<(String, usize, usize)> {
    let lines: Vec<&str> = text.lines().collect();
    let mut out = Vec::new();
    for (i, l) in lines.iter().enumerate() {
        let body = l.trim_start();
        let indent = l.len() - body.len();
        let mut rest = body;
        for prefix in [
            "pub(crate) ",
            "pub(super) ",
            "pub ",
            "const ",
            "unsafe ",
            "async ",
        ] {
            rest = rest.strip_prefix(prefix).unwrap_or(rest);
        }
        let Some(sig) = rest.strip_prefix("fn ") else {
            continue;
        };
        let name: String = sig
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect();
        // the signature's end: the line with its opening brace, or a `;`
        let Some(open) =
            (i..lines.len()).find(|&k| lines[k].contains('{') || lines[k].ends_with(';'))
        else {
            continue;
        };
        if !lines[open].contains('{') {
            continue;
        }
        if lines[open].trim_end().ends_with('}') {
            out.push((name, i + 1, 1));
            continue;
        }
        let close = (open + 1..lines.len())
            .find(|&k| {
                let t = lines[k].as_bytes();
                t.len() > indent && t[..indent].iter().all(|b| *b == b' ') && t[indent] == b'}'
            })
            .unwrap_or(lines.len() - 1);
        out.push((name, i + 1, close - i + 1));
    }
    out
}

/// No hand-written function is longer than 150 lines (generated modules
/// aside): a function is read on a screen or two.
#[test]
fn hand_written_functions_are_at_most_150_lines() {
    // the measure itself: a function of 3 lines, a one-liner, a declaration
    let sample = "fn a() {\n    x();\n}\nfn b() -> u8 { 1 }\ntrait T {\n    fn c(&self);\n}\n";
    assert_eq!(
        functions(sample),
        [("a".to_string(), 1, 3), ("b".to_string(), 4, 1)]
    );
    let src = root().join("src");
    let mut longest = (0, String::new());
    let mut problems = Vec::new();
    let mut counted = 0;
    for f in rust_files(&src) {
        if f.starts_with(src.join("generated")) {
            continue;
        }
        let text = std::fs::read_to_string(&f).unwrap();
        for (name, line, n) in functions(&text) {
            counted += 1;
            let place = format!("{}:{line} {name}", f.strip_prefix(&src).unwrap().display());
            if n > longest.0 {
                longest = (n, place.clone());
            }
            if n > 150 {
                problems.push(format!("{place}: {n} lines"));
            }
        }
    }
    eprintln!(
        "{counted} functions, the longest {} lines ({})",
        longest.0, longest.1
    );
    assert!(counted > 500, "only {counted} functions found");
    assert!(
        longest.0 > 50,
        "the measure finds no long function: {longest:?}"
    );
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

/// The library reads no environment variable for its behaviour and never
/// exits its host: the command line (`src/cli/`) reads the switches the
/// tests set and passes them on; only the lock's place under `HOME` is read.
#[test]
fn only_the_command_line_reads_the_environment_or_exits() {
    let src = root().join("src");
    let mut problems = Vec::new();
    let mut read = 0;
    for f in rust_files(&src) {
        let rel = f.strip_prefix(&src).unwrap().to_string_lossy().to_string();
        let text = std::fs::read_to_string(&f).unwrap();
        for (n, line) in text.lines().enumerate() {
            let code = line.split("//").next().unwrap();
            let env = code.contains("env::var") || code.contains("env::set_var");
            let exit = code.contains("process::exit");
            read += usize::from(env && rel.starts_with("cli/"));
            let allowed = rel.starts_with("cli/")
                || rel == "main.rs"
                || (rel == "symbolic/session.rs" && code.contains("var_os(\"HOME\")"));
            if (env || exit) && !allowed {
                problems.push(format!("src/{rel}:{}: {}", n + 1, line.trim()));
            }
        }
    }
    assert!(
        read >= 3,
        "the command line reads the switches ({read} reads found)"
    );
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

/// The command line parses, calls the library's questions and prints: it
/// reaches neither the numeric core (`numeric::`) nor the compiled forms
/// (`compile::`) itself, but through `analysis::` and the crate root; each
/// command takes its own options struct, so no command destructures the
/// whole grammar again behind an `unreachable!`.
#[test]
fn the_command_line_imports_neither_numeric_nor_compile_nor_destructures_twice() {
    let cli = root().join("src").join("cli");
    let mut problems = Vec::new();
    let mut files = 0;
    for f in rust_files(&cli) {
        files += 1;
        let text = std::fs::read_to_string(&f).unwrap();
        for (n, line) in text.lines().enumerate() {
            let code = line.split("//").next().unwrap();
            if code.contains("numeric::")
                || code.contains("compile::")
                || code.contains("unreachable!")
            {
                problems.push(format!("{}:{}: {}", f.display(), n + 1, line.trim()));
            }
        }
    }
    assert!(files >= 10, "the command line's files ({files} found)");
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

/// The crate root lists the stages in pipeline order (`1. [`model`]`, …) and
/// each stage's own page says the same number (`Stage N`).
#[test]
fn stage_numbers_agree_between_the_crate_root_and_each_stage() {
    let src = root().join("src");
    let lib = std::fs::read_to_string(src.join("lib.rs")).unwrap();
    let mut stages = Vec::new();
    for line in lib.lines() {
        let Some(rest) = line.strip_prefix("//! ") else {
            continue;
        };
        let Some((n, item)) = rest.split_once(". ") else {
            continue;
        };
        let Ok(n) = n.parse::<usize>() else { continue };
        let name: String = item
            .trim_start_matches("[`")
            .trim_start_matches("mod@")
            .trim_start_matches('`')
            .chars()
            .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
            .collect();
        stages.push((n, name));
    }
    assert!(stages.len() >= 9, "the crate root's stage list: {stages:?}");
    for (n, name) in &stages {
        let page = std::fs::read_to_string(src.join(name).join("mod.rs"))
            .unwrap_or_else(|e| panic!("stage {n} `{name}`: {e}"));
        let first = page.lines().next().unwrap_or("");
        assert!(
            first.contains(&format!("Stage {n}:")),
            "src/{name}/mod.rs begins '{first}', the crate root numbers it {n}"
        );
    }
}

/// The command line's files import one another without a circle: the
/// dispatch (`commands.rs`) reaches each command's file, a command's file
/// reaches the shared ones (options, output, errors, start, sink, args),
/// and nothing reaches back (`mod.rs`, the parent, aside).
#[test]
fn the_command_lines_files_import_one_another_without_a_circle() {
    let cli = root().join("src").join("cli");
    let files: Vec<(String, String)> = rust_files(&cli)
        .into_iter()
        .map(|f| {
            let name = f.file_stem().unwrap().to_string_lossy().to_string();
            (name, std::fs::read_to_string(&f).unwrap())
        })
        .collect();
    let names: Vec<&str> = files.iter().map(|(n, _)| n.as_str()).collect();
    let edges: Vec<Vec<usize>> = files
        .iter()
        .map(|(me, text)| {
            let mut to = Vec::new();
            for (j, other) in names.iter().enumerate() {
                let uses = text.contains(&format!("super::{other}::"))
                    || text.contains(&format!("super::{{{other}::"));
                if *other != me && *other != "mod" && me != "mod" && uses {
                    to.push(j);
                }
            }
            to
        })
        .collect();
    assert!(
        edges.iter().map(Vec::len).sum::<usize>() >= 20,
        "the files' imports were read ({edges:?})"
    );
    // depth-first search; a grey node met again closes a circle
    fn visit(
        v: usize,
        edges: &[Vec<usize>],
        colour: &mut [u8],
        path: &mut Vec<usize>,
    ) -> Option<Vec<usize>> {
        colour[v] = 1;
        path.push(v);
        for &w in &edges[v] {
            if colour[w] == 1 {
                let from = path.iter().position(|&p| p == w).unwrap();
                return Some(path[from..].to_vec());
            }
            if colour[w] == 0
                && let Some(c) = visit(w, edges, colour, path)
            {
                return Some(c);
            }
        }
        path.pop();
        colour[v] = 2;
        None
    }
    let mut colour = vec![0u8; names.len()];
    for v in 0..names.len() {
        if colour[v] == 0
            && let Some(circle) = visit(v, &edges, &mut colour, &mut Vec::new())
        {
            let circle: Vec<&str> = circle.iter().map(|&i| names[i]).collect();
            panic!("src/cli imports in a circle: {}", circle.join(" -> "));
        }
    }
}
