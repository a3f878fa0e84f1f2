#!/usr/bin/env bash
# Continuation speed, pendula and the SciPy continuation a user would write,
# side by side in one run: the 200-point damped Duffing branch through its
# primary resonance and the 100-point free-pendulum backbone
# (benches/continuation.rs; benches/peers/scipy_continuation.py: the same
# predictor, corrector, step rule, tolerances and fold/PD location). The
# folds and period doublings each finds are printed next to each other, with
# the whole `pendula continue` processes of the same branches. Prints a
# Markdown table, the date, the machine and this command.
#
#   bash benches/peers/continuation.sh     (from the checkout; a few minutes after the build)
PEERS="scipy numpy" source "$(dirname "$0")/setup.sh"
echo "criterion: continuation ..." >&2
cargo bench -q --bench continuation -- --warm-up-time 1 --measurement-time 5 > "$tmp/bench.log" 2>&1
duf=$(median continuation_duffing/points_200)
bb=$(median continuation_backbone/points_100)
# the whole pendula processes (median of 5) and the bifurcations they locate
read -r wd wb tags <<< "$(python3 - "$bin" "$tmp" <<'EOF2'
import json, statistics, subprocess, sys, time
bin, tmp = sys.argv[1], sys.argv[2]
runs = {
    "d": [bin, "continue", "derivations/damped_duffing.toml", "--vary", "Omega=1.6:0.2",
          "--set", "delta=0.1,beta3=1,f=0.1,mu=1", "--initial", "zero", "--step", "0.004",
          "--max-points", "200", "--out", f"{tmp}/d.json"],
    "b": [bin, "continue", "derivations/simple_pendulum.toml", "--vary", "q=0.05:3.0",
          "--set", "mu=1", "--step", "0.005", "--max-points", "100", "--out", f"{tmp}/b.json"],
}
out = []
for k, cmd in runs.items():
    ts = []
    for _ in range(5):
        s = time.perf_counter()
        subprocess.run(cmd, check=True, capture_output=True)
        ts.append(time.perf_counter() - s)
    out.append(statistics.median(ts))
doc = json.load(open(f"{tmp}/d.json"))
pts = doc["branches"][0]["points"]
folds = ",".join(f"{p['value']:.6f}" for p in pts if p["tag"] == "fold") or "-"
print(out[0], out[1], f"{len(pts)}:{folds}")
EOF2
)"
echo "SciPy ..." >&2
read -r sd nd fd pdd <<< "$(python3 $here/scipy_continuation.py duffing)"
read -r sb nb fb pdb <<< "$(python3 $here/scipy_continuation.py backbone)"
python3 - "$duf" "$bb" "$wd" "$wb" "$sd" "$nd" "$sb" "$nb" "$tags" "$fd" <<'EOF'
import sys
v = sys.argv[1:]
duf, bb = float(v[0]) * 1e-9, float(v[1]) * 1e-9
wd, wb, sd, nd, sb, nb = float(v[2]), float(v[3]), float(v[4]), int(v[5]), float(v[6]), int(v[7])
tags, fd = v[8], v[9]
n_p, folds_p = tags.split(":")
def ms(t):
    return f"{t:.3g} s" if t >= 1.0 else f"{t * 1e3:.3g} ms"
print("| branch | points (pendula / SciPy) | pendula, in-process | pendula, whole process | SciPy | SciPy / pendula in-process | SciPy / pendula whole process |")
print("|---|---|---|---|---|---|---|")
print(f"| damped Duffing through resonance | {n_p} / {nd} | {ms(duf)} | {ms(wd)} | {ms(sd)} | {sd / duf:.0f}x | {sd / wd:.0f}x |")
print(f"| free pendulum backbone | 100 / {nb} | {ms(bb)} | {ms(wb)} | {ms(sb)} | {sb / bb:.0f}x | {sb / wb:.0f}x |")
print()
print(f"Duffing folds located: pendula {folds_p}; SciPy {fd}.")
EOF
echo
echo "Measured $(date -u +%Y-%m-%d) on $(nproc) cores, $(awk '/model name/ {sub(/.*: /, ""); print; exit}' /proc/cpuinfo), $(free -g | awk '/Mem/ {print $2}') GiB; \`bash benches/peers/continuation.sh\`;"
echo "SciPy $(python3 -c 'import scipy; print(scipy.__version__)'), NumPy $(python3 -c 'import numpy; print(numpy.__version__)'), $(python3 --version), $(rustc --version | cut -d' ' -f1-2). One thread each."
