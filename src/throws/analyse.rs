//! The throws flown, each javelin's as one batch, compared with their measured distances and summed up by
//! athlete and by javelin.

use super::MIN_THROWS_FOR_FIT;
use super::athletes::athlete_reports;
use super::fit::{FitFailure, fit_lift_drag};
use super::javelins::Javelins;
use super::read::Throw;
use super::report::{ModelReport, Report, ThrowResult};
use super::rows::{BadRow, ThrowsError};
use crate::batch;
use crate::flight::{End, Environment, FlightError, Release, Settings};

/// What to do with a throw whose flight fails.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BadRows {
    /// Refuse the file, naming every bad row.
    Refuse,
    /// Leave the row out and say so.
    Skip,
}

/// The throws that fly, with their landings (first contact and range).
pub(super) type Flown<'a> = Vec<(&'a Throw, (f64, End))>;

/// Flies every throw, each javelin's as one batch: the throws that fly, and a bad row for each that does not
/// (refused, unless `BadRows::Skip`, and an error when none flies).
pub(super) fn flown_throws<'a>(
    throws: &'a [Throw],
    javelins: &Javelins,
    default: &str,
    file: &str,
    bad: BadRows,
    env: &Environment,
) -> Result<(Flown<'a>, Vec<BadRow>), ThrowsError> {
    let mut results: Vec<Option<(f64, End)>> = vec![None; throws.len()];
    let mut errors = Vec::new();
    for (j, (_, model)) in javelins.models.iter().enumerate() {
        let idx: Vec<usize> = (0..throws.len()).filter(|&i| javelins.of(&throws[i], default) == Some(j)).collect();
        let releases: Vec<Release> = idx.iter().map(|&i| throws[i].release).collect();
        for (&i, r) in idx.iter().zip(batch::fly_many_par(&**model, &releases, env, &Settings::summary_only())) {
            match r {
                Ok(l) => results[i] = Some((l.range_m, l.first_contact)),
                Err(e) => errors.push(BadRow {
                    file: file.into(),
                    line: throws[i].line,
                    column: matches!(e, FlightError::BelowGround { .. }).then(|| "height_m".into()),
                    kind: super::BadRowKind::Flight(e),
                    hint: None,
                }),
            }
        }
    }
    if !errors.is_empty() && bad == BadRows::Refuse {
        return Err(ThrowsError::of(errors));
    }
    let flown: Flown<'a> = throws.iter().zip(&results).filter_map(|(t, r)| r.map(|r| (t, r))).collect();
    if flown.is_empty() {
        return Err(ThrowsError::of(errors));
    }
    Ok((flown, errors))
}

/// Flies every throw and sums up. `default` is the javelin for rows without one. Throws whose flight
/// fails are bad rows: refused, or left out with `BadRows::Skip` (in `Report::skipped`).
pub fn analyse(
    throws: &[Throw],
    javelins: &Javelins,
    default: &str,
    file: &str,
    bad: BadRows,
    progress: &(dyn Fn(&str) + Sync),
) -> Result<Report, ThrowsError> {
    let env = Environment::default();
    let mut flights = throws.len();
    let (flown, errors) = flown_throws(throws, javelins, default, file, bad, &env)?;
    let name_of = |t: &Throw| {
        javelins.of(t, default).map_or_else(
            || t.javelin.clone().unwrap_or_else(|| default.to_string()),
            |k| javelins.models[k].1.javelin().name.clone(),
        )
    };
    let throw_results: Vec<ThrowResult> = flown
        .iter()
        .map(|(t, (range, end))| {
            let simulated = range - t.behind_line_m;
            ThrowResult {
                line: t.line,
                athlete: t.athlete.clone(),
                javelin: name_of(t),
                measured_m: t.distance_m,
                simulated_m: simulated,
                residual_m: t.distance_m - simulated,
                first_contact: *end,
                landing_recorded: t.landing,
            }
        })
        .collect();

    let (athlete_reports, used) = athlete_reports(&flown, javelins, default, &env, progress);
    flights += used;

    // By javelin, with the fit.
    let mut model_reports = Vec::new();
    for (j, (key, model)) in javelins.models.iter().enumerate() {
        let own: Vec<(&Throw, f64)> = flown
            .iter()
            .zip(&throw_results)
            .filter(|((t, _), _)| javelins.of(t, default) == Some(j))
            .map(|((t, _), r)| (*t, r.residual_m))
            .collect();
        if own.is_empty() {
            continue;
        }
        progress(&format!(
            "javelin {} of {}: the fit of {} to its {} throws",
            j + 1,
            javelins.models.len(),
            model.javelin().name,
            own.len()
        ));
        let residuals: Vec<f64> = own.iter().map(|o| o.1).collect();
        let n = residuals.len() as f64;
        let rms = (residuals.iter().map(|r| r * r).sum::<f64>() / n).sqrt();
        let max = residuals.iter().copied().fold(0.0_f64, |m, r| if r.abs() > m.abs() { r } else { m });
        let throws_of: Vec<&Throw> = own.iter().map(|o| o.0).collect();
        let (fit, note, used) = if own.len() < MIN_THROWS_FOR_FIT {
            (None, Some(format!("{} throw(s): the fit needs {MIN_THROWS_FOR_FIT} or more", own.len())), 0)
        } else {
            match fit_lift_drag(&**model, &throws_of, &env) {
                Ok((f, used)) => (Some(f), None, used),
                Err(FitFailure { why, flights: used }) => (None, Some(why.to_string()), used),
            }
        };
        flights += used;
        model_reports.push(ModelReport {
            javelin: model.javelin().name.clone(),
            throws: own.len(),
            residual_mean_m: residuals.iter().sum::<f64>() / n,
            residual_rms_m: rms,
            residual_max_m: max,
            fit,
            note,
            key: key.clone(),
        });
    }
    Ok(Report { throws: throw_results, athletes: athlete_reports, models: model_reports, skipped: errors, flights })
}
