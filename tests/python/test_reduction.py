"""The Hankel singular values of `ewb compare`'s balanced reduction (double-double, in Rust)
against an independent computation in mpmath at 50 digits: the Gramians from the Lyapunov
equations as one Kronecker system, the HSVs as the square roots of the eigenvalues of P Q.

The design is scripts/designs/fast-motor.toml (a motor with a fifth of the paper's inductance
and a lighter rotor): its wedge resonance is as lightly damped as the paper design's, and its
two resonance HSVs (1.132 N/V) sit between larger and smaller ones, so that an error in the
ordering or in the resonance shows. The paper design's figures are checked against the 60-digit
table in crates/analysis/tests/reduction.rs."""
import json
import os
import subprocess

import mpmath as mp
import numpy as np
import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
EWB = os.path.join(ROOT, "target", "release", "ewb")
FAST = os.path.join(ROOT, "scripts", "designs", "fast-motor.toml")


def ewb(*args):
    p = subprocess.run([EWB, *args], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout)


def hankel_singular_values(A, B, C):
    """sqrt(eig(P Q)) with A P + P A^T + B B^T = 0 and A^T Q + Q A + C^T C = 0, in mpmath."""
    n = A.rows
    eye = mp.eye(n)

    def lyapunov(a, r):
        # (I kron a + a kron I) vec(X) = -vec(R), vec stacking rows.
        k = mp.matrix(n * n, n * n)
        for i in range(n):
            for j in range(n):
                for m in range(n):
                    k[i * n + j, m * n + j] += a[i, m]
                    k[i * n + j, i * n + m] += a[j, m]
        rhs = mp.matrix([-r[i, j] for i in range(n) for j in range(n)])
        x = mp.lu_solve(k, rhs)
        return mp.matrix([[x[i * n + j] for j in range(n)] for i in range(n)])

    P = lyapunov(A, B * B.T)
    Q = lyapunov(A.T, C.T * C)
    values = mp.eig(P * Q, left=False, right=False)
    return sorted((mp.sqrt(mp.re(v)) for v in values), reverse=True)


@pytest.mark.filterwarnings("ignore:Input \"a\" has an eigenvalue pair")
@pytest.mark.parametrize("design", [[], ["--design", FAST]], ids=["paper", "fast-motor"])
def test_hankel_singular_values_agree_with_50_digit_mpmath(design):
    mp.mp.dps = 50
    m = ewb("matrices", "--model", "EwbBenchmark", *design)
    A = mp.matrix(m["A"])
    B = mp.matrix(m["B"])
    C = mp.matrix([m["C"][0]])  # F_c
    want = hankel_singular_values(A, B, C)
    got = ewb("compare", "--json", *design)["reduction"]
    assert len(got["hankel_singular_values"]) == 5
    for g, w in zip(got["hankel_singular_values"], want):
        assert abs(g - float(w)) <= 1e-12 * float(w), (g, w)
    # The bounds are twice the discarded HSVs' sum, for every order of both methods.
    for model in got["models"]:
        if model["outputs"] == ["F_c"]:
            bound = 2 * sum(want[model["order"]:])
            assert abs(model["bound"] - float(bound)) <= 1e-12 * float(bound), model
            assert model["hinf_error"] <= model["bound"] * (1 + 1e-9), model
    # The test discriminates: float64 Gramians (scipy) miss the resonance's HSVs by far.
    from scipy.linalg import solve_continuous_lyapunov
    a, b, c = (np.array(m[k], dtype=float) for k in ("A", "B", "C"))
    p = solve_continuous_lyapunov(a, -b @ b.T)
    q = solve_continuous_lyapunov(a.T, -c[:1].T @ c[:1])
    float64 = np.sort(np.sqrt(np.abs(np.linalg.eigvals(p @ q))))[::-1]
    worst = max(abs(f - float(w)) / float(w) for f, w in zip(float64, want))
    assert worst > 1e-3, worst


def test_balanced_models_of_the_paper_design():
    """What the report says of them: BT of order 2 dips below zero after the step (a contact
    law would read lift-off), SPA keeps the benchmark's DC gain with a feed-through, and the
    least certified order is 2."""
    r = ewb("compare", "--json")
    dc = r["models"][0]["dc_gain_N_per_V"]
    models = {(m["method"], m["order"], tuple(m["outputs"])): m for m in r["reduction"]["models"]}
    assert models[("bt", 2, ("F_c",))]["min_F_c_N"] < -20
    spa = models[("spa", 2, ("F_c",))]
    assert spa["min_F_c_N"] > 0 and abs(spa["feedthrough_N_per_V"] - 3.93) < 0.01
    assert r["reduction"]["least_order"] == 2
    # The four outputs together: X_w is an output, so its least value is reported.
    assert "min_X_w_m" in models[("bt", 2, ("F_c", "X_w", "theta_m", "I_m"))]
    assert dc > 0


def test_the_sweep_maps_the_least_certified_order():
    """Each row of `ewb sweep` carries the least order of `ewb compare` of its design."""
    p = subprocess.run([EWB, "sweep", "--vary", "L_m=1e-4:5e-2:log:3", "--duration", "0.5"],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    rows = json.loads(p.stdout)["rows"]
    assert len(rows) == 3
    for row in rows:
        one = ewb("compare", "--json", "--set", f"L_m={row['L_m']!r}", "--duration", "0.5")
        assert row["least_balanced_order"] == one["reduction"]["least_order"] is not None, row
