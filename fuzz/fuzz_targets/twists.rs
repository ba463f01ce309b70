//! The body-twist CSV reader (`TwistTrajectory::from_csv_str`): never a panic; a twist
//! trajectory it accepts gives finite references at its start and a minute later.
#![no_main]

use libfuzzer_sys::fuzz_target;
use mecanum_trajectories::{Trajectory, TwistTrajectory};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(twists) = TwistTrajectory::from_csv_str(text, [0.0, 0.0, 0.0]) {
        for t in [0.0, 60.0] {
            let r = twists.reference(t);
            assert!(r.pose.iter().all(|x| x.is_finite()), "t = {t}: {r:?}");
        }
    }
});
