//! Range and shape checks for the values of the TOML input files (scenarios, robustness study
//! files); each failure names the file, the key path and what was expected.

use super::ScenarioError;

/// The range a number must lie in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Range {
    /// Any finite number.
    Finite,
    /// A finite number > 0.
    Positive,
    /// A finite number ≥ 0.
    NonNegative,
    /// An angle in rad of magnitude at most [`MAX_ANGLE`]: beyond it, sin and cos of the
    /// angle keep none of its digits (the spacing of doubles near 1e16 is 2 rad).
    Angle,
}

/// The largest angle magnitude a phase may have, rad: there a double still resolves 1e-10 rad.
pub(crate) const MAX_ANGLE: f64 = 1e6;

impl Range {
    fn admits(self, value: f64) -> bool {
        value.is_finite()
            && match self {
                Range::Finite => true,
                Range::Positive => value > 0.0,
                Range::NonNegative => value >= 0.0,
                Range::Angle => value.abs() <= MAX_ANGLE,
            }
    }

    pub(crate) fn expected(self) -> &'static str {
        match self {
            Range::Finite => "a finite number",
            Range::Positive => "a finite number > 0",
            Range::NonNegative => "a finite number >= 0",
            Range::Angle => "an angle in rad within [-1e6, 1e6]",
        }
    }
}

/// Writes a number the way TOML spells it (`nan`, `inf`, `-inf`, otherwise shortest
/// round-trip), for quoting a value back in a message.
pub(crate) fn toml_number(value: f64) -> String {
    if value.is_nan() {
        "nan".to_owned()
    } else if value.is_infinite() {
        if value > 0.0 { "inf" } else { "-inf" }.to_owned()
    } else {
        format!("{value:?}")
    }
}

/// Writes an array of numbers the way TOML spells it.
pub(crate) fn toml_array(values: &[f64]) -> String {
    let items: Vec<String> = values.iter().map(|&v| toml_number(v)).collect();
    format!("[{}]", items.join(", "))
}

/// Checks values of one scenario file; carries the file name into every error.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Checker<'a> {
    pub(crate) file: &'a str,
}

impl Checker<'_> {
    /// An [`ScenarioError::InvalidValue`] for `key`.
    pub(crate) fn invalid(
        &self,
        key: &str,
        value: impl Into<String>,
        expected: impl Into<String>,
    ) -> ScenarioError {
        ScenarioError::InvalidValue {
            file: self.file.to_owned(),
            key: key.to_owned(),
            value: value.into(),
            expected: expected.into(),
        }
    }

    /// A [`ScenarioError::Missing`] for `key`.
    pub(crate) fn missing(&self, key: &str, expected: impl Into<String>) -> ScenarioError {
        ScenarioError::Missing {
            file: self.file.to_owned(),
            key: key.to_owned(),
            expected: expected.into(),
        }
    }

    /// `value` if it lies in `range`.
    pub(crate) fn number(&self, key: &str, value: f64, range: Range) -> Result<f64, ScenarioError> {
        if range.admits(value) {
            Ok(value)
        } else {
            Err(self.invalid(key, toml_number(value), range.expected()))
        }
    }

    /// `value` (or `default` when omitted) if it lies in `range`.
    pub(crate) fn number_or(
        &self,
        key: &str,
        value: Option<f64>,
        default: f64,
        range: Range,
    ) -> Result<f64, ScenarioError> {
        self.number(key, value.unwrap_or(default), range)
    }

    /// An array of exactly `N` entries, each in `range` (errors name `key[i]`).
    pub(crate) fn array<const N: usize>(
        &self,
        key: &str,
        values: &[f64],
        range: Range,
    ) -> Result<[f64; N], ScenarioError> {
        if values.len() != N {
            return Err(ScenarioError::WrongLength {
                file: self.file.to_owned(),
                key: key.to_owned(),
                found: values.len(),
                expected: N,
            });
        }
        let mut out = [0.0; N];
        for (i, (slot, &value)) in out.iter_mut().zip(values).enumerate() {
            *slot = self.number(&format!("{key}[{i}]"), value, range)?;
        }
        Ok(out)
    }

    /// Like [`Checker::array`], with `default` when the key is omitted.
    pub(crate) fn array_or<const N: usize>(
        &self,
        key: &str,
        values: Option<&[f64]>,
        default: [f64; N],
        range: Range,
    ) -> Result<[f64; N], ScenarioError> {
        self.array(key, values.unwrap_or(&default), range)
    }

    /// A TOML value that must be a number (integer or float) in `range`.
    pub(crate) fn value_number(
        &self,
        key: &str,
        value: &toml::Value,
        range: Range,
    ) -> Result<f64, ScenarioError> {
        match value {
            toml::Value::Float(v) => self.number(key, *v, range),
            // TOML integers are exact up to 2^53 in f64; larger ones are not sensible angles.
            #[allow(clippy::cast_precision_loss)]
            toml::Value::Integer(v) => self.number(key, *v as f64, range),
            other => Err(self.invalid(key, other.to_string(), range.expected())),
        }
    }

    /// A TOML value that must be an array of `N` numbers in `range`.
    pub(crate) fn value_array<const N: usize>(
        &self,
        key: &str,
        value: &toml::Value,
        range: Range,
    ) -> Result<[f64; N], ScenarioError> {
        let expected = || format!("an array of {N} numbers");
        let toml::Value::Array(items) = value else {
            return Err(self.invalid(key, value.to_string(), expected()));
        };
        if items.len() != N {
            return Err(ScenarioError::WrongLength {
                file: self.file.to_owned(),
                key: key.to_owned(),
                found: items.len(),
                expected: N,
            });
        }
        let mut out = [0.0; N];
        for (i, (slot, item)) in out.iter_mut().zip(items).enumerate() {
            *slot = self.value_number(&format!("{key}[{i}]"), item, range)?;
        }
        Ok(out)
    }
}

impl Checker<'_> {
    /// A TOML value that must be an integer in [`min`, `max`].
    pub(crate) fn value_integer(
        &self,
        key: &str,
        value: &toml::Value,
        min: i64,
        max: i64,
    ) -> Result<i64, ScenarioError> {
        match value {
            toml::Value::Integer(v) if (min..=max).contains(v) => Ok(*v),
            other => Err(self.invalid(
                key,
                other.to_string(),
                format!("an integer in [{min}, {max}]"),
            )),
        }
    }

    /// A TOML value that must be a string.
    pub(crate) fn value_string<'v>(
        &self,
        key: &str,
        value: &'v toml::Value,
    ) -> Result<&'v str, ScenarioError> {
        match value {
            toml::Value::String(s) => Ok(s),
            other => Err(self.invalid(key, other.to_string(), "a string")),
        }
    }

    /// A TOML value that must be a non-empty array of numbers in `range`; every error says
    /// `expected` (and names `key[i]` for a bad entry).
    pub(crate) fn value_list(
        &self,
        key: &str,
        value: &toml::Value,
        range: Range,
        expected: &str,
    ) -> Result<Vec<f64>, ScenarioError> {
        let toml::Value::Array(items) = value else {
            return Err(self.invalid(key, value.to_string(), expected));
        };
        if items.is_empty() {
            return Err(self.invalid(key, "[]", expected));
        }
        items
            .iter()
            .enumerate()
            .map(|(i, item)| {
                let key = format!("{key}[{i}]");
                match item {
                    toml::Value::Float(_) | toml::Value::Integer(_) => self
                        .value_number(&key, item, range)
                        .map_err(|_| self.invalid(&key, item.to_string(), expected)),
                    _ => Err(self.invalid(&key, item.to_string(), expected)),
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const CHECK: Checker<'static> = Checker { file: "x.toml" };

    #[test]
    fn ranges_reject_what_they_say() {
        assert!(CHECK.number("k", 0.0, Range::NonNegative).is_ok());
        assert!(CHECK.number("k", 0.0, Range::Positive).is_err());
        assert!(CHECK.number("k", f64::NAN, Range::Finite).is_err());
        assert!(
            CHECK
                .number("k", f64::INFINITY, Range::NonNegative)
                .is_err()
        );
        assert!(CHECK.number("k", -1.0, Range::Finite).is_ok());
    }

    #[test]
    fn array_errors_name_the_entry() {
        let error = CHECK
            .array::<3>("initial.pose", &[0.0, f64::NAN, 0.0], Range::Finite)
            .expect_err("nan entry");
        assert_eq!(
            error.to_string(),
            "x.toml: key `initial.pose[1]` = nan: expected a finite number"
        );
        let error = CHECK
            .array::<4>("controller.q", &[1.0, 2.0, 3.0], Range::NonNegative)
            .expect_err("short");
        assert_eq!(
            error.to_string(),
            "x.toml: key `controller.q` has 3 entries, expected 4"
        );
    }

    #[test]
    fn numbers_are_quoted_as_toml() {
        assert_eq!(toml_number(-0.001), "-0.001");
        assert_eq!(toml_number(f64::NEG_INFINITY), "-inf");
        assert_eq!(toml_array(&[1.0, 2.5]), "[1.0, 2.5]");
    }
}
