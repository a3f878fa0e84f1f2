#!/usr/bin/env bash
# Compare what this working tree makes with what commit BASE made, byte for byte:
# a full `pendula reproduce` (every derivation, solution, audit, LaTeX document,
# table and figure) and the insta snapshots in snapshots/.
#
#   scripts/compare-outputs.sh BASE        e.g. scripts/compare-outputs.sh 64e88a0
#
# Prints every file that differs (or exists on one side only) and exits 1 if
# any does, 0 if both sides are identical. Both binaries are release builds in
# the checkout's target/ folder (the dependencies are built once for both).
set -euo pipefail
base=${1:?usage: scripts/compare-outputs.sh BASE_COMMIT}
root=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
cleanup() {
  git -C "$root" worktree remove --force "$work/base" >/dev/null 2>&1 || true
  rm -rf "$work"
}
trap cleanup EXIT
git -C "$root" worktree add --detach --quiet "$work/base" "$base"
export CARGO_TARGET_DIR="$root/target"
echo "building $base ..." >&2
(cd "$work/base" && cargo build --release --quiet --bin pendula)
cp "$CARGO_TARGET_DIR/release/pendula" "$work/pendula-base"
echo "building the working tree ..." >&2
(cd "$root" && cargo build --release --quiet --bin pendula)
cp "$CARGO_TARGET_DIR/release/pendula" "$work/pendula-head"
# one Symbolica-using process at a time
(cd "$work" && ./pendula-base reproduce --out "$work/base-out" \
  --derivations "$work/base/derivations" --data "$work/base/data/paper_tables.csv" >/dev/null)
(cd "$work" && ./pendula-head reproduce --out "$work/head-out" \
  --derivations "$root/derivations" --data "$root/data/paper_tables.csv" >/dev/null)
status=0
echo "== reproduce: $(find "$work/base-out" -type f | wc -l) files at $base, $(find "$work/head-out" -type f | wc -l) here"
if ! diff -rq "$work/base-out" "$work/head-out" | sed "s|$work/base-out|base|g; s|$work/head-out|head|g"; then
  status=1
fi
echo "== snapshots/: $(find "$work/base/snapshots" -type f | wc -l) files at $base, $(find "$root/snapshots" -type f | wc -l) here"
if ! diff -rq "$work/base/snapshots" "$root/snapshots" | sed "s|$work/base/snapshots|base|g; s|$root/snapshots|head|g"; then
  status=1
fi
if [ "$status" = 0 ]; then echo "identical"; fi
exit "$status"
