//! Slip detection: wheel angles that no rigid motion produces, and a gyro that disagrees with
//! the wheels' heading.
//!
//! **Null-space drift.** Without slip the wheel speeds are φ̇ = J ν, and nᵀ φ̇ = 0 for the null
//! direction n = (1, 1, −1, −1)/2 of Jᵀ; nᵀ φ is constant along any rigid motion. Over every
//! window of [`SLIP_WINDOW`] the change of nᵀ φ is compared with
//! max([`SLIP_FLOOR`], [`SLIP_FRACTION`] × the wheels' mean travel in the window); a window
//! above it is flagged. The floor is 13 encoder counts at 4096 counts per revolution (the
//! quantization alone moves nᵀ φ by at most two counts' worth).
//!
//! **Gyro.** The wheels' heading θ_w = (r / 4L)(−φ1 + φ2 − φ3 + φ4) (the one integrable
//! combination besides nᵀ φ) is compared with the trapezoidal integral of `gyro_z` over the same
//! windows; a difference above max([`SLIP_FLOOR`], [`SLIP_FRACTION`] × |Δθ_gyro|) is flagged.
//!
//! Flagged windows that overlap are merged into time ranges. The fit still uses every sample;
//! the ranges say where the logged wheel angles are not the robot's motion.

use super::log::IdentificationLog;
use super::regressor::Geometry;

/// Length of the sliding window, s.
pub const SLIP_WINDOW: f64 = 0.5;

/// Smallest flagged drift, rad.
pub const SLIP_FLOOR: f64 = 0.02;

/// Largest drift accepted as a fraction of the window's motion.
pub const SLIP_FRACTION: f64 = 0.05;

/// Spacing of the windows' starts, s.
const WINDOW_STEP: f64 = 0.01;

/// The slip found in one log.
#[derive(Debug, Clone, PartialEq)]
pub struct SlipReport {
    /// The log's name.
    pub source: String,
    /// Time ranges [start, end] (s) where the wheel angles leave a rigid motion.
    pub null_space: Vec<[f64; 2]>,
    /// The largest change of nᵀ φ over a window, rad.
    pub largest_null_space_drift: f64,
    /// Time ranges where the gyro's heading leaves the wheels'; `None` without `gyro_z`.
    pub gyro: Option<Vec<[f64; 2]>>,
    /// The largest heading difference over a window, rad (`None` without `gyro_z`).
    pub largest_heading_difference: Option<f64>,
}

impl SlipReport {
    /// Whether anything was flagged.
    pub fn slipped(&self) -> bool {
        !self.null_space.is_empty() || self.gyro.as_ref().is_some_and(|g| !g.is_empty())
    }
}

fn merge(ranges: &mut Vec<[f64; 2]>, range: [f64; 2]) {
    match ranges.last_mut() {
        Some(last) if range[0] <= last[1] => last[1] = last[1].max(range[1]),
        _ => ranges.push(range),
    }
}

/// The slip report of `log`.
pub fn detect(log: &IdentificationLog, geometry: &Geometry) -> SlipReport {
    let t = log.t();
    let phi = |i: usize| [log.phi(0)[i], log.phi(1)[i], log.phi(2)[i], log.phi(3)[i]];
    let null = |p: [f64; 4]| (p[0] + p[1] - p[2] - p[3]) / 2.0;
    let heading = |p: [f64; 4]| {
        geometry.wheel_radius / (4.0 * geometry.half_sum) * (-p[0] + p[1] - p[2] + p[3])
    };
    let gyro_heading: Option<Vec<f64>> = log.gyro_z().map(|g| {
        let mut out = Vec::with_capacity(g.len());
        let mut acc = 0.0;
        out.push(0.0);
        for i in 1..g.len() {
            acc += 0.5 * (g[i] + g[i - 1]) * (t[i] - t[i - 1]);
            out.push(acc);
        }
        out
    });
    let mut report = SlipReport {
        source: log.source().to_owned(),
        null_space: Vec::new(),
        largest_null_space_drift: 0.0,
        gyro: gyro_heading.as_ref().map(|_| Vec::new()),
        largest_heading_difference: gyro_heading.as_ref().map(|_| 0.0),
    };
    let mut end = 0usize;
    let mut next = t[0];
    for start in 0..t.len() {
        if t[start] < next {
            continue;
        }
        next = t[start] + WINDOW_STEP;
        while end < t.len() && t[end] < t[start] + SLIP_WINDOW {
            end += 1;
        }
        if end >= t.len() {
            break;
        }
        let (a, b) = (phi(start), phi(end));
        let travel = (0..4).map(|w| (b[w] - a[w]).abs()).sum::<f64>() / 4.0;
        let drift = (null(b) - null(a)).abs();
        report.largest_null_space_drift = report.largest_null_space_drift.max(drift);
        let range = [t[start], t[end]];
        if drift > SLIP_FLOOR.max(SLIP_FRACTION * travel) {
            merge(&mut report.null_space, range);
        }
        if let (Some(g), Some(ranges), Some(largest)) = (
            gyro_heading.as_ref(),
            report.gyro.as_mut(),
            report.largest_heading_difference.as_mut(),
        ) {
            let turned = g[end] - g[start];
            let difference = (heading(b) - heading(a) - turned).abs();
            *largest = largest.max(difference);
            if difference > SLIP_FLOOR.max(SLIP_FRACTION * turned.abs()) {
                merge(ranges, range);
            }
        }
    }
    report
}

#[cfg(test)]
mod tests {
    use super::*;

    fn geometry() -> Geometry {
        Geometry {
            wheel_radius: 0.05,
            half_sum: 0.35,
            gravity: 9.81,
            friction_smoothing: 0.01,
        }
    }

    /// A robot driving forward while turning; wheel 2 slips by 0.6 rad between 2 s and 2.5 s,
    /// and the gyro reads 10 % low after 4 s.
    #[test]
    fn slipping_wheels_and_a_wrong_gyro_are_flagged_with_their_times() {
        let g = geometry();
        let t: Vec<f64> = (0..6000).map(|i| i as f64 * 1e-3).collect();
        let (v, w) = (0.3, 0.5);
        let mut phi = Vec::new();
        let mut gyro = Vec::new();
        for &s in &t {
            let base = [
                (v * s - 0.35 * w * s) / 0.05,
                (v * s + 0.35 * w * s) / 0.05,
                (v * s - 0.35 * w * s) / 0.05,
                (v * s + 0.35 * w * s) / 0.05,
            ];
            let slip = 0.6 * ((s - 2.0) / 0.5).clamp(0.0, 1.0);
            phi.push([base[0], base[1] + slip, base[2], base[3]]);
            gyro.push(if s > 4.0 { 0.9 * w } else { w });
        }
        let tau = vec![[0.0; 4]; t.len()];
        let log =
            IdentificationLog::from_samples("slip", &t, &phi, &tau, Some(&gyro)).expect("valid");
        let report = detect(&log, &g);
        assert_eq!(report.null_space.len(), 1, "{report:?}");
        let [a, b] = report.null_space[0];
        assert!(a > 1.5 && a < 2.2 && b > 2.3 && b < 3.1, "{a}..{b}");
        let gyro_ranges = report.gyro.as_ref().expect("gyro given");
        // The slip also turns the wheels' heading (0.6 rad on wheel 2 is 0.021 rad of θ_w),
        // and the gyro's 10 % error flags from about 4 s on.
        assert!(
            gyro_ranges.iter().any(|r| r[1] > 5.0 && r[0] < 4.5),
            "{gyro_ranges:?}"
        );
        // Without slip nothing is flagged.
        let clean: Vec<[f64; 4]> = phi
            .iter()
            .zip(&t)
            .map(|(p, &s)| {
                [
                    p[0],
                    p[1] - 0.6 * ((s - 2.0) / 0.5).clamp(0.0, 1.0),
                    p[2],
                    p[3],
                ]
            })
            .collect();
        let log = IdentificationLog::from_samples("clean", &t, &clean, &tau, None).expect("valid");
        let report = detect(&log, &g);
        assert!(
            !report.slipped() && report.largest_null_space_drift < 1e-9,
            "{report:?}"
        );
    }
}
