//! The release and the air as the shared flags give them ([`ReleaseArgs`]): checked against the limits of
//! docs/bad-input.md, each refusal a [`FlagProblem`] worded once.

use super::CliError;
use super::args::ReleaseArgs;
use crate::catalog::{self, Model};
use crate::flight::{self, Environment, Release, Settings, WindProfile};
use crate::inputs;
use clap::Parser;

/// A value of the shared release and air flags that cannot be used (exit 1, docs/bad-input.md).
#[derive(Debug, Clone, PartialEq)]
pub enum FlagProblem {
    /// `--rho` outside [`RHO_LIMITS`].
    Rho(f64),
    /// A weather flag outside its plausible range.
    Weather {
        /// The flag, without its dashes (`temperature`).
        flag: &'static str,
        /// The value given.
        value: f64,
        /// The range.
        range: [f64; 2],
        /// The unit.
        unit: &'static str,
    },
    /// Weather flags that give an air density outside [`RHO_LIMITS`].
    Density {
        /// Temperature, deg C.
        temperature: f64,
        /// Pressure, hPa.
        pressure: f64,
        /// Altitude, m.
        altitude: f64,
        /// The density they give, kg/m^3.
        rho: f64,
    },
    /// `--wind-exponent` outside 0 to 1.
    WindExponent(f64),
    /// `--dt` outside [`flight::DT_LIMITS_S`].
    Dt(f64),
}

impl std::fmt::Display for FlagProblem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        use crate::text::num;
        let [lo, hi] = RHO_LIMITS;
        match *self {
            FlagProblem::Rho(r) => {
                write!(f, "--rho {} kg/m^3 is outside {lo} to {hi} kg/m^3 (sea level is about 1.2)", num(r))
            }
            FlagProblem::Weather { flag, value, range: [a, b], unit } => {
                write!(f, "--{flag} {} {unit} is outside {a} to {b} {unit}", num(value))
            }
            FlagProblem::Density { temperature: t, pressure: p, altitude: a, rho } => write!(
                f,
                "--temperature {t}, --pressure {p} and --altitude {a} give an air density of {rho:.3} kg/m^3, outside \
                    {lo} to {hi}"
            ),
            FlagProblem::WindExponent(a) => {
                write!(f, "--wind-exponent {a} is not usable: expected 0 to 1 (about 0.14 in the open)")
            }
            FlagProblem::Dt(dt) => {
                let [lo, hi] = flight::DT_LIMITS_S;
                write!(f, "--dt {} s is outside {lo} to {hi} s", num(dt))
            }
        }
    }
}

impl std::error::Error for FlagProblem {}

/// Checks one weather flag against its plausible range.
fn weather_flag(
    flag: &'static str,
    v: Option<f64>,
    default: f64,
    range: [f64; 2],
    unit: &'static str,
) -> Result<f64, FlagProblem> {
    match v {
        None => Ok(default),
        Some(x) if x.is_finite() && (range[0]..=range[1]).contains(&x) => Ok(x),
        Some(value) => Err(FlagProblem::Weather { flag, value, range, unit }),
    }
}

impl ReleaseArgs {
    /// The flags' values when none is given.
    pub fn defaults() -> ReleaseArgs {
        #[derive(Parser)]
        struct Only {
            #[command(flatten)]
            release: ReleaseArgs,
        }
        Only::parse_from(["javelin"]).release
    }

    /// The release these flags describe.
    pub fn release(&self) -> Release {
        Release {
            speed_mps: self.speed,
            speed_kind: if self.fixed_speed { flight::SpeedKind::AtRelease } else { flight::SpeedKind::Nominal },
            angle_deg: self.angle,
            attack_deg: self.attack,
            pitch_rate_dps: self.pitch_rate,
            height_m: self.height,
            wind_mps: self.wind,
        }
    }

    /// The air, checked: each weather flag against its own range, then the density they give against
    /// [`RHO_LIMITS`] (docs/bad-input.md).
    pub fn environment(&self) -> Result<Environment, FlagProblem> {
        let [lo, hi] = RHO_LIMITS;
        let rho = match self.rho {
            Some(r) => {
                if !(r.is_finite() && (lo..=hi).contains(&r)) {
                    return Err(FlagProblem::Rho(r));
                }
                r
            }
            None if self.temperature.is_some() || self.pressure.is_some() || self.altitude.is_some() => {
                let t = weather_flag("temperature", self.temperature, 20.0, [-50.0, 60.0], "deg C")?;
                let p = weather_flag("pressure", self.pressure, 1013.25, [850.0, 1100.0], "hPa")?;
                let a = weather_flag("altitude", self.altitude, 0.0, [-500.0, 5000.0], "m")?;
                let rho = flight::air_density(t, p, a);
                if !(rho.is_finite() && (lo..=hi).contains(&rho)) {
                    return Err(FlagProblem::Density { temperature: t, pressure: p, altitude: a, rho });
                }
                rho
            }
            None => flight::RHO_DEFAULT,
        };
        let wind_profile = match self.wind_exponent {
            None => WindProfile::Uniform,
            Some(a) if a.is_finite() && (0.0..=1.0).contains(&a) => WindProfile::PowerLaw { exponent: a },
            Some(a) => return Err(FlagProblem::WindExponent(a)),
        };
        Ok(Environment { rho_kgm3: rho, wind_profile, ..Environment::default() })
    }

    /// The model, the release (checked against the hard limits; cautions printed) and the air.
    pub fn resolve(&self) -> Result<(Model, Release, Environment), CliError> {
        let model = catalog::find(&self.model)?;
        if let Some(user) = catalog::shadowing(&self.model) {
            eprintln!(
                "note: '{}' is {}, a file of the bundled model's name (it is used instead)",
                self.model,
                user.display()
            );
        }
        let release = self.release();
        match inputs::check_release(&release) {
            Ok(cautions) => {
                for c in cautions {
                    eprintln!("caution: {c}");
                }
            }
            Err(refusals) => return Err(CliError::Refused(refusals)),
        }
        Ok((model, release, self.environment()?))
    }

    /// The integration settings: `--dt` checked against [`flight::DT_LIMITS_S`].
    pub(super) fn settings(&self) -> Result<Settings, FlagProblem> {
        let s = Settings { dt_s: self.dt.unwrap_or(flight::DT_DEFAULT_S), ..Settings::default() };
        s.check().map_err(|_| FlagProblem::Dt(s.dt_s))?;
        Ok(s)
    }

    /// Refuses `--dt` where it does not apply (docs/bad-input.md: refused, not ignored): a usage error.
    pub(super) fn no_dt(&self, command: &'static str) -> Result<(), CliError> {
        match self.dt {
            Some(_) => Err(super::UsageError::DtNotFly(command).into()),
            None => Ok(()),
        }
    }
}

/// The air densities accepted, kg/m^3 (docs/bad-input.md).
pub const RHO_LIMITS: [f64; 2] = [0.5, 1.6];
