"""Type stubs of the ``mecanum`` package (its functions live in the Rust extension
``mecanum._mecanum``).

Units are SI throughout: m, rad, s, kg, N m. Every wheel-indexed array is in the order
``WHEEL_ORDER`` = (front-left, front-right, rear-left, rear-right). Poses q = (x, y, theta) are
those of the wheel rectangle's centre C in the global frame (theta counter-clockwise); body
twists have x forward and y left.

Errors: bad input raises ``ValueError`` with the message the ``mecanum`` command line prints
(naming the file, the key and what was expected); a failure at run time (a diverging run, a
search in which every candidate failed) raises ``RuntimeError``. Matrix arguments accept
anything ``numpy.asarray(x, dtype=float)`` accepts; a scalar is a 1x1 matrix and a 1-D array a
row, as in python-control.
"""

import os
from collections.abc import Sequence
from typing import Any, Literal

import numpy as np
import numpy.typing as npt

__version__: str

WHEEL_ORDER: tuple[str, str, str, str]
"""("FL", "FR", "RL", "RR"): the order of every wheel-indexed array."""

_Matrix = npt.ArrayLike
_F64 = npt.NDArray[np.float64]
_C128 = npt.NDArray[np.complex128]
_Path = str | os.PathLike[str]

def lqr(A: _Matrix, B: _Matrix, Q: _Matrix, R: _Matrix) -> tuple[_F64, _F64, _C128]:
    """Continuous-time LQR of dx/dt = A x + B u with the cost integral of x'Qx + u'Ru.

    As python-control's ``lqr(A, B, Q, R)``; solved by the Schur method with a checked residual.

    Returns:
        ``(K, S, E)``: the gain K (m x n) of u = -K x, the stabilizing solution S (n x n) of
        A'S + SA - SBR^-1B'S + Q = 0, and the eigenvalues E (n, complex) of A - BK, sorted by
        real part, then imaginary part.

    Raises:
        ValueError: shapes that do not fit, non-finite entries, Q not symmetric positive
            semidefinite, R not symmetric positive definite, no stabilizing solution, or an
            answer that fails the solver's checks (the message says which).
    """

def dlqr(A: _Matrix, B: _Matrix, Q: _Matrix, R: _Matrix) -> tuple[_F64, _F64, _C128]:
    """Discrete-time LQR of x[k+1] = A x[k] + B u[k] with the cost sum of x'Qx + u'Ru.

    As python-control's ``dlqr(A, B, Q, R)``.

    Returns:
        ``(K, S, E)``: K = (R + B'SB)^-1 B'SA (m x n), the stabilizing solution S (n x n) of the
        discrete Riccati equation, and the eigenvalues E (n, complex) of A - BK, inside the unit
        circle.

    Raises:
        ValueError: as ``lqr``.
    """

def care(
    A: _Matrix, B: _Matrix, Q: _Matrix, R: _Matrix | None = None
) -> tuple[_F64, _C128, _F64]:
    """The stabilizing solution of A'X + XA - XBR^-1B'X + Q = 0.

    As python-control's ``care(A, B, Q, R)`` (R = identity when omitted).

    Returns:
        ``(X, L, G)``: the solution X (n x n), the closed-loop eigenvalues L (n, complex) of
        A - BG, and the gain G = R^-1 B'X (m x n).

    Raises:
        ValueError: as ``lqr``.
    """

def dare(A: _Matrix, B: _Matrix, Q: _Matrix, R: _Matrix) -> tuple[_F64, _C128, _F64]:
    """The stabilizing solution of A'XA - X - A'XB(B'XB + R)^-1 B'XA + Q = 0.

    As python-control's ``dare(A, B, Q, R)``.

    Returns:
        ``(X, L, G)``: the solution X (n x n), the closed-loop eigenvalues L (n, complex) of
        A - BG, and the gain G = (B'XB + R)^-1 B'XA (m x n).

    Raises:
        ValueError: as ``lqr``.
    """

def riccati_report(
    A: _Matrix, B: _Matrix, Q: _Matrix, R: _Matrix, *, discrete: bool = False
) -> dict[str, Any]:
    """Solves the continuous (or, with ``discrete=True``, the discrete) Riccati equation and
    returns the solver's diagnostics.

    Keys:
        ``residual``: the scale-free relative residual of X, ||A'X + XA + Q - XGX||_F divided
        by the sum of the terms' norms (continuous; the discrete equation's analogue), on the
        data as given.
        ``residual_bound``: the bound the residual was checked against.
        ``u11_reciprocal_condition``: reciprocal 1-norm condition number of U11, the upper block
        of the stable invariant subspace's basis; X loses about log10(1 / this) digits.
        ``imaginary_axis_distance``: min |Re lambda(H)| / ||H||_F of the Hamiltonian
        (continuous), or min ||lambda| - 1| of the symplectic pencil (discrete).
        ``newton_steps``: Newton refinement steps after the Schur method (0 when its residual
        was already at the backward-stable level).
        ``schur_sweeps``: QR sweeps of the Schur iteration.
        ``scaling``: the power-of-two balance applied to the Hamiltonian's blocks.
        ``discrete``: as given. ``X``, ``K``, ``E``: the solution, the gain and the closed-loop
        eigenvalues, as ``lqr`` returns them.

    Raises:
        ValueError: as ``lqr``.
    """

class Robot:
    """A four-mecanum-wheeled robot (parameters in SI units) and its model.

    ``Robot()`` is the paper's robot; ``Robot(preset="paper", wheel_radius=0.04)`` overrides
    parameters; ``Robot(preset=None, ...)`` must give every parameter but ``gravity`` and
    ``friction_smoothing``. Keywords are the ``[robot]`` keys of a scenario file:
    ``platform_mass`` (kg), ``wheel_mass`` (kg), ``platform_inertia`` (kg m^2, about the mass
    centre), ``wheel_inertia`` (kg m^2, about the axle), ``wheel_radius`` (m), ``half_length``
    (a, m), ``half_width`` (b, m), ``mass_center_offset`` ((h1, h2), m, in the body frame),
    ``friction_coefficient`` (mu), ``gravity`` (m/s^2), ``friction_smoothing`` (rad/s) and
    ``model`` (``"nonholonomic"``, the default, ``"paper-lagrangian"`` or ``"as-printed"``).

    Raises:
        ValueError: an unknown keyword, or a parameter out of its domain (the model's message).
    """

    def __init__(
        self,
        preset: Literal["paper"] | None = "paper",
        *,
        platform_mass: float = ...,
        wheel_mass: float = ...,
        platform_inertia: float = ...,
        wheel_inertia: float = ...,
        wheel_radius: float = ...,
        half_length: float = ...,
        half_width: float = ...,
        mass_center_offset: Sequence[float] = ...,
        friction_coefficient: float = ...,
        gravity: float = ...,
        friction_smoothing: float = ...,
        model: Literal["nonholonomic", "paper-lagrangian", "as-printed"] = ...,
    ) -> None: ...
    @property
    def params(self) -> dict[str, Any]:
        """The parameters, as the ``[robot]`` keys of a scenario file."""
    @property
    def jacobian(self) -> _F64:
        """J (4 x 3, equation 1): wheel speeds (rad/s) = J @ body twist (m/s, m/s, rad/s)."""
    def wheel_speeds(self, twist: npt.ArrayLike, theta: float | None = None) -> _F64:
        """The four wheel speeds (rad/s, FL, FR, RL, RR) of a twist.

        Args:
            twist: (v_x, v_y, omega) in m/s, m/s, rad/s in the body frame; or, with ``theta``,
                the global velocity (x_dot, y_dot, theta_dot). Shape (3,), or (k, 3) for k
                twists (the result is then (k, 4)).
            theta: the heading (rad) for a global velocity; ``None`` for a body twist.
        """
    def twist(self, wheel_speeds: npt.ArrayLike, theta: float | None = None) -> _F64:
        """The twist (m/s, m/s, rad/s) of four wheel speeds (rad/s, FL, FR, RL, RR): the body
        twist J^+ phi_dot, or with ``theta`` (rad) the global velocity. Least squares: the
        wheel speeds' component along the null direction (1, 1, -1, -1)/2 moves nothing.
        Shape (4,) or (k, 4)."""
    def mass_matrix(self, q: npt.ArrayLike) -> _F64:
        """M(q) (3 x 3; kg, kg m, kg m^2) at the pose q = (x m, y m, theta rad)."""
    def forward_dynamics(
        self, q: npt.ArrayLike, q_dot: npt.ArrayLike, tau: npt.ArrayLike
    ) -> _F64:
        """The acceleration q_ddot (m/s^2, m/s^2, rad/s^2) at the pose q (m, m, rad) and the
        global velocity q_dot (m/s, m/s, rad/s) under the wheel torques tau (N m, FL, FR, RL,
        RR), friction included."""
    def inverse_dynamics(
        self, q: npt.ArrayLike, q_dot: npt.ArrayLike, q_ddot: npt.ArrayLike
    ) -> _F64:
        """The wheel torques tau (N m, FL, FR, RL, RR) that give the acceleration q_ddot at
        (q, q_dot)."""

class Simulation:
    """A scenario run: one float64 array per column of ``log.csv`` (one entry per integration
    step, t = 0 included) and the summary.

    Columns (``sim.columns``, in ``log.csv``'s order): ``t`` (s); ``x``, ``y`` (m), ``theta``
    (rad); ``x_dot``, ``y_dot`` (m/s), ``theta_dot`` (rad/s); ``x_d``, ``y_d``, ``theta_d``
    (the reference pose); ``e_x``, ``e_y`` (m), ``e_theta`` (rad, wrapped to (-pi, pi]): the
    error q_d - q; ``phi_dot_1`` .. ``phi_dot_4`` (wheel speeds, rad/s); ``tau_1`` .. ``tau_4``
    (applied wheel torques on [t_k, t_k+1), N m); ``phi_1`` .. ``phi_4`` (wheel angles, rad,
    positive driving forward); wheel i is ``WHEEL_ORDER[i - 1]``. Read a
    column as ``sim["tau_1"]`` or ``sim.tau_1``.
    """

    @property
    def columns(self) -> list[str]:
        """The column names, in ``log.csv``'s order."""
    @property
    def summary(self) -> dict[str, Any]:
        """``summary.json`` as a dict: ``objective``, ``max_abs_error``, ``final_abs_error``,
        ``settled_max_abs_error`` (m, m, rad), ``torque`` (N m), ``wheel_speed`` (rad/s),
        ``steps``, ``saturation``, ``settings``; see docs/interfaces.md."""
    @property
    def summary_json(self) -> str:
        """The exact text ``mecanum simulate`` writes as ``summary.json``."""
    def __getitem__(self, name: str) -> _F64: ...
    def __getattr__(self, name: str) -> _F64: ...
    def __len__(self) -> int:
        """Rows: integration steps + 1 (0 for a run with ``log=False``)."""
    def __contains__(self, name: str) -> bool: ...
    def to_dict(self) -> dict[str, _F64]:
        """The columns as a dict of arrays, in ``log.csv``'s order."""
    def to_pandas(self) -> Any:
        """The columns as a ``pandas.DataFrame`` (needs pandas)."""

def simulate(path: _Path, *, log: bool = True) -> Simulation:
    """Runs the scenario file at ``path`` (TOML, see docs/interfaces.md; ``"-"`` reads standard
    input) as ``mecanum simulate`` does, and returns its log and summary instead of writing
    them: ``summary_json`` is byte for byte the command's ``summary.json``.

    Releases the GIL; Ctrl-C stops the run within about 50 ms and raises ``KeyboardInterrupt``.

    Args:
        log: keep the per-step log (at most 5e6 steps, as the command line); ``False`` keeps
            the summary alone (columns empty), for long runs.

    Raises:
        ValueError: the file cannot be read or is invalid, naming the file and the key; a
            controller that cannot be designed.
        RuntimeError: the run diverged (when and what).
    """

def simulate_toml(
    text: str,
    name: str = "<string>",
    *,
    base_dir: _Path | None = None,
    log: bool = True,
) -> Simulation:
    """As ``simulate``, for scenario text; ``name`` stands for the file in messages (and gives
    the scenario's name without a ``name`` key); a relative ``trajectory.file`` is resolved
    against ``base_dir`` (default: the current directory)."""

def tune(
    scenarios: _Path | Sequence[_Path],
    *,
    method: Literal["graph", "acor", "random"] = "graph",
    ants: int = 30,
    iterations: int = 100,
    seed: int = 2024,
    objective: Literal["paper", "effort", "torque-bound"] = "paper",
    effort_weight: float | None = None,
    torque_bound: float | None = None,
    tune_kinematic_gain: bool = False,
    horizon: float | None = None,
) -> dict[str, Any]:
    """Tunes the diagonals of Q and R (and with ``tune_kinematic_gain`` K_p, 1/s) of the
    scenarios' hybrid LQR controller, as ``mecanum tune`` does with the same options; the
    same seed gives the same result, whatever the number of threads.

    Args:
        scenarios: one scenario file or several (the cost is the mean of their objectives).
        effort_weight: W of ``objective="effort"``, m/(N m) (default 0.002).
        torque_bound: B of ``objective="torque-bound"``, N m.
        horizon: simulate only the first ``horizon`` seconds of each scenario.

    Returns:
        ``best.json`` as a dict (``q``, ``r``, ``objective``, ...; see docs/interfaces.md), with
        the per-iteration history under ``"history"``: arrays ``iteration``, ``evaluations``,
        ``best_objective``, ``iteration_best``, ``iteration_mean`` (NaN where every candidate
        failed), ``spread``, ``failures``.

    Releases the GIL; Ctrl-C is raised when the search ends.

    Raises:
        ValueError: bad scenario files or settings. RuntimeError: every candidate failed.
    """

def design(scenario: _Path) -> dict[str, Any]:
    """The gains of a scenario's hybrid LQR controller, as ``mecanum design`` computes them.

    Returns:
        ``K`` (4 x 4, N m s/rad: torques from wheel speeds), ``V`` (4 x 4, N m s/rad: torques
        from wheel-speed references), ``kinematic_gain`` (3, 1/s), ``feedforward`` (bool),
        ``sample_period`` (s, or None for a continuous design) and ``gains``: the
        ``gains.json`` file as a dict.

    Raises:
        ValueError: a bad scenario, a controller that is not ``hybrid-lqr``, a failed design.
    """

def identify(
    logs: _Path | Sequence[_Path],
    robot: _Path,
    *,
    fix: dict[str, float | Sequence[float]] | None = None,
) -> dict[str, Any]:
    """Fits the robot's dynamic parameters to logged runs, as ``mecanum identify`` does.

    Args:
        logs: one CSV log or several (columns ``t`` in s, ``phi_1`` .. ``phi_4`` in rad,
            wheel order FL, FR, RL, RR, ``tau_1`` .. ``tau_4`` in N m, optional ``gyro_z`` in
            rad/s; ``mecanum simulate``'s log.csv is one).
        robot: a scenario or robot-only file; its measured keys (wheel radius, half length and
            width in m, wheel mass in kg, gravity, friction smoothing, model) are used.
        fix: parameters held at known values, e.g. ``{"platform_mass": 10.2}`` (kg) or
            ``{"mass_center_offset": (0.01, 0.0)}`` (m).

    Returns:
        ``identify.json`` as a dict (``parameters`` with ``value``, ``std_error`` and
        ``ci95`` in SI units, ``base_parameters``, ``covariance``, ``fit``, ``validation``,
        ``ignored_columns``, ``slip``; see docs/interfaces.md), plus ``"robot_toml"`` and
        ``"study_toml"``: the texts of the ``robot.toml`` and ``study.toml`` the command
        writes.

    Releases the GIL during the fit.

    Raises:
        ValueError: a malformed log (naming the file and line), a bad robot file, an unknown
        ``fix`` key. RuntimeError: data that cannot separate a parameter.
    """
