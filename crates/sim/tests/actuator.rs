//! Actuator limits in the simulation loop: the plain clamp is bit for bit the controller-side
//! clamp, "scale" keeps the direction of the command, and saturation is counted.
#![allow(clippy::unwrap_used)]

mod common;

use common::start;
use mecanum_model::Robot;
use mecanum_sim::{
    ActuatorLimits, Controller, Desaturate, DormandPrinceSettings, HybridLqr, HybridLqrSettings,
    Integrator, PlantState, Recording, SimulationOutput, SimulationSettings, TorqueSpeedLine,
    simulate,
};
use mecanum_trajectories::{Circle, Reference};
use nalgebra::Vector4;

/// The paper's controller, optionally clamping its own output, remembering every command.
struct Recorded {
    inner: HybridLqr,
    clamp: Option<f64>,
    commands: Vec<Vector4<f64>>,
}

impl Controller for Recorded {
    fn torques(
        &mut self,
        t: f64,
        state: &PlantState,
        wheel_speeds: &Vector4<f64>,
        reference: &Reference,
    ) -> Vector4<f64> {
        let tau = self.inner.torques(t, state, wheel_speeds, reference);
        self.commands.push(tau);
        match self.clamp {
            Some(l) => tau.map(|x| x.clamp(-l, l)),
            None => tau,
        }
    }
    fn reset(&mut self, run: &mecanum_sim::RunContext) {
        self.inner.reset(run);
    }

    fn design_sample_period(&self) -> Option<f64> {
        self.inner.design_sample_period()
    }
}

fn recorded(clamp: Option<f64>) -> Recorded {
    Recorded {
        inner: HybridLqr::design(&Robot::paper(), &HybridLqrSettings::paper()).unwrap(),
        clamp,
        commands: Vec::new(),
    }
}

/// The paper's circle from rest under `controller`.
fn circle_run(controller: &mut Recorded, settings: &SimulationSettings) -> SimulationOutput {
    let circle = Circle::paper();
    simulate(
        &Robot::paper(),
        controller,
        &circle,
        start(&circle, false),
        settings,
        Recording::FullLog,
    )
    .unwrap()
}

fn with(actuator: Option<ActuatorLimits>) -> SimulationSettings {
    SimulationSettings {
        actuator,
        ..SimulationSettings::paper_circle()
    }
}

#[test]
fn plain_clamp_is_bit_for_bit_the_old_clamp() {
    // The clamp the simulator applied before `ActuatorLimits` (tau.clamp(-l, l) per wheel),
    // done here by the controller itself, against the simulator's own clamp.
    let old = circle_run(&mut recorded(Some(1.5)), &with(None));
    let new = circle_run(&mut recorded(None), &with(Some(ActuatorLimits::clamp(1.5))));
    assert_eq!(old.log, new.log);
    assert_eq!(
        old.metrics.objective.to_bits(),
        new.metrics.objective.to_bits()
    );
    assert_eq!(old.metrics.effort.to_bits(), new.metrics.effort.to_bits());
    // The same under Dormand–Prince (continuous-time control, clamped at every stage).
    let dp = SimulationSettings {
        duration: 2.0,
        settling_time: 1.0,
        integrator: Integrator::DormandPrince(DormandPrinceSettings::ode45()),
        ..SimulationSettings::paper_circle()
    };
    let old = circle_run(&mut recorded(Some(1.5)), &dp);
    let new = circle_run(
        &mut recorded(None),
        &SimulationSettings {
            actuator: Some(ActuatorLimits::clamp(1.5)),
            ..dp
        },
    );
    assert_eq!(old.log, new.log);
    assert_eq!(old.stats, new.stats);
}

#[test]
fn saturation_is_counted_on_a_run_that_saturates() {
    let mut controller = recorded(None);
    let out = circle_run(&mut controller, &with(Some(ActuatorLimits::clamp(1.5))));
    let m = &out.metrics;
    assert_eq!(controller.commands.len(), m.steps + 1);
    // Counted independently: rows k < N whose command exceeds 1.5 N m on wheel i.
    let h = SimulationSettings::paper_circle().step;
    for wheel in 0..4 {
        let expected = controller.commands[..m.steps]
            .iter()
            .filter(|tau| tau[wheel].abs() > 1.5)
            .count();
        assert!(expected > 0, "wheel {wheel} saturates at the start");
        assert!(expected < m.steps / 2, "but not for most of the lap");
        assert_eq!(m.saturated_steps[wheel], expected, "wheel {wheel}");
        let time = m.saturated_time[wheel];
        assert!((time - expected as f64 * h).abs() < 1e-9, "{time}");
        assert_eq!(
            m.saturated_fraction_of_steps()[wheel],
            expected as f64 / m.steps as f64
        );
    }
    // The start from rest is saturated: the first command exceeds the bound on some wheel.
    assert!(controller.commands[0].amax() > 1.5);

    // Without limits nothing is saturated, though the commands are large.
    let free = circle_run(&mut recorded(None), &with(None));
    assert_eq!(free.metrics.saturated_steps, [0; 4]);
    assert_eq!(free.metrics.saturated_time, [0.0; 4]);
    assert!(free.metrics.peak_abs_torque() > 1.5);
}

#[test]
fn scale_keeps_the_direction_of_the_command_and_every_bound() {
    let plant = Robot::paper();
    let j_t = plant.jacobian().transpose();
    let limits = ActuatorLimits {
        desaturate: Desaturate::Scale,
        ..ActuatorLimits::clamp(1.5)
    };
    let mut controller = recorded(None);
    let out = circle_run(&mut controller, &with(Some(limits)));
    let mut scaled = 0;
    for (row, command) in out.log.iter().zip(&controller.commands) {
        let applied = row.torques;
        assert!(applied.iter().all(|t| t.abs() <= 1.5), "{applied:?}");
        if applied != *command {
            scaled += 1;
            // Parallel and pointing the same way: applied = s command with 0 < s < 1.
            let s = applied.dot(command) / command.norm_squared();
            assert!(s > 0.0 && s < 1.0, "{s}");
            assert!((applied - command * s).amax() < 1e-12 * command.amax());
            assert!(
                (applied.amax() - 1.5).abs() < 1e-12,
                "the largest wheel at its bound"
            );
            // The body force Jᵀτ keeps its direction.
            let (f_applied, f_command) = (j_t * applied, j_t * *command);
            let cos = f_applied.dot(&f_command) / (f_applied.norm() * f_command.norm());
            assert!((cos - 1.0).abs() < 1e-12, "{cos}");
        }
    }
    assert!(scaled > 0, "the start from rest is scaled");
    // A clamp changes the direction there (the test above is not vacuous).
    let clamp = ActuatorLimits::clamp(1.5);
    let first = controller.commands[0];
    let clamped = clamp.apply(&first, &Vector4::zeros());
    let s = clamped.dot(&first) / first.norm_squared();
    assert!((clamped - first * s).amax() > 1e-3);
}

#[test]
fn the_torque_speed_line_lowers_the_bound_with_speed() {
    // Stall 3 N m, free speed 20 rad/s: at the paper circle's wheel speeds the bound is below
    // the stall torque, and every applied torque respects its row's bound.
    let limits = ActuatorLimits {
        max_torque: Some(10.0),
        torque_speed: Some(TorqueSpeedLine {
            stall_torque: 3.0,
            free_speed: 20.0,
        }),
        desaturate: Desaturate::Clamp,
        max_wheel_speed: None,
    };
    let out = circle_run(&mut recorded(None), &with(Some(limits)));
    let mut below_stall = false;
    for row in &out.log {
        for i in 0..4 {
            let bound = 3.0 * (1.0 - row.wheel_speeds[i].abs() / 20.0);
            assert!(row.torques[i].abs() <= bound.max(0.0) + 1e-12);
            below_stall |= bound < 2.9;
        }
    }
    assert!(below_stall);
    // Linear, and zero at the free speed.
    let speeds = Vector4::new(0.0, 5.0, -10.0, 20.0);
    assert_eq!(limits.bounds(&speeds), Vector4::new(3.0, 2.25, 1.5, 0.0));
}
