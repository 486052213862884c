//! Result files: the summary JSON, the per-element maps (CSV, VTK, PNG) and the time series,
//! each written atomically (to a temporary name in the same folder, then renamed), so nothing
//! is ever half-written.

pub mod font;
pub mod maps;
pub mod png;
pub mod timeseries;

use crate::model::HipModel;
use crate::summary::Summary;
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

/// Writes `summary.json` and `maps.csv` into `dir` (created if missing), each atomically.
pub fn write_results(dir: &Path, model: &HipModel, run_time_s: f64) -> std::io::Result<()> {
    std::fs::create_dir_all(dir)?;
    let summary = serde_json::to_string_pretty(&Summary::of(model, run_time_s)).map_err(std::io::Error::other)?;
    write_atomic(&dir.join("summary.json"), summary.as_bytes())?;
    write_atomic(&dir.join("maps.csv"), maps_csv(model).as_bytes())
}

/// Everything `hipwear simulate --out DIR` writes: `summary.json`, `timeseries.csv`,
/// `maps.csv`, `maps.vtk` and the PNG maps of linear wear, creep, total penetration and mean
/// pressure. Returns the files written.
pub fn write_study(
    dir: &Path,
    model: &HipModel,
    summary: &Summary,
    series: &[timeseries::Row],
) -> std::io::Result<Vec<String>> {
    std::fs::create_dir_all(dir)?;
    let json = serde_json::to_string_pretty(summary).map_err(std::io::Error::other)? + "\n";
    let fields = maps::ElementFields::of(model);
    let path: Vec<(f64, f64)> = series
        .iter()
        .filter(|r| r.penetration > 0.0)
        .map(|r| (r.contact_polar, r.contact_azimuth))
        .collect();
    let mesh = model.mesh();
    let law = model.params().wear_law;
    let selected = match law {
        crate::params::WearLaw::Kang2008 => &fields.wear_kang2008,
        crate::params::WearLaw::Kang2009 => &fields.wear_kang2009,
        crate::params::WearLaw::Constant => &fields.wear_constant,
    };
    let wear_title = format!("linear wear, {law}");
    let files: Vec<(&str, Vec<u8>)> = vec![
        ("summary.json", json.into_bytes()),
        ("timeseries.csv", timeseries::csv(series).into_bytes()),
        ("maps.csv", maps_csv(model).into_bytes()),
        ("maps.vtk", maps::vtk(model, &fields).into_bytes()),
        ("wear.png", png::render_map(mesh, selected, &path, &wear_title, "mm/yr")),
        (
            "creep.png",
            png::render_map(mesh, &fields.creep, &path, "creep after one year", "mm"),
        ),
        (
            "total_penetration.png",
            png::render_map(mesh, &fields.total, &path, "total penetration, one year", "mm"),
        ),
        (
            "mean_pressure.png",
            png::render_map(mesh, &fields.mean_pressure, &path, "mean contact pressure", "MPa"),
        ),
    ];
    let mut written = Vec::new();
    for (name, bytes) in files {
        write_atomic(&dir.join(name), &bytes)?;
        written.push(name.to_string());
    }
    Ok(written)
}
