//! Reading a CSV file with a size bound, so that a huge or endless file (a device, a log
//! mistaken for waypoints) is refused before it is read into memory.

use std::io::Read;
use std::path::Path;

use crate::error::TrajectoryError;

/// The largest CSV file accepted, bytes: 64 MiB, about two million waypoint rows (a row is
/// ~30 bytes), far beyond any authored path.
pub const MAX_CSV_BYTES: u64 = 64 * 1024 * 1024;

/// The file's text, or [`TrajectoryError::Io`] (unreadable) / [`TrajectoryError::TooLarge`]
/// (more than [`MAX_CSV_BYTES`]; checked while reading, so it holds for pipes and devices
/// whose length the metadata does not give).
pub(crate) fn read_bounded(path: &Path) -> Result<String, TrajectoryError> {
    let io = |source| TrajectoryError::Io {
        path: path.to_path_buf(),
        source,
    };
    let file = std::fs::File::open(path).map_err(io)?;
    let mut text = String::new();
    let read = file
        .take(MAX_CSV_BYTES + 1)
        .read_to_string(&mut text)
        .map_err(io)?;
    if read as u64 > MAX_CSV_BYTES {
        return Err(TrajectoryError::TooLarge {
            path: path.to_path_buf(),
            limit: MAX_CSV_BYTES,
        });
    }
    Ok(text)
}
