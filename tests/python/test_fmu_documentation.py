"""Each FMU explains itself: documentation/index.html names every variable of its
modelDescription, shows its equations (which, evaluated, are the independent reference's
A x + B u), what it neglects, the contact law, units and signs, the default design with
exact values, both interfaces' capabilities and solver advice, with an fmpy example that
runs; model.png is a valid icon."""
import html
import math
import os
import re
import struct
import subprocess
import sys
import xml.etree.ElementTree as ET
import zipfile

import mpmath as mp
import pytest

import reference as ref
from test_fmus import ROOT, fmu

sys.path.insert(0, os.path.join(ROOT, "scripts"))
import ewb_catalog  # noqa: E402
import fmu_documentation as doc  # noqa: E402


def contents(model):
    with zipfile.ZipFile(fmu(model)) as z:
        page = z.read("documentation/index.html").decode()
        description = ET.fromstring(z.read("modelDescription.xml"))
        icon = z.read("model.png")
    return page, description, icon


def catalog():
    return ewb_catalog.CATALOG


def text(page):
    """The page's text without tags, entities resolved."""
    return html.unescape(re.sub(r"<[^>]+>", " ", page))


@pytest.mark.parametrize("model", ref.MODELS)
def test_the_page_names_every_variable_and_has_every_section(model):
    page, description, _ = contents(model)
    words = text(page)
    for v in description.find("ModelVariables"):
        assert f"<code>{html.escape(v.get('name'))}</code>" in page, v.get("name")
    for heading in ["Equations", "What it neglects, and why", "Contact law and validity",
                    "Force-request mode", "Start values across models", "Units and sign conventions",
                    "Simulating it", "A minimal fmpy example",
                    "Parameters: the default design", "Co-Simulation", "Model Exchange"]:
        assert f">{heading}<" in page, heading
    for tag in ("CoSimulation", "ModelExchange"):
        for flag in description.find(tag).attrib:
            assert f"<code>{flag}</code>" in page.split(f">{'Co-Simulation' if tag == 'CoSimulation' else 'Model Exchange'}<")[1], flag
    assert "against the wheel's rotation" in words
    # The contact law: which holds, the lifted model, the clearance and supply limit rules.
    contact = " ".join(
        words.split("Contact law and validity")[1].split("Units and sign conventions")[0].split())
    for fact in ("unilateral (2, the default)", "it never pulls", "retracts the wedge without bound",
                 "setting a state's start value as well is refused", "once per instance"):
        assert fact in contact, fact
    default = next(v for v in description.find("ModelVariables") if v.get("name") == "contact")
    assert default.find("Enumeration").get("start") == "2"
    assert description.get("numberOfEventIndicators") == "1"
    # Force-request mode names its controller's every setting, and which start values
    # carry across models: the states all seven share.
    force = words.split("Force-request mode")[1].split("Start values across models")[0]
    for name in ("F_req", "Kp", "Ki", "Kw", "K_theta", "T_ctrl", "nextEventTime", "anti-windup"):
        assert name in force, name
    shared = [s for s in catalog()["EwbBenchmark"]["states"]
              if all(s in m["states"] for m in catalog().values())]
    assert shared == ["theta_m", "omega_m"]
    across = re.sub(r"\s+([,;])", r"\1",
                    " ".join(words.split("Start values across models")[1].split()))
    assert f"carry across models only for {', '.join(shared)};" in across, across
    assert "earasteh/ElectronicWedgeBrake" in words
    # N_a = 1/24 in its short form, with the exact double beside it.
    assert "0.0416667" in words and "exactly 0.041666666666666664" in words
    entry = catalog()[model]
    for n in entry["neglects"]:
        assert n["why"] in words
    assert page.count("<math") == len(entry["equations"]) + len(entry["coefficients"])


def test_solver_advice_follows_the_eigenvalues():
    words = {m: text(contents(m)[0]) for m in ref.MODELS}
    for m in ["EwbBenchmark", "EwbRom1", "EwbRom2", "EwbRom3", "EwbRom4"]:
        assert "Explicit Euler is stable only for steps below" in words[m], m
        assert "diverges at any practical step size" in words[m], m
    assert "needs an implicit solver" in words["EwbRom3"]
    for m in ["EwbRom5", "EwbRom6"]:
        assert "diverges" not in words[m] and "needs an implicit solver" not in words[m]
    # The paper design's slow mode and its response to 12 V.
    assert "-0.0378 ± 0.396 j" in words["EwbBenchmark"]
    assert "8.95 kN after 1 s" in words["EwbBenchmark"]


def evaluate(equations, coefficients, values):
    """Evaluates the catalog's equations in order, in mpmath: definitions (F_m, g, I_m, V_w)
    and derivatives (der(x) stored as 'der_x')."""
    env = dict(values, tan=mp.tan, cos=mp.cos, pi=mp.pi)
    pending = list(coefficients) + list(equations)
    for _ in range(len(pending)):  # in dependency order: what cannot be evaluated yet waits
        waiting = []
        for q in pending:
            try:
                assign(q, env)
            except NameError:
                waiting.append(q)
        pending = waiting
    assert not pending, f"undefined names in {pending}"
    return env


def assign(q, env):
    """Evaluates one equation `lhs = rhs` of the notation into env."""
    lhs, rhs = (s.strip() for s in q.split("=", 1))
    code = []
    previous = None
    # Powers of a function (tan^2(alpha)) apply to its value: at its closing parenthesis.
    depth, powers = 0, {}
    for m in doc.tokens(rhs):
        if m.group("der"):
            piece, kind = "der_" + m.group("der"), "value"
        elif m.group("name") in doc.FUNCTIONS:
            piece, kind = m.group("name"), "function"
            if m.group("sup"):
                powers[depth] = m.group("sup")
        elif m.group("name"):
            name = m.group("name") + (f"_{m.group('sub')}" if m.group("sub") else "")
            piece, kind = name + (f"**{m.group('sup')}" if m.group("sup") else ""), "value"
        elif m.group("number"):
            piece, kind = m.group("number"), "value"
        elif m.group("op") == "(":
            piece, kind, depth = "(", "open", depth + 1
        elif m.group("op") == ")":
            depth -= 1
            piece, kind = ")" + (f"**{powers.pop(depth)}" if depth in powers else ""), "close"
        else:
            piece, kind = m.group("op"), "op"
        # Juxtaposition multiplies: a value or ')' followed by a value, a function or '('.
        if previous in ("value", "close") and kind in ("value", "function", "open"):
            code.append("*")
        code.append(piece)
        previous = kind
    env[lhs.replace("der(", "der_").replace(")", "")] = eval("".join(code), {"__builtins__": {}}, env)


@pytest.mark.parametrize("model", ref.MODELS)
@pytest.mark.parametrize("actuation", [1, 2])
def test_the_equations_shown_are_the_model(model, actuation):
    """The page's equations, evaluated at a random state and input, give the independent
    reference's derivatives A x + B u and outputs C x + D u (reference.py, 40 digits)."""
    entry = catalog()[model]
    design = dict(ref.PAPER, actuation=actuation)
    A, B, C, D = ref.matrices(model, design)
    states = entry["states"]
    x = [mp.mpf(1e-4) * (k + 1) * (-1) ** k for k in range(len(states))]
    u = mp.mpf(7)
    values = {k: mp.mpf(v) for k, v in design.items()}
    values["beta"] = mp.mpf(0) if actuation == 1 else values["alpha"]
    values.update(dict(zip(states, x)), V_m=u)
    env = evaluate(entry["equations"], entry["coefficients"], values)
    for i, s in enumerate(states):
        want = sum(A[i, j] * x[j] for j in range(len(x))) + B[i, 0] * u
        assert mp.almosteq(env["der_" + s], want, 1e-25, 1e-30), (s, env["der_" + s], want)
    for i, name in enumerate(ref.OUTPUTS):
        if name in env and name not in states:
            want = sum(C[i, j] * x[j] for j in range(len(x))) + D[i, 0] * u
            assert mp.almosteq(env[name], want, 1e-25, 1e-30), (name, env[name], want)


@pytest.mark.parametrize("model", ["EwbBenchmark", "EwbRom6"])
def test_the_fmpy_example_runs(model, tmp_path):
    page, _, _ = contents(model)
    code = html.unescape(re.search(r'<pre class="example">(.*?)</pre>', page, re.S).group(1))
    code = code.replace(f'"{model}.fmu"', repr(fmu(model)))
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         cwd=tmp_path, check=True).stdout
    force = float(re.search(r"F_c after 2 s: (\S+) N", out).group(1))
    assert math.isclose(force, catalog()[model]["design"]["step_f_c"][-1], rel_tol=1e-9)


@pytest.mark.parametrize("model", ref.MODELS)
def test_the_icon_is_a_png(model):
    _, _, icon = contents(model)
    assert icon[:8] == b"\x89PNG\r\n\x1a\n"
    width, height = struct.unpack(">II", icon[16:24])
    assert (width, height) == (128, 128)


def test_the_notation_refuses_what_it_cannot_render():
    with pytest.raises(ValueError, match="cannot read"):
        doc.mathml("x = y * z")
