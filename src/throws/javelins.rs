//! The javelins a throws file names: one entry a javelin however the rows name it ([`same_javelin`]).

use super::read::Throw;
use super::rows::{BadRow, ThrowsError};
use crate::catalog::{Model, ModelError};
use std::collections::BTreeMap;

/// The javelins of the throws: each throw's key (its `javelin` column, or the default) to a model.
pub struct Javelins {
    /// Key to model, in order of first use: one entry for each javelin, under the first name it went by.
    pub models: Vec<(String, Model)>,
    /// The other names of the javelins in `models` (a path and a short name of one file, two spellings of
    /// one path): each with the index of its javelin. One javelin is flown and fitted as one, however named.
    pub aliases: Vec<(String, usize)>,
}

/// True when two models are one javelin: the same source, or the same tables for the same implement (a
/// bundled model and a copy of its file, one file by two paths).
pub fn same_javelin(a: &dyn crate::aero::AeroModel, b: &dyn crate::aero::AeroModel) -> bool {
    if a.source() == b.source() {
        return true;
    }
    match (a.tables(), b.tables()) {
        (Some(x), Some(y)) => x == y && a.javelin() == b.javelin() && a.reference() == b.reference(),
        _ => false,
    }
}

impl Javelins {
    /// Finds every javelin the throws name (`find` is the catalog lookup). A name that cannot be found is a
    /// bad row at each line that uses it.
    pub fn resolve(
        throws: &[Throw],
        default: &str,
        file: &str,
        find: &dyn Fn(&str) -> Result<Model, ModelError>,
    ) -> Result<Javelins, ThrowsError> {
        let (javelins, bad) = Javelins::resolve_all(throws, default, file, find);
        if bad.is_empty() { Ok(javelins) } else { Err(ThrowsError::of(bad)) }
    }

    /// As [`Javelins::resolve`] with `--skip-bad`: the throws whose javelin cannot be found are taken out of
    /// `throws` and returned as bad rows (each javelin is looked for once).
    pub(crate) fn resolve_skipping(
        throws: &mut Vec<Throw>,
        default: &str,
        file: &str,
        find: &dyn Fn(&str) -> Result<Model, ModelError>,
    ) -> (Javelins, Vec<BadRow>) {
        let (javelins, bad) = Javelins::resolve_all(throws, default, file, find);
        throws.retain(|t| !bad.iter().any(|b| b.line == t.line));
        (javelins, bad)
    }

    /// The javelins found, and a bad row for each throw whose javelin is not.
    fn resolve_all(
        throws: &[Throw],
        default: &str,
        file: &str,
        find: &dyn Fn(&str) -> Result<Model, ModelError>,
    ) -> (Javelins, Vec<BadRow>) {
        let mut models: Vec<(String, Model)> = Vec::new();
        let mut aliases: Vec<(String, usize)> = Vec::new();
        let mut failed: BTreeMap<String, String> = BTreeMap::new();
        let mut errors = Vec::new();
        for t in throws {
            let key = t.javelin.clone().unwrap_or_else(|| default.to_string());
            if models.iter().any(|(k, _)| *k == key) || aliases.iter().any(|(k, _)| *k == key) {
                continue;
            }
            let why = match failed.get(&key) {
                Some(why) => why.clone(),
                None => match find(&key) {
                    Ok(m) => {
                        match models.iter().position(|(_, o)| same_javelin(&**o, &*m)) {
                            Some(j) => aliases.push((key, j)),
                            None => models.push((key, m)),
                        }
                        continue;
                    }
                    Err(e) => {
                        let why = e.to_string();
                        failed.insert(key.clone(), why.clone());
                        why
                    }
                },
            };
            errors.push(BadRow {
                file: file.into(),
                line: t.line,
                column: t.javelin.is_some().then(|| "javelin".into()),
                kind: super::BadRowKind::Javelin { why, named: t.javelin.is_some() },
                hint: None,
            });
        }
        (Javelins { models, aliases }, errors)
    }

    /// The javelin a key names (its first name or another).
    pub fn by_key(&self, key: &str) -> Option<&Model> {
        self.index(key).map(|j| &self.models[j].1)
    }

    /// The index in `models` of the javelin a key names.
    pub(crate) fn index(&self, key: &str) -> Option<usize> {
        self.models
            .iter()
            .position(|(k, _)| k == key)
            .or_else(|| self.aliases.iter().find(|(k, _)| k == key).map(|&(_, j)| j))
    }

    /// The names each javelin went by when it had more than one: (its first name, the others).
    pub(crate) fn other_names(&self) -> Vec<(&str, Vec<&str>)> {
        self.models
            .iter()
            .enumerate()
            .filter_map(|(j, (k, _))| {
                let others: Vec<&str> = self.aliases.iter().filter(|a| a.1 == j).map(|a| a.0.as_str()).collect();
                (!others.is_empty()).then_some((k.as_str(), others))
            })
            .collect()
    }

    /// The index of the javelin `t` is flown with (its own, or `default`); `None` for a throw whose javelin
    /// was not resolved (one left out as a bad row), never silently the first javelin.
    pub(super) fn of(&self, t: &Throw, default: &str) -> Option<usize> {
        self.index(t.javelin.as_deref().unwrap_or(default))
    }
}
