#!/usr/bin/env bash
# pendula and the peers a user would otherwise pick, side by side in one run:
#   derive + expand (Euler-Lagrange -> scaled -> accelerations -> series in 1/mu)
#     pendula (criterion, in-process) vs plain SymPy, models 1 and 2;
#   derive + solve of model 1's hierarchy to mu^-3, pendula (criterion) vs SymPy;
#   the whole `pendula derive MODEL --format json --out F` command vs the SymPy script;
#   DOP853 on the exact model-1 equation over [0, 200 pi], pendula (criterion) vs SciPy.
# Installs SymPy and SciPy with pip when they are missing. Prints a Markdown
# table with the ratios, the date, the machine and this command.
#
#   bash benches/peers/run.sh            (from the checkout; about 4 minutes after the build)
set -euo pipefail
cd "$(dirname "$0")/../.."
here=benches/peers
python3 -c "import sympy, scipy" 2>/dev/null || pip install -q sympy scipy
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

cargo build --release -q --bin pendula --example integrate_model1
bin=target/release/pendula

# criterion medians (ns) from target/criterion/GROUP/ID/new/estimates.json
median() {
  python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['median']['point_estimate'])" \
    "target/criterion/$1/new/estimates.json"
}

echo "criterion: derive (models 1 and 2) ..." >&2
cargo bench -q --bench derive -- --warm-up-time 1 --measurement-time 3 \
  'derive/(elliptic_pendulum/3|spring_body_ellipse/2)$' > "$tmp/derive.log" 2>&1
echo "criterion: solve (model 1) ..." >&2
cargo bench -q --bench solve -- --warm-up-time 1 --measurement-time 3 \
  'solve/elliptic_pendulum/3$' > "$tmp/solve.log" 2>&1
echo "criterion: integrate ..." >&2
cargo bench -q --bench integrate -- --warm-up-time 1 --measurement-time 3 \
  'integrate_model1_200pi/dop853' > "$tmp/integrate.log" 2>&1

# a command's wall-clock seconds (median of N runs) and its last output line
wall() {
  python3 - "$@" <<'EOF2'
import statistics, subprocess, sys, time
n = int(sys.argv[1]); cmd = sys.argv[2:]
ts = []
for _ in range(n):
    s = time.perf_counter()
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    ts.append(time.perf_counter() - s)
last = (out.strip().splitlines() or [""])[-1]
print(statistics.median(ts), last)
EOF2
}

echo "SymPy (model 2 takes minutes) ..." >&2
s1=$(python3 $here/sympy_derive.py model1 3 --json "$tmp/s1.json")
# one run of model 2: its own timing (derivation only) and the whole script's wall clock
read -r py2 s2 <<< "$(wall 1 python3 $here/sympy_derive.py model2 2 --json "$tmp/s2.json")"
# the peers computed the same series as pendula
$bin derive derivations/elliptic_pendulum.toml --order 3 --format json --out "$tmp/p1.json" > /dev/null
$bin derive derivations/spring_body_ellipse.toml --order 2 --format json --out "$tmp/p2.json" > /dev/null
check1=$(python3 $here/check_series.py "$tmp/p1.json" "$tmp/s1.json")
check2=$(python3 $here/check_series.py "$tmp/p2.json" "$tmp/s2.json")
# derive + solve of model 1, and the same periodic solution
so1=$(python3 $here/sympy_solve.py 3 --json "$tmp/so1.json")
$bin solve derivations/elliptic_pendulum.toml --variant exact --order 3 --format json --out "$tmp/q1.json" > /dev/null
check3=$(python3 $here/check_solution.py "$tmp/q1.json" "$tmp/so1.json")

# the whole pendula command, wall clock, median of 5 (the SymPy script's is above)
read -r cli2 _ <<< "$(wall 5 $bin derive derivations/spring_body_ellipse.toml --order 2 --format json --out "$tmp/c2.json")"

echo "SciPy ..." >&2
y0=$(cargo run --release -q --example integrate_model1 | awk '/^y0/ {print $2, $3}')
read -r sc12 nfev12 end12 <<< "$(python3 $here/scipy_dop853.py 1e-12 $y0)"
read -r sc8 nfev8 end8 <<< "$(python3 $here/scipy_dop853.py 1e-8 $y0)"

d1=$(median "derive/elliptic_pendulum/3")
d2=$(median "derive/spring_body_ellipse/2")
q1=$(median "solve/elliptic_pendulum/3")
i12=$(median "integrate_model1_200pi/dop853_rtol_1e-12")
i8=$(median "integrate_model1_200pi/dop853_rtol_1e-8")

python3 - "$d1" "$s1" "$d2" "$s2" "$cli2" "$py2" "$i12" "$sc12" "$nfev12" "$i8" "$sc8" "$nfev8" "$q1" "$so1" <<'EOF'
import sys
v = sys.argv[1:]
q1, so1 = float(v[12]) * 1e-9, float(v[13])
def t(s):
    s = float(s)
    return f"{s * 1e3:.3g} ms" if s < 1 else f"{s:.3g} s"
d1, s1, d2, s2, cli2, py2 = float(v[0]) * 1e-9, float(v[1]), float(v[2]) * 1e-9, float(v[3]), float(v[4]), float(v[5])
i12, sc12, n12, i8, sc8, n8 = float(v[6]) * 1e-9, float(v[7]), v[8], float(v[9]) * 1e-9, float(v[10]), v[11]
print("| work | pendula | peer | peer / pendula |")
print("|---|---|---|---|")
print(f"| model 1 derive + series to mu^-3 (in-process) | {t(d1)} | SymPy {t(s1)} | {s1 / d1:.0f}x |")
print(f"| model 1 derive + solve to mu^-3 (in-process) | {t(q1)} | SymPy {t(so1)} | {so1 / q1:.0f}x |")
print(f"| model 2 derive + series to mu^-2 (in-process) | {t(d2)} | SymPy {t(s2)} | {s2 / d2:.0f}x |")
print(f"| model 2: whole `pendula derive --order 2 --format json` vs the SymPy script | {t(cli2)} | SymPy {t(py2)} | {py2 / cli2:.0f}x |")
print(f"| DOP853 rtol = atol = 1e-12, [0, 200 pi] | {t(i12)} | SciPy {t(sc12)} ({n12} evaluations) | {sc12 / i12:.0f}x |")
print(f"| DOP853 rtol = atol = 1e-8, [0, 200 pi] | {t(i8)} | SciPy {t(sc8)} ({n8} evaluations) | {sc8 / i8:.0f}x |")
EOF
echo
echo "Series checked against SymPy: model 1: $check1; model 2: $check2. Model 1's periodic solution: $check3."
echo "Measured $(date -u +%Y-%m-%d) on $(nproc) cores, $(awk '/model name/ {sub(/.*: /, ""); print; exit}' /proc/cpuinfo), $(free -g | awk '/Mem/ {print $2}') GiB; \`bash benches/peers/run.sh\`;"
echo "SymPy $(python3 -c 'import sympy; print(sympy.__version__)'), SciPy $(python3 -c 'import scipy; print(scipy.__version__)'), $(python3 --version), $(rustc --version | cut -d' ' -f1-2)."
