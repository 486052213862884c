//! `hipwear sweep`: the Cartesian grid of designs, run in parallel on all cores, one row per
//! design in the layout of the paper's Tables 4 and 5.

use crate::args::RunOptions;
use crate::run::{in_parallel, model_warnings, prepare, run, Progress};
use hipwear::params::ParamSpec;
use hipwear::summary::Summary;
use std::fmt::Write;

/// One design: its axis values (as written) and its options.
pub struct Design {
    /// `(name, value)` of each axis.
    pub values: Vec<(String, String)>,
    /// The options with the values applied.
    pub options: RunOptions,
}

/// The designs of the grid, in row-major order of the axes; errors are bad input.
pub fn designs(axes: &[(String, Vec<String>)], base: &RunOptions) -> Result<Vec<Design>, String> {
    let mut grid: Vec<Vec<(String, String)>> = vec![Vec::new()];
    for (name, values) in axes {
        grid = grid
            .into_iter()
            .flat_map(|prefix| {
                values
                    .iter()
                    .map(move |v| [prefix.clone(), vec![(name.clone(), v.clone())]].concat())
            })
            .collect();
    }
    grid.into_iter()
        .map(|values| {
            let mut options = base.clone();
            for (name, v) in &values {
                options
                    .params
                    .set_from_str(name, v)
                    .map_err(|e| format!("sweep {name}={v}: {e}"))?;
                options.cycle_period_given |= name == "cycle_period";
            }
            options
                .params
                .validate()
                .map_err(|e| format!("sweep design {}: {e}", describe(&values)))?;
            Ok(Design { values, options })
        })
        .collect()
}

/// A design's values as `name=value name=value`.
pub fn describe(values: &[(String, String)]) -> String {
    values
        .iter()
        .map(|(n, v)| format!("{n}={v}"))
        .collect::<Vec<_>>()
        .join(" ")
}

/// A design that failed: the exit status it calls for (1, or 3 for a validity limit) and why.
pub type Failure = (u8, String);

/// Runs every design on `jobs` threads; results in grid order.
pub fn run_all(designs: &[Design], jobs: usize, quiet: bool) -> Result<Vec<Summary>, Failure> {
    let label = |n: usize, total: usize| format!("{n}/{total} designs");
    in_parallel(designs, jobs, quiet, label, |design| {
        let started = std::time::Instant::now();
        prepare(&design.options).map_err(|e| (2, e)).and_then(|mut p| {
            let failed = |e: hipwear::model::ModelError| {
                let status = if e.is_validity_limit() { 3 } else { 1 };
                (status, format!("design {}: {e}", describe(&design.values)))
            };
            run(&mut p, false, &mut Progress::new(false)).map_err(failed)?;
            let (mut summary, _) =
                crate::run::summarize(&p.model, started, &mut Progress::new(false)).map_err(failed)?;
            // The run's warnings (the gait's, the model's, the swing's) before the surface
            // updates', as `simulate` gives them.
            let mut run_warnings = std::mem::take(&mut p.warnings);
            run_warnings.extend(model_warnings(&mut p.model));
            summary.warnings.splice(0..0, run_warnings);
            Ok(crate::run::with_span(summary, &p))
        })
    })
    .into_iter()
    .collect()
}

/// The table in the layout of the paper's Tables 4 and 5.
pub fn table(designs: &[Design], summaries: &[Summary]) -> String {
    let names: Vec<&str> = designs
        .first()
        .map(|d| d.values.iter().map(|(n, _)| n.as_str()).collect())
        .unwrap_or_default();
    let mut out = String::new();
    let design_width = names.iter().map(|n| n.len() + 2).sum::<usize>().max(16);
    let _ = writeln!(
        out,
        "{:<design_width$}{:>14}{:>14}{:>16}{:>16}{:>12}",
        "design", "linear Eq.32", "linear Eq.33", "volume Eq.32", "volume Eq.33", "creep"
    );
    let _ = writeln!(
        out,
        "{:<design_width$}{:>14}{:>14}{:>16}{:>16}{:>12}",
        names.join(", "),
        "mm/yr",
        "mm/yr",
        "mm3/yr",
        "mm3/yr",
        "mm"
    );
    for (d, s) in designs.iter().zip(summaries) {
        let values: Vec<&str> = d.values.iter().map(|(_, v)| v.as_str()).collect();
        let _ = writeln!(
            out,
            "{:<design_width$}{:>14.4}{:>14.4}{:>16.2}{:>16.2}{:>12.4}",
            values.join(", "),
            s.linear_wear_mm_per_year["kang2008"],
            s.linear_wear_mm_per_year["kang2009"],
            s.volumetric_wear_mm3_per_year["kang2008"],
            s.volumetric_wear_mm3_per_year["kang2009"],
            s.creep_mm
        );
    }
    out
}

/// The table as CSV, the axis values in SI units.
pub fn csv(designs: &[Design], summaries: &[Summary]) -> String {
    let mut out = String::new();
    if let Some(first) = designs.first() {
        for (name, _) in &first.values {
            let unit = ParamSpec::find(name).map_or("", |s| s.unit);
            let _ = write!(out, "{name}[{unit}],");
        }
    }
    out.push_str("linear_wear_kang2008[mm/yr],linear_wear_kang2009[mm/yr],volumetric_wear_kang2008[mm3/yr],volumetric_wear_kang2009[mm3/yr],creep[mm],total_penetration[mm],mean_pressure_max[MPa],edge_loading\n");
    for (d, s) in designs.iter().zip(summaries) {
        for (name, _) in &d.values {
            let spec = ParamSpec::find(name).expect("validated axis");
            let _ = write!(out, "{},", spec.format(&d.options.params));
        }
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{},{}",
            s.linear_wear_mm_per_year["kang2008"],
            s.linear_wear_mm_per_year["kang2009"],
            s.volumetric_wear_mm3_per_year["kang2008"],
            s.volumetric_wear_mm3_per_year["kang2009"],
            s.creep_mm,
            s.total_penetration_mm,
            s.mean_pressure_max_mpa,
            s.edge_loading
        );
    }
    out
}
