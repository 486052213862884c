//! Human-readable output: the summary table next to the paper's figures, and the parameter
//! list.

use hipwear::params::{GridChosenBy, ParamKind};
use hipwear::summary::{paper_figures, Summary};
use std::fmt::Write;

fn paper(value: Option<f64>, digits: usize) -> String {
    value.map_or_else(|| "-".to_string(), |v| format!("{v:.digits$}"))
}

fn paper_range(value: Option<(f64, f64)>, digits: usize) -> String {
    value.map_or_else(|| "-".to_string(), |(a, b)| format!("{a:.digits$}-{b:.digits$}"))
}

/// The summary as a table, with the paper's figures where it has them.
pub fn table(s: &Summary, cycles: f64, gait: &str) -> String {
    let p = &s.parameters.values;
    // A mix is no design of the paper's tables: no paper column.
    let fig = if s.activities.is_some() {
        Default::default()
    } else {
        paper_figures(p).unwrap_or_default()
    };
    let law = |map: &std::collections::BTreeMap<String, f64>, key: &str| map.get(key).copied().unwrap_or(0.0);
    let mut out = String::new();
    let length = if s.activities.is_some() {
        format!("{cycles} cycle(s) of each")
    } else if s.strides.as_ref().is_some_and(|v| v.len() > 1) {
        format!(
            "{} strides, {:.3} s each on average",
            s.stride_count.unwrap_or(1.0),
            s.cycle_period_s
        )
    } else {
        format!("{cycles} cycle(s) of {:.3} s", s.cycle_period_s)
    };
    let _ = writeln!(
        out,
        "HipWear: {gait}, {length}; head {:.1} mm, clearance {:.0} um, liner {:.1} mm; wear law {}",
        p.head_diameter * 1e3,
        p.radial_clearance * 1e6,
        p.liner_thickness * 1e3,
        s.wear_law
    );
    let why = match s.parameters.grid_chosen_by {
        GridChosenBy::Accuracy => format!("chosen for accuracy {:e}", p.accuracy),
        GridChosenBy::User => "set by the user".to_string(),
    };
    let _ = writeln!(
        out,
        "grid: mesh_resolution {}, wear_sample_interval {:.4e} s ({why}; docs/accuracy.md)",
        p.mesh_resolution, p.wear_sample_interval
    );
    let _ = writeln!(out, "{:<44}{:>14}{:>14}", "figure", "HipWear", "paper");
    let mut row = |name: &str, unit: &str, ours: String, theirs: String| {
        let _ = writeln!(out, "{:<44}{:>14}{:>14}", format!("{name} [{unit}]"), ours, theirs);
    };
    row("peak load", "N", format!("{:.1}", s.peak_load_n), "-".into());
    row(
        "peak contact pressure",
        "MPa",
        format!("{:.2}", s.peak_contact_pressure_mpa),
        "-".into(),
    );
    row(
        "max element mean pressure",
        "MPa",
        format!("{:.2}", s.mean_pressure_max_mpa),
        paper(fig.mean_pressure_max_mpa, 1),
    );
    row(
        "contact radius over the cycle",
        "mm",
        format!("{:.1}-{:.1}", s.contact_radius_min_mm, s.contact_radius_max_mm),
        paper_range(fig.contact_radius_mm, 1),
    );
    row(
        "contact-path length per cycle",
        "mm",
        format!("{:.2}", s.contact_path_length_mm),
        paper(fig.contact_path_length_mm, 1),
    );
    row(
        "max element sliding distance per cycle",
        "mm",
        format!("{:.2}", s.max_sliding_distance_mm),
        "-".into(),
    );
    row(
        "cross-shear ratio",
        "1",
        format!("{:.4}", s.cross_shear_ratio),
        "-".into(),
    );
    row("PMO angle", "deg", format!("{:.1}", s.pmo_angle_deg), "-".into());
    row(
        "wear factor (selected law)",
        "mm3/Nm",
        format!("{:.3e}", s.wear_factor_mm3_per_nm),
        fig.wear_factor_mm3_per_nm
            .map_or_else(|| "-".to_string(), |v| format!("{:.2}e-6", v * 1e6)),
    );
    row(
        "linear wear, Eq. 32 (kang2008)",
        "mm/yr",
        format!("{:.4}", law(&s.linear_wear_mm_per_year, "kang2008")),
        paper(fig.linear_wear_mm_per_year, 3),
    );
    row(
        "linear wear, Eq. 33 (kang2009)",
        "mm/yr",
        format!("{:.4}", law(&s.linear_wear_mm_per_year, "kang2009")),
        "-".into(),
    );
    row(
        "volumetric wear, Eq. 32 (kang2008)",
        "mm3/yr",
        format!("{:.2}", law(&s.volumetric_wear_mm3_per_year, "kang2008")),
        paper(fig.volumetric_wear_mm3_per_year, 1),
    );
    row(
        "volumetric wear, Eq. 33 (kang2009)",
        "mm3/yr",
        format!("{:.2}", law(&s.volumetric_wear_mm3_per_year, "kang2009")),
        "-".into(),
    );
    if let Some(v) = s.linear_wear_mm_per_year.get("constant") {
        row("linear wear, constant factor", "mm/yr", format!("{v:.4}"), "-".into());
        row(
            "volumetric wear, constant factor",
            "mm3/yr",
            format!("{:.2}", law(&s.volumetric_wear_mm3_per_year, "constant")),
            "-".into(),
        );
    }
    row(
        "creep after one year",
        "mm",
        format!("{:.4}", s.creep_mm),
        paper_range(fig.creep_mm, 3),
    );
    row(
        "total penetration after one year",
        "mm",
        format!("{:.4}", s.total_penetration_mm),
        "-".into(),
    );
    row(
        "edge loading",
        "",
        if s.edge_loading { "yes" } else { "no" }.into(),
        "-".into(),
    );
    row(
        "largest rim angle of the patch",
        "deg",
        format!("{:.1}", s.rim_angle_max_deg),
        "-".into(),
    );
    row(
        "time with the patch cut by the rim",
        "%",
        format!("{:.1}", 100.0 * s.rim_time_share),
        "-".into(),
    );
    let _ = writeln!(
        out,
        "cycles per year {:.3e}; run time {:.3} s",
        s.cycles_per_year, s.run_time_s
    );
    if let Some(activities) = &s.activities {
        out.push_str(&activity_table(activities, &s.wear_law));
    }
    if let (Some(strides), Some(spread)) = (&s.strides, &s.stride_spread) {
        out.push_str(&stride_table(strides, spread, s, &s.wear_law));
    }
    for w in &s.warnings {
        let _ = writeln!(out, "warning: {w}");
    }
    if let Some(years) = &s.yearly {
        out.push_str(&yearly_table(years, p.geometry_update_cycles));
    }
    if fig.linear_wear_mm_per_year.is_some() {
        let _ = writeln!(out, "paper: Askari & Andersen 2019, in vivo loads (Bergmann 2001); HipWear's builtin cycle is a stand-in, so compare magnitude and trend.");
    }
    out
}

/// One row per stride of a trial (each simulated on its own), their mean and spread, and the
/// window the figures above come from.
fn stride_table(
    strides: &[hipwear::summary::StrideFigures],
    spread: &hipwear::summary::StrideSpread,
    s: &Summary,
    law: &str,
) -> String {
    let mut out = String::new();
    let window = s
        .window_s
        .map_or_else(String::new, |w| format!(" from {:.3} to {:.3} s", w[0], w[1]));
    let _ = writeln!(
        out,
        "
strides{window} (each simulated on its own; wear law {law}; the figures above are the whole run per stride):
{:>7}{:>11}{:>11}{:>11}{:>14}{:>15}{:>12}",
        "stride", "start [s]", "dur. [s]", "peak [N]", "wear [mm/yr]", "vol. [mm3/yr]", "creep [mm]"
    );
    let line = |out: &mut String, name: &str, f: &hipwear::summary::StrideFigures, start: String| {
        let _ = writeln!(
            out,
            "{name:>7}{start:>11}{:>11.3}{:>11.1}{:>14.4}{:>15.2}{:>12.4}",
            f.duration_s, f.peak_load_n, f.linear_wear_mm_per_year, f.volumetric_wear_mm3_per_year, f.creep_mm
        );
    };
    for (k, f) in strides.iter().enumerate() {
        line(&mut out, &(k + 1).to_string(), f, format!("{:.3}", f.start_s));
    }
    let n = strides.len().max(1) as f64;
    let mean = hipwear::summary::StrideFigures {
        start_s: 0.0,
        duration_s: strides.iter().map(|f| f.duration_s).sum::<f64>() / n,
        peak_load_n: strides.iter().map(|f| f.peak_load_n).sum::<f64>() / n,
        linear_wear_mm_per_year: strides.iter().map(|f| f.linear_wear_mm_per_year).sum::<f64>() / n,
        volumetric_wear_mm3_per_year: strides.iter().map(|f| f.volumetric_wear_mm3_per_year).sum::<f64>() / n,
        creep_mm: strides.iter().map(|f| f.creep_mm).sum::<f64>() / n,
    };
    line(&mut out, "mean", &mean, "-".into());
    line(&mut out, "min", &spread.min, "-".into());
    line(&mut out, "max", &spread.max, "-".into());
    out
}

/// One row per year of service.
fn yearly_table(years: &[hipwear::summary::YearSummary], update_cycles: u32) -> String {
    let method = if update_cycles > 0 {
        format!("cup surface updated by its wear and creep, blocks up to {update_cycles} cycles")
    } else {
        "the paper's constant geometry".to_string()
    };
    let mut out = String::new();
    let _ = writeln!(
        out,
        "\nyears of service ({method}):\n{:>5}{:>16}{:>16}{:>12}{:>14}{:>12}{:>12}",
        "year", "wear [mm/yr]", "vol. [mm3/yr]", "creep [mm]", "total [mm]", "peak [MPa]", "mean [MPa]"
    );
    for y in years {
        let _ = writeln!(
            out,
            "{:>5}{:>16.4}{:>16.2}{:>12.4}{:>14.4}{:>12.2}{:>12.2}",
            y.year,
            y.linear_wear_mm,
            y.volumetric_wear_mm3,
            y.creep_mm,
            y.total_penetration_mm,
            y.peak_contact_pressure_mpa,
            y.mean_pressure_max_mpa
        );
    }
    out
}

/// One row per activity of a mix: its share of the year and its own figures (each as if it
/// were the whole year at its cycles per year).
fn activity_table(activities: &[hipwear::summary::ActivitySummary], law: &str) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "\nactivities (each alone, at its cycles per year; wear law {law}):\n{:<32}{:>12}{:>10}{:>11}{:>13}{:>14}{:>11}",
        "activity", "cycles/yr", "period", "peak [N]", "wear [mm/yr]", "vol. [mm3/yr]", "creep [mm]"
    );
    for a in activities {
        let s = &a.summary;
        let mut name = a.activity.clone();
        if name.chars().count() > 31 {
            name = format!(
                "...{}",
                name.chars()
                    .rev()
                    .take(28)
                    .collect::<Vec<_>>()
                    .into_iter()
                    .rev()
                    .collect::<String>()
            );
        }
        let _ = writeln!(
            out,
            "{:<32}{:>12.3e}{:>10.3}{:>11.1}{:>13.4}{:>14.2}{:>11.4}",
            name,
            s.cycles_per_year,
            s.cycle_period_s,
            s.peak_load_n,
            s.linear_wear_mm_per_year.get(law).copied().unwrap_or(0.0),
            s.volumetric_wear_mm3_per_year.get(law).copied().unwrap_or(0.0),
            s.creep_mm
        );
    }
    out
}

/// Every FMU variable with its causality, unit, default and meaning.
pub fn describe() -> String {
    use hipwear::fmi2::variables::{fmu_defaults, variables, Causality, Role};
    let defaults = fmu_defaults();
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{:<28}{:<11}{:<10}{:<26}meaning",
        "name", "causality", "unit", "default"
    );
    for v in variables() {
        let causality = match v.causality {
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Parameter if v.variability == hipwear::fmi2::variables::Variability::Tunable => "tunable",
            Causality::Parameter => "parameter",
        };
        let default = match v.role {
            Role::Parameter(spec) => match spec.kind {
                ParamKind::Enumeration { items, .. } => {
                    let names: Vec<&str> = items().iter().map(|(n, _)| *n).collect();
                    format!("{} ({})", spec.format(&defaults), names.join("|"))
                }
                _ => spec.format(&defaults),
            },
            Role::Input(_) => "0".into(),
            Role::Output(_) => String::new(),
        };
        let unit = if v.unit.is_empty() { "1" } else { v.unit };
        let _ = writeln!(
            out,
            "{:<28}{:<11}{:<10}{:<26}{}",
            v.name, causality, unit, default, v.description
        );
    }
    let _ = writeln!(
        out,
        "\nThe CLI's default input_source is builtin_walking; the FMU's is host. Set values with --set NAME=VALUE."
    );
    out
}
