//! The waypoint CSV reader (`Spline::from_csv_str`, both heading modes): never a panic; a
//! spline it accepts gives finite references at its ends and between them.
#![no_main]

use libfuzzer_sys::fuzz_target;
use mecanum_trajectories::{Heading, Spline, Trajectory};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    for heading in [Heading::Tangent, Heading::Fixed(0.0)] {
        if let Ok(spline) = Spline::from_csv_str(text, heading) {
            let end = spline.end_time();
            for t in [0.0, 0.5 * end, end] {
                let r = spline.reference(t);
                assert!(r.pose.iter().all(|x| x.is_finite()), "t = {t}: {r:?}");
            }
        }
    }
});
