//! `cargo run -p mecanum-downstream-example [GAINS.json]`: one lap of the paper's circle under
//! the gains of a gains file (default: the one this crate ships with).

use std::process::ExitCode;

use mecanum_sim::gains_file::read_gains_file;

fn main() -> ExitCode {
    let gains = match std::env::args_os().nth(1) {
        Some(path) => read_gains_file(path.as_ref()),
        None => mecanum_downstream_example::paper_gains(),
    };
    let gains = match gains {
        Ok(gains) => gains,
        Err(error) => {
            eprintln!("error: {error}");
            return ExitCode::from(2);
        }
    };
    // One lap, 2π/0.4 s, at a 1 ms control period.
    match mecanum_downstream_example::follow_circle(&gains, 1e-3, 15_708) {
        Ok(run) => {
            let q = run.last.q;
            println!(
                "after one lap: pose ({:.5}, {:.5}, {:.5}); largest position error {:.3e} m",
                q.x, q.y, q.z, run.max_position_error
            );
            ExitCode::SUCCESS
        }
        Err(error) => {
            eprintln!("error: {error}");
            ExitCode::from(1)
        }
    }
}
