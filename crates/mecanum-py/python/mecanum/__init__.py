"""mecanum: modelling, LQR control and ant-colony tuning of four-mecanum-wheeled robots.

Riccati solvers with python-control's names and return orders (``lqr``, ``dlqr``, ``care``,
``dare``), the robot model (``Robot``), scenario runs (``simulate``, ``simulate_toml``), the
tuner (``tune``), the gains of a design (``design``) and the fit of a robot's dynamics to its
logs (``identify``), numpy arrays in and out. Bad input
raises ``ValueError`` with the message the ``mecanum`` command line prints; a failure at run
time raises ``RuntimeError``. See docs/python.md in the repository.
"""

from ._mecanum import (
    Robot,
    Simulation,
    __version__,
    care,
    dare,
    design,
    dlqr,
    identify,
    lqr,
    riccati_report,
    simulate,
    simulate_toml,
    tune,
)

#: The order of every wheel-indexed array (the rows of J): front-left, front-right,
#: rear-left, rear-right.
WHEEL_ORDER = ("FL", "FR", "RL", "RR")

__all__ = [
    "WHEEL_ORDER",
    "Robot",
    "Simulation",
    "__version__",
    "care",
    "dare",
    "design",
    "dlqr",
    "identify",
    "lqr",
    "riccati_report",
    "simulate",
    "simulate_toml",
    "tune",
]
