"""The robot model from Python: kinematics round trips against the closed form of J, the
dynamics against each other, and the parameters' errors."""

import numpy as np
import pytest

import mecanum


def closed_form_jacobian(r, length):
    """J of docs/model.md (equation 1), rows FL, FR, RL, RR: (1/r)[[1, −1, −L], [1, 1, L],
    [1, 1, −L], [1, −1, L]], L = a + b."""
    return np.array(
        [[1, -1, -length], [1, 1, length], [1, 1, -length], [1, -1, length]]
    ) / r


def rotation(theta):
    """R(θ) of equation 4: body twist = R(θ) q̇."""
    c, s = np.cos(theta), np.sin(theta)
    return np.array([[c, s, 0], [-s, c, 0], [0, 0, 1]])


def test_paper_robot_parameters_and_jacobian():
    robot = mecanum.Robot()
    p = robot.params
    assert p["wheel_radius"] == 0.05 and p["half_length"] == 0.2 and p["half_width"] == 0.15
    assert p["model"] == "nonholonomic"
    np.testing.assert_allclose(robot.jacobian, closed_form_jacobian(0.05, 0.35), rtol=1e-15)


def test_kinematics_round_trip():
    robot = mecanum.Robot(wheel_radius=0.04, half_length=0.25)
    j = closed_form_jacobian(0.04, 0.25 + 0.15)
    rng = np.random.default_rng(1)
    twists = rng.normal(size=(50, 3))
    wheels = robot.wheel_speeds(twists)
    assert wheels.shape == (50, 4)
    np.testing.assert_allclose(wheels, twists @ j.T, rtol=1e-13, atol=1e-13)
    # twist → wheel speeds → twist is the identity (J⁺J = I₃) ...
    np.testing.assert_allclose(robot.twist(wheels), twists, rtol=1e-13, atol=1e-13)
    # ... and wheel speeds → twist → wheel speeds removes the null direction (1, 1, −1, −1)/2.
    phi = rng.normal(size=4)
    n = np.array([1, 1, -1, -1]) / 2
    np.testing.assert_allclose(
        robot.wheel_speeds(robot.twist(phi)), phi - n * (n @ phi), rtol=1e-13, atol=1e-13
    )
    # One vector in, one vector out.
    assert robot.wheel_speeds([0.2, 0.0, 0.5]).shape == (4,)


def test_global_velocities_use_the_heading():
    robot = mecanum.Robot()
    theta = 0.7
    q_dot = np.array([0.3, -0.1, 0.4])
    body = rotation(theta) @ q_dot
    np.testing.assert_allclose(
        robot.wheel_speeds(q_dot, theta=theta), robot.wheel_speeds(body), rtol=1e-14
    )
    np.testing.assert_allclose(
        robot.twist(robot.wheel_speeds(q_dot, theta=theta), theta=theta), q_dot, atol=1e-14
    )


@pytest.mark.parametrize("model", ["nonholonomic", "paper-lagrangian", "as-printed"])
def test_forward_and_inverse_dynamics_invert_each_other(model):
    robot = mecanum.Robot(model=model, wheel_mass=0.5)
    q = np.array([1.0, 0.0, np.pi / 2])
    q_dot = np.array([0.0, 0.4, 0.4])
    q_ddot = np.array([-0.16, 0.0, 0.0])
    tau = robot.inverse_dynamics(q, q_dot, q_ddot)
    np.testing.assert_allclose(robot.forward_dynamics(q, q_dot, tau), q_ddot, atol=1e-12)


def test_mass_matrix_is_symmetric_positive_definite_and_depends_on_theta_only():
    robot = mecanum.Robot(model="paper-lagrangian")
    m = robot.mass_matrix([0.3, -2.0, 0.9])
    np.testing.assert_allclose(m, m.T, atol=1e-15)
    assert np.all(np.linalg.eigvalsh(m) > 0)
    assert np.array_equal(m, robot.mass_matrix([5.0, 7.0, 0.9]))
    # At rest with no friction (mu = 0) the acceleration is M⁻¹ times the generalized force
    # (1/r) B(θ)ᵀ τ = R(θ)ᵀ Jᵀ τ (docs/model.md), for the paper-lagrangian model.
    still = mecanum.Robot(model="paper-lagrangian", friction_coefficient=0.0)
    q = np.array([0.0, 0.0, 0.9])
    tau = np.array([0.1, -0.2, 0.3, 0.05])
    force = rotation(q[2]).T @ still.jacobian.T @ tau
    np.testing.assert_allclose(
        still.forward_dynamics(q, [0, 0, 0], tau),
        np.linalg.solve(still.mass_matrix(q), force),
        rtol=1e-12,
    )


def test_bad_parameters_raise_value_error():
    with pytest.raises(ValueError, match="wheel_radius"):
        mecanum.Robot(wheel_radius=-1.0)
    with pytest.raises(ValueError, match='unknown keyword "wheel_radus"'):
        mecanum.Robot(wheel_radus=0.05)
    with pytest.raises(ValueError, match="missing: platform_mass"):
        mecanum.Robot(preset=None)
    with pytest.raises(ValueError, match="model"):
        mecanum.Robot(model="derived")
    with pytest.raises(ValueError, match=r"twist: expected 3 numbers"):
        mecanum.Robot().wheel_speeds([1.0, 2.0])
    with pytest.raises(ValueError, match="tau"):
        mecanum.Robot().forward_dynamics([0, 0, 0], [0, 0, 0], [0, 0, np.inf, 0])
