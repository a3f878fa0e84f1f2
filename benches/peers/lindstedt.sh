#!/usr/bin/env bash
# Lindstedt-Poincare speed, pendula and the `asymptotics` package (PyPI) side
# by side in one run: the free pendulum and the undamped Duffing oscillator
# at orders 2, 4, 8 in 1/mu (benches/lindstedt.rs: derive + solve from the
# model file; benches/peers/asymptotics_lindstedt.py: the same equation from
# its string, the same order). Each side's highest frequency coefficient is
# printed next to the other's. Prints a Markdown table, the date, the
# machine and this command.
#
#   bash benches/peers/lindstedt.sh     (from the checkout; a few minutes after the build)
PEERS="asymptotics" source "$(dirname "$0")/setup.sh"
echo "criterion: lindstedt ..." >&2
cargo bench -q --bench lindstedt -- --warm-up-time 1 --measurement-time 5 > "$tmp/bench.log" 2>&1
echo "| model | order | pendula, in-process | pendula, whole process | asymptotics | asymptotics / pendula whole process | omega_N (pendula) | omega_N (asymptotics) |"
echo "|---|---|---|---|---|---|---|---|"
for case in "simple_pendulum derivations/simple_pendulum.toml pendulum" \
            "duffing tests/models/duffing_scaled.toml duffing"; do
  read -r name file peer <<< "$case"
  for n in 2 4 8; do
    inproc=$(median "lindstedt/$name/$n")
    python3 - "$bin" "$file" "$n" "$tmp" "$inproc" "$here" "$peer" "$name" <<'EOF2'
import json, statistics, subprocess, sys, time
bin, file, n, tmp, inproc, here, peer, name = sys.argv[1:]
cmd = [bin, "solve", file, "--lindstedt", "q:A", "--convention", "initial",
       "--order", n, "--format", "json", "--out", f"{tmp}/l.json"]
ts = []
for _ in range(5):
    s = time.perf_counter()
    subprocess.run(cmd, check=True, capture_output=True)
    ts.append(time.perf_counter() - s)
whole = statistics.median(ts)
ours = json.load(open(f"{tmp}/l.json"))["frequency"][int(n)]["expr"]
runs = [subprocess.run(["python3", f"{here}/asymptotics_lindstedt.py", peer, n],
                       check=True, capture_output=True, text=True).stdout.strip().splitlines()[-1].split()
        for _ in range(3)]
peer_s = statistics.median(float(r[0]) for r in runs)
def ms(t):
    return f"{t:.3g} s" if t >= 1.0 else f"{t * 1e3:.3g} ms"
print(f"| {name} | {n} | {ms(float(inproc) * 1e-9)} | {ms(whole)} | {ms(peer_s)} | {peer_s / whole:.0f}x | `{ours}` | {runs[0][1]} |")
EOF2
  done
done
echo
echo "Measured $(date -u +%Y-%m-%d) on $(nproc) cores, $(awk '/model name/ {sub(/.*: /, ""); print; exit}' /proc/cpuinfo), $(free -g | awk '/Mem/ {print $2}') GiB; \`bash benches/peers/lindstedt.sh\`;"
echo "asymptotics $(python3 -c 'import asymptotics; print(asymptotics.__version__)'), SymPy $(python3 -c 'import sympy; print(sympy.__version__)'), $(python3 --version), $(rustc --version | cut -d' ' -f1-2). One thread each; the asymptotics times are its own process's, from the equation string to the expansion (Python's start excluded); pendula's whole process includes reading and deriving the model file."
