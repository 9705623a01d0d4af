//! The 2-D flight model of docs/flight-model.md: six states, lift, drag and pitching moment, RK4, wind,
//! the thrower's speed/angle relation, and the landing located inside the last step.
//!
//! Earth axes: x forward along the throw, z up, origin on the ground under the CG at release. State
//! (x, z, theta, u, w, q). Angles are radians inside, degrees in [`Release`] and [`Sample`].
//!
//! *Architecture invariant*: time is data. The step is a field of [`Settings`]; nothing here reads a clock,
//! does IO or panics on a model's answers.

/// Standard gravity used by the program, m/s^2.
pub const G_MPS2: f64 = 9.81;
/// Default air density, kg/m^3.
pub const RHO_DEFAULT: f64 = 1.20;
/// Default RK4 step in seconds: at most 0.2 mm range error on the bundled models and presets
/// (test `default_step_is_within_a_millimetre`, benchmark `flight`).
pub const DT_DEFAULT_S: f64 = 0.05;
/// A flight that has not landed after this long ends with an error.
pub const MAX_TIME_S: f64 = 60.0;
/// The smallest and largest RK4 step accepted, s (docs/bad-input.md): below 0.1 ms a flight is millions of
/// steps for nothing; above 0.2 s RK4 no longer follows the pitching of a javelin.
pub const DT_LIMITS_S: [f64; 2] = [1e-4, 0.2];
/// A flight whose CG speed passes this is unphysical (a javelin is thrown at about 30 m/s), m/s.
pub const MAX_SPEED_MPS: f64 = 200.0;
/// A flight whose pitch rate passes this is unphysical, deg/s.
pub const MAX_PITCH_RATE_DPS: f64 = 10_000.0;

mod contact;
mod error;
mod integrate;
mod record;
mod release;
mod rhs;
mod setup;
mod state;

pub(crate) use contact::{Contact, ContactSearch, landed_ahead};
pub(crate) use error::StepError;
pub use error::{BadRelease, BadSetting, FlightError, Unphysical};
pub(crate) use integrate::rk4_update;
pub use integrate::{propagate, simulate};
pub use record::{COLUMN_HELP, Col, Column, End, Flight, SAMPLE_COLUMNS, Sample, Summary};
pub use release::{Release, SpeedKind, Technique, speed_angle_relation};
pub use rhs::wrap_angle;
pub(crate) use rhs::{Air, Dynamics, Wrap};
pub use setup::{Environment, Settings, WindProfile, air_density};
pub use state::{State, initial_state, start, wrap_deg};
pub(crate) use state::{check_physical, end_heights, end_heights_at, lowest_end, maybe_unphysical};
