"""lqr, dlqr, care and dare against python-control (method='scipy') on random problems, and
the solver's diagnostics."""

import control
import numpy as np
import pytest

import mecanum

# Agreement required, relative in the Frobenius norm: both solvers are backward stable, and on
# problems with cond(S) < 1e6 the forward error of either is at most about cond(S)·n·ε ≈ 1e-9.
TOLERANCE = 1e-8
MAX_CONDITION = 1e6


def relative(x, reference):
    return np.linalg.norm(x - reference) / np.linalg.norm(reference)


def sorted_eigenvalues(e):
    e = np.asarray(e, dtype=complex)
    return e[np.lexsort((e.imag, e.real))]


def random_problem(rng, n, m, discrete):
    """A random stabilizable problem: A with spectrum spread around the stability boundary
    (both stable and unstable modes), B dense, Q = C'C + δI positive definite, R SPD."""
    a = rng.normal(size=(n, n))
    if discrete:
        a /= max(abs(np.linalg.eigvals(a))) / rng.uniform(0.5, 1.5)
    b = rng.normal(size=(n, m))
    c = rng.normal(size=(n, n))
    q = c.T @ c + 0.1 * np.eye(n)
    d = rng.normal(size=(m, m))
    r = d.T @ d + 0.5 * np.eye(m)
    return a, b, q, r


def problems(discrete, count=60, seed=2024):
    """(A, B, Q, R) and python-control's (K, S, E) for problems of n = 1..10 states whose
    solution has cond(S) < 1e6."""
    rng = np.random.default_rng(seed + discrete)
    kept = []
    while len(kept) < count:
        n = int(rng.integers(1, 11))
        m = int(rng.integers(1, n + 1))
        a, b, q, r = random_problem(rng, n, m, discrete)
        solve = control.dlqr if discrete else control.lqr
        k, s, e = solve(a, b, q, r, method="scipy")
        if np.linalg.cond(s) < MAX_CONDITION:
            kept.append(((a, b, q, r), (k, s, e)))
    return kept


@pytest.mark.parametrize("discrete", [False, True], ids=["lqr", "dlqr"])
def test_lqr_agrees_with_python_control(discrete):
    sizes = set()
    for (a, b, q, r), (k_ref, s_ref, e_ref) in problems(discrete):
        k, s, e = (mecanum.dlqr if discrete else mecanum.lqr)(a, b, q, r)
        assert k.shape == k_ref.shape and s.shape == s_ref.shape and e.shape == e_ref.shape
        assert relative(k, k_ref) < TOLERANCE
        assert relative(s, s_ref) < TOLERANCE
        e_ref = sorted_eigenvalues(e_ref)
        assert np.linalg.norm(sorted_eigenvalues(e) - e_ref) <= TOLERANCE * np.linalg.norm(e_ref)
        sizes.add(a.shape[0])
    assert sizes == set(range(1, 11)), "every n from 1 to 10 was compared"


@pytest.mark.parametrize("discrete", [False, True], ids=["care", "dare"])
def test_care_and_dare_agree_with_python_control(discrete):
    for (a, b, q, r), _ in problems(discrete, count=30, seed=7):
        solve_ref = control.dare if discrete else control.care
        x_ref, l_ref, g_ref = solve_ref(a, b, q, r, method="scipy")
        x, l, g = (mecanum.dare if discrete else mecanum.care)(a, b, q, r)
        assert relative(x, x_ref) < TOLERANCE
        assert relative(g, g_ref) < TOLERANCE
        l_ref = sorted_eigenvalues(l_ref)
        assert np.linalg.norm(sorted_eigenvalues(l) - l_ref) <= TOLERANCE * np.linalg.norm(l_ref)


def test_double_integrator_closed_form():
    # x'' = u, Q = I, R = 1: S = [[√3, 1], [1, √3]], K = [1, √3], E = (−√3 ± i)/2.
    k, s, e = mecanum.lqr([[0, 1], [0, 0]], [[0], [1]], np.eye(2), 1)
    r3 = np.sqrt(3.0)
    np.testing.assert_allclose(s, [[r3, 1], [1, r3]], rtol=1e-14)
    np.testing.assert_allclose(k, [[1, r3]], rtol=1e-14)
    np.testing.assert_allclose(sorted_eigenvalues(e), [(-r3 - 1j) / 2, (-r3 + 1j) / 2], rtol=1e-14)
    assert e.dtype == np.complex128


def test_care_defaults_r_to_identity():
    a, b, q = [[0, 1], [0, 0]], [[0], [1]], np.eye(2)
    x, _, g = mecanum.care(a, b, q)
    x1, _, g1 = mecanum.care(a, b, q, [[1.0]])
    assert np.array_equal(x, x1) and np.array_equal(g, g1)


def test_scalar_dare_is_the_golden_ratio():
    x, l, g = mecanum.dare(1, 1, 1, 1)
    golden = (1 + np.sqrt(5)) / 2
    assert abs(x[0, 0] - golden) < 1e-14
    assert abs(g[0, 0] - golden / (1 + golden)) < 1e-14
    assert abs(l[0] - (1 - g[0, 0])) < 1e-14


def test_riccati_report_diagnostics():
    rng = np.random.default_rng(5)
    a, b, q, r = random_problem(rng, 4, 4, False)
    report = mecanum.riccati_report(a, b, q, r)
    assert 0 <= report["residual"] <= report["residual_bound"]
    assert 0 < report["u11_reciprocal_condition"] <= 1
    assert report["imaginary_axis_distance"] > 0
    assert isinstance(report["newton_steps"], int) and report["newton_steps"] >= 0
    assert report["discrete"] is False
    k, s, e = mecanum.lqr(a, b, q, r)
    assert np.array_equal(report["X"], s) and np.array_equal(report["K"], k)
    # The residual it reports is the one of X on the data as given.
    g = b @ np.linalg.solve(r, b.T)
    s = report["X"]
    terms = [a.T @ s, s @ a, q, s @ g @ s]
    res = np.linalg.norm(terms[0] + terms[1] + terms[2] - terms[3])
    assert res / sum(map(np.linalg.norm, terms)) < 1e3 * report["residual_bound"]
    discrete = mecanum.riccati_report(0.5 * a / max(abs(np.linalg.eigvals(a))), b, q, r,
                                      discrete=True)
    assert discrete["discrete"] is True
    assert 0 <= discrete["residual"] <= discrete["residual_bound"]


@pytest.mark.parametrize(
    "args, words",
    [
        # The solver's own messages name the matrices as `mecanum lqr`'s file keys do.
        (([[0, 1]], [[0], [1]], np.eye(2), 1), ["matrix `a` is 1×2"]),
        (([[0, 1], [0, 0]], [[0], [1]], np.eye(2), -1), ["matrix `r`", "positive definite"]),
        (([[0, 1], [0, 0]], [[0], [1]], [[1, 2], [0, 1]], 1), ["matrix `q`", "not symmetric"]),
        (([[1, 0], [0, 1]], [[0], [1]], np.eye(2), 1), ["(A, B) is not stabilizable"]),
        (([[0, np.nan], [0, 0]], [[0], [1]], np.eye(2), 1), ["matrix `a`", "non-finite"]),
        (([[[0]]], [[0], [1]], np.eye(2), 1), ["A", "2-D"]),
        ((["x"], [[0], [1]], np.eye(2), 1), ["A", "real numbers"]),
    ],
)
def test_bad_problems_raise_value_error(args, words):
    with pytest.raises(ValueError) as raised:
        mecanum.lqr(*args)
    message = str(raised.value)
    for word in words:
        assert word in message, message
