//! A throws file read, flown and summed up for the screens, as the command line would with its bad rows
//! skipped.

use super::analyse::{BadRows, analyse};
use super::javelins::Javelins;
use super::read::{ReadOptions, Throw, parse};
use super::report::{ModelReport, Report, ThrowResult};
use super::rows::{BadRowList, ReadHint, ThrowsError};
use crate::catalog::{Model, ModelError};

/// A throws file read, flown and summed up, for the screens.
pub struct Loaded {
    /// The file as named by the user.
    pub path: String,
    /// The throws flown (bad rows left out).
    pub throws: Vec<Throw>,
    /// Their javelins.
    pub javelins: Javelins,
    /// The javelin of rows without one.
    pub default_model: String,
    /// The report.
    pub report: Report,
    /// What was left out or guessed while reading, for the message line.
    pub notes: Vec<String>,
}

impl Loaded {
    /// Reads `text` (`file` names it) and analyses it as the command line would with `--skip-bad`: bad rows
    /// are left out and named in `notes`. A file separated by semicolons is read again as such, with decimal
    /// commas, and the notes say so. `find` is the catalog lookup.
    pub fn from_text(
        text: &str,
        file: &str,
        default_model: &str,
        find: &dyn Fn(&str) -> Result<Model, ModelError>,
    ) -> Result<Loaded, ThrowsError> {
        Loaded::from_text_with(text, file, default_model, find, &|_| {})
    }

    /// [`Loaded::from_text`], telling `stage` what it is doing (an athlete's optimum, a javelin's fit).
    pub(crate) fn from_text_with(
        text: &str,
        file: &str,
        default_model: &str,
        find: &dyn Fn(&str) -> Result<Model, ModelError>,
        stage: &(dyn Fn(&str) + Sync),
    ) -> Result<Loaded, ThrowsError> {
        let mut opts = ReadOptions { skip_bad: true, ..ReadOptions::default() };
        let mut notes: BadRowList<String> = BadRowList::default();
        let parsed = match parse(text, file, &opts) {
            Err(e) if e.0.rows.len() == 1 && e.0.rows[0].hint == Some(ReadHint::Semicolons) => {
                opts = ReadOptions { delimiter: b';', decimal_comma: true, skip_bad: true };
                notes.push("read as separated by semicolons with decimal commas".to_string());
                parse(text, file, &opts)
            }
            other => other,
        }?;
        parsed.skipped.rows.iter().for_each(|b| notes.push(format!("skipped {b}")));
        notes.more += parsed.skipped.more;
        let mut list = parsed.throws;
        let (javelins, bad) = Javelins::resolve_skipping(&mut list, default_model, file, find);
        if list.is_empty() {
            return Err(ThrowsError::of(bad));
        }
        bad.iter().for_each(|b| notes.push(format!("skipped {b}")));
        stage(&format!("flying {} throws", list.len()));
        let report = analyse(&list, &javelins, default_model, file, BadRows::Skip, stage)?;
        report.skipped.iter().for_each(|b| notes.push(format!("skipped {b}")));
        // The first rows skipped, then how many more: a file of bad rows never floods the screen.
        let BadRowList { rows: mut notes, more } = notes;
        if more > 0 {
            notes.push(format!("and {more} more (the first {} are shown)", notes.len()));
        }
        Ok(Loaded {
            path: file.to_string(),
            throws: list,
            javelins,
            default_model: default_model.to_string(),
            report,
            notes,
        })
    }

    /// The throws of one athlete that were flown, with their results, in file order. (The screen asks every
    /// frame: the results are in file order, so each is found by a binary search on its line.)
    pub fn of_athlete(&self, athlete: &str) -> Vec<(&Throw, &ThrowResult)> {
        let results = &self.report.throws;
        self.throws
            .iter()
            .filter(|t| t.athlete == athlete)
            .filter_map(|t| results.binary_search_by_key(&t.line, |r| r.line).ok().map(|k| (t, &results[k])))
            .collect()
    }

    /// The javelin a throw was flown with.
    pub(crate) fn model_of(&self, t: &Throw) -> Option<&Model> {
        self.javelins.of(t, &self.default_model).map(|k| &self.javelins.models[k].1)
    }

    /// The report of the javelin named `name`.
    pub(crate) fn model_report(&self, name: &str) -> Option<&ModelReport> {
        self.report.models.iter().find(|m| m.javelin == name)
    }
}
