//! Fuzzing of the model-file reader and the expression parser (no Symbolica:
//! both stages are pure Rust), by structure-aware mutation.
//!
//! Seeds are the bundled models, the bad-input corpus and `tests/fuzz/corpus/`.
//! A mutation flips, deletes, duplicates or splices byte ranges, or inserts a
//! token from a dictionary of the syntax (`(`, `^-`, `[[`, `"`, `1/0`, …). The
//! properties: neither `Model::from_source` nor `expr::parse` panics; a parsed
//! expression prints (fully parenthesised) to text that parses back to the same
//! value; every error names the file and a position inside it.
//!
//! `cargo test` replays the corpus and the regressions, then runs a fixed,
//! seeded batch (seconds). The long run, `PENDULA_FUZZ_SECONDS=600 cargo test
//! --release --test cli fuzz -- --nocapture`, mutates until the time is up,
//! keeps inputs with a new error signature in the corpus and writes any input
//! that panics to `tests/fuzz/crashes/` (a regression file to add).

use pendula::expr::{self, parse};
use pendula::model::Model;
use std::collections::{BTreeSet, HashMap};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

const DICTIONARY: &[&str] = &[
    "(",
    ")",
    "^",
    "^-",
    "-",
    "--",
    "+",
    "*",
    "/",
    "1/0",
    "0^-1",
    "0.",
    ".5",
    "1e3",
    "sin(",
    "cos(",
    "sqrt(",
    "log(0)",
    "exp(",
    "pi",
    "q_t",
    "mu",
    "[",
    "]",
    "[[",
    "]]",
    "{",
    "}",
    "\"",
    "'",
    "=",
    "\n",
    ",",
    "#",
    "\\u00e9",
    "é",
    "∞",
    "\u{0}",
    "99999999999999999999",
    "0.000000000000000001",
    "[[bodies]]\n",
    "[scaling]\n",
    "[variants.v]\n",
    "[[potentials]]\nkind = \"spring\"\n",
    "kind = \"gravity\"\n",
    "truncate = -1\n",
    "time_factor = \"0\"\n",
];

/// A small xorshift generator.
struct Rng(u64);

impl Rng {
    fn below(&mut self, n: usize) -> usize {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 % n.max(1) as u64) as usize
    }
}

/// A char boundary at or below `i`.
fn boundary(s: &str, mut i: usize) -> usize {
    i = i.min(s.len());
    while !s.is_char_boundary(i) {
        i -= 1;
    }
    i
}

fn mutate(rng: &mut Rng, input: &str, other: &str) -> String {
    let mut s = input.to_string();
    for _ in 0..1 + rng.below(4) {
        let a = boundary(&s, rng.below(s.len() + 1));
        let b = boundary(&s, a + rng.below(16));
        let b = b.max(a);
        match rng.below(6) {
            0 => s.insert_str(a, DICTIONARY[rng.below(DICTIONARY.len())]),
            1 => s.replace_range(a..b, ""),
            2 => {
                let piece = s[a..b].to_string();
                s.insert_str(b, &piece);
            }
            3 => {
                // splice a piece of another input
                let c = boundary(other, rng.below(other.len() + 1));
                let d = boundary(other, c + rng.below(64)).max(c);
                s.replace_range(a..b, &other[c..d]);
            }
            4 => {
                // repeat a token many times (nesting, long sums)
                let t = ["(", "-", "+x", "*x", "^2"][rng.below(5)];
                s.insert_str(a, &t.repeat(1 + rng.below(600)));
            }
            _ => {
                if let Some(c) = s[a..].chars().next() {
                    let n = c.len_utf8();
                    let r = char::from_u32(rng.below(128) as u32).unwrap_or('x');
                    s.replace_range(a..a + n, &r.to_string());
                }
            }
        }
    }
    s
}

/// What one input does: `Err` with the panic message when it panics, else a
/// signature of the outcome (which error, by field and first words).
fn run_model(src: &str) -> Result<String, String> {
    catch_unwind(AssertUnwindSafe(|| {
        match Model::from_source(src, Path::new("fuzz.toml")) {
            Ok(m) => format!("ok {}", m.coordinates.len()),
            Err(e) => {
                assert_eq!(e.file, "fuzz.toml");
                // line 0 is the whole file and has column 0; any other
                // position lies inside the text: a line of it, a column of
                // that line or just past its end (columns count characters)
                let lines: Vec<&str> = src.split('\n').collect();
                if e.line == 0 {
                    assert_eq!(e.column, 0, "whole-file error with a column: {e}");
                } else {
                    assert!(
                        e.line <= lines.len(),
                        "line {} of {}: {e}",
                        e.line,
                        lines.len()
                    );
                    let width = lines[e.line - 1].chars().count();
                    assert!(
                        e.column >= 1 && e.column <= width + 1,
                        "column {} of a line of {width} characters: {e}",
                        e.column
                    );
                }
                format!(
                    "{} {}",
                    e.field.split(['[', '.']).next().unwrap_or(""),
                    shape(&e.message)
                )
            }
        }
    }))
    .map_err(panic_text)
}

fn run_expr(src: &str) -> Result<String, String> {
    catch_unwind(AssertUnwindSafe(|| match parse(src) {
        Err(e) => {
            assert!(
                e.offset <= src.len(),
                "offset {} of {}",
                e.offset,
                src.len()
            );
            format!("err {}", shape(&e.message))
        }
        Ok(e) => {
            // printed fully parenthesised, it parses back to the same value
            let again =
                parse(&e.to_string()).unwrap_or_else(|err| panic!("{e} does not reparse: {err}"));
            let names: Vec<String> = e.symbols().into_iter().map(|s| s.0).collect();
            let env: HashMap<String, f64> = expr::sample_point(names.iter().cloned(), &names, 5);
            match (e.eval(&env), again.eval(&env)) {
                (Ok(a), Ok(b)) => {
                    let same = a == b
                        || (a.is_nan() && b.is_nan())
                        || (a - b).abs() <= 1e-9 * a.abs().max(1.0);
                    assert!(same, "'{src}' = {a}, printed '{e}' = {b}");
                }
                (Err(_), Err(_)) => {}
                (a, b) => panic!("'{src}' gives {a:?}, printed '{e}' gives {b:?}"),
            }
            "ok".to_string()
        }
    }))
    .map_err(panic_text)
}

/// The words of a message without what varies with the input (quoted text,
/// numbers, backticked names): a coarse signature of the code path taken.
fn shape(message: &str) -> String {
    let mut out = String::new();
    let mut quoted = false;
    for c in message.chars() {
        match c {
            '\'' | '`' | '"' => quoted = !quoted,
            _ if quoted => {}
            c if c.is_ascii_digit() => {}
            c => out.push(c),
        }
    }
    out.split_whitespace().take(6).collect::<Vec<_>>().join(" ")
}

fn panic_text(p: Box<dyn std::any::Any + Send>) -> String {
    p.downcast_ref::<String>()
        .cloned()
        .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
        .unwrap_or_else(|| "panic".into())
}

fn files(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|rd| {
            rd.flatten()
                .map(|e| e.path())
                .filter(|p| p.is_file())
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

fn seeds() -> (Vec<String>, Vec<String>) {
    let read = |p: &PathBuf| std::fs::read_to_string(p).unwrap();
    let mut models: Vec<String> = files(&root().join("derivations"))
        .iter()
        .chain(&files(&root().join("tests/bad_input")))
        .chain(&files(&root().join("tests/fuzz/corpus/model")))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .map(read)
        .collect();
    models.extend(
        files(&root().join("tests/fuzz/regressions"))
            .iter()
            .filter(|p| p.extension().is_some_and(|x| x == "toml"))
            .map(read),
    );
    let mut exprs: Vec<String> = files(&root().join("tests/fuzz/corpus/expr"))
        .iter()
        .map(read)
        .collect();
    // every quoted string of the model seeds is an expression seed too
    for m in &models {
        exprs.extend(m.split('"').skip(1).step_by(2).map(str::to_string));
    }
    exprs.extend(
        files(&root().join("tests/fuzz/regressions"))
            .iter()
            .filter(|p| p.extension().is_some_and(|x| x == "txt"))
            .map(read),
    );
    (models, exprs)
}

/// Mutate for `seconds` (or `rounds` inputs); returns inputs, panics found.
fn campaign(seed: u64, rounds: usize, seconds: Option<u64>, keep: bool) -> (usize, Vec<String>) {
    let (mut models, mut exprs) = seeds();
    let mut rng = Rng(seed | 1);
    let mut seen: BTreeSet<String> = BTreeSet::new();
    let mut crashes = Vec::new();
    let started = std::time::Instant::now();
    let mut n = 0;
    loop {
        match seconds {
            Some(s) if started.elapsed().as_secs() >= s => break,
            None if n >= rounds => break,
            _ => {}
        }
        let model_round = n % 2 == 0;
        let pool = if model_round { &models } else { &exprs };
        let (i, j) = (rng.below(pool.len()), rng.below(pool.len()));
        let input = mutate(&mut rng, &pool[i], &pool[j]);
        let outcome = if model_round {
            run_model(&input)
        } else {
            run_expr(&input)
        };
        n += 1;
        match outcome {
            Err(msg) => {
                eprintln!("fuzz: panic on input {n}: {msg}");
                crashes.push(input);
            }
            Ok(sig) => {
                let sig = format!("{} {sig}", if model_round { "model" } else { "expr" });
                // a bounded corpus: the first input of each new signature
                if keep && seen.len() < 300 && input.len() < 4000 && seen.insert(sig) {
                    let (dir, ext, pool) = if model_round {
                        ("model", "toml", &mut models)
                    } else {
                        ("expr", "txt", &mut exprs)
                    };
                    let name = format!("{:016x}.{ext}", fnv(&input));
                    std::fs::write(
                        root().join("tests/fuzz/corpus").join(dir).join(name),
                        &input,
                    )
                    .unwrap();
                    pool.push(input);
                }
            }
        }
    }
    (n, crashes)
}

fn fnv(s: &str) -> u64 {
    s.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x100_0000_01b3)
    })
}

#[test]
fn fuzz_corpus_and_regressions_replay_without_a_panic() {
    let (models, exprs) = seeds();
    assert!(
        models.len() >= 40 && exprs.len() >= 200,
        "{} / {}",
        models.len(),
        exprs.len()
    );
    for m in &models {
        run_model(m).unwrap_or_else(|e| panic!("panic on a model seed: {e}\n{m}"));
    }
    for e in &exprs {
        run_expr(e).unwrap_or_else(|err| panic!("panic on '{e}': {err}"));
    }
}

#[test]
fn fuzz_mutations_do_not_panic() {
    let long: Option<u64> = std::env::var("PENDULA_FUZZ_SECONDS")
        .ok()
        .and_then(|s| s.parse().ok());
    let started = std::time::Instant::now();
    let (n, crashes) = campaign(0x5eed, 4000, long, long.is_some());
    eprintln!(
        "fuzz: {n} inputs in {:.1} s, {} panics",
        started.elapsed().as_secs_f64(),
        crashes.len()
    );
    if !crashes.is_empty() {
        let dir = root().join("tests/fuzz/crashes");
        std::fs::create_dir_all(&dir).unwrap();
        for c in &crashes {
            std::fs::write(dir.join(format!("{:016x}", fnv(c))), c).unwrap();
        }
        panic!(
            "{} inputs panicked; written to {}",
            crashes.len(),
            dir.display()
        );
    }
}

/// Found by the fuzzer: a power tower `b^2^2^…` of depth 391 parsed, but its
/// fully parenthesised print nests twice as deep (each level opens a
/// parenthesis and an exponent) and did not read back. The parser's own
/// nesting bound is now four times the tree-depth bound.
#[test]
fn regression_power_tower_prints_back() {
    let src =
        std::fs::read_to_string(root().join("tests/fuzz/regressions/power_tower_reparse.txt"))
            .unwrap();
    let e = parse(&src).unwrap();
    parse(&e.to_string()).unwrap();
    run_expr(&src).unwrap();
}

/// The crash: 20 000 nested parentheses (and signs) overflowed the
/// stack; now a syntax error at the nesting bound.
#[test]
fn regression_deep_nesting_is_a_syntax_error() {
    for name in ["deep_parentheses.txt", "deep_minus.txt"] {
        let src =
            std::fs::read_to_string(root().join("tests/fuzz/regressions").join(name)).unwrap();
        let e = parse(&src).unwrap_err();
        assert_eq!(e.offset, expr::MAX_NESTING, "{name}");
        assert!(
            e.message.contains("nested deeper than 1600 levels"),
            "{name}: {}",
            e.message
        );
    }
    // a 5000-term power chain nests to the right: too deep as a tree
    let src = std::fs::read_to_string(root().join("tests/fuzz/regressions/long_power_tower.txt"))
        .unwrap();
    assert!(parse(&src).is_err());
}

/// Found by the fuzzer: a tree of exactly the depth bound with a fraction at
/// the bottom (`1/1000000000000000000`, one literal) printed as `(1/…)`, a
/// division one level deeper, and did not read back. Fractional and negative
/// literals now count as the operations they print as.
#[test]
fn regression_fraction_at_the_depth_bound_prints_back() {
    let src =
        std::fs::read_to_string(root().join("tests/fuzz/regressions/fraction_at_depth_limit.txt"))
            .unwrap();
    run_expr(&src).unwrap();
}
