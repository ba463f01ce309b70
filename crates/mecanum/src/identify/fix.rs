//! `--fix KEY=VALUE`: parameters the user knows, held at their values in the fit.
//!
//! Each fixed parameter is a constraint on the base parameters β. Those on the platform mass,
//! the wheel inertia, the friction coefficient and the mass-centre offset are linear in β
//! (m_p = m_r + 4 m_w; m − m_p = 4 I_w / r²; μ m_p = μ · m_p; m_r h = h · (m_p − 4 m_w)); the
//! platform inertia's, I_C = I_r + (m_r h)² / m_r + 4 m_w (a² + b²) + (m − m_p) L², is not, and
//! is linearized at the current estimate and iterated (Gauss–Newton on the constraint).

use super::error::IdentifyError;
use super::parameters::Known;
use super::regressor::BASE_COUNT;

/// A parameter that `--fix` can hold.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum FixKey {
    /// `platform_mass`, kg.
    PlatformMass,
    /// `platform_inertia`, kg m².
    PlatformInertia,
    /// `wheel_inertia`, kg m².
    WheelInertia,
    /// `mass_center_offset`, two numbers `h1,h2`, m.
    MassCenterOffset,
    /// `friction_coefficient`.
    FrictionCoefficient,
}

impl FixKey {
    /// Every key, in the order messages list them.
    pub const ALL: [FixKey; 5] = [
        FixKey::PlatformMass,
        FixKey::PlatformInertia,
        FixKey::WheelInertia,
        FixKey::MassCenterOffset,
        FixKey::FrictionCoefficient,
    ];

    /// The key as written (the `[robot]` key).
    pub const fn as_str(self) -> &'static str {
        match self {
            FixKey::PlatformMass => "platform_mass",
            FixKey::PlatformInertia => "platform_inertia",
            FixKey::WheelInertia => "wheel_inertia",
            FixKey::MassCenterOffset => "mass_center_offset",
            FixKey::FrictionCoefficient => "friction_coefficient",
        }
    }
}

/// The `[robot]` keys that are read from the robot file, not fitted.
const GIVEN_KEYS: [&str; 7] = [
    "wheel_radius",
    "half_length",
    "half_width",
    "wheel_mass",
    "gravity",
    "friction_smoothing",
    "model",
];

/// The fixed parameters of one fit (at most one value per key).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Fixes {
    platform_mass: Option<f64>,
    platform_inertia: Option<f64>,
    wheel_inertia: Option<f64>,
    mass_center_offset: Option<[f64; 2]>,
    friction_coefficient: Option<f64>,
}

impl Fixes {
    /// No parameter fixed.
    pub fn none() -> Self {
        Fixes::default()
    }

    /// Parses `KEY=VALUE` arguments (`mass_center_offset=H1,H2`).
    ///
    /// # Errors
    /// [`IdentifyError::BadFix`] naming the argument: no `=`, an unknown key (or one that the
    /// robot file gives), a key given twice, a value that is not a number in its domain.
    pub fn parse<S: AsRef<str>>(arguments: &[S]) -> Result<Self, IdentifyError> {
        let mut fixes = Fixes::none();
        for argument in arguments {
            fixes.add(argument.as_ref())?;
        }
        Ok(fixes)
    }

    fn add(&mut self, given: &str) -> Result<(), IdentifyError> {
        let bad = |reason: String| IdentifyError::BadFix {
            given: given.to_owned(),
            reason,
        };
        let (key, value) = given
            .split_once('=')
            .ok_or_else(|| bad("expected KEY=VALUE, e.g. platform_mass=12.5".to_owned()))?;
        let key = key.trim();
        let accepted = FixKey::ALL.map(FixKey::as_str).join(", ");
        let Some(fix) = FixKey::ALL.into_iter().find(|k| k.as_str() == key) else {
            if GIVEN_KEYS.contains(&key) {
                return Err(bad(format!(
                    "`{key}` is not fitted: it is read from the robot file's [robot] table; \
                     the keys that can be fixed are {accepted}"
                )));
            }
            return Err(bad(format!(
                "unknown key `{key}`: expected one of {accepted}"
            )));
        };
        let numbers: Vec<f64> = value
            .split(',')
            .map(|v| v.trim().parse::<f64>().ok().filter(|v| v.is_finite()))
            .collect::<Option<_>>()
            .ok_or_else(|| bad(format!("{value:?} is not a finite number")))?;
        let single = |positive: bool| -> Result<f64, IdentifyError> {
            match numbers[..] {
                [v] if v > 0.0 || (!positive && v >= 0.0) => Ok(v),
                [v] => Err(bad(format!(
                    "{v} is out of range: expected a value {}",
                    if positive { "> 0" } else { "≥ 0" }
                ))),
                _ => Err(bad("expected one number".to_owned())),
            }
        };
        let taken = match fix {
            FixKey::PlatformMass => self.platform_mass.replace(single(true)?).is_some(),
            FixKey::PlatformInertia => self.platform_inertia.replace(single(true)?).is_some(),
            FixKey::WheelInertia => self.wheel_inertia.replace(single(true)?).is_some(),
            FixKey::FrictionCoefficient => {
                self.friction_coefficient.replace(single(false)?).is_some()
            }
            FixKey::MassCenterOffset => match numbers[..] {
                [h1, h2] => self.mass_center_offset.replace([h1, h2]).is_some(),
                _ => return Err(bad("expected two numbers H1,H2 (m)".to_owned())),
            },
        };
        if taken {
            return Err(bad(format!("`{key}` is fixed twice")));
        }
        Ok(())
    }

    /// The fixed keys, in [`FixKey::ALL`] order.
    pub fn keys(&self) -> Vec<FixKey> {
        FixKey::ALL
            .into_iter()
            .filter(|k| match k {
                FixKey::PlatformMass => self.platform_mass.is_some(),
                FixKey::PlatformInertia => self.platform_inertia.is_some(),
                FixKey::WheelInertia => self.wheel_inertia.is_some(),
                FixKey::MassCenterOffset => self.mass_center_offset.is_some(),
                FixKey::FrictionCoefficient => self.friction_coefficient.is_some(),
            })
            .collect()
    }

    /// Whether no parameter is fixed.
    pub fn is_empty(&self) -> bool {
        self.keys().is_empty()
    }

    /// Whether one of the constraints is nonlinear in β (then the fit iterates).
    pub(crate) fn is_nonlinear(&self) -> bool {
        self.platform_inertia.is_some()
    }

    /// A β that satisfies the linear constraints roughly, to linearize the others at
    /// (only the fixed values and positive masses matter).
    pub(crate) fn starting_point(&self, known: &Known) -> [f64; BASE_COUNT] {
        let m_r = self.platform_mass.unwrap_or(10.0);
        let m_p = m_r + 4.0 * known.wheel_mass;
        let k = 4.0 * self.wheel_inertia.unwrap_or(1e-3) / known.wheel_radius.powi(2);
        let [h1, h2] = self.mass_center_offset.unwrap_or([0.0, 0.0]);
        let mu = self.friction_coefficient.unwrap_or(0.01);
        [m_p + k, m_p, m_r * h1, m_r * h2, 1.0, mu * m_p]
    }

    /// The constraints linearized at `at`: rows (c, d) of c · β = d.
    pub(crate) fn constraints(
        &self,
        known: &Known,
        at: &[f64; BASE_COUNT],
    ) -> Vec<([f64; BASE_COUNT], f64)> {
        let mut rows = Vec::new();
        let four_mw = 4.0 * known.wheel_mass;
        if let Some(m_r) = self.platform_mass {
            rows.push(([0.0, 1.0, 0.0, 0.0, 0.0, 0.0], m_r + four_mw));
        }
        if let Some(i_w) = self.wheel_inertia {
            rows.push((
                [1.0, -1.0, 0.0, 0.0, 0.0, 0.0],
                4.0 * i_w / known.wheel_radius.powi(2),
            ));
        }
        if let Some(mu) = self.friction_coefficient {
            rows.push(([0.0, -mu, 0.0, 0.0, 0.0, 1.0], 0.0));
        }
        if let Some([h1, h2]) = self.mass_center_offset {
            rows.push(([0.0, -h1, 1.0, 0.0, 0.0, 0.0], -h1 * four_mw));
            rows.push(([0.0, -h2, 0.0, 1.0, 0.0, 0.0], -h2 * four_mw));
        }
        if let Some(i_r) = self.platform_inertia {
            // f(β) = I_C − (mh1² + mh2²)/(m_p − 4 m_w) − (m − m_p) L² − hub = I_r, linearized:
            // ∇f · β = I_r + hub + ∇f · at − f(at).
            let grad_user = known.jacobian(at)[1];
            let f_at = known.user_parameters(at)[1];
            let dot: f64 = grad_user.iter().zip(at).map(|(g, b)| g * b).sum();
            rows.push((grad_user, i_r + dot - f_at));
        }
        rows
    }

    /// The fixed value of each user-facing parameter (in
    /// [`USER_KEYS`](super::parameters::USER_KEYS) order), `None` where it is fitted.
    pub fn user_values(&self) -> [Option<f64>; super::parameters::USER_COUNT] {
        [
            self.platform_mass,
            self.platform_inertia,
            self.wheel_inertia,
            self.mass_center_offset.map(|h| h[0]),
            self.mass_center_offset.map(|h| h[1]),
            self.friction_coefficient,
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reason(arguments: &[&str]) -> String {
        Fixes::parse(arguments).expect_err("refused").to_string()
    }

    #[test]
    fn fixes_parse_and_bad_ones_are_named() {
        let fixes =
            Fixes::parse(&["platform_mass=12.5", "mass_center_offset=0.01,-0.02"]).expect("valid");
        assert_eq!(
            fixes.keys(),
            [FixKey::PlatformMass, FixKey::MassCenterOffset]
        );
        assert!(reason(&["mass=3"]).contains("unknown key `mass`"));
        assert!(reason(&["wheel_radius=0.05"]).contains("read from the robot file"));
        assert!(reason(&["platform_mass"]).contains("KEY=VALUE"));
        assert!(reason(&["platform_mass=-1"]).contains("out of range"));
        assert!(reason(&["platform_mass=nan"]).contains("not a finite number"));
        assert!(reason(&["mass_center_offset=0.1"]).contains("two numbers"));
        assert!(reason(&["wheel_inertia=1e-3", "wheel_inertia=2e-3"]).contains("twice"));
    }
}
