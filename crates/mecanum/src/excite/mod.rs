//! The excitation run of an identification (`mecanum excite`): a closed-loop twist program
//! ([`program`]) that stays inside a floor area and within the actuator limits, and covers
//! v_x, v_y and ω in both directions at several speeds plus combined translation and rotation
//! (what separates m from m_p). `docs/identification.md` says how to run it safely.

pub mod files;
pub mod plan;
pub mod program;

pub use plan::{ExciteError, ExcitePlan, plan};
pub use program::{Excitation, ExcitationSettings, Pulse};
