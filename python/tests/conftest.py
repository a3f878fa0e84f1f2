"""Shared fixtures. Work that needs other processes using Symbolica (the
command line, a second interpreter, an interrupted one) runs at session
start, before this process takes Symbolica's one-instance lock for its life;
the tests then assert on what was seen."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
MODELS = ROOT / "derivations"
SEEN: dict[str, object] = {}


def pendula_bin() -> Path:
    """The command line the documents are compared with (the test script
    builds it first); missing, the session fails."""
    p = Path(os.environ.get("PENDULA_BIN", ROOT / "target" / "debug" / "pendula"))
    if not p.exists():
        raise RuntimeError(f"no pendula binary at {p}: build it (cargo build) or set PENDULA_BIN")
    return p


CLI_DOCUMENTS = {
    "derive": ["derive", "derivations/simple_pendulum.toml", "--order", "2", "--format", "json"],
    "solve": ["solve", "derivations/elliptic_pendulum.toml", "--order", "2", "--format", "json"],
    "stability": ["stability", "derivations/mathieu.toml", "--set", "a=0.4,q=0.2", "--format", "json"],
    "lindstedt": ["solve", "derivations/simple_pendulum.toml", "--lindstedt", "q:A", "--order", "2", "--format", "json"],
    "simulate": ["simulate", "derivations/simple_pendulum.toml", "--set", "mu=5", "--initial", "2,0", "--t-end", "10", "--samples", "50", "--format", "json"],
    "chart": ["chart", "derivations/mathieu.toml", "--x", "a=0.1:1:4", "--y", "q=0:0.4:3"],
    "continue": ["continue", "derivations/damped_driven_pendulum.toml", "--vary", "f=0.5:8", "--set", "Omega=2,delta=0.2,mu=1", "--initial", "zero", "--max-points", "150", "--switch", "BP"],
    "response": ["response", "derivations/damped_duffing.toml", "--variant", "weak", "--resonance", "Omega = 1 + sigma*mu^-2", "--vary", "sigma=-1:1", "--set", "delta=0.1,beta3=1,f=0.1"],
}

INTERRUPTED = """
import sys, time, pendula
m = pendula.load(sys.argv[1])
print("ready", flush=True)
t = time.monotonic()
try:
    m.chart(x=("a", -1, 6, 400), y=("q", 0, 5, 400), threads=1)
    print("finished", flush=True)
except KeyboardInterrupt:
    print("interrupted", flush=True)
"""

BRANCH = """
import sys, pendula
m = pendula.load(sys.argv[1])
print("ready", flush=True)
try:
    m.continuation(vary=("q", 0.2, 31.0), set={"mu": 10.0}, max_points=10**6, step=1e-5)
    print("finished", flush=True)
except KeyboardInterrupt:
    print("interrupted", flush=True)
"""

TWO = """
import sys, pendula
d = pendula.load(sys.argv[1]).derive(order=2)
print("series", [str(e) for _, e in d.series["q"]], flush=True)
"""


def pytest_sessionstart(session: pytest.Session) -> None:
    env = dict(os.environ)
    # the command line's documents, at the root (paths in them as given)
    exe = pendula_bin()
    for name, args in CLI_DOCUMENTS.items():
        out = ROOT / "target" / f"py-cli-{name}.json"
        r = subprocess.run([exe, *args, "--out", out], cwd=ROOT, capture_output=True, text=True, env=env)
        # a branch that stops short of its end is written too (exit code 4)
        SEEN[f"cli:{name}"] = (r.returncode, out.read_text() if out.exists() else r.stderr)
        if out.exists():
            out.unlink()
    # two interpreters deriving at once: both finish, neither aborts
    model = str(MODELS / "simple_pendulum.toml")
    two = [subprocess.Popen([sys.executable, "-c", TWO, model], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True) for _ in range(2)]
    SEEN["two"] = [(p.wait(timeout=600), p.stdout.read(), p.stderr.read()) for p in two]
    # the quick-start notebook, executed headless in a kernel of this interpreter
    import nbformat
    from nbclient import NotebookClient

    nb = nbformat.read(ROOT / "examples" / "python" / "quickstart.ipynb", as_version=4)
    try:
        NotebookClient(nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(ROOT)}}).execute()
        SEEN["notebook"] = nb
    except Exception as e:  # the test reports it
        SEEN["notebook"] = e
    # Ctrl-C during a long chart and a long continuation: KeyboardInterrupt, and how long it took
    for key, script, model in [("interrupt", INTERRUPTED, "mathieu"), ("interrupt-branch", BRANCH, "simple_pendulum")]:
        p = subprocess.Popen([sys.executable, "-c", script, str(MODELS / f"{model}.toml")], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        assert p.stdout is not None
        while "ready" not in p.stdout.readline():
            pass
        time.sleep(3.0)
        sent = time.monotonic()
        p.send_signal(signal.SIGINT)
        rest = p.stdout.read()
        p.wait(timeout=600)
        SEEN[key] = (time.monotonic() - sent, rest, p.returncode, p.stderr.read())


@pytest.fixture
def seen() -> dict[str, object]:
    return SEEN


def model_path(name: str) -> str:
    return str(MODELS / f"{name}.toml")
