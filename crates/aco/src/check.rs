//! Validation of the methods' settings: one error shape, [`AcoError::InvalidSetting`], naming
//! the field.

use crate::error::AcoError;

/// `value` must be at least 1 (a count of ants, iterations, samples, particles).
pub(crate) fn check_positive_count(name: &'static str, value: usize) -> Result<(), AcoError> {
    if value == 0 {
        return Err(AcoError::InvalidSetting {
            name,
            value: "0".to_owned(),
            expected: "an integer >= 1",
        });
    }
    Ok(())
}

/// `value` must be at least 2 (an archive or a swarm: a spread needs two members).
pub(crate) fn check_at_least_two(name: &'static str, value: usize) -> Result<(), AcoError> {
    if value < 2 {
        return Err(AcoError::InvalidSetting {
            name,
            value: value.to_string(),
            expected: "an integer >= 2",
        });
    }
    Ok(())
}

/// `value` must satisfy `ok`, which the caller computed; otherwise the error says `expected`.
pub(crate) fn check(
    name: &'static str,
    value: f64,
    ok: bool,
    expected: &'static str,
) -> Result<(), AcoError> {
    if ok {
        Ok(())
    } else {
        Err(AcoError::InvalidSetting {
            name,
            value: value.to_string(),
            expected,
        })
    }
}
