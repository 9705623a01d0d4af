//! A track as the screens show it: read, fitted and flown ([`Shown`]), or why not ([`LoadError`]).

use super::{Fitted, Geometry, Track, TrackError, fit};
use std::fmt;

/// A track read, fitted and flown, as the screens show it.
#[derive(Debug, Clone)]
pub struct Shown {
    /// The file's name (without its folder).
    pub name: String,
    /// What was read ("CSV in metres", ...).
    pub kind: String,
    /// The javelin's name.
    pub javelin: String,
    /// The release fitted.
    pub fitted: Fitted,
    /// The flight from it, still air.
    pub flight: Result<crate::flight::Flight, crate::flight::FlightError>,
}

impl Shown {
    /// Fits `track` for `model` and flies the release found.
    pub(crate) fn of(track: &Track, model: &dyn crate::aero::AeroModel, name: &str) -> Result<Shown, TrackError> {
        let fitted = fit(track, Geometry::of(model.javelin()), None)?;
        let settings = crate::flight::Settings::default();
        let env = crate::flight::Environment::default();
        let flight = crate::flight::simulate(model, &fitted.flight_release(), &env, &settings);
        let javelin = model.javelin().name.clone();
        Ok(Shown { name: name.to_string(), kind: track.kind.clone(), javelin, fitted, flight })
    }
}

/// Why a track file was not shown.
#[derive(Debug, Clone, PartialEq)]
pub enum LoadError {
    /// The file could not be read.
    File(crate::files::FileError),
    /// The track is bad.
    Track(TrackError),
}

impl fmt::Display for LoadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LoadError::File(e) => write!(f, "{e}"),
            LoadError::Track(e) => write!(f, "{e}"),
        }
    }
}
