#!/usr/bin/env bash
# Equilibria and modes, pendula and the peers a user would pick, side by side
# in one run (benches/equilibria.rs):
#   the double pendulum's four equilibria, linearizations and closed-form
#     modes: `pendula modes` (criterion, in-process, and the whole process)
#     against SymPy's Linearizer + det(K - lam M) solved (sympy_linearize.py);
#   the upright equilibrium of Ziegler's damped column continued in the
#     follower load P from 0 to 3 with its Hopf point: `pendula continue
#     --equilibria` (criterion and the whole process) against AUTO-07p
#     (Debian's auto-07p, the C model benches/peers/auto/ziegler.c, one
#     OpenMP thread), the Hopf points each locates printed side by side.
# Prints a Markdown table, the date, the machine and this command.
#
#   bash benches/peers/equilibria.sh     (from the checkout; apt install auto-07p gfortran)
PEERS="sympy" source "$(dirname "$0")/setup.sh"
command -v gfortran > /dev/null && test -d /usr/lib/auto-07p \
  || { echo "equilibria.sh: needs auto-07p and gfortran (apt install auto-07p gfortran)" >&2; exit 2; }
echo "criterion: equilibria ..." >&2
cargo bench -q --bench equilibria -- --warm-up-time 1 --measurement-time 5 > "$tmp/bench.log" 2>&1
modes=$(median equilibria/modes_double_pendulum)
cont=$(median equilibria/continue_ziegler)
# AUTO-07p: built once, its run timed (median of 20)
cp "$here/auto/ziegler.c" "$here/auto/c.ziegler" "$tmp/"
(cd "$tmp" && AUTO_DIR=/usr/lib/auto-07p OMP_NUM_THREADS=1 bash /usr/lib/auto-07p/cmds/@@R ziegler > auto.log 2>&1)
# AUTO prints its own "Total Time" (in-process); the wall clock is the whole process
read -r auto_in auto_run auto_hb auto_pts <<< "$(python3 - "$tmp" <<'EOF2'
import os, re, statistics, subprocess, sys, time
tmp = sys.argv[1]
env = dict(os.environ, OMP_NUM_THREADS="1")
ts, inside = [], []
for _ in range(20):
    s = time.perf_counter()
    # the constants file on standard input, as AUTO's @@R gives it
    with open(f"{tmp}/c.ziegler") as constants:
        out = subprocess.run(["./ziegler.exe"], cwd=tmp, env=env, check=True, stdin=constants,
                             capture_output=True, text=True).stdout
    ts.append(time.perf_counter() - s)
    inside.append(float(re.search(r"Total Time\s+(\S+)", out).group(1)))
hb = [l.split()[4] for l in out.splitlines() if re.match(r"\s*1\s+\d+\s+HB", l)]
pts = [l.split()[1] for l in out.splitlines() if re.match(r"\s*1\s+\d+\s+UZ", l)]
print(statistics.median(inside), statistics.median(ts), hb[0] if hb else "-", pts[0] if pts else "-")
EOF2
)"
# the whole pendula processes (median of 5) and the Hopf point located
read -r whole_modes whole_cont hopf npts <<< "$(python3 - "$bin" "$tmp" <<'EOF2'
import json, statistics, subprocess, sys, time
bin, tmp = sys.argv[1], sys.argv[2]
runs = [[bin, "modes", "derivations/double_pendulum.toml", "--format", "json", "--out", f"{tmp}/m.json"],
        [bin, "continue", "derivations/ziegler.toml", "--equilibria", "--vary", "P=0:3",
         "--set", "m=1,l=1,k=1,c=0.05", "--out", f"{tmp}/z.json"]]
out = []
for cmd in runs:
    ts = []
    for _ in range(5):
        s = time.perf_counter()
        subprocess.run(cmd, check=True, capture_output=True)
        ts.append(time.perf_counter() - s)
    out.append(statistics.median(ts))
pts = json.load(open(f"{tmp}/z.json"))["branches"][0]["points"]
hopf = [p["value"] for p in pts if p["tag"] == "Hopf"]
print(out[0], out[1], f"{hopf[0]:.10f}", len(pts))
EOF2
)"
echo "SymPy ..." >&2
sympy_whole_start=$(date +%s.%N)
read -r sympy_in roots <<< "$(python3 $here/sympy_linearize.py)"
sympy_whole=$(python3 -c "print($(date +%s.%N) - $sympy_whole_start)")
python3 - "$modes" "$cont" "$whole_modes" "$whole_cont" "$sympy_in" "$sympy_whole" "$roots" "$auto_in" "$auto_run" "$auto_hb" "$auto_pts" "$hopf" "$npts" <<'EOF'
import sys
v = sys.argv[1:]
modes, cont = float(v[0]) * 1e-9, float(v[1]) * 1e-9
wm, wc, si, sw = float(v[2]), float(v[3]), float(v[4]), float(v[5])
roots, ai, ar, ahb, apts, hopf, npts = v[6], float(v[7]), float(v[8]), v[9], v[10], v[11], v[12]
def ms(t):
    return f"{t:.3g} s" if t >= 1.0 else f"{t * 1e3:.3g} ms"
print("| task | pendula, in-process | pendula, whole process | peer, in-process | peer, whole process | peer / pendula in-process | peer / pendula whole process |")
print("|---|---|---|---|---|---|---|")
print(f"| double pendulum: 4 equilibria, modes ({roots} roots in SymPy) | {ms(modes)} | {ms(wm)} | SymPy {ms(si)} | {ms(sw)} | {si / modes:.0f}x | {sw / wm:.0f}x |")
print(f"| Ziegler's column, P = 0 to 3, Hopf point (points: pendula {npts}, AUTO {apts}) | {ms(cont)} | {ms(wc)} | AUTO-07p {ms(ai)} | {ms(ar)} | {ai / cont:.1f}x | {ar / wc:.1f}x |")
print()
per_p, per_a = cont / int(npts), ai / int(apts)
print(f"Per point in-process: pendula {per_p * 1e6:.3g} us, AUTO-07p {per_a * 1e6:.3g} us ({per_a / per_p:.1f}x).")
print(f"Hopf point: pendula P = {hopf}; AUTO-07p HB at P = {ahb}.")
EOF
echo
echo "$(date -u '+%Y-%m-%d %H:%M UTC'); $(lscpu | sed -n 's/^Model name:[[:space:]]*//p'), $(nproc) cores; bash benches/peers/equilibria.sh"
