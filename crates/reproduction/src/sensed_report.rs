//! The report's section of the paper's runs with realistic sensors ([`crate::sensed`]).

use std::fmt::Write as _;

use crate::markdown::sci;
use crate::sensed::SensedRecord;

/// The report's section.
pub(crate) fn section(s: &mut String, records: &[SensedRecord]) {
    let _ = writeln!(s, "## With realistic sensors\n");
    let _ = writeln!(
        s,
        "The paper's settled errors are those of a controller that reads the true pose. Here \
         the same two runs read what a robot has (`docs/sensors.md`): 4096-count encoders with \
         ±1 % effective-radius errors and 0.5 % slip, a gyro with a MEMS datasheet's noise \
         (0.1 °/s/√Hz, turn-on bias 0.05 °/s, bias walk 0.005 °/s/√s), a 1 kHz loop and one \
         period of latency, no absolute fix; seed 0. The tracking error is the true pose \
         against the reference; the estimation error the estimate against the truth. Both \
         after settling (max over the settled window), m and rad.\n"
    );
    let _ = writeln!(
        s,
        "| trajectory | true state: e_x, e_y, e_θ | with sensors: e_x, e_y, e_θ | estimation error: x, y, θ | mean NEES |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|");
    for r in records {
        let three = |e: &[f64; 3]| format!("{}, {}, {}", sci(e[0]), sci(e[1]), sci(e[2]));
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} |",
            r.track,
            three(&r.ideal_settled_max_abs_error),
            three(&r.sensed_settled_max_abs_error),
            three(&r.estimation_settled_max_abs_error),
            r.mean_nees
                .map_or_else(|| "-".to_owned(), |n| format!("{n:.1}"))
        );
    }
    let _ = writeln!(
        s,
        "\nThe controller holds the estimate on the reference as tightly as it held the truth; \
         the error that remains is the estimator's, dominated by the odometry's drift from the \
         radius errors the estimator does not know (hence a mean NEES far above 3). An \
         absolute pose fix (`pose_fix_period`) or calibrated radii bound it.\n"
    );
}
