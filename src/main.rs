//! The `pendula` command line (see `pendula --help` and the README).

fn main() {
    pendula::cli::main();
}
