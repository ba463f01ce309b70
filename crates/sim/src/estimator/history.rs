//! The estimator's past: for each of the last `N` samples its odometry input, the belief
//! after it and the fix applied at it, in a fixed-capacity ring (no allocation), so that a late pose fix can be applied
//! at its own sample and the samples since replayed.

use nalgebra::{Matrix3, Vector3};

use super::covariance::{Belief, OdometryInput};

/// One processed sample.
#[derive(Debug, Clone, Copy)]
pub(super) struct Entry {
    /// The odometry input of the sample (`None`: the first reading, which only set the
    /// encoders' reference).
    pub(super) input: Option<OdometryInput>,
    /// The pose fix applied at the sample, if any: (pose, covariance), replayed with it.
    pub(super) fix: Option<(Vector3<f64>, Matrix3<f64>)>,
    /// The belief after the sample's input, before its fix: a replay starts from it.
    pub(super) prior: Belief,
}

/// The ring of the last `N` entries; entry `i` back from the newest is sample `newest − i`.
#[derive(Debug, Clone)]
pub(super) struct History<const N: usize> {
    entries: [Option<Entry>; N],
    /// Where the newest entry is.
    newest: usize,
    len: usize,
}

impl<const N: usize> History<N> {
    pub(super) fn new() -> Self {
        Self {
            entries: [None; N],
            newest: 0,
            len: 0,
        }
    }

    pub(super) fn clear(&mut self) {
        self.len = 0;
        self.newest = 0;
    }

    /// Entries held (at most `N`).
    pub(super) fn len(&self) -> usize {
        self.len
    }

    /// Appends the next sample's entry, dropping the oldest when full.
    pub(super) fn push(&mut self, entry: Entry) {
        if N == 0 {
            return;
        }
        if self.len > 0 {
            self.newest = (self.newest + 1) % N;
        }
        self.entries[self.newest] = Some(entry);
        self.len = (self.len + 1).min(N);
    }

    /// The entry `back` samples before the newest (0: the newest), if held.
    pub(super) fn get_mut(&mut self, back: usize) -> Option<&mut Entry> {
        if back >= self.len {
            return None;
        }
        let index = (self.newest + N - back) % N;
        self.entries[index].as_mut()
    }
}
