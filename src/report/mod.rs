//! Result files: the summary JSON, the per-element maps (CSV, VTK, PNG) and the time series,
//! each written atomically (to a temporary name in the same folder, then renamed), so nothing
//! is ever half-written.

pub mod chart;
pub mod font;
pub mod maps;
pub mod png;
pub mod timeseries;

use crate::model::evolution::WornSurface;
use crate::model::HipModel;
use crate::summary::Summary;
use crate::surface::CupMesh;
use maps::maps_csv;
use std::io::Write as _;
use std::path::Path;

/// Writes `bytes` to `path` through a temporary file in the same folder and a rename.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("output");
    let temporary = dir.join(format!(".{name}.{}.tmp", std::process::id()));
    let result = (|| {
        let mut file = std::fs::File::create(&temporary)?;
        file.write_all(bytes)?;
        file.sync_all()?;
        std::fs::rename(&temporary, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&temporary);
    }
    result
}

/// Writes `summary.json` and `maps.csv` into `dir` (created if missing), each atomically. The
/// summary's `warnings` are `warnings` (those the run logged), then, unless among them, the
/// note of a model that kept too few samples for the maxima between the element centres
/// ([`crate::surface::SampleRecord::shortfall_note`]).
pub fn write_results(dir: &Path, model: &HipModel, run_time_s: f64, warnings: &[String]) -> std::io::Result<()> {
    std::fs::create_dir_all(dir)?;
    let mut summary = Summary::of(model, run_time_s);
    summary.warnings = warnings.to_vec();
    // A run too long to keep its samples warned of it when it started: the note stands once.
    if let Some(note) = model.sample_record().shortfall_note() {
        if !summary.warnings.iter().any(|w| w == note) {
            summary.warnings.push(note.to_string());
        }
    }
    let summary = serde_json::to_string_pretty(&summary).map_err(std::io::Error::other)?;
    write_atomic(&dir.join("summary.json"), summary.as_bytes())?;
    let fields = maps::ElementFields::of(model);
    write_atomic(
        &dir.join("maps.csv"),
        maps_csv(model.mesh(), &fields.columns()).as_bytes(),
    )
}

/// One run of a study: the model after its run and its recorded time series.
pub struct StudyRun<'a> {
    /// The model, run.
    pub model: &'a HipModel,
    /// Its time series.
    pub series: &'a [timeseries::Row],
}

/// Everything `hipwear simulate --out DIR` writes: `summary.json`, the time series, `maps.csv`,
/// `maps.vtk` and the PNG maps of linear wear, creep, total penetration and mean pressure,
/// with every run's contact path drawn, and `yearly.png` when the summary has a `yearly`
/// array. One run writes `timeseries.csv`; an activity mix
/// writes `activity_K_timeseries.csv` for its K-th activity (from 1) and maps of the whole
/// year. With `worn`, the surface a multi-year run leaves, it also writes `worn_surface.csv`,
/// `worn_surface.vtk`, `worn_total_penetration.png` and `worn_mean_pressure.png`. Returns the
/// files written.
pub fn write_study(
    dir: &Path,
    runs: &[StudyRun],
    summary: &Summary,
    worn: Option<&WornSurface>,
) -> std::io::Result<Vec<String>> {
    std::fs::create_dir_all(dir)?;
    let json = serde_json::to_string_pretty(summary).map_err(std::io::Error::other)? + "\n";
    let models: Vec<&HipModel> = runs.iter().map(|r| r.model).collect();
    let fields = maps::ElementFields::of_mix(&models);
    let paths: Vec<Vec<(f64, f64)>> = runs
        .iter()
        .map(|run| {
            run.series
                .iter()
                .filter(|r| r.penetration > 0.0)
                .map(|r| (r.contact_polar, r.contact_azimuth))
                .collect()
        })
        .collect();
    let mesh = models[0].mesh();
    let law = models[0].params().wear_law;
    let selected = match law {
        crate::params::WearLaw::Kang2008 => &fields.wear_kang2008,
        crate::params::WearLaw::Kang2009 => &fields.wear_kang2009,
        crate::params::WearLaw::Constant => &fields.wear_constant,
    };
    let wear_title = format!("linear wear, {law}");
    let mut files: Vec<(String, Vec<u8>)> = vec![("summary.json".into(), json.into_bytes())];
    for (k, run) in runs.iter().enumerate() {
        let name = if runs.len() == 1 {
            "timeseries.csv".to_string()
        } else {
            format!("activity_{}_timeseries.csv", k + 1)
        };
        files.push((name, timeseries::csv(run.series).into_bytes()));
    }
    let maps: [(&str, &[f64], &str, &str); 4] = [
        ("wear.png", selected, &wear_title, "mm/yr"),
        ("creep.png", &fields.creep, "creep after one year", "mm"),
        (
            "total_penetration.png",
            &fields.total,
            "total penetration, one year",
            "mm",
        ),
        (
            "mean_pressure.png",
            &fields.mean_pressure,
            "mean contact pressure",
            "MPa",
        ),
    ];
    if let Some(years) = &summary.yearly {
        let p = models[0].params();
        let method = if p.geometry_update_cycles > 0 {
            format!("surface updated, blocks up to {} cycles", p.geometry_update_cycles)
        } else {
            "constant geometry".to_string()
        };
        files.push((
            "yearly.png".into(),
            chart::yearly_png(years, &format!("years of service, {method}")),
        ));
    }
    let columns = fields.columns();
    files.push(("maps.csv".into(), maps_csv(mesh, &columns).into_bytes()));
    files.push((
        "maps.vtk".into(),
        maps::vtk(mesh, "after one year of service", &columns).into_bytes(),
    ));
    for (name, values, title, unit) in maps {
        files.push((name.into(), png::render_map(mesh, values, &paths, title, unit)));
    }
    if let Some(surface) = worn {
        files.extend(worn_files(mesh, surface, models[0].params().service_years));
    }
    let mut written = Vec::new();
    for (name, bytes) in files {
        write_atomic(&dir.join(&name), &bytes)?;
        written.push(name);
    }
    Ok(written)
}

/// The files of the surface `service_years` of service leave: `worn_surface.csv`,
/// `worn_surface.vtk`, and the PNG maps of its total penetration and its last year's mean
/// pressure (without a contact path, which is the first cycle's on the original surface).
fn worn_files(mesh: &CupMesh, surface: &WornSurface, service_years: u32) -> Vec<(String, Vec<u8>)> {
    let span = if service_years == 1 {
        "1 year".to_string()
    } else {
        format!("{service_years} years")
    };
    let worn = maps::WornFields::of(surface);
    let columns = worn.columns();
    let what = format!("after {span} of service, updated by its wear and creep");
    let total_title = format!("penetration after {span} (updated)");
    let pressure_title = format!("mean pressure in year {service_years} (updated)");
    vec![
        ("worn_surface.csv".into(), maps_csv(mesh, &columns).into_bytes()),
        ("worn_surface.vtk".into(), maps::vtk(mesh, &what, &columns).into_bytes()),
        (
            "worn_total_penetration.png".into(),
            png::render_map(mesh, &worn.total, &[], &total_title, "mm"),
        ),
        (
            "worn_mean_pressure.png".into(),
            png::render_map(mesh, &worn.mean_pressure, &[], &pressure_title, "MPa"),
        ),
    ]
}
