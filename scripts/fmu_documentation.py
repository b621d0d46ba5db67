"""Writes an FMU's documentation/index.html (to stdout) from its modelDescription.xml and the
model catalog of `ewb models --json`: both are generated from the Rust tables, so the page
says what the binary does. Usage: fmu_documentation.py modelDescription.xml models.json, or
fmu_documentation.py --vehicle modelDescription.xml for the QuarterVehicle FMU."""
import html
import json
import math
import re
import sys
import xml.etree.ElementTree as ET

GREEK = {"alpha": "α", "beta": "β", "eta": "η", "mu": "μ", "theta": "θ", "omega": "ω",
         "pi": "π"}
FUNCTIONS = {"tan", "cos"}
TOKEN = re.compile(r"der\((?P<der>[A-Za-z]+(?:_[A-Za-z0-9]+)?)\)"
                   r"|(?P<name>[A-Za-z]+)(?:_(?P<sub>[A-Za-z0-9]+))?(?:\^(?P<sup>[0-9]+))?"
                   r"|(?P<number>[0-9]+(?:\.[0-9]+)?)|(?P<op>[-+=/(),])|(?P<space>\s+)")


def tokens(text):
    """The tokens of the catalog's equation notation; an unknown character is an error."""
    at = 0
    while at < len(text):
        m = TOKEN.match(text, at)
        if not m:
            raise ValueError(f"cannot read {text[at:]!r} in {text!r}")
        at = m.end()
        if not m.group("space"):
            yield m


def identifier(name, sub=None, sup=None):
    base = f"<mi>{GREEK.get(name, name)}</mi>"
    if name in FUNCTIONS:
        base = f'<mi mathvariant="normal">{name}</mi>'
    sub_ml = f"<mi>{GREEK.get(sub, sub)}</mi>" if sub else None
    sup_ml = f"<mn>{sup}</mn>" if sup else None
    if sub_ml and sup_ml:
        return f"<msubsup>{base}{sub_ml}{sup_ml}</msubsup>"
    if sub_ml:
        return f"<msub>{base}{sub_ml}</msub>"
    if sup_ml:
        return f"<msup>{base}{sup_ml}</msup>"
    return base


def mathml(text):
    """One equation as MathML: der(x) as dx/dt, a_3^2 with sub- and superscript, Greek
    letters by name, juxtaposition as multiplication."""
    out = []
    for m in tokens(text):
        if m.group("der"):
            name, _, sub = m.group("der").partition("_")
            out.append(f"<mfrac><mrow><mi>d</mi>{identifier(name, sub or None)}</mrow>"
                       f"<mrow><mi>d</mi><mi>t</mi></mrow></mfrac>")
        elif m.group("name"):
            out.append(identifier(m.group("name"), m.group("sub"), m.group("sup")))
        elif m.group("number"):
            out.append(f"<mn>{m.group('number')}</mn>")
        else:
            out.append(f"<mo>{'−' if m.group('op') == '-' else html.escape(m.group('op'))}</mo>")
    return f'<math display="block"><mrow>{"".join(out)}</mrow></math>'


def short(x):
    """A number as people read it: 6 significant digits, with the exact double beside it
    where the two differ (N_a = 1/24: 0.0416667, exactly 0.041666666666666664); a Boolean
    as it is written."""
    if x in ("true", "false"):
        return x
    value = float(x)
    shown = f"{value:.6g}"
    exact = repr(value)
    if float(shown) == value:
        return html.escape(shown)
    return f'{html.escape(shown)} <small title="the exact double">(exactly {exact})</small>'


def eigenvalue(re_part, im_part):
    magnitude = math.hypot(re_part, im_part)
    if im_part == 0:
        return f"{re_part:.3g}"
    if abs(re_part) < 1e-9 * magnitude:
        return f"±{abs(im_part):.3g} j (undamped to within rounding)"
    return f"{re_part:.3g} ± {abs(im_part):.3g} j"


def solver_advice(model):
    """What the design's eigenvalues say about solvers, in Model Exchange."""
    facts = model["design"]
    lam = facts["eigenvalues"]
    fastest = max(math.hypot(*l) for l in lam)
    euler = facts["explicit_euler_max_step"]
    lines = [f"Eigenvalues of the paper design [rad/s]: {', '.join(eigenvalue(*l) for l in lam if l[1] >= 0)}.",
             f"Stiffness ratio (largest over smallest |λ|): {facts['stiffness_ratio']:.3g}."]
    if euler is None:
        lines.append("The design is unstable: no solver will settle it.")
    elif euler < 1e-6:
        lines.append(f"Explicit Euler is stable only for steps below {euler:.2g} s: it "
                     "diverges at any practical step size.")
    else:
        lines.append(f"Explicit Euler is stable for steps below {euler:.3g} s (accuracy asks "
                     "for shorter ones).")
    if facts["stiffness_ratio"] > 1e9:
        lines.append(f"With |λ| up to {fastest:.3g} rad/s this model needs an implicit solver "
                     "(CVODE's BDF, as fmpy's default ModelExchange solver uses): an explicit "
                     f"one would need steps below {2.8 / fastest:.2g} s.")
    elif fastest > 1e3:
        lines.append(f"An explicit Runge-Kutta solver (RK4) needs steps below about "
                     f"{2.8 / fastest:.2g} s for the {fastest:.3g} rad/s mode; implicit solvers "
                     "(CVODE BDF) cope with it.")
    else:
        lines.append("The model is not stiff: explicit and implicit solvers both work.")
    lines.append("In Co-Simulation none of this matters: each step is the exact solution, at "
                 "any step size.")
    return lines


def variable_table(variables, filter_fn):
    """The rows of the variables that pass filter_fn: vr, name, causality, variability, type,
    unit, start and description."""
    e = html.escape
    rows = []
    for v in variables:
        if not filter_fn(v):
            continue
        kind = v[0]
        unit = kind.get("unit", kind.get("declaredType", ""))
        start = kind.get("start")
        cells = [v.get("valueReference"), f"<code>{e(v.get('name'))}</code>",
                 e(v.get("causality")), e(v.get("variability", "continuous")), e(kind.tag),
                 e(unit), short(start) if start is not None else "", e(v.get("description", ""))]
        rows.append("<tr>" + "".join(f"<td>{c}</td>" for c in cells) + "</tr>")
    header = ("<table><tr><th>vr</th><th>name</th><th>causality</th><th>variability</th>"
              "<th>type</th><th>unit</th><th>start</th><th>description</th></tr>\n")
    return header + "\n".join(rows) + "\n</table>"


def vehicle_page(description_path):
    """The QuarterVehicle FMU's page: its equations, how it is integrated, its variables."""
    root = ET.parse(description_path).getroot()
    variables = list(root.find("ModelVariables"))
    e = html.escape
    caps = "".join(f"<li><code>{k}</code> = {e(v)}</li>"
                   for k, v in root.find("CoSimulation").attrib.items())
    print(f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>QuarterVehicle</title>
<style>body{{font-family:sans-serif;max-width:72em;margin:2em auto;line-height:1.4}}
table{{border-collapse:collapse}}td,th{{border:1px solid #ccc;padding:.2em .5em;vertical-align:top}}</style>
</head><body>
<h1>QuarterVehicle</h1>
<p>{e(root.get("description"))}. Version {e(root.get("version"))}, GUID
<code>{e(root.get("guid"))}</code>. Co-Simulation only. Couple it with any of the seven EWB
brake FMUs in force-request mode (<code>control</code> = 2): its <code>F_req</code> to the
brake's <code>F_req</code>, the brake's <code>T_b</code> to its <code>T_b</code>.</p>
<h2>Equations</h2>
<p>m dv/dt = −F_x, J_w dω/dt = F_x R_w − T_b, F_x = μ(s) m g (g = 9.81 m/s²),
s = (v − ω R_w)/v, μ(s) = c1 (1 − e<sup>−c2 s</sup>) − c3 s (Burckhardt's tyre curve; the
defaults are dry asphalt, wet is c1 = 0.857, c2 = 33.822, c3 = 0.347). The wheel does not turn
backwards: a locked wheel stays locked while the brake torque exceeds the tyre's. The driver's
request <code>F_req</code> is a ramp from 0 at <code>t_brake</code> to <code>F_peak</code>
over <code>t_rise</code>, then held.</p>
<h2>Integration and its error</h2>
<p>Each communication step is integrated by the classical Runge-Kutta method (RK4) with the
brake torque held, in sub-steps of at most <code>dt_max</code> and at most 0.25/λ, where
λ = m g R_w² c1 c2 / (J_w v) bounds the slip's rate (it grows as 1/v: about 9e4 1/s at
0.1 m/s). The vehicle stops when v reaches <code>v_stop</code>: the stop is located within
the sub-step (to 1e-12 m/s), <code>stopped</code> becomes true, <code>t_stop</code> holds the
time, v and ω are 0 from then on and the distance is frozen. The distance agrees with a 16
times finer integration to better than 1e-6 m (the test suite measures it), so the stopping
distance of a co-simulation is set by the brake and the coupling, not by this integrator.</p>
<h2>Variables</h2>
{variable_table(variables, lambda v: True)}
<h2>Co-Simulation</h2><ul>{caps}</ul>
</body></html>""")


def main(description_path, catalog_path):
    root = ET.parse(description_path).getroot()
    ident = root.find("CoSimulation").get("modelIdentifier")
    model = next(m for m in json.load(open(catalog_path)) if m["model"] == ident)
    variables = list(root.find("ModelVariables"))
    name = html.escape(root.get("modelName"))
    e = html.escape


    facts = model["design"]
    slow = facts["eigenvalues"][0]
    step = ", ".join(f"{f / 1e3:.3g} kN after {t:g} s"
                     for t, f in zip(facts["step_times"], facts["step_f_c"]))
    neglects = ("<p>Nothing: this is the paper's benchmark, eqs. (1)-(7).</p>" if not model["neglects"]
                else "<ul>" + "".join(
                    f"<li>the {e(n['what'])} <code>{e(n['parameter'])}</code>: {e(n['why'])}. "
                    f"The parameter is still declared, and ignored.</li>"
                    for n in model["neglects"]) + "</ul>")
    capability = lambda tag: "".join(
        f"<li><code>{k}</code> = {e(v)}</li>" for k, v in root.find(tag).attrib.items())
    states = ", ".join(f"<code>{e(s)}</code>" for s in model["states"])
    catalog = json.load(open(catalog_path))
    states_across = "; ".join(
        f"{e(m['model'])}: {', '.join(m['states'])}" for m in catalog)
    common = ", ".join(f"<code>{e(s)}</code>" for s in catalog[0]["states"]
                       if all(s in m["states"] for m in catalog))
    print(f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{name}</title>
<style>body{{font-family:sans-serif;max-width:72em;margin:2em auto;line-height:1.4}}
table{{border-collapse:collapse}}td,th{{border:1px solid #ccc;padding:.2em .5em;vertical-align:top}}
math[display=block]{{margin:.3em 0}}pre{{background:#f4f4f4;padding:.8em}}</style>
</head><body>
<h1>{name}</h1>
<p>{e(root.get("description"))}.</p>
<p>Electronic wedge brake after Che Hasan et al., "Simplifying the electronic wedge brake system
model through model order reduction techniques", Bulletin of Electrical Engineering and
Informatics 12(6), 2023. Version {e(root.get("version"))}, GUID <code>{e(root.get("guid"))}</code>.
All seven EWB FMUs share one interface (names, value references, units), so one can replace
another without rewiring.</p>

<h2>Equations</h2>
<p>Order {model["order"]}; states {states} (the paper's state vector). The input is the motor
voltage <code>V_m</code>.</p>
{chr(10).join(mathml(q) for q in model["equations"])}
<p>with the coefficients</p>
{chr(10).join(mathml(q) for q in model["coefficients"])}
<p>where β = 0 for tangential and β = α for optimised actuation (parameter <code>actuation</code>).</p>

<h2>What it neglects, and why</h2>
{neglects}

<h2>Contact law and validity</h2>
<p>The paper's equations hold while the pads touch the disc, that is while
<code>X_w</code> ≥ 0. With <code>contact</code> = unilateral (2, the default) the FMU applies
them there, and while the pads are lifted (<code>X_w</code> &lt; 0) the caliper exerts no
force: the same equations with a<sub>1</sub> = 0 and <code>F_c</code> = 0, the screw, the wedge
mass and the motor unchanged. So <code>F_c</code> ≥ 0 and <code>T_b</code> ≥ 0 always: the
brake pushes, it never pulls. The state is continuous at a switch; where X_w is computed from
theta_m (ROMs 5, 6: X_w = g theta_m, so the switching surface is theta_m = 0),
<code>V_w</code> = g omega_m jumps by the change of g (about 0.2 % for the paper design). At
rest at exactly X_w = 0 the pads touch. With <code>contact</code> = linear (1) the paper's
equations hold for every X_w, and a negative F_c (the caliper pulling the pads) is possible,
as in the paper.</p>
<p>Lifted, nothing restores the motor angle: with V_m = 0 the motor stays where it is, and a
held negative V_m retracts the wedge without bound (the model has no retraction stop; a
force-controlled actuator should hold a rest position). <code>x_gap</code> (m, ≥ 0) is a
clearance: at rest the pads stand x_gap off the disc, the start state is X_w = −x_gap,
theta_m = −x_gap/(a<sub>3</sub> a<sub>4</sub>) (in ROMs 5, 6 theta_m only), all else 0. It
needs the unilateral law, and it defines the start: setting a state's start value as well is
refused. <code>V_max</code> (V, &gt; 0, default 12) is the supply limit: the motor sees V_m
clamped to [−V_max, V_max] (the output <code>V_drive</code>); exceeding it is the driver
saturating, not an error: the call returns fmi2OK and the FMU logs a warning (category
logStatusWarning) once per instance. The model further assumes linear screw and caliper
stiffness and a constant friction coefficient between steps (<code>mu</code> is tunable). A
design with mu ≥ tan(alpha) is self-locking (an unstable model): it is accepted with a
warning.</p>

<h2>Force-request mode</h2>
<p>Vehicle tools command a brake by a force request. With <code>control</code> = force (2;
the default is voltage, 1) the brake ECU's digital controller drives the motor so that
<code>F_c</code> tracks the input <code>F_req</code> (N), and <code>V_m</code> is ignored. At
the instants t<sub>k</sub> = t<sub>start</sub> + k <code>T_ctrl</code>, with
e = F_req(t<sub>k</sub>) − F_c(t<sub>k</sub>) and w = omega_m(t<sub>k</sub>):
v = Kp e + Ki z − Kw w; unless |v| ≥ V_max in the direction of e (anti-windup),
z += T_ctrl e and v is computed again. The motor voltage clamp(v, −V_max, V_max) is held until
t<sub>k+1</sub> (the output <code>V_drive</code>). On release (F_req(t<sub>k</sub>) ≤ 0) the
ECU holds the motor at its rest angle, v = −K_theta (theta_m − theta_rest) − Kw w with
theta_rest = −x_gap/(a<sub>3</sub> a<sub>4</sub>), and resets z to 0: once the pads lift the
force error says nothing, and a frozen integrator would retract the wedge without bound.</p>
<p><code>force_control</code> = true selects force-request mode as well, for importers that
cannot set an Enumeration: libcosim ignores Enumeration variables, so an OSP system structure
sets this Boolean instead.</p>
<p>Instant 0 runs at fmi2ExitInitializationMode with the inputs set then. Every later instant
runs in the communication step [t, t+h] with t ≤ t<sub>k</sub> &lt; t+h (an instant within
1e-9 T_ctrl of t+h belongs to the next step), with that step's F_req (ramped by its input
derivative, if set): any step size gives the same result, and between instants the plant is
stepped exactly, lift-off included. z, the held voltage and the clock are part of the FMU
state. In Model Exchange the instants are time events (fmi2EventInfo.nextEventTime); the
ECU samples in Event Mode. The defaults (Kp 2e-2 V/N, Ki 2e-3 V/(N s), Kw 2 V s/rad,
K_theta 7 V/rad, T_ctrl 1 ms) suit the paper's design; K_theta = 7 V/rad puts the three slowest
poles of the sampled loop with the pads lifted at a decay rate of about 6.9 1/s each (damping
ratio 0.70): a release without overshoot to speak of.</p>

<h2>Start values across models</h2>
<p>Every parameter, input and output has the same name and value reference in all seven
FMUs, but the states differ: {states_across}. Start values of states therefore carry across
models only for {common}; a system description meant for any brake model should start the
brake with <code>x_gap</code> (a parameter of all seven) rather than with state start values.
A start value set for a variable that is not a state of this model (such as
<code>X_w</code> in ROMs 5, 6) is refused by fmi2SetReal.</p>

<h2>Units and sign conventions</h2>
<p>All values in SI units (<code>alpha</code> in rad, displayed in degrees). A positive
<code>V_m</code> applies the brake; <code>X_w</code>, <code>theta_m</code>, <code>omega_m</code>,
<code>I_m</code> are positive in the applying direction. <code>F_c</code> is the clamping force
on the disc and <code>T_b</code> = n_faces mu r_eff F_c the brake torque: a magnitude, which the
vehicle applies against the wheel's rotation (T_wheel = −sign(ω_wheel) T_b).</p>

<h2>Simulating it</h2>
<p>A 12 V step from rest gives F_c = {step} (exact); the steady state,
{facts["dc_gain_f_c"] * 12 / 1e3:.4g} kN ({facts["dc_gain_f_c"]:.4g} N/V), is reached only
after the slow mode at {eigenvalue(*slow)} rad/s decays (time constant
{-1 / slow[0]:.3g} s, period {2 * math.pi / abs(slow[1]):.3g} s): in the first seconds the
brake responds in about a second, and rings slowly after that.</p>
<ul>{"".join(f"<li>{e(x)}</li>" for x in solver_advice(model))}</ul>

<h2>A minimal fmpy example</h2>
<pre class="example">import numpy as np
from fmpy import simulate_fmu

step = np.array([(0.0, 12.0), (2.0, 12.0)], dtype=[("time", float), ("V_m", float)])
result = simulate_fmu("{e(ident)}.fmu", stop_time=2.0, output_interval=1e-3, input=step,
                      output=["F_c", "T_b"])
print("F_c after 2 s:", result["F_c"][-1], "N")
</pre>

<h2>Parameters: the default design</h2>
<p>The start values are the paper's design as published by one of its co-authors
(<code>scripts/parameters_chehasan.m</code> of the public repository
earasteh/ElectronicWedgeBrake; the paper prints none), except <code>r_eff</code>, an assumption
(the paper gives no disc), and <code>n_faces</code>.</p>
{variable_table(variables, lambda v: v.get("causality") == "parameter")}

<h2>Inputs, outputs and derivatives</h2>
{variable_table(variables, lambda v: v.get("causality") != "parameter")}
<p>Outputs with a start value are this model's states: set them before initialization to start
from another state.</p>

<h2>Interfaces</h2>
<h3>Co-Simulation</h3><ul>{capability("CoSimulation")}</ul>
<p>Each step holds <code>V_m</code> (or ramps it, after fmi2SetRealInputDerivatives) over the
communication step and advances the state by the exact solution: within a contact mode the
exact ZOH/FOH solution, every lift-off and re-contact located on the exact solution (to a few
ulps of the step) and the step continued in the other mode from there. Several switches
within one step all count; more than 64 in one step are refused as chatter.</p>
<h3>Model Exchange</h3><ul>{capability("ModelExchange")}</ul>
<p>The continuous states are the model's states; the directional derivatives give the exact
A, B, C, D matrices of the current contact mode. X_w is the event indicator: the solver
locates its zero, and the mode switches in Event Mode (fmi2NewDiscreteStates; on the surface
itself, by the direction the state moves).</p>
</body></html>""")


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "--vehicle":
        vehicle_page(sys.argv[2])
    elif len(sys.argv) == 3:
        main(sys.argv[1], sys.argv[2])
    else:
        sys.exit(__doc__)
