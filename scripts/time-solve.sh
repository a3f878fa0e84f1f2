#!/usr/bin/env bash
# Time whole `pendula solve` processes of model 2 one order beyond the paper,
# for one or more binaries side by side, each case three times (interleaved,
# so that a busy machine slows every binary alike):
#
#   scripts/time-solve.sh BINARY [BINARY …]
#
# Prints one line per binary and case: the wall-clock times and their
# median, in seconds. MODEL (default model 2's file) the model; RUNS
# (default 3) runs per case; CASES (default the
# three below, separated by ';') the solve options; a run longer than LIMIT
# seconds (default 900) is stopped and reported as such. Every binary's output is compared with the
# first binary's (byte for byte) and the difference, if any, reported.
set -euo pipefail
[ $# -ge 1 ] || { echo "usage: scripts/time-solve.sh BINARY [BINARY …]" >&2; exit 2; }
root=$(cd "$(dirname "$0")/.." && pwd)
model=${MODEL:-$root/derivations/spring_body_ellipse.toml}
limit=${LIMIT:-900}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
IFS=';' read -r -a cases <<<"${CASES:---order 2 --parametric b:1;--order 2 --parametric b:2;--order 3 --parametric b:0}"
for c in "${cases[@]}"; do
  declare -A times=()
  for run in $(seq 1 "${RUNS:-3}"); do
    for i in $(seq 1 $#); do
      bin=${!i}
      start=$(date +%s%N)
      # shellcheck disable=SC2086
      if timeout "$limit" "$bin" solve "$model" $c --out "$work/out-$i.txt" >/dev/null 2>"$work/err"; then
        ms=$((($(date +%s%N) - start) / 1000000))
        t=$(printf '%d.%02d' $((ms / 1000)) $((ms % 1000 / 10)))
      else
        t="stopped"
      fi
      times[$i]="${times[$i]:-} $t"
      if [ "$i" -gt 1 ] && [ "$t" != stopped ] && [ -f "$work/out-1.txt" ] \
        && ! cmp -s "$work/out-1.txt" "$work/out-$i.txt"; then
        echo "  $bin: output differs from $1 ($c)"
      fi
    done
  done
  for i in $(seq 1 $#); do
    read -r -a ts <<<"${times[$i]}"
    if [[ " ${ts[*]} " == *" stopped "* ]]; then
      med="over $limit s"
    else
      med=$(printf '%s\n' "${ts[@]}" | sort -g | sed -n "$(((${#ts[@]} + 1) / 2))p")
    fi
    printf '%-28s %-32s %s  median %s\n' "$c" "${!i}" "${ts[*]}" "$med"
  done
  unset times
done
