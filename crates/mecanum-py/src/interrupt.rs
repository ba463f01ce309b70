//! Ctrl-C during a long run. Python's own SIGINT handler only sets a flag, which Python acts on
//! when the main thread runs Python code again; a run in Rust without the GIL would therefore
//! ignore Ctrl-C until it ends. [`Interruptible`] wraps the run's trajectory, the one thing the
//! simulator asks once per step through a trait object: about every
//! [`POLL_INTERVAL`] it takes the GIL and asks Python whether a signal arrived
//! (`PyErr_CheckSignals`, which runs the handlers on the main thread). When one did (its
//! handler raised, `KeyboardInterrupt` for SIGINT), the wrapper keeps the exception and from
//! then on returns a non-finite reference, which the simulator's divergence check stops at
//! the same step; the caller then raises the kept exception instead of the divergence.
//!
//! The library installs no signal handler on this path (only a written output set does, in
//! `mecanum::output`), so SIGINT stays Python's.

use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicU32, Ordering};
use std::time::{Duration, Instant};

use mecanum_trajectories::{Reference, Trajectory};
use nalgebra::Vector3;
use pyo3::prelude::*;

/// How often a run asks Python for pending signals, at most: often enough for Ctrl-C to feel
/// immediate, rarely enough that taking the GIL costs nothing measurable (and does not hold
/// up other Python threads).
pub(crate) const POLL_INTERVAL: Duration = Duration::from_millis(50);

/// Steps between two looks at the clock (about 0.2 ms of the paper's simulation).
const STEPS_PER_CLOCK_CHECK: u32 = 1024;

/// A trajectory that stops the run when Python has a pending signal; see the module docs.
#[derive(Debug)]
pub(crate) struct Interruptible<'a> {
    inner: &'a dyn Trajectory,
    /// Whether this thread may run Python's signal handlers (the main thread only).
    polls: bool,
    calls: AtomicU32,
    next_poll: Mutex<Instant>,
    stopped: AtomicBool,
    raised: Mutex<Option<PyErr>>,
}

impl<'a> Interruptible<'a> {
    /// Wraps `inner`; `polls` is whether the calling thread is Python's main thread.
    pub(crate) fn new(inner: &'a dyn Trajectory, polls: bool) -> Self {
        Self {
            inner,
            polls,
            calls: AtomicU32::new(0),
            next_poll: Mutex::new(Instant::now() + POLL_INTERVAL),
            stopped: AtomicBool::new(false),
            raised: Mutex::new(None),
        }
    }

    /// The exception a signal handler raised during the run, if any.
    pub(crate) fn take_raised(&self) -> Option<PyErr> {
        self.raised
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
            .take()
    }

    /// Asks Python for pending signals when the poll interval has passed; true when a handler
    /// raised.
    fn signalled(&self) -> bool {
        if !self.polls {
            return false;
        }
        let calls = self.calls.fetch_add(1, Ordering::Relaxed);
        if !calls.is_multiple_of(STEPS_PER_CLOCK_CHECK) {
            return false;
        }
        let now = Instant::now();
        {
            let mut next = self
                .next_poll
                .lock()
                .unwrap_or_else(std::sync::PoisonError::into_inner);
            if now < *next {
                return false;
            }
            *next = now + POLL_INTERVAL;
        }
        match Python::attach(|py| py.check_signals()) {
            Ok(()) => false,
            Err(raised) => {
                *self
                    .raised
                    .lock()
                    .unwrap_or_else(std::sync::PoisonError::into_inner) = Some(raised);
                true
            }
        }
    }
}

impl Trajectory for Interruptible<'_> {
    fn reference(&self, t: f64) -> Reference {
        if self.stopped.load(Ordering::Relaxed) || self.signalled() {
            self.stopped.store(true, Ordering::Relaxed);
            let stop = Vector3::repeat(f64::NAN);
            return Reference {
                pose: stop,
                velocity: stop,
                acceleration: stop,
            };
        }
        self.inner.reference(t)
    }
}

/// Whether the calling thread is Python's main thread (the only one that runs signal
/// handlers).
pub(crate) fn on_main_thread(py: Python<'_>) -> PyResult<bool> {
    let threading = py.import("threading")?;
    let current = threading.call_method0("current_thread")?;
    let main = threading.call_method0("main_thread")?;
    Ok(current.is(&main))
}
