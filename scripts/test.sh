#!/usr/bin/env bash
# The tests, Rust and Python, in one command (the README's): the Rust tests
# (insta in check mode), then the Python package built from python/ and
# installed into a fresh virtual environment (target/py-venv), then its
# pytest suite (python/tests), which compares documents with the command
# line's and runs the quick-start notebook headless.
set -euo pipefail
cd "$(dirname "$0")/.."
INSTA_UPDATE=no cargo test
# the command line the Python tests compare documents with: the binary `cargo test` built
# (a `cargo build` here would rebuild much of the tree: without the dev-dependencies some
# crates' features differ)
test -x target/debug/pendula || cargo build --bin pendula
venv=target/py-venv
rm -rf "$venv"
python3 -m venv "$venv"
"$venv/bin/pip" install --quiet --upgrade pip
# what the tests need, then the package itself (maturin builds the native module)
"$venv/bin/pip" install --quiet "./python[test]"
# from the tests' folder: `import pendula` is the installed package, not python/pendula
cd python/tests
PENDULA_BIN="$PWD/../../target/debug/pendula" "../../$venv/bin/python" -m pytest -q -p no:cacheprovider
