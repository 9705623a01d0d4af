//! The reader: a throws file's text to its throws, row by row, every bad row named with its line and column
//! (the checks of one row are in `row`).

use super::row::{RawRow, check_row, has_decimal_comma};
use super::rows::{BadRow, BadRowKind, BadRowList, ReadHint, ThrowsError};
use super::{COLUMNS, MAX_THROWS, REQUIRED};
use crate::flight::{End, Release};
use serde::Serialize;

/// How to read the file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ReadOptions {
    /// The field separator (`,` by default; `;` as many spreadsheets write).
    pub delimiter: u8,
    /// Numbers are written with a decimal comma (`30,5`).
    pub decimal_comma: bool,
    /// Leave out bad rows (each still reported) instead of refusing the file.
    pub skip_bad: bool,
}

impl Default for ReadOptions {
    fn default() -> Self {
        ReadOptions { delimiter: b',', decimal_comma: false, skip_bad: false }
    }
}

/// One measured throw.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Throw {
    /// Line of the file (1 = the first line).
    pub line: usize,
    /// Who threw ("athlete" when the file does not say).
    pub athlete: String,
    /// YYYY-MM-DD, when given.
    pub date: Option<String>,
    /// The javelin's name or path, when the row gives one.
    pub javelin: Option<String>,
    /// The release: the speed is VK(0) as measured (`speed_kind` at release).
    pub release: Release,
    /// How far the CG was behind the foul line at release, m.
    pub behind_line_m: f64,
    /// The measured official distance, m.
    pub distance_m: f64,
    /// The landing as recorded.
    pub landing: Option<End>,
}

/// A file read: the good throws, and the rows left out with `skip_bad`.
#[derive(Debug, Clone, PartialEq)]
pub struct ThrowsFile {
    /// The throws, in file order.
    pub throws: Vec<Throw>,
    /// The bad rows skipped (none unless `skip_bad`): the first [`MAX_ROWS_SHOWN`](super::MAX_ROWS_SHOWN), and how
    /// many more.
    pub skipped: BadRowList,
}

/// Reads and checks a throws file. `file` names it in messages.
pub fn parse(text: &str, file: &str, opts: &ReadOptions) -> Result<ThrowsFile, ThrowsError> {
    let rd = Reader { file, opts };
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    // One record a line, so that every message has the line of the file: blank lines and `#` comments are
    // skipped (a quoted field cannot run over two lines in a throws file).
    let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty() && !l.starts_with('#'));
    let (header_line, headers) = rd.header(lines.next())?;
    let mut throws = Vec::new();
    let mut bad_rows = BadRowList::default();
    for (i, l) in lines {
        match rd.row(i + 1, l, &headers) {
            Ok(Some(t)) => throws.push(t),
            Ok(None) => {}
            Err(bad) => bad.into_iter().for_each(|b| bad_rows.push(b)),
        }
    }
    if throws.len() > MAX_THROWS {
        return Err(rd.whole(header_line, BadRowKind::TooManyThrows(throws.len())));
    }
    if !bad_rows.is_empty() && !opts.skip_bad {
        return Err(ThrowsError(bad_rows));
    }
    if throws.is_empty() {
        let kind = BadRowKind::NothingToFly { every_row_bad: !bad_rows.is_empty() };
        let mut all = bad_rows;
        // The whole file's word is said even when the list is full.
        all.rows.push(rd.bad(header_line, None, kind));
        return Err(ThrowsError(all));
    }
    Ok(ThrowsFile { throws, skipped: bad_rows })
}

/// Reading one throws file: its name for messages and how it is read.
struct Reader<'a> {
    file: &'a str,
    opts: &'a ReadOptions,
}

impl Reader<'_> {
    /// A bad row at `line`.
    fn bad(&self, line: usize, column: Option<&str>, kind: BadRowKind) -> BadRow {
        BadRow { file: self.file.to_string(), line, column: column.map(str::to_string), kind, hint: None }
    }

    /// The whole file refused for one reason.
    fn whole(&self, line: usize, kind: BadRowKind) -> ThrowsError {
        ThrowsError::one(self.bad(line, None, kind))
    }

    /// One line as a CSV record. A line without quotes is its fields between delimiters, trimmed (what the
    /// CSV reader would give, without building one a line: 100 000 throws are read in well under a second);
    /// a line with quotes goes through the CSV reader.
    fn split(&self, l: &str) -> Result<csv::StringRecord, csv::Error> {
        if !l.contains('"') {
            return Ok(l.split(char::from(self.opts.delimiter)).map(str::trim).collect());
        }
        let mut r = csv::ReaderBuilder::new()
            .delimiter(self.opts.delimiter)
            .trim(csv::Trim::All)
            .flexible(true)
            .has_headers(false)
            .from_reader(l.as_bytes());
        let mut record = csv::StringRecord::new();
        r.read_record(&mut record)?;
        Ok(record)
    }

    /// The header row (the first line that is not blank or a comment), checked: its line and the names.
    fn header(&self, first: Option<(usize, &str)>) -> Result<(usize, csv::StringRecord), ThrowsError> {
        let (line, headers) = match first {
            None => (1, csv::StringRecord::new()),
            Some((i, l)) => match self.split(l) {
                Ok(h) => (i + 1, h),
                Err(e) => return Err(self.whole(i + 1, BadRowKind::HeaderUnreadable(e.to_string()))),
            },
        };
        if headers.is_empty() || headers.iter().all(str::is_empty) {
            return Err(self.whole(1, BadRowKind::Empty));
        }
        if self.opts.delimiter == b',' && headers.len() == 1 && headers[0].contains(';') {
            let kind = BadRowKind::HeaderSemicolons(headers[0].to_string());
            let row = BadRow { hint: Some(ReadHint::Semicolons), ..self.bad(line, None, kind) };
            return Err(ThrowsError::one(row));
        }
        let errors = self.header_problems(line, &headers);
        if errors.is_empty() { Ok((line, headers)) } else { Err(ThrowsError::of(errors)) }
    }

    /// Unknown, repeated and missing columns of the header.
    fn header_problems(&self, line: usize, headers: &csv::StringRecord) -> Vec<BadRow> {
        let mut errors = Vec::new();
        for (i, h) in headers.iter().enumerate() {
            if !COLUMNS.contains(&h) {
                errors.push(self.bad(line, Some(h), BadRowKind::UnknownColumn(h.to_string())));
            } else if headers.iter().take(i).any(|g| g == h) {
                errors.push(self.bad(line, Some(h), BadRowKind::ColumnTwice));
            }
        }
        for r in REQUIRED {
            if !headers.iter().any(|h| h == r) {
                errors.push(self.bad(line, Some(r), BadRowKind::ColumnMissing));
            }
        }
        if !headers.iter().any(|h| h == "attack_deg" || h == "attitude_deg") {
            errors.push(self.bad(line, Some("attack_deg"), BadRowKind::NoAttackColumn));
        }
        errors
    }

    /// One data row: the throw, nothing for a row of empty fields, or its problems.
    fn row(&self, line: usize, l: &str, headers: &csv::StringRecord) -> Result<Option<Throw>, Vec<BadRow>> {
        // A quote opened and not closed on its line swallows the fields after it: say so, with the column.
        if l.matches('"').count() % 2 == 1 {
            let before = l[..l.find('"').unwrap_or(0)].matches(char::from(self.opts.delimiter)).count();
            return Err(vec![self.bad(line, headers.get(before), BadRowKind::UnclosedQuote)]);
        }
        let record = self.split(l).map_err(|e| vec![self.bad(line, None, BadRowKind::NotCsv(e.to_string()))])?;
        if record.iter().all(str::is_empty) {
            return Ok(None);
        }
        if record.len() != headers.len() {
            let sep = char::from(self.opts.delimiter);
            let decimal_commas = sep == ',' && record.iter().any(|f| f.chars().all(|c| c.is_ascii_digit() || c == '-'));
            let split = decimal_commas && record.len() > headers.len();
            let kind = BadRowKind::FieldCount { found: record.len(), expected: headers.len(), decimal_commas: split };
            let row = self.bad(line, None, kind);
            return Err(vec![BadRow { hint: split.then_some(ReadHint::Semicolons), ..row }]);
        }
        let raw: RawRow = record
            .deserialize(Some(headers))
            .map_err(|e| vec![self.bad(line, None, BadRowKind::Unreadable(e.to_string()))])?;
        check_row(&raw, line, self.opts).map(Some).map_err(|problems| {
            let commas = !self.opts.decimal_comma && record.iter().any(has_decimal_comma);
            let hint = commas.then_some(ReadHint::DecimalComma);
            problems.into_iter().map(|(c, m)| BadRow { hint, ..self.bad(line, Some(c), m) }).collect()
        })
    }
}
