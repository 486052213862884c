//! The CSV gait format: a header of names with units, e.g.
//! `time[s],hip_force_x[N],hip_force_y[N],hip_force_z[N],hip_flexion[deg],hip_adduction[deg],hip_rotation[deg]`
//! (forces in N or %BW, angles in deg or rad, time in s or ms), one row per sample.
//!
//! Read by hand rather than with the `csv` crate: the format has no embedded separators
//! (numbers and `name[unit]` headers only), and the reader's job is the messages, which name
//! the file, the 1-based line of the text (comment and blank lines counted) and the column for
//! every fault; the whole reader is [`parse_table`] and [`super::parse_rows`]. A cell in double
//! quotes, as R's `write.csv` writes every name, is read without them.

use super::{name_and_unit, parse_rows, read_text, ReadError, Table};
use crate::gait::spline::Spline;
use crate::gait::tabulated::TabulatedGait;
use crate::gait::trial::TimeWindow;
use crate::gait::LoadSpec;

/// The six signal columns, in order.
pub const SIGNALS: [&str; 6] = [
    "hip_force_x",
    "hip_force_y",
    "hip_force_z",
    "hip_flexion",
    "hip_adduction",
    "hip_rotation",
];

/// Parses CSV text (the file name is for messages).
pub fn parse_table(file: &str, text: &str) -> Result<Table, ReadError> {
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l))
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let (header_line, header) = lines.next().ok_or_else(|| ReadError {
        file: file.into(),
        line: None,
        column: None,
        message: "the file is empty".into(),
    })?;
    if !header.contains(',') {
        if let Some(separator) = [(';', "`;`"), ('\t', "tabs")].iter().find(|(c, _)| header.contains(*c)) {
            return Err(ReadError {
                file: file.into(),
                line: Some(header_line),
                column: None,
                message: format!(
                    "the columns are separated by {}, not by commas: save the table as comma-separated \
                     values with a point as the decimal mark",
                    separator.1
                ),
            });
        }
    }
    let (names, mut units): (Vec<String>, Vec<String>) = cells(header).map(name_and_unit).unzip();
    let mut lines = lines.peekable();
    if units.iter().all(String::is_empty) {
        // A header of bare names over a row of units (as motion-capture exports write them).
        if let Some(&(_, next)) = lines.peek() {
            let row: Vec<&str> = cells(next).collect();
            if row.len() == names.len() && row.iter().all(|c| !c.is_empty() && c.parse::<f64>().is_err()) {
                units = row
                    .iter()
                    .map(|u| u.trim_start_matches('[').trim_end_matches(']').trim().to_string())
                    .collect();
                lines.next();
            }
        }
    }
    let (rows, row_lines) = parse_rows(file, &names, lines, |l| cells(l).collect())?;
    if rows.is_empty() {
        return Err(ReadError {
            file: file.into(),
            line: Some(header_line),
            column: None,
            message: "the file has a header but no data rows".into(),
        });
    }
    Ok(Table {
        file: file.into(),
        names,
        units,
        rows,
        lines: row_lines,
    })
}

/// A line's cells: split at commas, a comma at the end of the line (as spreadsheets and
/// MATLAB's writers leave it) ending the last cell rather than opening an empty one, and a
/// cell's surrounding double quotes taken off.
fn cells(line: &str) -> impl Iterator<Item = &str> {
    let line = line.trim_end();
    line.strip_suffix(',').unwrap_or(line).split(',').map(unquoted)
}

/// `cell` without its surrounding blanks and one pair of surrounding double quotes.
fn unquoted(cell: &str) -> &str {
    let cell = cell.trim();
    cell.strip_prefix('"').and_then(|c| c.strip_suffix('"')).unwrap_or(cell)
}

/// Scale of a unit to SI for a column of the given kind, or `None` if the unit is unknown.
fn scale(kind: &str, unit: &str, body_weight: f64) -> Option<f64> {
    match (kind, unit) {
        ("time", "s") => Some(1.0),
        ("time", "ms") => Some(1e-3),
        ("force", "N") => Some(1.0),
        ("force", "kN") => Some(1e3),
        ("force", "%BW") => Some(0.01 * body_weight),
        ("angle", "deg") => Some(std::f64::consts::PI / 180.0),
        ("angle", "rad") => Some(1.0),
        _ => None,
    }
}

/// A gait from a parsed CSV table; `body_weight` (N) scales %BW; loads read with `spec`.
pub fn gait_from_table(table: &Table, body_weight: f64, spec: LoadSpec) -> Result<TabulatedGait, ReadError> {
    let time = table.column("time")?;
    let header = Some(table.header_line());
    let unit_of = |k: usize, kind: &str| {
        scale(kind, &table.units[k], body_weight).ok_or_else(|| {
            let allowed = match kind {
                "time" => "s or ms",
                "force" => "N, kN or %BW",
                _ => "deg or rad",
            };
            let message = if table.units[k].is_empty() {
                format!(
                    "the column has no unit: name it with its unit in brackets, e.g. `{}[{}]` ({allowed}), or give a row of units under the header",
                    table.names[k],
                    allowed.split([' ', ',']).next().unwrap_or("")
                )
            } else {
                format!("unknown unit `[{}]`; it must be one of {allowed}", table.units[k])
            };
            table.error(header, Some(&table.names[k]), message)
        })
    };
    let t_scale = unit_of(time, "time")?;
    table.check_time(time)?;
    let t: Vec<f64> = table.values(time).iter().map(|v| v * t_scale).collect();
    let mut splines = Vec::with_capacity(6);
    for (k, name) in SIGNALS.iter().enumerate() {
        let column = table.column(name)?;
        let s = unit_of(column, if k < 3 { "force" } else { "angle" })?;
        if k >= 3 {
            table.check_radians(column, s, &format!("the header says [{}]", table.units[column]))?;
        }
        let values: Vec<f64> = table.values(column).iter().map(|v| v * s).collect();
        splines.push(Spline::not_a_knot(&t, &values));
    }
    let mut it = splines.into_iter();
    let mut next = || it.next().expect("six splines");
    Ok(TabulatedGait {
        forces: [next(), next(), next()],
        angles: [next(), next(), next()],
        spec,
        span: (t[0], t[t.len() - 1]),
        period: None,
    })
}

/// A CSV gait file as read.
#[derive(Debug, Clone)]
pub struct CsvGait {
    /// Its signals.
    pub gait: TabulatedGait,
    /// Whether a force column is in `%BW`, so that the body weight scaled it.
    pub forces_in_body_weight: bool,
}

/// Reads a CSV gait file; `window` (`--from`, `--to`, s) must lie inside its data; forces in
/// `%BW` are scaled by `body_weight` (N).
pub fn read(path: &str, body_weight: f64, spec: LoadSpec, window: TimeWindow) -> Result<CsvGait, ReadError> {
    let text = read_text(path)?;
    let table = parse_table(path, &text)?;
    let gait = gait_from_table(&table, body_weight, spec)?;
    super::check_window(window, &[(path, gait.span)])?;
    let forces_in_body_weight = SIGNALS[..3]
        .iter()
        .any(|name| table.column(name).is_ok_and(|k| table.units[k] == "%BW"));
    Ok(CsvGait {
        gait,
        forces_in_body_weight,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gait::GaitSignal;
    use crate::params::{LoadConvention, LoadFrame};

    const SPEC: LoadSpec = LoadSpec {
        convention: LoadConvention::Drive,
        frame: LoadFrame::Pelvis,
    };
    const HEADER: &str =
        "time[s],hip_force_x[N],hip_force_y[N],hip_force_z[N],hip_flexion[deg],hip_adduction[deg],hip_rotation[deg]";

    fn parse(text: &str) -> Result<TabulatedGait, ReadError> {
        gait_from_table(&parse_table("gait.csv", text)?, 833.85, SPEC)
    }

    #[test]
    fn units_are_converted() {
        let text = "time[ms],hip_force_x[%BW],hip_force_y[N],hip_force_z[kN],hip_flexion[deg],hip_adduction[rad],hip_rotation[deg]\n0,100,1,1,90,1,0\n1000,100,1,1,90,1,0\n";
        let g = parse(text).unwrap();
        let s = g.sample(0.5);
        assert!((s.load.x - 833.85).abs() < 1e-9 && (s.load.z - 1000.0).abs() < 1e-9);
        assert!((s.angles[0] - std::f64::consts::FRAC_PI_2).abs() < 1e-12 && (s.angles[1] - 1.0).abs() < 1e-12);
        assert_eq!(g.span, (0.0, 1.0));
    }

    fn message(text: &str) -> String {
        parse(text).unwrap_err().to_string()
    }

    #[test]
    fn malformed_files_name_the_line_and_the_column() {
        let m = message("time[s],hip_force_x[N]\n0,1\n1,2\n");
        assert!(
            m.contains("gait.csv, line 1, column `hip_force_y`") && m.contains("missing"),
            "{m}"
        );
        let m = message(&format!("{HEADER}\n0,1,2,3,4,5,6\n0.1,1,2,x,4,5,6\n"));
        assert!(
            m.contains("line 3, column `hip_force_z`") && m.contains("`x` is not a finite number"),
            "{m}"
        );
        let m = message(&format!("{HEADER}\n0,1,2,3,4,5,6\n0.1,1,NaN,3,4,5,6\n"));
        assert!(m.contains("line 3, column `hip_force_y`"), "{m}");
        let m = message(&format!("{HEADER}\n0.1,1,2,3,4,5,6\n0.1,1,2,3,4,5,6\n"));
        assert!(
            m.contains("line 3, column `time`") && m.contains("does not increase"),
            "{m}"
        );
        let m = message(&format!(
            "{}\n0,1,2,3,4,5,6\n1,1,2,3,4,5,6\n",
            HEADER.replace("hip_flexion[deg]", "hip_flexion[grad]")
        ));
        assert!(
            m.contains("line 1, column `hip_flexion`") && m.contains("unknown unit `[grad]`"),
            "{m}"
        );
        let m = message("");
        assert!(m.contains("empty"), "{m}");
        let m = message(&format!("{HEADER}\n0,1,2,3,4,5\n"));
        assert!(
            m.contains("line 2") && m.contains("6 cells but the header names 7 columns"),
            "{m}"
        );
        let m = message(&format!("{HEADER}\n"));
        assert!(m.contains("no data rows"), "{m}");
    }

    #[test]
    fn a_row_of_units_under_bare_names_reads_like_bracketed_units() {
        let text = format!("{HEADER}\n0,1,2,3,4,5,6\n0.1,1,2,3,4,5,6\n");
        let plain = parse_table("gait.csv", &text).unwrap();
        let bare = HEADER
            .split(',')
            .map(|c| c.split('[').next().unwrap())
            .collect::<Vec<_>>()
            .join(",");
        let under = parse_table(
            "gait.csv",
            &format!("{bare}\ns,N,N,N,deg,deg,deg\n0,1,2,3,4,5,6\n0.1,1,2,3,4,5,6\n"),
        )
        .unwrap();
        assert_eq!(
            (&under.names, &under.units, &under.rows),
            (&plain.names, &plain.units, &plain.rows)
        );
        assert_eq!(under.lines, vec![3, 4], "the data lines keep their numbers");
        let m = message(&format!("{bare}\n0,1,2,3,4,5,6\n0.1,1,2,3,4,5,6\n"));
        assert!(
            m.contains("line 1, column `time`: the column has no unit") && m.contains("`time[s]` (s or ms)"),
            "{m}"
        );
    }

    #[test]
    fn names_that_differ_in_case_alone_are_found() {
        let text = format!("{HEADER}\n0,1,2,3,4,5,6\n0.1,1,2,3,4,5,6\n");
        let plain = parse(&text).unwrap();
        let capitalised = parse(
            &text
                .replacen("time[s]", "Time[s]", 1)
                .replacen("hip_force_x", "Hip_Force_X", 1),
        );
        assert_eq!(capitalised.unwrap().span, plain.span);
        // Two columns alike in case: neither is taken for the other.
        let m = message(&format!(
            "Time[s],TIME[s],{}\n0,0,1,2,3,4,5,6\n0.1,0.1,1,2,3,4,5,6\n",
            &HEADER[8..]
        ));
        assert!(m.contains("column `time`: the column is missing"), "{m}");
    }

    #[test]
    fn quoted_cells_read_like_plain_ones() {
        // R's write.csv: every name quoted, and a first column of quoted row names.
        let text = format!("{HEADER}\n0,1,2,3,4,5,6\n0.1,1,2,3,4,5,6\n");
        let plain = parse_table("gait.csv", &text).unwrap();
        let quoted_header: Vec<String> = HEADER.split(',').map(|c| format!("\"{c}\"")).collect();
        let r = format!(
            "\"\",{}\n\"1\",0,1,2,3,4,5,6\n\"2\",0.1,1,2,3,4,5,6\n",
            quoted_header.join(",")
        );
        let quoted = parse_table("gait.csv", &r).unwrap();
        assert_eq!(&quoted.names[1..], &plain.names[..]);
        assert_eq!(
            quoted.rows.iter().map(|r| r[1..].to_vec()).collect::<Vec<_>>(),
            plain.rows
        );
        assert_eq!(gait_from_table(&quoted, 833.85, SPEC).unwrap().span, (0.0, 0.1));
    }

    #[test]
    fn a_comma_at_the_end_of_each_line_opens_no_empty_column() {
        let text = format!("{HEADER}\n0,1,2,3,4,5,6\n0.1,1,2,3,4,5,6\n");
        let plain = parse_table("gait.csv", &text).unwrap();
        let trailing = parse_table("gait.csv", &text.replace('\n', ",\r\n")).unwrap();
        assert_eq!((trailing.names, trailing.rows), (plain.names, plain.rows));
        let m = message(&format!("{HEADER}\n0,1,2,3,4,5,6\n0.1,1,2,,4,5,6\n"));
        assert!(m.contains("line 3, column `hip_force_z`"), "{m}");
    }
}
