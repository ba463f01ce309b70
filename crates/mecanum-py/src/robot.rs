//! `mecanum.Robot`: mecanum-model's `Robot` (kinematics, mass matrix, forward and inverse
//! dynamics) with numpy arrays in and out. Wheels in the paper's order: front-left,
//! front-right, rear-left, rear-right; q = (x, y, θ) is the pose of the wheel rectangle's
//! centre in the global frame; body twists have x forward, y left.

use mecanum_model::{ModelVariant, Robot, RobotParams};
use nalgebra::{Vector3, Vector4};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::arrays::{Vectors, from_smatrix, from_svector, from_vectors, vector, vectors};
use crate::errors::value_error;

/// The scalar parameters of `RobotParams`, by their scenario-file names (`[robot]` keys).
const SCALAR_PARAMETERS: [&str; 10] = [
    "platform_mass",
    "wheel_mass",
    "platform_inertia",
    "wheel_inertia",
    "wheel_radius",
    "half_length",
    "half_width",
    "friction_coefficient",
    "gravity",
    "friction_smoothing",
];

/// The scalar field of `params` named `name`.
fn scalar_field<'a>(params: &'a mut RobotParams, name: &str) -> Option<&'a mut f64> {
    Some(match name {
        "platform_mass" => &mut params.platform_mass,
        "wheel_mass" => &mut params.wheel_mass,
        "platform_inertia" => &mut params.platform_inertia,
        "wheel_inertia" => &mut params.wheel_inertia,
        "wheel_radius" => &mut params.wheel_radius,
        "half_length" => &mut params.half_length,
        "half_width" => &mut params.half_width,
        "friction_coefficient" => &mut params.friction_coefficient,
        "gravity" => &mut params.gravity,
        "friction_smoothing" => &mut params.friction_smoothing,
        _ => return None,
    })
}

/// Every keyword `Robot(...)` accepts besides `preset`.
fn keywords() -> String {
    let mut names: Vec<&str> = SCALAR_PARAMETERS.to_vec();
    names.extend(["mass_center_offset", "model"]);
    names.join(", ")
}

/// A four-mecanum-wheeled robot: its parameters (SI units) and its model.
#[pyclass(name = "Robot", module = "mecanum", frozen)]
pub(crate) struct PyRobot {
    pub(crate) robot: Robot,
}

impl PyRobot {
    /// The robot of `preset` (`"paper"`, or `None` for every parameter given) with `params`.
    fn build(preset: Option<&str>, params: Option<&Bound<'_, PyDict>>) -> PyResult<RobotParams> {
        let mut robot = RobotParams::paper();
        let given = |name: &str| -> PyResult<bool> {
            Ok(match params {
                Some(p) => p.contains(name)?,
                None => false,
            })
        };
        match preset {
            Some("paper") => {}
            Some(other) => {
                return Err(value_error(format!(
                    "Robot: preset = {other:?}: expected \"paper\" or None"
                )));
            }
            None => {
                let mut missing = Vec::new();
                for name in SCALAR_PARAMETERS.iter().chain(&["mass_center_offset"]) {
                    if !given(name)? && !matches!(*name, "gravity" | "friction_smoothing") {
                        missing.push(*name);
                    }
                }
                if !missing.is_empty() {
                    return Err(value_error(format!(
                        "Robot: preset = None: expected every parameter (missing: {}); or \
                         preset = \"paper\", to start from the paper's robot and override only \
                         the keywords given",
                        missing.join(", ")
                    )));
                }
            }
        }
        if let Some(params) = params {
            for (key, value) in params.iter() {
                let key: String = key.extract()?;
                if let Some(field) = scalar_field(&mut robot, &key) {
                    *field = value.extract::<f64>().map_err(|_| {
                        value_error(format!("Robot: {key} = {value}: expected a number"))
                    })?;
                } else if key == "mass_center_offset" {
                    robot.mass_center_offset =
                        vector::<2>(&value, "Robot: mass_center_offset", "h1, h2 in m")?.into();
                } else if key == "model" {
                    let name: String = value.extract().map_err(|_| {
                        value_error(format!("Robot: model = {value}: expected a string"))
                    })?;
                    robot.variant = ModelVariant::from_name(&name).ok_or_else(|| {
                        let names: Vec<String> = ModelVariant::ALL
                            .iter()
                            .map(|v| format!("{:?}", v.as_str()))
                            .collect();
                        value_error(format!(
                            "Robot: model = {name:?}: expected one of {}",
                            names.join(", ")
                        ))
                    })?;
                } else {
                    return Err(value_error(format!(
                        "Robot: unknown keyword {key:?}: expected one of {}",
                        keywords()
                    )));
                }
            }
        }
        Ok(robot)
    }
}

#[pymethods]
impl PyRobot {
    #[new]
    #[pyo3(signature = (preset = Some("paper"), **params))]
    fn new(preset: Option<&str>, params: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let params = Self::build(preset, params)?;
        let robot = Robot::new(params).map_err(|e| value_error(format!("Robot: {e}")))?;
        Ok(Self { robot })
    }

    /// The parameters as a dict of the `[robot]` keys of a scenario file.
    #[getter]
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let p = *self.robot.params();
        let dict = PyDict::new(py);
        let mut copy = p;
        for name in SCALAR_PARAMETERS {
            if let Some(value) = scalar_field(&mut copy, name) {
                dict.set_item(name, *value)?;
            }
        }
        dict.set_item("mass_center_offset", PyList::new(py, p.mass_center_offset)?)?;
        dict.set_item("model", p.variant.as_str())?;
        Ok(dict)
    }

    /// J (4×3, equation 1): φ̇ = J ν.
    #[getter]
    fn jacobian<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        from_smatrix(py, &self.robot.jacobian()).into_any()
    }

    /// Wheel speeds φ̇ (rad/s) of a body twist, or with `theta` of a global velocity q̇.
    #[pyo3(signature = (twist, theta = None))]
    fn wheel_speeds<'py>(
        &self,
        py: Python<'py>,
        twist: &Bound<'py, PyAny>,
        theta: Option<f64>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let what = if theta.is_some() {
            "x_dot, y_dot in m/s, theta_dot in rad/s, global frame"
        } else {
            "v_x, v_y in m/s, omega in rad/s, body frame"
        };
        let input = vectors::<3>(twist, "twist", what)?;
        if let Some(theta) = theta
            && !theta.is_finite()
        {
            return Err(value_error(format!(
                "theta = {theta}: expected a finite angle, rad"
            )));
        }
        let speed = |v: &Vector3<f64>| match theta {
            Some(theta) => self.robot.wheel_speeds_from_global(theta, v),
            None => self.robot.wheel_speeds_from_body(v),
        };
        Ok(from_vectors(py, &map(&input, speed)))
    }

    /// The twist (body, or with `theta` the global velocity) of four wheel speeds, rad/s
    /// (least squares: J⁺ φ̇, equation 5).
    #[pyo3(signature = (wheel_speeds, theta = None))]
    fn twist<'py>(
        &self,
        py: Python<'py>,
        wheel_speeds: &Bound<'py, PyAny>,
        theta: Option<f64>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let input = vectors::<4>(wheel_speeds, "wheel_speeds", "rad/s, FL, FR, RL, RR")?;
        if let Some(theta) = theta
            && !theta.is_finite()
        {
            return Err(value_error(format!(
                "theta = {theta}: expected a finite angle, rad"
            )));
        }
        let twist = |w: &Vector4<f64>| match theta {
            Some(theta) => self.robot.global_velocity_from_wheels(theta, w),
            None => self.robot.body_velocity_from_wheels(w),
        };
        Ok(from_vectors(py, &map(&input, twist)))
    }

    /// M(q) (3×3): the mass matrix at the pose q = (x, y, θ) (it depends on θ only).
    fn mass_matrix<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let q = vector::<3>(q, "q", "x, y in m, theta in rad")?;
        Ok(from_smatrix(py, &self.robot.mass_matrix(q.z)).into_any())
    }

    /// q̈ (m/s², m/s², rad/s²) under the wheel torques τ (N m), at the state (q, q̇).
    fn forward_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        q_dot: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let q = vector::<3>(q, "q", "x, y in m, theta in rad")?;
        let q_dot = vector::<3>(q_dot, "q_dot", "m/s, m/s, rad/s, global frame")?;
        let tau = vector::<4>(tau, "tau", "N m, FL, FR, RL, RR")?;
        Ok(from_svector(py, &self.robot.forward_dynamics(&q, &q_dot, &tau)).into_any())
    }

    /// The wheel torques τ (N m) that give the acceleration q̈ at the state (q, q̇).
    fn inverse_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        q_dot: &Bound<'py, PyAny>,
        q_ddot: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let q = vector::<3>(q, "q", "x, y in m, theta in rad")?;
        let q_dot = vector::<3>(q_dot, "q_dot", "m/s, m/s, rad/s, global frame")?;
        let q_ddot = vector::<3>(q_ddot, "q_ddot", "m/s^2, m/s^2, rad/s^2, global frame")?;
        Ok(from_svector(py, &self.robot.inverse_dynamics(&q, &q_dot, &q_ddot)).into_any())
    }

    fn __repr__(&self) -> String {
        let p = self.robot.params();
        format!(
            "Robot(preset=None, platform_mass={:?}, wheel_mass={:?}, platform_inertia={:?}, \
             wheel_inertia={:?}, wheel_radius={:?}, half_length={:?}, half_width={:?}, \
             mass_center_offset={:?}, friction_coefficient={:?}, gravity={:?}, \
             friction_smoothing={:?}, model={:?})",
            p.platform_mass,
            p.wheel_mass,
            p.platform_inertia,
            p.wheel_inertia,
            p.wheel_radius,
            p.half_length,
            p.half_width,
            p.mass_center_offset,
            p.friction_coefficient,
            p.gravity,
            p.friction_smoothing,
            p.variant.as_str()
        )
    }
}

/// `f` of each vector of a batch.
fn map<const N: usize, const M: usize>(
    input: &Vectors<N>,
    f: impl Fn(&nalgebra::SVector<f64, N>) -> nalgebra::SVector<f64, M>,
) -> Vectors<M> {
    match input {
        Vectors::One(v) => Vectors::One(f(v)),
        Vectors::Many(rows) => Vectors::Many(rows.iter().map(f).collect()),
    }
}
