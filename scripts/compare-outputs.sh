#!/usr/bin/env bash
# Compare what two versions make, byte for byte: a full `pendula reproduce`
# (every derivation, solution, audit, LaTeX document, table and figure) and the
# insta snapshots in snapshots/.
#
#   scripts/compare-outputs.sh BASE            BASE against the working tree
#   scripts/compare-outputs.sh BASE OTHER      two commits
#
# Prints every file that differs (or exists on one side only) and exits 1 if
# any does, 0 if both sides are identical. Both binaries are release builds in
# the checkout's target/ folder (the dependencies are built once for both).
# Both sides' crates have the same name and version, so cargo keeps one set of
# pendula artefacts for both: every source file of a side is touched before
# its build, so that cargo rebuilds the crate from that side's sources instead
# of taking the other side's artefacts as fresh.
set -euo pipefail
base=${1:?usage: scripts/compare-outputs.sh BASE [OTHER]}
other=${2:-}
root=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
cleanup() {
  # the checkout's own next build must not take the compared sides' artefacts as fresh
  find "$root/src" "$root/assets" -type f -exec touch {} + 2>/dev/null || true
  git -C "$root" worktree remove --force "$work/base" >/dev/null 2>&1 || true
  git -C "$root" worktree remove --force "$work/other" >/dev/null 2>&1 || true
  rm -rf "$work"
}
trap cleanup EXIT
export CARGO_TARGET_DIR="$root/target"
build() { # checkout dir, output binary
  find "$1/src" "$1/assets" -type f -exec touch {} +
  (cd "$1" && cargo build --release --quiet --bin pendula)
  cp "$CARGO_TARGET_DIR/release/pendula" "$2"
}
git -C "$root" worktree add --detach --quiet "$work/base" "$base"
echo "building $base ..." >&2
build "$work/base" "$work/pendula-base"
if [ -n "$other" ]; then
  git -C "$root" worktree add --detach --quiet "$work/other" "$other"
  head="$work/other"
  name=$other
else
  head=$root
  name="the working tree"
fi
echo "building $name ..." >&2
build "$head" "$work/pendula-head"
if cmp -s "$work/pendula-base" "$work/pendula-head"; then
  echo "note: the two binaries are identical" >&2
fi
# one Symbolica-using process at a time
(cd "$work" && ./pendula-base reproduce --out "$work/base-out" \
  --derivations "$work/base/derivations" --data "$work/base/data/paper_tables.csv" >/dev/null)
(cd "$work" && ./pendula-head reproduce --out "$work/head-out" \
  --derivations "$head/derivations" --data "$head/data/paper_tables.csv" >/dev/null)
status=0
echo "== reproduce: $(find "$work/base-out" -type f | wc -l) files at $base, $(find "$work/head-out" -type f | wc -l) in $name"
if ! diff -rq "$work/base-out" "$work/head-out" | sed "s|$work/base-out|base|g; s|$work/head-out|head|g"; then
  status=1
fi
echo "== snapshots/: $(find "$work/base/snapshots" -type f | wc -l) files at $base, $(find "$head/snapshots" -type f | wc -l) in $name"
if ! diff -rq "$work/base/snapshots" "$head/snapshots" | sed "s|$work/base/snapshots|base|g; s|$head/snapshots|head|g"; then
  status=1
fi
if [ "$status" = 0 ]; then echo "identical"; fi
exit "$status"
