//! Result files: the summary JSON and the per-element map CSV, written atomically (to a
//! temporary name in the same folder, then renamed), so nothing is ever half-written.

use crate::model::HipModel;
use crate::summary::Summary;
use crate::surface::damage::element_damage;
use std::fmt::Write as _;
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

/// The per-element map as CSV: one row per element of the cup mesh, after one year of
/// service (MODEL.md sections 5-7); positions in the cup frame (e1, e2, p), mm.
pub fn maps_csv(model: &HipModel) -> String {
    let mesh = model.mesh();
    let acc = model.accumulators();
    let settings = model.damage_settings();
    let global_cs = acc.path_tensor.cross_shear();
    let mut out = String::with_capacity(mesh.len() * 160);
    out.push_str("theta[deg],phi[deg],x[mm],y[mm],z[mm],area[mm2],wear_kang2008[mm/yr],wear_kang2009[mm/yr],wear_constant[mm/yr],creep[mm],total[mm],mean_pressure[MPa],contact_time[s],cross_shear[1],wear_factor[mm3/Nm]\n");
    for row in 0..mesh.rows() {
        for col in 0..mesh.cols() {
            let j = row * mesh.cols() + col;
            let u = mesh.direction(row, col) * (mesh.radius * 1e3);
            let d = element_damage(acc, j, global_cs, &settings);
            let _ = writeln!(
                out,
                "{:.6},{:.6},{:.6},{:.6},{:.6},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e}",
                mesh.row_theta[row].to_degrees(),
                mesh.col_phi[col].to_degrees(),
                u.x,
                u.y,
                u.z,
                mesh.area(j) * 1e6,
                d.wear_kang2008 * 1e3,
                d.wear_kang2009 * 1e3,
                d.wear_constant * 1e3,
                d.creep * 1e3,
                d.total * 1e3,
                d.mean_pressure * 1e-6,
                d.contact_time,
                d.cross_shear,
                d.wear_factor * 1e9
            );
        }
    }
    out
}

/// Writes `summary.json` and `maps.csv` into `dir` (created if missing), each atomically.
pub fn write_results(dir: &Path, model: &HipModel, run_time_s: f64) -> std::io::Result<()> {
    std::fs::create_dir_all(dir)?;
    let summary = serde_json::to_string_pretty(&Summary::of(model, run_time_s)).map_err(std::io::Error::other)?;
    write_atomic(&dir.join("summary.json"), summary.as_bytes())?;
    write_atomic(&dir.join("maps.csv"), maps_csv(model).as_bytes())
}
