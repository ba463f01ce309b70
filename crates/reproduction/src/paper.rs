//! Every number the paper reports, with where it is stated, what we compare it with, and the
//! verdict rule.

use crate::analysis::{PAPER_TORQUE_BOUND, RunSummary, SETTLING_THRESHOLD, VELOCITY_WINDOW_START};
use crate::tracks::Track;

/// Where the paper states a number.
pub(crate) const ABSTRACT_AND_4: &str = "abstract, §4";
/// Abstract, section 4 and conclusion.
pub(crate) const ALL_THREE: &str = "abstract, §4, conclusion";
/// Section 4 only.
pub(crate) const SECTION_4: &str = "§4";
/// Conclusion only.
pub(crate) const CONCLUSION: &str = "conclusion";
/// Equations 35–36 (section 4).
pub(crate) const EQUATIONS_35_36: &str = "§4, eqs. 35–36";

/// What of our run a paper number is compared with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Measure {
    /// max |e_axis| over [from, T].
    ErrorAfter {
        /// 0 = x, 1 = y, 2 = θ.
        axis: usize,
        /// Window start, s.
        from: f64,
    },
    /// max |e_axis| over the whole run.
    MaxError {
        /// 0 = x, 1 = y, 2 = θ.
        axis: usize,
    },
    /// Settling time of e_axis (threshold [`SETTLING_THRESHOLD`]).
    SettlingTime {
        /// 0 = x, 1 = y, 2 = θ.
        axis: usize,
    },
    /// max |q̇_axis| after [`VELOCITY_WINDOW_START`].
    SettledSpeed {
        /// 0 = ẋ, 1 = ẏ, 2 = θ̇.
        axis: usize,
    },
    /// The torque range must lie within ±bound.
    TorqueWithin,
    /// The tuned weight at this index of (Q₁..Q₄, R₁..R₄).
    Weight {
        /// 0..8.
        index: usize,
    },
}

/// How a paper number and ours are judged.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Rule {
    /// Levels (errors, speeds, times): "agrees" within a factor of 3, "same order" within a
    /// factor of 10, "differs" beyond.
    Level,
    /// A bound: "agrees" when ours is within it.
    Bound,
    /// Not comparable (tuned weights depend on the parameters the paper does not give).
    NotComparable,
}

/// One number the paper reports.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PaperNumber {
    /// Stable key (results.json, golden file).
    pub(crate) key: &'static str,
    /// The trajectory, or `None` for the tuned weights.
    pub(crate) track: Option<Track>,
    /// What the number is, for the report.
    pub(crate) quantity: &'static str,
    /// The paper's value (for a bound: the bound).
    pub(crate) value: f64,
    /// Unit, as we write it.
    pub(crate) unit: &'static str,
    /// Where the paper states it.
    pub(crate) source: &'static str,
    /// What we compare it with.
    pub(crate) measure: Measure,
    /// How it is judged.
    pub(crate) rule: Rule,
}

const fn n(
    key: &'static str,
    track: Option<Track>,
    quantity: &'static str,
    (value, unit): (f64, &'static str),
    source: &'static str,
    measure: Measure,
    rule: Rule,
) -> PaperNumber {
    PaperNumber {
        key,
        track,
        quantity,
        value,
        unit,
        source,
        measure,
        rule,
    }
}

const C: Option<Track> = Some(Track::Circle);
const I: Option<Track> = Some(Track::Infinity);

/// Every number the paper reports, in report order.
#[rustfmt::skip]
pub(crate) fn numbers() -> Vec<PaperNumber> {
    use Measure::*;
    use Rule::*;
    const TORQUE: &str = "wheel torques within ±1.5 N m (\"N/m\" in the paper)";
    vec![
        n("circle.ex_after_2s", C, "e_x after 2 s", (3.218e-5, "m"), ABSTRACT_AND_4, ErrorAfter { axis: 0, from: 2.0 }, Level),
        n("circle.ey_after_2s", C, "e_y after 2 s", (2.224e-5, "m"), ABSTRACT_AND_4, ErrorAfter { axis: 1, from: 2.0 }, Level),
        n("circle.ex_after_2s_conclusion", C, "e_x after 2 s", (4.645e-4, "m"), CONCLUSION, ErrorAfter { axis: 0, from: 2.0 }, Level),
        n("circle.ey_after_2s_conclusion", C, "e_y after 2 s", (7.382e-5, "m"), CONCLUSION, ErrorAfter { axis: 1, from: 2.0 }, Level),
        n("circle.max_etheta", C, "max |e_θ|", (0.103, "rad"), ABSTRACT_AND_4, MaxError { axis: 2 }, Level),
        n("circle.settle_theta", C, "e_θ settles (\"convergent to zero after two seconds\")", (2.0, "s"), ABSTRACT_AND_4, SettlingTime { axis: 2 }, Level),
        n("circle.settle_x", C, "e_x settles (\"converge to zero after two seconds\")", (2.0, "s"), CONCLUSION, SettlingTime { axis: 0 }, Level),
        n("circle.settle_y", C, "e_y settles (\"converge to zero after two seconds\")", (2.0, "s"), CONCLUSION, SettlingTime { axis: 1 }, Level),
        n("circle.speed_x", C, "linear velocity ẋ \"about ±0.4 m/s\"", (0.4, "m/s"), SECTION_4, SettledSpeed { axis: 0 }, Level),
        n("circle.speed_y", C, "linear velocity ẏ \"about ±0.4 m/s\"", (0.4, "m/s"), SECTION_4, SettledSpeed { axis: 1 }, Level),
        n("circle.rate_theta", C, "rotation velocity θ̇", (0.4, "rad/s"), SECTION_4, SettledSpeed { axis: 2 }, Level),
        n("circle.torque", C, TORQUE, (PAPER_TORQUE_BOUND, "N m"), CONCLUSION, TorqueWithin, Bound),
        n("infinity.ey_after_3s", I, "e_y after 3 s", (4.078e-4, "m"), ALL_THREE, ErrorAfter { axis: 1, from: 3.0 }, Level),
        n("infinity.etheta_after_3s", I, "e_θ after 3 s", (3.174e-4, "rad"), ALL_THREE, ErrorAfter { axis: 2, from: 3.0 }, Level),
        n("infinity.ex_after_15s", I, "e_x after 15 s", (5.263e-4, "m"), ALL_THREE, ErrorAfter { axis: 0, from: 15.0 }, Level),
        n("infinity.settle_y", I, "e_y settles (\"after about three seconds\")", (3.0, "s"), ALL_THREE, SettlingTime { axis: 1 }, Level),
        n("infinity.settle_theta", I, "e_θ settles (\"after about three seconds\")", (3.0, "s"), ALL_THREE, SettlingTime { axis: 2 }, Level),
        n("infinity.settle_x", I, "e_x settles (\"after about 15 seconds\")", (15.0, "s"), ALL_THREE, SettlingTime { axis: 0 }, Level),
        n("infinity.max_ex", I, "max |e_x|", (0.05, "m"), CONCLUSION, MaxError { axis: 0 }, Level),
        n("infinity.max_ey", I, "max |e_y|", (0.01, "m"), CONCLUSION, MaxError { axis: 1 }, Level),
        n("infinity.max_etheta", I, "max |e_θ|", (0.08, "rad"), CONCLUSION, MaxError { axis: 2 }, Level),
        n("infinity.torque", I, TORQUE, (PAPER_TORQUE_BOUND, "N m"), CONCLUSION, TorqueWithin, Bound),
        n("weights.q1", None, "Q₁", (12.59, ""), EQUATIONS_35_36, Weight { index: 0 }, NotComparable),
        n("weights.q2", None, "Q₂", (27.35, ""), EQUATIONS_35_36, Weight { index: 1 }, NotComparable),
        n("weights.q3", None, "Q₃", (18.22, ""), EQUATIONS_35_36, Weight { index: 2 }, NotComparable),
        n("weights.q4", None, "Q₄", (14.87, ""), EQUATIONS_35_36, Weight { index: 3 }, NotComparable),
        n("weights.r1", None, "R₁", (4.36, ""), EQUATIONS_35_36, Weight { index: 4 }, NotComparable),
        n("weights.r2", None, "R₂", (5.88, ""), EQUATIONS_35_36, Weight { index: 5 }, NotComparable),
        n("weights.r3", None, "R₃", (7.21, ""), EQUATIONS_35_36, Weight { index: 6 }, NotComparable),
        n("weights.r4", None, "R₄", (7.28, ""), EQUATIONS_35_36, Weight { index: 7 }, NotComparable),
    ]
}

/// The paper's own inconsistencies and gaps, for the report.
pub(crate) const INCONSISTENCIES: [&str; 5] = [
    "The circle's position errors after 2 s are e_x = 3.218e-5 m, e_y = 2.224e-5 m in the \
     abstract and section 4, but e_x = 4.645e-4 m, e_y = 7.382e-5 m in the conclusion (14× and \
     3.3× larger). Both are listed; neither is preferred.",
    "The torque bound is written \"(±1.5) N/m\"; a wheel torque is in N m.",
    "The figure-eight's initial pose is not given. We start at the desired pose at t = 0, \
     (0, 0, atan2(0.4, 0.2)) = (0, 0, 1.107 rad), at rest.",
    "The conclusion's \"converge to zero after two seconds\" for the circle contradicts the \
     abstract's \"remained almost at these values until the end\" (non-zero errors); we compare \
     both the levels after 2 s and the settling times.",
    "Equation 13 reads M11 = M12 (M11 = M22 is meant), and the signs in equations 14, 15 and \
     17 are not those of the derivation (see docs/model.md); the `as-printed` ablation measures \
     what the printed equations change.",
];

/// Our number for `measure`, from a run (`None` when it does not apply or does not exist).
pub(crate) fn ours(measure: Measure, run: &RunSummary) -> Option<f64> {
    match measure {
        Measure::ErrorAfter { axis, from } => run.error_after(from).map(|e| e[axis]),
        Measure::MaxError { axis } => Some(run.max_abs_error[axis]),
        Measure::SettlingTime { axis } => run.settling_time[axis],
        Measure::SettledSpeed { axis } => {
            let [lo, hi] = run.settled_velocity_range[axis];
            Some(lo.abs().max(hi.abs()))
        }
        Measure::TorqueWithin => Some(run.peak_torque()),
        Measure::Weight { .. } => None,
    }
}

/// Whether our number for `number` holds by construction in a run, so that it says nothing
/// about the controller: the settled speeds are the reference trajectory's own (any working
/// tracker reproduces them), and a peak torque cannot exceed the bound when the run clips the
/// torques at it (`saturated`). Such rows are shown but left out of every agreement count.
pub(crate) fn by_construction(number: &PaperNumber, saturated: bool) -> bool {
    match number.measure {
        Measure::SettledSpeed { .. } => true,
        Measure::TorqueWithin => saturated && number.value >= PAPER_TORQUE_BOUND,
        _ => false,
    }
}

/// ours / paper, when both exist and the paper's value is not zero.
pub(crate) fn ratio(number: &PaperNumber, ours: Option<f64>) -> Option<f64> {
    match (number.rule, ours) {
        (Rule::NotComparable, _) | (_, None) => None,
        (_, Some(_)) if number.value == 0.0 => None,
        // A settling time of 0 means "never above the threshold": no ratio to speak of.
        (_, Some(v)) if v == 0.0 && matches!(number.measure, Measure::SettlingTime { .. }) => None,
        (_, Some(v)) => Some(v / number.value),
    }
}

/// The band of a verdict: its first words, which the counts and the sweep compare.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub(crate) enum Band {
    /// Within a factor of 3 (or within the bound).
    Agrees,
    /// Within a factor of 10.
    SameOrder,
    /// Beyond.
    Differs,
    /// True by construction (see [`by_construction`]); not counted.
    ByConstruction,
    /// Not comparable or not available; not counted.
    NotApplicable,
}

impl Band {
    /// The band of a verdict string of [`verdict`].
    pub(crate) fn of(verdict: &str, by_construction: bool) -> Band {
        if by_construction {
            Band::ByConstruction
        } else if verdict.starts_with("agrees") {
            Band::Agrees
        } else if verdict.starts_with("same order") {
            Band::SameOrder
        } else if verdict.starts_with("differs") {
            Band::Differs
        } else {
            Band::NotApplicable
        }
    }

    /// One letter for the sweep table: A, S, D, c (by construction), - (n/a).
    pub(crate) fn letter(self) -> &'static str {
        match self {
            Band::Agrees => "A",
            Band::SameOrder => "S",
            Band::Differs => "D",
            Band::ByConstruction => "c",
            Band::NotApplicable => "-",
        }
    }

    /// Whether it enters the agreement counts.
    pub(crate) fn counted(self) -> bool {
        matches!(self, Band::Agrees | Band::SameOrder | Band::Differs)
    }
}

/// A verdict, with the reason when it is not plain agreement.
pub(crate) fn verdict(number: &PaperNumber, ours: Option<f64>) -> String {
    let Some(ours) = ours else {
        return match number.measure {
            Measure::SettlingTime { .. } => "differs (does not settle)".to_owned(),
            _ => "n/a".to_owned(),
        };
    };
    match number.rule {
        Rule::NotComparable => "n/a".to_owned(),
        Rule::Bound => {
            if ours <= number.value {
                "agrees".to_owned()
            } else {
                "differs (peak above the bound)".to_owned()
            }
        }
        Rule::Level if ours == 0.0 && matches!(number.measure, Measure::SettlingTime { .. }) => {
            "differs (never above the threshold)".to_owned()
        }
        Rule::Level => level_verdict(number.value, ours),
    }
}

/// The factor-3 / factor-10 rule of [`Rule::Level`].
pub(crate) fn level_verdict(paper: f64, ours: f64) -> String {
    if paper == 0.0 || !ours.is_finite() {
        return "n/a".to_owned();
    }
    let ratio = ours / paper;
    let direction = if ratio < 1.0 { "smaller" } else { "larger" };
    if (1.0 / 3.0..=3.0).contains(&ratio) {
        "agrees".to_owned()
    } else if (0.1..=10.0).contains(&ratio) {
        format!("same order (ours {direction}, ×{ratio:.2})")
    } else if ratio > 0.0 {
        if ratio >= 10.0 {
            format!("differs (ours {direction}, ×{ratio:.0})")
        } else {
            format!("differs (ours {direction}, ×{ratio:.1e})")
        }
    } else {
        format!("differs (ours {ours})")
    }
}

/// The verdict rule and the definitions behind "ours", for the report.
pub(crate) fn verdict_rule() -> String {
    format!(
        "Errors, speeds and settling times: **agrees** when ours is within a factor of 3 of the \
         paper's, **same order** within a factor of 10, **differs** beyond (with the ratio \
         ours/paper). Torque bound: **agrees** when our peak |τ| over the whole run is within \
         it. Tuned Q and R: **n/a** (the optimum of a plant whose undocumented parameters are \
         ours). \"e after t s\" is max |e| over [t, T]; the settling time is the first time \
         after which |e| stays below {SETTLING_THRESHOLD:e} (m or rad) until the end of the run; \
         velocities are max |q̇| after {VELOCITY_WINDOW_START} s (after the start-up transient). \
         Rows marked **by construction** say nothing about the controller and are left out of \
         every count: the settled speeds are the reference's own, and a peak torque cannot \
         exceed ±1.5 N m in a run that clips the torques there."
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn level_rule_boundaries() {
        assert_eq!(level_verdict(1.0, 3.0), "agrees");
        assert_eq!(level_verdict(1.0, 1.0 / 3.0), "agrees");
        assert!(level_verdict(1.0, 3.5).starts_with("same order (ours larger"));
        assert!(level_verdict(1.0, 0.05).starts_with("differs (ours smaller"));
    }

    /// Reference speeds always, a clipped peak torque only when clipped, are by construction;
    /// errors never.
    #[test]
    fn rows_true_by_construction() {
        let numbers = numbers();
        let get = |key: &str| numbers.iter().find(|n| n.key == key).copied().unwrap();
        assert!(by_construction(&get("circle.speed_x"), false));
        assert!(by_construction(&get("circle.torque"), true));
        assert!(!by_construction(&get("circle.torque"), false));
        assert!(!by_construction(&get("circle.ex_after_2s"), true));
        assert_eq!(Band::of("agrees", true), Band::ByConstruction);
        assert_eq!(
            Band::of("same order (ours smaller, ×0.2)", false),
            Band::SameOrder
        );
        assert!(!Band::of("n/a", false).counted());
        assert_eq!(
            ratio(&get("circle.ex_after_2s"), Some(6.436e-5)),
            Some(6.436e-5 / 3.218e-5)
        );
        assert_eq!(ratio(&get("weights.q1"), Some(1.0)), None);
    }

    #[test]
    fn keys_are_unique() {
        let numbers = numbers();
        let mut keys: Vec<_> = numbers.iter().map(|n| n.key).collect();
        keys.sort_unstable();
        keys.dedup();
        assert_eq!(keys.len(), numbers.len());
    }

    fn get(key: &str) -> PaperNumber {
        numbers()
            .into_iter()
            .find(|n| n.key == key)
            .expect("a paper number of that key")
    }

    /// The band boundaries are inclusive on both sides (×3 agrees, ×10 is the same order) and
    /// symmetric in the ratio: exact ratios here, no tolerance needed.
    #[test]
    fn level_bands_are_inclusive_factors_of_3_and_10() {
        let band = |ours: f64| Band::of(&level_verdict(2.0, ours), false);
        assert_eq!(band(2.0), Band::Agrees);
        assert_eq!(band(6.0), Band::Agrees);
        assert_eq!(band(6.000_001), Band::SameOrder);
        assert_eq!(band(20.0), Band::SameOrder);
        assert_eq!(band(20.000_01), Band::Differs);
        assert_eq!(band(0.2), Band::SameOrder);
        assert_eq!(band(0.199_999), Band::Differs);
        // Large ratios are written without decimals, small ones in scientific notation.
        assert_eq!(level_verdict(1.0, 41.0), "differs (ours larger, ×41)");
        assert_eq!(
            level_verdict(1.0, 7.4e-3),
            "differs (ours smaller, ×7.4e-3)"
        );
        assert_eq!(level_verdict(1.0, -1.0), "differs (ours -1)");
        // Nothing to compare with: not a verdict, and not counted.
        assert_eq!(level_verdict(0.0, 1.0), "n/a");
        assert_eq!(level_verdict(1.0, f64::NAN), "n/a");
        assert!(!Band::of("n/a", false).counted());
    }

    /// A bound agrees up to and including the bound; a settling time is judged on its level,
    /// except "never above the threshold" (0) and "does not settle" (no value), which differ.
    #[test]
    fn bounds_and_settling_times_have_their_own_verdicts() {
        let torque = get("circle.torque");
        assert_eq!(verdict(&torque, Some(1.5)), "agrees");
        assert_eq!(
            verdict(&torque, Some(1.5001)),
            "differs (peak above the bound)"
        );
        let settle = get("circle.settle_theta");
        assert_eq!(verdict(&settle, Some(0.58)), level_verdict(2.0, 0.58));
        assert_eq!(
            verdict(&settle, Some(0.0)),
            "differs (never above the threshold)"
        );
        assert_eq!(verdict(&settle, None), "differs (does not settle)");
        assert_eq!(ratio(&settle, Some(0.0)), None);
        assert_eq!(ratio(&settle, Some(1.0)), Some(0.5));
        assert_eq!(verdict(&get("circle.max_etheta"), None), "n/a");
        assert_eq!(verdict(&get("weights.r1"), Some(4.36)), "n/a");
        for v in [
            "agrees",
            "same order (ours larger, ×4.00)",
            "differs (peak above the bound)",
        ] {
            assert!(Band::of(v, false).counted(), "{v}");
        }
    }

    /// Every band has its own letter in the sweep table, and only the three verdict bands
    /// enter the counts.
    #[test]
    fn band_letters_and_counting() {
        let all = [
            Band::Agrees,
            Band::SameOrder,
            Band::Differs,
            Band::ByConstruction,
            Band::NotApplicable,
        ];
        let letters: Vec<&str> = all.iter().map(|b| b.letter()).collect();
        assert_eq!(letters, ["A", "S", "D", "c", "-"]);
        let counted: Vec<bool> = all.iter().map(|b| b.counted()).collect();
        assert_eq!(counted, [true, true, true, false, false]);
        // By construction wins over whatever the verdict says.
        for v in ["agrees", "same order", "differs", "n/a"] {
            assert_eq!(Band::of(v, true), Band::ByConstruction);
        }
    }

    /// Over the whole table: the three reference speeds are by construction in every run, the
    /// two torque bounds only in a saturated run, nothing else ever (the README's "3 hold by
    /// construction ... 2 more").
    #[test]
    fn exactly_the_speeds_and_a_clipped_torque_hold_by_construction() {
        let comparable: Vec<PaperNumber> = numbers()
            .into_iter()
            .filter(|n| n.track.is_some())
            .collect();
        assert_eq!(comparable.len(), 22);
        let count = |saturated: bool| {
            comparable
                .iter()
                .filter(|n| by_construction(n, saturated))
                .count()
        };
        assert_eq!(count(false), 3);
        assert_eq!(count(true), 5);
        for n in &comparable {
            let expected_unsaturated = matches!(n.measure, Measure::SettledSpeed { .. });
            assert_eq!(by_construction(n, false), expected_unsaturated, "{}", n.key);
        }
        // The weights are not comparable: no ratio, whatever the value.
        for n in numbers().iter().filter(|n| n.track.is_none()) {
            assert_eq!(n.rule, Rule::NotComparable);
            assert_eq!(ratio(n, Some(n.value)), None);
        }
    }

    /// `ours` reads the right field of a run for every kind of measure.
    #[test]
    fn ours_reads_the_measured_quantity() {
        let mut run = crate::test_support::summary(1e-4);
        run.windows[1].max_abs_error = [1.0, 2.0, 3.0]; // after 3 s
        run.settled_velocity_range[1] = [-0.5, 0.3];
        run.torque_range = [-4.0, 2.5];
        run.settling_time[2] = None;
        let ours_of = |key: &str| ours(get(key).measure, &run);
        assert_eq!(ours_of("infinity.etheta_after_3s"), Some(3.0));
        assert_eq!(ours_of("circle.ex_after_2s"), Some(1e-4));
        assert_eq!(ours_of("circle.max_etheta"), Some(run.max_abs_error[2]));
        assert_eq!(ours_of("circle.speed_y"), Some(0.5));
        assert_eq!(ours_of("circle.torque"), Some(4.0));
        assert_eq!(ours_of("circle.settle_theta"), None);
        assert_eq!(ours_of("circle.settle_x"), Some(1.0));
        assert_eq!(ours_of("weights.q1"), None);
        // A window start that is not one of WINDOW_STARTS has no value.
        let odd = Measure::ErrorAfter { axis: 0, from: 4.0 };
        assert_eq!(ours(odd, &run), None);
    }
}
