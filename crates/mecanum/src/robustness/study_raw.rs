//! The study file exactly as written: one serde struct per table, every table closed
//! (`deny_unknown_fields`, so that a misspelt key is an error naming its path, as in a
//! scenario file), values kept as TOML values so that validation can quote them back with the
//! range it expected.

use std::fmt;

use serde::Deserialize;
use serde::de::{self, MapAccess, Visitor};

use crate::scenario::raw::RawSensors;

/// The whole file.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawStudy {
    pub(super) seed: Option<toml::Value>,
    pub(super) runs: Option<toml::Value>,
    pub(super) distribution: Option<toml::Value>,
    pub(super) error_bound: Option<toml::Value>,
    pub(super) envelope_interval: Option<toml::Value>,
    pub(super) simulation: Option<RawOverrides>,
    pub(super) sampled_data: Option<RawSampledData>,
    pub(super) configuration: Option<Vec<RawConfiguration>>,
}

/// `[simulation]`: overrides of the scenario's.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawOverrides {
    pub(super) duration: Option<toml::Value>,
    pub(super) settling_time: Option<toml::Value>,
    pub(super) control_period: Option<toml::Value>,
}

/// `[sampled_data]`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawSampledData {
    pub(super) periods: Option<toml::Value>,
}

/// One `[[configuration]]`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawConfiguration {
    pub(super) name: Option<toml::Value>,
    pub(super) parameters: Option<RawParameters>,
    pub(super) pose_noise: Option<toml::Value>,
    pub(super) wheel_speed_noise: Option<toml::Value>,
    pub(super) delay: Option<toml::Value>,
    pub(super) torque_limit: Option<toml::Value>,
    /// `sensors = { ... }` or `[configuration.sensors]`: the scenario's `[sensors]` keys.
    pub(super) sensors: Option<RawSensors>,
}

/// `parameters`: one spread for every group (a number), or a closed table of spreads per
/// group.
#[derive(Debug)]
pub(super) enum RawParameters {
    /// `parameters = 0.1`.
    Uniform(f64),
    /// `parameters = { platform_mass = 0.1, ... }` (boxed: seven TOML values).
    Groups(Box<RawParameterGroups>),
}

/// `parameters = { ... }`, in the order of `ParameterSpreads::entries`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawParameterGroups {
    pub(super) platform_mass: Option<toml::Value>,
    pub(super) platform_inertia: Option<toml::Value>,
    pub(super) wheel_inertia: Option<toml::Value>,
    pub(super) wheel_mass: Option<toml::Value>,
    pub(super) mass_center_offset: Option<toml::Value>,
    pub(super) wheel_radius: Option<toml::Value>,
    pub(super) friction_coefficient: Option<toml::Value>,
}

impl RawParameterGroups {
    /// (key, value) of every group, in the fixed order of the study file.
    pub(super) fn entries(&self) -> [(&'static str, Option<&toml::Value>); 7] {
        [
            ("platform_mass", self.platform_mass.as_ref()),
            ("platform_inertia", self.platform_inertia.as_ref()),
            ("wheel_inertia", self.wheel_inertia.as_ref()),
            ("wheel_mass", self.wheel_mass.as_ref()),
            ("mass_center_offset", self.mass_center_offset.as_ref()),
            ("wheel_radius", self.wheel_radius.as_ref()),
            ("friction_coefficient", self.friction_coefficient.as_ref()),
        ]
    }
}

impl<'de> Deserialize<'de> for RawParameters {
    /// A number or a table, decided by what the file holds; a table is read by the derived,
    /// closed [`RawParameterGroups`] inside the same deserializer, so that an unknown group
    /// keeps its line and key path.
    fn deserialize<D: de::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct Either;
        impl<'de> Visitor<'de> for Either {
            type Value = RawParameters;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a relative spread (a number) or a table of spreads per group")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<RawParameters, E> {
                Ok(RawParameters::Uniform(v))
            }
            // TOML integers are exact in f64 up to 2^53; a spread is below 1.
            #[allow(clippy::cast_precision_loss)]
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<RawParameters, E> {
                Ok(RawParameters::Uniform(v as f64))
            }
            fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<RawParameters, A::Error> {
                RawParameterGroups::deserialize(de::value::MapAccessDeserializer::new(map))
                    .map(|groups| RawParameters::Groups(Box::new(groups)))
            }
        }
        deserializer.deserialize_any(Either)
    }
}
