//! Gait file readers: CSV with names and units in the header, and OpenSim `.mot`/`.sto`.
//! Malformed input is rejected with one sentence naming the file, the line and the column.

pub mod csv;
pub mod opensim;

use crate::gait::trial::TimeWindow;
use std::fmt;

/// A malformed gait file: where and what.
#[derive(Debug, Clone, PartialEq)]
pub struct ReadError {
    /// The file.
    pub file: String,
    /// 1-based line, if the fault has one.
    pub line: Option<usize>,
    /// The column's name, if the fault has one.
    pub column: Option<String>,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for ReadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file)?;
        if let Some(line) = self.line {
            write!(f, ", line {line}")?;
        }
        if let Some(column) = &self.column {
            write!(f, ", column `{column}`")?;
        }
        write!(f, ": {}", self.message)
    }
}

impl std::error::Error for ReadError {}

/// A table of numbers read from a file: column names (and units) and rows.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// The file it came from.
    pub file: String,
    /// Column names as written (without units).
    pub names: Vec<String>,
    /// Units in brackets after the names ("" where none).
    pub units: Vec<String>,
    /// The rows (each as long as `names`).
    pub rows: Vec<Vec<f64>>,
    /// Line number of each row in the file.
    pub lines: Vec<usize>,
}

impl Table {
    /// An error at `line` and `column` of this table's file.
    pub fn error(&self, line: Option<usize>, column: Option<&str>, message: impl Into<String>) -> ReadError {
        ReadError {
            file: self.file.clone(),
            line,
            column: column.map(str::to_string),
            message: message.into(),
        }
    }

    /// Index of the column `name` (else of the one column whose name differs from it in case
    /// alone, such as `Time`), or an error naming it, the three closest names of the file and
    /// at most ten others.
    pub fn column(&self, name: &str) -> Result<usize, ReadError> {
        let in_case_alone = || {
            let mut alike = self
                .names
                .iter()
                .enumerate()
                .filter(|(_, n)| n.eq_ignore_ascii_case(name));
            match (alike.next(), alike.next()) {
                (Some((k, _)), None) => Some(k),
                _ => None,
            }
        };
        let found = self.names.iter().position(|n| n == name).or_else(in_case_alone);
        found.ok_or_else(|| {
            self.error(
                Some(self.header_line()),
                Some(name),
                format!("the column is missing; {}", closest_names(name, &self.names)),
            )
        })
    }

    /// First and last time of the data, s (column `k` is the time, already checked).
    pub fn time_range(&self, k: usize) -> (f64, f64) {
        (self.rows[0][k], self.rows[self.rows.len() - 1][k])
    }

    /// Mean interval between samples of the time column `k`, s.
    pub fn sample_interval(&self, k: usize) -> f64 {
        let (a, b) = self.time_range(k);
        (b - a) / (self.rows.len() - 1) as f64
    }

    /// An error when column `k`, times `scale` (to rad), reaches beyond pi anywhere: degrees
    /// read as radians, `header` saying what the file's header claims.
    pub fn check_radians(&self, k: usize, scale: f64, header: &str) -> Result<(), ReadError> {
        let Some((row, value)) = self
            .rows
            .iter()
            .enumerate()
            .map(|(i, r)| (i, r[k] * scale))
            .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
        else {
            return Ok(());
        };
        if value.abs() > std::f64::consts::PI {
            return Err(self.error(
                Some(self.lines[row]),
                Some(&self.names[k]),
                format!("the hip angle reaches {value:.3} rad, beyond pi: the values look like degrees, but {header}"),
            ));
        }
        Ok(())
    }

    /// Line of the header (the line before the first data row).
    pub fn header_line(&self) -> usize {
        self.lines.first().map_or(1, |l| l - 1)
    }

    /// The values of column `k`.
    pub fn values(&self, k: usize) -> Vec<f64> {
        self.rows.iter().map(|r| r[k]).collect()
    }

    /// Checks that column `k` (the time) increases strictly, and that there are two rows.
    pub fn check_time(&self, k: usize) -> Result<(), ReadError> {
        if self.rows.len() < 2 {
            return Err(self.error(None, None, "the file needs at least two rows of data"));
        }
        for (w, line) in self.rows.windows(2).zip(&self.lines[1..]) {
            if w[1][k] <= w[0][k] {
                return Err(self.error(
                    Some(*line),
                    Some(&self.names[k]),
                    format!("time {} does not increase after {}", w[1][k], w[0][k]),
                ));
            }
        }
        Ok(())
    }
}

/// "the closest names are A, B, C" and at most ten other names of `names`, for a message about
/// the missing column `name`.
pub fn closest_names(name: &str, names: &[String]) -> String {
    let mut scored: Vec<(usize, &str)> = names
        .iter()
        .map(|n| (crate::params::edit_distance(name, n), n.as_str()))
        .collect();
    scored.sort();
    let close: Vec<&str> = scored.iter().take(3).map(|(_, n)| *n).collect();
    let others: Vec<&str> = names
        .iter()
        .map(String::as_str)
        .filter(|n| !close.contains(n))
        .collect();
    let mut text = format!("the closest names in the file are {}", close.join(", "));
    if !others.is_empty() {
        let shown = others.len().min(10);
        text += &format!("; it also has {}", others[..shown].join(", "));
        if others.len() > shown {
            text += &format!(" and {} more", others.len() - shown);
        }
    }
    text
}

/// Checks a time window `(from, to)` (either end `None`: the data's) against the time range
/// of each file `(name, (first, last))`: the window must lie inside every one (to 1e-9 s).
pub fn check_window(window: TimeWindow, files: &[(&str, (f64, f64))]) -> Result<(), ReadError> {
    let (from, to) = window;
    if let (Some(a), Some(b)) = (from, to) {
        if b <= a {
            return Err(ReadError {
                file: files[0].0.into(),
                line: None,
                column: None,
                message: format!("the window `--from {a} --to {b}` is empty: `--to` must be later than `--from`"),
            });
        }
    }
    for (file, (first, last)) in files {
        let outside = from.is_some_and(|a| a < first - 1e-9 || a > last + 1e-9)
            || to.is_some_and(|b| b > last + 1e-9 || b < first - 1e-9);
        if outside {
            let ranges: Vec<String> = files
                .iter()
                .map(|(f, (a, b))| format!("{f} covers {a} to {b} s"))
                .collect();
            let asked = match (from, to) {
                (Some(a), Some(b)) => format!("`--from {a} --to {b}`"),
                (Some(a), None) => format!("`--from {a}`"),
                (None, Some(b)) => format!("`--to {b}`"),
                (None, None) => unreachable!("an empty window is inside every file"),
            };
            return Err(ReadError {
                file: (*file).into(),
                line: None,
                column: None,
                message: format!("the window {asked} lies outside its data ({})", ranges.join("; ")),
            });
        }
    }
    Ok(())
}

/// Splits `name[unit]` into its name and unit.
pub fn name_and_unit(header: &str) -> (String, String) {
    let header = header.trim();
    match header.split_once('[') {
        Some((name, rest)) => (name.trim().to_string(), rest.trim_end_matches(']').trim().to_string()),
        None => (header.to_string(), String::new()),
    }
}

/// Parses the data rows of `lines` (1-based numbers from `first_line`), cells split by
/// `split`; every cell must be a finite number.
pub fn parse_rows<'a>(
    file: &str,
    names: &[String],
    lines: impl Iterator<Item = (usize, &'a str)>,
    split: impl Fn(&'a str) -> Vec<&'a str>,
) -> Result<(Vec<Vec<f64>>, Vec<usize>), ReadError> {
    let (mut rows, mut numbers) = (Vec::new(), Vec::new());
    for (line_no, line) in lines {
        if line.trim().is_empty() {
            continue;
        }
        let cells = split(line);
        if cells.len() != names.len() {
            return Err(ReadError {
                file: file.into(),
                line: Some(line_no),
                column: None,
                message: format!(
                    "the row has {} cells but the header names {} columns",
                    cells.len(),
                    names.len()
                ),
            });
        }
        let mut row = Vec::with_capacity(cells.len());
        for (cell, name) in cells.iter().zip(names) {
            let value = cell.trim().parse::<f64>().ok().filter(|v| v.is_finite());
            match value {
                Some(v) => row.push(v),
                None => {
                    return Err(ReadError {
                        file: file.into(),
                        line: Some(line_no),
                        column: Some(name.clone()),
                        message: format!("`{}` is not a finite number", cell.trim()),
                    })
                }
            }
        }
        rows.push(row);
        numbers.push(line_no);
    }
    Ok((rows, numbers))
}

/// `text` without the byte-order mark (U+FEFF) that spreadsheet programs write at the start of
/// a UTF-8 file ("CSV UTF-8"): it is no part of the first column's name.
pub fn without_byte_order_mark(text: &str) -> &str {
    text.strip_prefix('\u{feff}').unwrap_or(text)
}

/// Reads a whole file as UTF-8 text, with the file named in the error; a leading byte-order
/// mark is dropped.
pub fn read_text(path: &str) -> Result<String, ReadError> {
    let bytes = std::fs::read(path).map_err(|e| ReadError {
        file: path.into(),
        line: None,
        column: None,
        message: format!("cannot be read: {e}"),
    })?;
    let text = std::str::from_utf8(&bytes).map_err(|e| ReadError {
        file: path.into(),
        line: None,
        column: None,
        message: format!("is not UTF-8 text ({e})"),
    })?;
    let text = without_byte_order_mark(text);
    if text.trim().is_empty() {
        return Err(ReadError {
            file: path.into(),
            line: None,
            column: None,
            message: "the file is empty".into(),
        });
    }
    Ok(text.to_string())
}
