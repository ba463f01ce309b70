//! How long each part of the reproduction took: printed as it runs and listed in the
//! report's "Timings" (the only numbers of the report that are not in `results.json`).

use std::time::Instant;

use anyhow::Result;

/// Wall-clock time of each part of the reproduction, in the order they ran.
#[derive(Debug, Default)]
pub(crate) struct Timings {
    /// (part, seconds).
    pub(crate) parts: Vec<(String, f64)>,
}

impl Timings {
    /// Runs `f`, records its wall-clock time under `name` and prints it.
    pub(crate) fn time<T>(&mut self, name: &str, f: impl FnOnce() -> Result<T>) -> Result<T> {
        let start = Instant::now();
        let value = f()?;
        let seconds = start.elapsed().as_secs_f64();
        println!("  {name:<58} {seconds:>7.2} s");
        self.parts.push((name.to_owned(), seconds));
        Ok(value)
    }

    /// Records a time measured elsewhere.
    pub(crate) fn record(&mut self, name: &str, seconds: f64) {
        println!("  {name:<58} {seconds:>7.2} s");
        self.parts.push((name.to_owned(), seconds));
    }
}

/// CPU time of this process so far (user + system, all threads), s, from `/proc/self/stat`
/// (Linux; `None` elsewhere). It shows what the run costs on an idle machine when other jobs
/// share the cores: CPU time / 2 is the wall time on two idle cores.
pub(crate) fn process_cpu_seconds() -> Option<f64> {
    // Clock ticks per second of /proc's utime and stime: USER_HZ, 100 on every Linux ABI.
    const USER_HZ: f64 = 100.0;
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // Fields after the command name (which may contain spaces, hence the last ')'):
    // state is field 3, utime field 14, stime field 15.
    let fields: Vec<&str> = stat.rsplit_once(')')?.1.split_whitespace().collect();
    let utime: f64 = fields.get(11)?.parse().ok()?;
    let stime: f64 = fields.get(12)?.parse().ok()?;
    Some((utime + stime) / USER_HZ)
}
