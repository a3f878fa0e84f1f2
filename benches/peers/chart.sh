#!/usr/bin/env bash
# Chart cells per second, pendula and the SciPy chart a user would write, side
# by side in one run: model 1 on its generated module and a copy of the
# Mathieu model outside derivations/ (benches/models/mathieu.toml: the
# portable form, a user's model), criterion in-process on 1 thread and all;
# the whole `pendula chart` process of the Mathieu copy (cold: derive,
# compile, chart); SciPy (benches/peers/scipy_chart.py: solve_ivp DOP853
# shooting with the monodromy matrix, same cells, start, tolerances and
# Newton rule). The classes of every cell are compared. Prints a Markdown
# table, the date, the machine and this command.
#
#   bash benches/peers/chart.sh        (from the checkout; about 2 minutes after the build)
PEERS="scipy numpy" source "$(dirname "$0")/setup.sh"
echo "criterion: chart ..." >&2
cargo bench -q --bench chart -- --warm-up-time 1 --measurement-time 5 > "$tmp/chart.log" 2>&1
all=$(nproc)
m1_1=$(median chart_model1_generated/threads_1)
m1_n=$(median "chart_model1_generated/threads_$all")
ma_1=$(median chart_mathieu_portable/threads_1)
ma_n=$(median "chart_mathieu_portable/threads_$all")
cold=$(median chart_mathieu_cold/derive_portable_compile)
# the whole pendula process on the Mathieu copy (median of 5), and its classes
classes() { grep -v '^[│┌└├]' "$1" | tail -n +2 | cut -d, -f4 | cut -c1 | tr -d '\n'; }
read -r wall <<< "$(python3 - "$bin" "$tmp" <<'EOF2'
import statistics, subprocess, sys, time
bin, tmp = sys.argv[1], sys.argv[2]
cmd = [bin, "chart", "benches/models/mathieu.toml", "--x", "a=-1:6:15", "--y", "q=0.25:2:4",
       "--initial", "zero", "--format", "csv", "--out", f"{tmp}/mathieu.csv"]
ts = []
for _ in range(5):
    s = time.perf_counter()
    subprocess.run(cmd, check=True, capture_output=True)
    ts.append(time.perf_counter() - s)
print(statistics.median(ts))
EOF2
)"
$bin chart derivations/elliptic_pendulum.toml --x Omega=0.3:2.5:12 --y nu=0:2:5 --set mu=5 \
  --initial "0,1/(Omega^2 - 1)" --format csv --out "$tmp/model1.csv" > /dev/null
echo "SciPy ..." >&2
read -r s1 n1 c1 <<< "$(python3 $here/scipy_chart.py model1)"
read -r sm nm cm <<< "$(python3 $here/scipy_chart.py mathieu)"
p1=$(classes "$tmp/model1.csv")
pm=$(classes "$tmp/mathieu.csv")
python3 - "$m1_1" "$m1_n" "$ma_1" "$ma_n" "$cold" "$wall" "$s1" "$n1" "$sm" "$nm" "$all" "$c1" "$p1" "$cm" "$pm" <<'EOF'
import sys
v = sys.argv[1:]
m1_1, m1_n, ma_1, ma_n, cold = (float(x) * 1e-9 for x in v[:5])
wall, s1, n1, sm, nm, cores = float(v[5]), float(v[6]), int(v[7]), float(v[8]), int(v[9]), v[10]
c1, p1, cm, pm = v[11:15]
def us(t, n):
    t = t / n
    return f"{t * 1e3:.3g} ms" if t >= 1e-3 else f"{t * 1e6:.3g} µs"
def agree(a, b):
    return f"{sum(x == y for x, y in zip(a, b))}/{len(a)}" if len(a) == len(b) else f"lengths {len(a)}, {len(b)}"
print("| chart | cells | pendula, 1 thread, per cell | pendula, all cores, per cell | SciPy, per cell | SciPy / pendula per core | classes equal |")
print("|---|---|---|---|---|---|---|")
print(f"| model 1 (generated module), μ = 5 | {n1} | {us(m1_1, n1)} | {us(m1_n, n1)} | {us(s1, n1)} | {s1 / m1_1:.0f}x | {agree(c1, p1)} |")
print(f"| Mathieu copy (portable form) | {nm} | {us(ma_1, nm)} | {us(ma_n, nm)} | {us(sm, nm)} | {sm / ma_1:.0f}x | {agree(cm, pm)} |")
print()
print(f"Cold start of a user's model (derive, portable form, compile; in-process): {cold * 1e3:.3g} ms. "
      f"The whole `pendula chart benches/models/mathieu.toml` process ({nm} cells, {cores} cores): {wall * 1e3:.3g} ms "
      f"against the SciPy chart's {sm * 1e3:.3g} ms (without Python's start): {sm / wall:.0f}x.")
EOF
echo
echo "Measured $(date -u +%Y-%m-%d) on $(nproc) cores, $(awk '/model name/ {sub(/.*: /, ""); print; exit}' /proc/cpuinfo), $(free -g | awk '/Mem/ {print $2}') GiB; \`bash benches/peers/chart.sh\`;"
echo "SciPy $(python3 -c 'import scipy; print(scipy.__version__)'), NumPy $(python3 -c 'import numpy; print(numpy.__version__)'), $(python3 --version), $(rustc --version | cut -d' ' -f1-2)."
