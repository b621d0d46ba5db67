"""An independent reference for the seven EWB models: the paper's equations (1)-(12) derived
again here, in mpmath at 40 significant digits, stepped exactly by eigendecomposition
(a different algorithm from the FMUs' double-double Taylor series)."""
import mpmath as mp

mp.mp.dps = 40

PAPER = dict(R_m=0.4781, L_m=0.0230, K_e=0.0158, K_t=0.0156, J_m=7.094e-3, D_m=1.9175e-5,
             N_a=1 / 24, K_a=750e6, D_a=9.3279e-5, L_a=3e-3, eta=0.63, M_w=0.3,
             alpha=24.5 * 3.141592653589793 / 180, K_cal=44.8385e6, mu=0.35,
             r_eff=0.12, n_faces=2, actuation=2)

MODELS = ["EwbBenchmark", "EwbRom1", "EwbRom2", "EwbRom3", "EwbRom4", "EwbRom5", "EwbRom6"]
OUTPUTS = ["F_c", "X_w", "V_w", "theta_m", "omega_m", "I_m"]


def model_states(model):
    """The state vector of a model: the wedge (X_w, V_w) unless it is massless, X_w alone
    if the massless wedge keeps its axial damping, the motor (theta_m, omega_m), and I_m
    unless the inductance is neglected."""
    massless = model in ("EwbRom3", "EwbRom5", "EwbRom6")
    no_l = model in ("EwbRom1", "EwbRom4", "EwbRom6")
    no_d = model in ("EwbRom2", "EwbRom4", "EwbRom5", "EwbRom6")
    if not massless:
        return ["X_w", "V_w", "theta_m", "omega_m"] + ([] if no_l else ["I_m"])
    if not no_d:
        return ["X_w", "theta_m", "omega_m", "I_m"]
    return ["theta_m", "omega_m"] + ([] if no_l else ["I_m"])


def matrices(model, design, lifted=False):
    """Continuous A, B, C (rows: OUTPUTS), D of a model, as mpmath matrices; `lifted`: the
    pads off the disc, where the caliper exerts no force (a_1 = 0, F_c = 0)."""
    p = {k: mp.mpf(v) for k, v in design.items() if k in PAPER}
    ta = mp.tan(p["alpha"])
    beta = mp.mpf(0) if int(design["actuation"]) == 1 else p["alpha"]
    a1 = mp.mpf(0) if lifted else p["K_cal"] * ta * (ta - p["mu"])
    a2 = p["M_w"] * (ta ** 2 + 1)
    a3 = p["L_a"] * p["N_a"] / (2 * mp.pi)
    a4 = mp.cos(beta)
    Ka, Da, Jm, eta = p["K_a"], p["D_a"], p["J_m"], p["eta"]
    Rm, Lm, Ke, Kt, Dm = p["R_m"], p["L_m"], p["K_e"], p["K_t"], p["D_m"]
    kc = mp.mpf(0) if lifted else p["K_cal"] * ta
    L_m_neglected = model in ("EwbRom1", "EwbRom4", "EwbRom6")
    D_a = mp.mpf(0) if model in ("EwbRom2", "EwbRom4", "EwbRom5", "EwbRom6") else Da
    massless = model in ("EwbRom3", "EwbRom5", "EwbRom6")

    # Motor current: eq. (1), or eq. (8) without inductance.
    # Screw force, eq. (3): F_m = Ka (a3 th - Xw/a4) + Da (a3 w - Vw/a4); torque eq. (4).
    # Wedge, eq. (6): a2 dVw = -a1 Xw + F_m/a4, or with M_w = 0, eq. (12): F_m = a1 a4 Xw.
    states = model_states(model)
    n = len(states)
    ix = {s: i for i, s in enumerate(states)}
    A = mp.zeros(n, n)
    B = mp.zeros(n, 1)
    # Each state variable, and each eliminated one, as a linear form over (states, V_m):
    # a row of n + 1 coefficients.
    def var(name):
        r = [mp.mpf(0)] * (n + 1)
        r[ix[name]] = mp.mpf(1)
        return r
    def lin(*terms):
        r = [mp.mpf(0)] * (n + 1)
        for c, v in terms:
            for j in range(n + 1):
                r[j] += c * v[j]
        return r
    u = [mp.mpf(0)] * n + [mp.mpf(1)]
    th, w = var("theta_m"), var("omega_m")
    I = lin((-Ke / Rm, w), (1 / Rm, u)) if L_m_neglected else var("I_m")
    if massless:
        if D_a != 0:
            Xw = var("X_w")
            # eq. (12) = eq. (3) solved for Vw: Vw = a4/Da (Ka a3 th + Da a3 w - (Ka/a4 + a1 a4) Xw)
            Vw = lin((a4 / Da * Ka * a3, th), (a4 * a3, w), (-(a4 / Da) * (Ka / a4 + a1 * a4), Xw))
        else:
            g = Ka * a3 * a4 / (Ka + a1 * a4 ** 2)     # eq. (24)
            Xw, Vw = lin((g, th)), lin((g, w))
        Fm = lin((a1 * a4, Xw))
    else:
        Xw, Vw = var("X_w"), var("V_w")
        Fm = lin((Ka * a3, th), (-Ka / a4, Xw), (D_a * a3, w), (-D_a / a4, Vw))
    Tscrew = lin((a3 / eta, Fm))
    dw = lin((-Dm / Jm, w), (Kt / Jm, I), (-1 / Jm, Tscrew))        # eq. (2)
    deriv = {"theta_m": w, "omega_m": dw}
    if "X_w" in ix:
        deriv["X_w"] = Vw
    if "V_w" in ix:
        deriv["V_w"] = lin((-a1 / a2, Xw), (1 / (a2 * a4), Fm))     # eq. (6)
    if "I_m" in ix:
        deriv["I_m"] = lin((-Ke / Lm, w), (-Rm / Lm, I), (1 / Lm, u))  # eq. (1)
    for s, r in deriv.items():
        for j in range(n):
            A[ix[s], j] = r[j]
        B[ix[s], 0] = r[n]
    out = {"F_c": lin((kc, Xw)), "X_w": Xw, "V_w": Vw, "theta_m": th, "omega_m": w, "I_m": I}
    C = mp.zeros(len(OUTPUTS), n)
    D = mp.zeros(len(OUTPUTS), 1)
    for i, name in enumerate(OUTPUTS):
        for j in range(n):
            C[i, j] = out[name][j]
        D[i, 0] = out[name][n]
    return A, B, C, D


class ExactStep:
    """x <- Ad(h) x + Bd(h) u by the eigendecomposition A = V diag(l) V^-1."""

    def __init__(self, A, B):
        self.l, self.V = mp.eig(A)
        self.Vi = mp.inverse(self.V)
        self.VB = self.Vi * B
        self.cache = {}

    def matrices(self, h):
        if h not in self.cache:
            h_ = mp.mpf(h)
            n = len(self.l)
            E = mp.diag([mp.exp(l * h_) for l in self.l])
            G = mp.diag([mp.expm1(l * h_) / l for l in self.l])
            Ad = (self.V * E * self.Vi).apply(mp.re)
            Bd = (self.V * G * self.VB).apply(mp.re)
            self.cache[h] = (Ad, Bd)
        return self.cache[h]


def simulate(model, design, times, inputs):
    """Outputs (dict name -> list of floats, with T_b) at `times` for the input inputs[k]
    held over [times[k], times[k+1]] from x = 0; the sample at times[k + 1] uses inputs[k],
    as a co-simulation master reads it after the step."""
    A, B, C, D = matrices(model, design)
    step = ExactStep(A, B)
    x = mp.zeros(A.rows, 1)
    ys = []
    def sample(u):
        y = C * x + D * mp.mpf(u)
        ys.append([float(y[i, 0]) for i in range(len(OUTPUTS))])
    sample(inputs[0])
    for k in range(len(times) - 1):
        Ad, Bd = step.matrices(float(times[k + 1]) - float(times[k]))
        x = Ad * x + Bd * mp.mpf(inputs[k])
        sample(inputs[k])
    result = {name: [y[i] for y in ys] for i, name in enumerate(OUTPUTS)}
    torque = float(design["n_faces"]) * design["mu"] * design["r_eff"]
    result["T_b"] = [torque * f for f in result["F_c"]]
    return result


class Mode:
    """One contact mode of a model in modal form, at 40 digits: q = V^-1 x evolves as
    q_k(t) = e^{l_k t} q_k + b_k u phi(l_k, t), phi = (e^{l t} - 1)/l, with b = V^-1 B; X_w is
    w q with w = c V (c: the X_w row of C). Also in complex128, for dense sign scans."""

    def __init__(self, A, B, C, D):
        self.C, self.D = C, D
        self.l, self.V = mp.eig(A)
        self.Vi = mp.inverse(self.V)
        self.b = self.Vi * B
        self.w = C[OUTPUTS.index("X_w"), :] * self.V
        n = len(self.l)
        self.n = n
        self.l_np = [complex(x) for x in self.l]
        self.b_np = [complex(self.b[k]) for k in range(n)]
        self.w_np = [complex(self.w[k]) for k in range(n)]
        self.omega = max(abs(x.imag) for x in self.l_np)

    def phi(self, l, t):
        z = l * t
        return t * (1 + z / 2 + z * z / 6) if abs(z) < mp.mpf(10) ** -12 else mp.expm1(z) / l

    def amplitudes(self, x):
        return self.Vi * x

    def advance(self, q, u, t):
        return mp.matrix([mp.exp(self.l[k] * t) * q[k] + self.b[k] * u * self.phi(self.l[k], t)
                          for k in range(self.n)])

    def travel(self, q):
        return mp.re(sum(self.w[k] * q[k] for k in range(self.n)))

    def state(self, q):
        return (self.V * q).apply(mp.re)

    def reach(self, q, u, t):
        """A bound on |X_w(s) - X_w(0)| for s in [0, t] (ZOH input u)."""
        total = mp.mpf(0)
        for k in range(self.n):
            l, lt = self.l[k], abs(self.l[k]) * t
            if lt < 1:
                move = mp.exp(lt) * (lt * abs(q[k]) + t * abs(self.b[k] * u))
            else:
                move = min(2, lt) * abs(q[k] + self.b[k] * u / l)
            total += abs(self.w[k]) * move
        return total * (1 + mp.mpf(10) ** -20) + mp.mpf(10) ** -30 * sum(
            abs(self.w[k] * q[k]) for k in range(self.n))

    def travel_np(self, q, u, times):
        """X_w at many times, in complex128 (for finding where to look)."""
        import numpy as np
        t = np.asarray(times)
        total = np.zeros(len(t))
        for k in range(self.n):
            l, qk = self.l_np[k], complex(q[k])
            e = np.exp(l * t)
            ph = np.where(np.abs(l * t) < 1e-12, t, (e - 1) / (l if l != 0 else 1))
            total += np.real(self.w_np[k] * (e * qk + self.b_np[k] * u * ph))
        return total


class Hybrid:
    """The hybrid plant at 40 digits: the model's state and whether the pads are lifted
    (X_w < 0, no caliper force, unilateral law), advanced exactly over an interval with the
    voltage held, every crossing of X_w = 0 found on the exact solution (modal bound, then a
    dense scan, then a 40-digit root) and the state carried through it. `start`: start values
    of states by name; `x_gap`: the brake at rest x_gap off the disc."""

    def __init__(self, model, design, law="unilateral", x_gap=0.0, start=None):
        self.modes = {False: Mode(*matrices(model, design)),
                      True: Mode(*matrices(model, design, True))}
        states = model_states(model)
        x = mp.zeros(self.modes[False].n, 1)
        if x_gap:
            for i, s in enumerate(states):
                x[i] = {"X_w": -mp.mpf(x_gap), "theta_m": rest_angle(design, x_gap)}.get(s, 0)
        for name, value in (start or {}).items():
            x[states.index(name)] = mp.mpf(value)
        self.x = x
        self.unilateral = law == "unilateral"
        self.lifted = self.unilateral and self.modes[False].travel(self.modes[False].amplitudes(x)) < 0
        self.switches = 0
        # The time since the start and when each switch happened (for early returns).
        self.clock = mp.mpf(0)
        self.switch_times = []
        # The outputs an instant after each switch, in the new mode (for early returns: an
        # output of a stiff mode, ROM 3's V_w, relaxes within 1e-13 s of it).
        self.switch_outputs = []
        self.switch_modes = []

    def outputs(self, u):
        """OUTPUTS for the held voltage u, in mpmath."""
        m = self.modes[self.lifted]
        y = m.C * self.x + m.D * u
        return [y[i, 0] for i in range(len(OUTPUTS))]

    def advance(self, u, length):
        rest = mp.mpf(length)
        while True:
            m = self.modes[self.lifted]
            q = m.amplitudes(self.x)
            root = _first_crossing(m, q, u, rest, self.lifted) if self.unilateral else None
            if root is None:
                self.x = m.state(m.advance(q, u, rest))
                self.clock += rest
                return
            self.x = m.state(m.advance(q, u, root))
            rest -= root
            self.clock += root
            self.switch_times.append(self.clock)
            self.lifted = not self.lifted
            self.switch_outputs.append(self.outputs(u) + [u])
            self.switch_modes.append(self.lifted)
            self.switches += 1


def rest_angle(design, x_gap):
    """theta_m at rest x_gap off the disc: -x_gap / (a_3 a_4)."""
    p = {k: mp.mpf(v) for k, v in design.items() if k in PAPER}
    beta = mp.mpf(0) if int(design["actuation"]) == 1 else p["alpha"]
    return -mp.mpf(x_gap) / (p["L_a"] * p["N_a"] / (2 * mp.pi) * mp.cos(beta))


def _result(ys, design, plant):
    names = OUTPUTS + ["V_drive"]
    result = {name: [float(y[i]) for y in ys] for i, name in enumerate(names)}
    torque = float(design["n_faces"]) * design["mu"] * design["r_eff"]
    result["T_b"] = [torque * f for f in result["F_c"]]
    result["switches"] = plant.switches
    result["switch_times"] = [float(t) for t in plant.switch_times]
    torque = float(design["n_faces"]) * design["mu"] * design["r_eff"]
    at_switch = {name: [float(y[i]) for y in plant.switch_outputs] for i, name in enumerate(names)}
    at_switch["T_b"] = [torque * f for f in at_switch["F_c"]]
    result["at_switch"] = at_switch
    result["lifted_after"] = list(plant.switch_modes)
    return result


def hybrid_simulate(model, design, times, inputs, law="unilateral", v_max=12.0, x_gap=0.0,
                    start=None):
    """Like `simulate`, with the pads lifting off the disc and touching it again (`Hybrid`),
    and the voltage clamped to [-v_max, v_max]. Returns the outputs (with T_b and V_drive),
    and the number of switches as result["switches"]."""
    plant = Hybrid(model, design, law, x_gap, start)
    ys = []

    def clamp(v):
        return mp.mpf(max(-v_max, min(v_max, v)))

    ys.append(plant.outputs(clamp(inputs[0])) + [clamp(inputs[0])])
    for k in range(len(times) - 1):
        u = clamp(inputs[k])
        plant.advance(u, mp.mpf(float(times[k + 1])) - mp.mpf(float(times[k])))
        ys.append(plant.outputs(u) + [u])
    return _result(ys, design, plant)


# The brake ECU's defaults (force-request mode), as the FMUs declare them.
GAINS = dict(Kp=2e-2, Ki=2e-3, Kw=2.0, K_theta=7.0, T_ctrl=1e-3)


def ecu_simulate(model, design, times, request, gains=GAINS, law="unilateral", v_max=12.0,
                 x_gap=0.0):
    """The sampled-data loop of force-request mode at 40 digits, written from the issue's
    definition: at t_k = times[0] + k T_ctrl, e = F_req(t_k) - F_c(t_k), w = omega_m(t_k);
    v = Kp e + Ki z - Kw w; unless |v| >= V_max in the direction of e, z += T_ctrl e and v
    again; on release (F_req <= 0) v = -K_theta (theta_m - theta_rest) - Kw w and z = 0; the
    voltage clamp(v) held until t_(k+1), the plant advanced exactly in between. `request(t)`:
    F_req at an mpmath time. Outputs at `times` (a communication point's outputs come before
    its own instant, as an FMU's after the step that ends there)."""
    plant = Hybrid(model, design, law, x_gap)
    g = {k: mp.mpf(v) for k, v in gains.items()}
    theta_rest = rest_angle(design, x_gap) if x_gap else mp.mpf(0)
    vmax = mp.mpf(v_max)
    t0 = mp.mpf(float(times[0]))
    z, held, k = mp.mpf(0), mp.mpf(0), 0
    same = mp.mpf(1e-9) * g["T_ctrl"]

    def instant(t):
        nonlocal z, held
        y = plant.outputs(held)
        f_req = request(t)
        f_c, theta, w = (y[OUTPUTS.index(n)] for n in ("F_c", "theta_m", "omega_m"))
        if f_req <= 0:
            z = mp.mpf(0)
            v = -g["K_theta"] * (theta - theta_rest) - g["Kw"] * w
        else:
            e = f_req - f_c
            v = g["Kp"] * e + g["Ki"] * z - g["Kw"] * w
            if not (abs(v) >= vmax and (v >= 0) == (e >= 0)):
                z += g["T_ctrl"] * e
                v = g["Kp"] * e + g["Ki"] * z - g["Kw"] * w
        held = max(-vmax, min(vmax, v))

    instant(t0)
    k = 1
    ys = [plant.outputs(held) + [held]]
    now = t0
    for j in range(len(times) - 1):
        end = mp.mpf(float(times[j + 1]))
        while t0 + k * g["T_ctrl"] < end - same:
            tk = t0 + k * g["T_ctrl"]
            if tk > now:
                plant.advance(held, tk - now)
                now = tk
            instant(tk)
            k += 1
        plant.advance(held, end - now)
        now = end
        ys.append(plant.outputs(held) + [held])
    return _result(ys, design, plant)


def _first_crossing(m, q, u, length, lifted):
    """The first time in (0, length] at which X_w reaches the other side (below 0 from
    contact, 0 or above when lifted), or None."""
    import numpy as np
    s0 = m.travel(q)
    reach = m.reach(q, u, length)
    if (not lifted and s0 - reach >= 0) or (lifted and s0 + reach < 0):
        return None
    cells = max(64, int(np.ceil(32 * float(length) * m.omega / (2 * np.pi))))
    grid = np.linspace(0.0, float(length), cells + 1)
    values = m.travel_np(q, float(u), grid)
    noise = 1e-9 * max(np.max(np.abs(values)), 1e-300)
    other = (lambda v: v < 0) if not lifted else (lambda v: v >= 0)
    for i in range(1, cells + 1):
        # Where the double-precision scan is near or beyond zero, decide at 40 digits (every
        # earlier grid point is on this side).
        if not (other(values[i]) or abs(values[i]) < noise):
            continue
        a, b = mp.mpf(grid[i - 1]), (mp.mpf(grid[i]) if i < cells else length)
        if other(m.travel(m.advance(q, u, b))):
            return _root(m, q, u, a, b, other)
        mids = [a + (b - a) * j / 16 for j in range(1, 16)]
        for lo, hi in zip([a] + mids, mids):
            if other(m.travel(m.advance(q, u, hi))):
                return _root(m, q, u, lo, hi, other)
    return None


def _root(m, q, u, a, b, other):
    """Bisection to 40 digits between a (this side) and b (the other side)."""
    for _ in range(140):
        mid = (a + b) / 2
        if other(m.travel(m.advance(q, u, mid))):
            b = mid
        else:
            a = mid
    return b
