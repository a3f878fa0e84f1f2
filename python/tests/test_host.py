"""pendula as a Python host sees it: errors as exception classes with the
command line's messages, keyword errors, the documents equal to the command
line's, Ctrl-C, two interpreters at once, the stubs."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

import pendula
from conftest import MODELS, ROOT, model_path


def test_bad_model_file_is_a_model_error_naming_file_and_position():
    bad = ROOT / "tests" / "bad_input" / "02_expression_syntax.toml"
    with pytest.raises(pendula.ModelError) as e:
        pendula.load(bad)
    message = str(e.value)
    assert message.startswith(str(bad) + ":")
    # line:column after the file name
    line, col = message[len(str(bad)) + 1 :].split(":")[:2]
    assert line.isdigit() and col.strip().split()[0].isdigit()


def test_every_bad_input_file_raises_a_pendula_error():
    files = sorted((ROOT / "tests" / "bad_input").glob("*.toml"))
    assert len(files) >= 10
    for f in files:
        with pytest.raises(pendula.PendulaError):
            pendula.load(f).derive()


def test_a_bad_keyword_is_a_type_error_and_a_bad_value_a_value_error_naming_it():
    m = pendula.load(model_path("mathieu"))
    with pytest.raises(TypeError, match="sett"):
        m.stability(sett={"a": 1})  # type: ignore[call-arg]
    with pytest.raises(ValueError, match=r"^set: 'b' is not a parameter"):
        m.stability(set={"a": 0.4, "q": 0.2, "b": 1})
    with pytest.raises(ValueError, match=r"^set: no value for the parameter 'q'"):
        m.stability(set={"a": 0.4})
    with pytest.raises(ValueError, match=r"^threads: must be at least 1"):
        m.chart(x=("a", 0, 1, 3), set={"q": 0.1}, threads=0)
    with pytest.raises(ValueError, match=r"^x: "):
        m.chart(x=("nope", 0, 1, 3), set={"q": 0.1})
    with pytest.raises(ValueError, match=r"^variant: "):
        m.derive(variant="nope")
    with pytest.raises(ValueError, match=r"^order: must be 0 or more"):
        pendula.load(model_path("elliptic_pendulum")).solve(order=-1)
    with pytest.raises(ValueError, match=r"^initial: 3 values given"):
        m.simulate(set={"a": 0.4, "q": 0.2}, initial=[1, 2, 3])


def same(a, b, at: str) -> None:
    """Equal documents: every key, string, integer and flag the same, every
    float within 1e-13 relative (the last bits of a number evaluated from a
    formula follow the order Symbolica keeps its terms in, which depends on
    what the process computed before)."""
    assert type(a) is type(b) or {type(a), type(b)} <= {int, float}, (at, a, b)
    if isinstance(a, dict):
        assert list(a) == list(b), at
        for k in a:
            same(a[k], b[k], f"{at}.{k}")
    elif isinstance(a, list):
        assert len(a) == len(b), at
        for i, (x, y) in enumerate(zip(a, b)):
            same(x, y, f"{at}[{i}]")
    elif isinstance(a, float) or isinstance(b, float):
        assert abs(a - b) <= 1e-13 * max(abs(a), abs(b)), (at, a, b)
    else:
        assert a == b, (at, a, b)


def test_documents_equal_the_command_lines(seen, monkeypatch):
    # at the root with the command line's relative paths: documents quote the command
    monkeypatch.chdir(ROOT)
    m = {n: pendula.load(f"derivations/{n}.toml") for n in ["simple_pendulum", "elliptic_pendulum", "mathieu", "damped_driven_pendulum", "damped_duffing"]}
    driven = m["damped_driven_pendulum"].continuation(
        vary=("f", 0.5, 8), set={"Omega": 2, "delta": 0.2, "mu": 1}, initial="zero", max_points=150, switch="BP"
    )
    ours = {
        "derive": m["simple_pendulum"].derive(order=2).to_json(),
        "solve": m["elliptic_pendulum"].solve(order=2).to_json(),
        "stability": m["mathieu"].stability(set={"a": 0.4, "q": 0.2}).to_json(),
        "lindstedt": m["simple_pendulum"].lindstedt("q", "A", order=2).to_json(),
        "simulate": m["simple_pendulum"].simulate(set={"mu": 5}, initial=[2, 0], t_end=10, samples=50).to_json(),
        "chart": m["mathieu"].chart(x=("a", 0.1, 1, 4), y=("q", 0, 0.4, 3)).to_json(),
        "continue": driven.to_json(),
        "response": m["damped_duffing"]
        .response("Omega = 1 + sigma*mu^-2", vary=("sigma", -1, 1), set={"delta": 0.1, "beta3": 1, "f": 0.1}, variant="weak")
        .to_json(),
    }
    for name, doc in ours.items():
        rc, cli = seen[f"cli:{name}"]
        assert rc == (4 if name == "continue" else 0), (name, cli)
        same(json.loads(doc), json.loads(cli), name)
    # the switched branch stops at its point limit, short of f = 8, as the command line's
    assert driven.switched is not None and not driven.switched.complete and not driven.complete


@pytest.mark.parametrize("work", ["interrupt", "interrupt-branch"])
def test_ctrl_c_interrupts_a_chart_and_a_continuation_within_a_second(seen, work):
    took, out, rc, err = seen[work]
    assert "interrupted" in out and "finished" not in out, (out, err)
    assert rc == 0, err
    assert took < 1.0, took


def test_two_interpreters_at_once_both_derive(seen):
    for rc, out, err in seen["two"]:
        assert rc == 0, err
        assert "series ['-q', '1/6*q^3']" in out


def test_stubs_match_the_native_module():
    r = subprocess.run([sys.executable, "-m", "mypy.stubtest", "pendula._native"], capture_output=True, text=True, cwd=MODELS)
    assert r.returncode == 0, r.stdout + r.stderr


def test_the_quick_start_notebook_runs_with_latex_output(seen):
    nb = seen["notebook"]
    assert not isinstance(nb, Exception), repr(nb)
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", [])]
    assert not [o for o in outputs if o.output_type == "error"]
    latex = [o["data"]["text/latex"] for o in outputs if "text/latex" in o.get("data", {})]
    # the pendulum's equation and series, the elliptic pendulum's phi_1
    assert len(latex) >= 3 and all(t.startswith("$") for t in latex)
    assert any("\\sin" in t for t in latex)
    texts = [o["data"]["text/plain"] for o in outputs if "text/plain" in o.get("data", {})]
    assert any("'stable'" in t for t in texts)


def test_progress_true_shows_the_cells_done_and_a_bad_progress_is_a_type_error(capfd):
    m = pendula.load(model_path("mathieu"))
    m.chart(x=("a", 0.2, 1.8, 33), set={"q": 0.5}, progress=True)
    assert "33/33" in capfd.readouterr().err
    with pytest.raises(TypeError, match="progress"):
        m.chart(x=("a", 0.2, 1.8, 3), set={"q": 0.5}, progress="yes")  # type: ignore[arg-type]


def test_bad_values_of_the_closed_forms_and_branches_name_their_keyword():
    p = pendula.load(model_path("simple_pendulum"))
    with pytest.raises(ValueError, match=r"^coordinate: 'x' is not a scaled coordinate"):
        p.lindstedt("x", "A")
    with pytest.raises(ValueError, match=r"^amplitude: the amplitude name 'mu' is already a name"):
        p.lindstedt("q", "mu")
    with pytest.raises(ValueError, match=r"^convention: "):
        p.lindstedt("q", "A", convention="last")
    with pytest.raises(ValueError, match=r"^vary: "):
        p.continuation(vary=("q", 1.0, 1.0), set={"mu": 10})
    with pytest.raises(ValueError, match=r"^max_points: must be at least 2"):
        p.continuation(vary=("q", 1.0, 2.0), set={"mu": 10}, max_points=1)
    with pytest.raises(ValueError, match=r"^switch: 'XY' is neither"):
        p.continuation(vary=("q", 1.0, 2.0), set={"mu": 10}, switch="XY")
    d = pendula.load(model_path("damped_duffing"))
    with pytest.raises(ValueError, match=r"^resonance: "):
        d.resonance("Omega = ", variant="weak")
    with pytest.raises(ValueError, match=r"^vary: 'Omega' is not the detuning"):
        d.response("Omega = 1 + sigma*mu^-2", vary=("Omega", -1, 1), set={"delta": 0.1, "beta3": 1, "f": 0.1}, variant="weak")
    with pytest.raises(ValueError, match=r"^set: no value for the parameter"):
        d.response("Omega = 1 + sigma*mu^-2", vary=("sigma", -1, 1), set={"delta": 0.1}, variant="weak")
