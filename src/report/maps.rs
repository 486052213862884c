//! Per-element maps: CSV (one row per element) and legacy VTK (the cup surface as quads with
//! the fields as cell data, for ParaView or meshio), of one year of service
//! ([`ElementFields`]) and of the surface a multi-year run leaves ([`WornFields`]).

use crate::math::PortableMath;
use crate::model::evolution::WornSurface;
use crate::model::HipModel;
use crate::surface::damage::{for_each_element_damage, Activity};
use crate::surface::mesh::CupMesh;
use std::fmt::Write;

/// Per-element fields in display units (mm/yr, mm, MPa, s, 1, mm^3/(N m)).
pub struct ElementFields {
    /// Linear wear per year under Eq. 32, mm/yr.
    pub wear_kang2008: Vec<f64>,
    /// Linear wear per year under Eq. 33, mm/yr.
    pub wear_kang2009: Vec<f64>,
    /// Linear wear per year under the constant law, mm/yr.
    pub wear_constant: Vec<f64>,
    /// Creep after one year, mm.
    pub creep: Vec<f64>,
    /// Selected wear plus creep after one year, mm.
    pub total: Vec<f64>,
    /// In-contact mean pressure, MPa.
    pub mean_pressure: Vec<f64>,
    /// Loaded time in one year of service, s.
    pub loaded_time: Vec<f64>,
    /// Cross-shear ratio, 1.
    pub cross_shear: Vec<f64>,
    /// Wear factor of the selected law, mm^3/(N m).
    pub wear_factor: Vec<f64>,
    /// Sliding distance per cycle, `sum ds` over the year's cycles over their number, mm.
    pub sliding_distance: Vec<f64>,
}

impl ElementFields {
    /// The fields of a model's run so far.
    pub fn of(model: &HipModel) -> ElementFields {
        ElementFields::of_mix(&[model])
    }

    /// The fields of a year made of the runs of `models` (an activity mix on one implant:
    /// [`crate::summary::Summary::of_mix`]).
    pub fn of_mix(models: &[&HipModel]) -> ElementFields {
        let activities: Vec<Activity> = models
            .iter()
            .map(|m| Activity::new(m.accumulators(), m.damage_settings()))
            .collect();
        let mut d = Vec::with_capacity(models[0].mesh().len());
        for_each_element_damage(&activities, models[0].mesh().len(), |_, e| d.push(e));
        let field = |f: &dyn Fn(&crate::surface::ElementDamage) -> f64| d.iter().map(f).collect::<Vec<f64>>();
        let cycles_per_year: f64 = models.iter().map(|m| m.params().cycles_per_year).sum();
        ElementFields {
            wear_kang2008: field(&|e| e.wear_kang2008 * 1e3),
            wear_kang2009: field(&|e| e.wear_kang2009 * 1e3),
            wear_constant: field(&|e| e.wear_constant * 1e3),
            creep: field(&|e| e.creep * 1e3),
            total: field(&|e| e.total * 1e3),
            mean_pressure: field(&|e| e.mean_pressure * 1e-6),
            loaded_time: field(&|e| e.loaded_time),
            cross_shear: field(&|e| e.cross_shear),
            wear_factor: field(&|e| e.wear_factor * 1e9),
            sliding_distance: field(&|e| {
                if cycles_per_year > 0.0 {
                    e.distance / cycles_per_year * 1e3
                } else {
                    0.0
                }
            }),
        }
    }

    /// The fields as the maps' columns.
    pub fn columns(&self) -> Vec<Column<'_>> {
        vec![
            Column::new("wear_kang2008[mm/yr]", "wear_kang2008_mm_per_yr", &self.wear_kang2008),
            Column::new("wear_kang2009[mm/yr]", "wear_kang2009_mm_per_yr", &self.wear_kang2009),
            Column::new("wear_constant[mm/yr]", "wear_constant_mm_per_yr", &self.wear_constant),
            Column::new("creep[mm]", "creep_mm", &self.creep),
            Column::new("total[mm]", "total_penetration_mm", &self.total),
            Column::new("mean_pressure[MPa]", "mean_pressure_MPa", &self.mean_pressure),
            Column::new("loaded_time[s/yr]", "loaded_time_s_per_yr", &self.loaded_time),
            Column::new("cross_shear[1]", "cross_shear", &self.cross_shear),
            Column::new("wear_factor[mm3/Nm]", "wear_factor_mm3_per_Nm", &self.wear_factor),
            Column::new(
                "sliding_distance[mm/cycle]",
                "sliding_distance_mm_per_cycle",
                &self.sliding_distance,
            ),
        ]
    }
}

/// Per-element fields of the surface a multi-year run leaves
/// ([`crate::model::evolution::WornSurface`]), in display units (mm, MPa, s).
pub struct WornFields {
    /// Wear over the whole service, mm.
    pub wear: Vec<f64>,
    /// Wear of the last year, mm.
    pub last_year_wear: Vec<f64>,
    /// Creep at the end of service, mm.
    pub creep: Vec<f64>,
    /// Total penetration (wear plus creep) at the end of service, mm.
    pub total: Vec<f64>,
    /// Largest in-contact mean pressure of the last year's cycles, MPa.
    pub mean_pressure: Vec<f64>,
    /// Loaded time over the whole service, s.
    pub loaded_time: Vec<f64>,
}

impl WornFields {
    /// The fields of `surface`.
    pub fn of(surface: &WornSurface) -> WornFields {
        let scaled = |v: &[f64], factor: f64| v.iter().map(|x| x * factor).collect::<Vec<f64>>();
        WornFields {
            wear: scaled(&surface.wear, 1e3),
            last_year_wear: scaled(&surface.last_year_wear, 1e3),
            creep: scaled(&surface.creep, 1e3),
            total: scaled(&surface.depth, 1e3),
            mean_pressure: scaled(&surface.mean_pressure, 1e-6),
            loaded_time: surface.loaded_time.clone(),
        }
    }

    /// The fields as the maps' columns.
    pub fn columns(&self) -> Vec<Column<'_>> {
        vec![
            Column::new("wear[mm]", "wear_mm", &self.wear),
            Column::new("last_year_wear[mm]", "last_year_wear_mm", &self.last_year_wear),
            Column::new("creep[mm]", "creep_mm", &self.creep),
            Column::new("total[mm]", "total_penetration_mm", &self.total),
            Column::new("mean_pressure[MPa]", "mean_pressure_MPa", &self.mean_pressure),
            Column::new("loaded_time[s]", "loaded_time_s", &self.loaded_time),
        ]
    }
}

/// One per-element field of a map: its CSV header (name and unit), its VTK name and its
/// values in the mesh's order.
pub struct Column<'a> {
    /// The CSV header, `name[unit]`.
    pub header: &'static str,
    /// The VTK scalar's name, `name_unit`.
    pub vtk_name: &'static str,
    /// One value per element.
    pub values: &'a [f64],
}

impl<'a> Column<'a> {
    /// A column of `values`.
    pub fn new(header: &'static str, vtk_name: &'static str, values: &'a [f64]) -> Column<'a> {
        Column {
            header,
            vtk_name,
            values,
        }
    }
}

/// The per-element map as CSV: one row per element of the cup mesh (docs/model.md sections
/// 5-7), positions in the cup frame (e1, e2, p), mm, then `columns`.
pub fn maps_csv(mesh: &CupMesh, columns: &[Column]) -> String {
    let mut out = String::with_capacity(mesh.len() * (60 + 14 * columns.len()));
    out.push_str("theta[deg],phi[deg],x[mm],y[mm],z[mm],area[mm2]");
    for c in columns {
        out.push(',');
        out.push_str(c.header);
    }
    out.push('\n');
    for row in 0..mesh.rows() {
        for col in 0..mesh.cols() {
            let j = row * mesh.cols() + col;
            let u = mesh.direction(row, col) * (mesh.radius * 1e3);
            let _ = write!(
                out,
                "{:.6},{:.6},{:.6},{:.6},{:.6},{:.6e}",
                mesh.row_theta[row].to_degrees(),
                mesh.col_phi[col].to_degrees(),
                u.x,
                u.y,
                u.z,
                mesh.area(j) * 1e6
            );
            for c in columns {
                let _ = write!(out, ",{:.6e}", c.values[j]);
            }
            out.push('\n');
        }
    }
    out
}

/// The cup surface as a legacy VTK unstructured grid (read by ParaView, VTK and meshio),
/// titled `what` (one line): corner points in the cup frame (mm), one quad per element (the
/// pole row's quads have two coincident corners), the area and `columns` as cell data.
pub fn vtk(mesh: &CupMesh, what: &str, columns: &[Column]) -> String {
    let (rows, cols) = (mesh.rows(), mesh.cols());
    let mut out = String::with_capacity(mesh.len() * (100 + 14 * columns.len()));
    let _ = writeln!(
        out,
        "# vtk DataFile Version 3.0\nhipwear cup surface {what} (cup frame e1, e2, pole; mm)\nASCII\nDATASET UNSTRUCTURED_GRID"
    );
    let _ = writeln!(out, "POINTS {} double", (rows + 1) * cols);
    let r = mesh.radius * 1e3;
    for i in 0..=rows {
        let theta = if i < rows {
            mesh.row_bounds[i].0
        } else {
            mesh.row_bounds[rows - 1].1
        };
        for j in 0..cols {
            let phi = j as f64 * mesh.azimuth_step;
            let _ = writeln!(
                out,
                "{:.6} {:.6} {:.6}",
                r * theta.sin_p() * phi.cos_p(),
                r * theta.sin_p() * phi.sin_p(),
                r * theta.cos_p()
            );
        }
    }
    let _ = writeln!(out, "CELLS {} {}", mesh.len(), 5 * mesh.len());
    for i in 0..rows {
        for j in 0..cols {
            let next = (j + 1) % cols;
            let _ = writeln!(
                out,
                "4 {} {} {} {}",
                i * cols + j,
                i * cols + next,
                (i + 1) * cols + next,
                (i + 1) * cols + j
            );
        }
    }
    let _ = writeln!(out, "CELL_TYPES {}", mesh.len());
    // VTK_QUAD.
    out.push_str(&"9\n".repeat(mesh.len()));
    let _ = writeln!(out, "CELL_DATA {}", mesh.len());
    let area: Vec<f64> = (0..mesh.len()).map(|j| mesh.area(j) * 1e6).collect();
    let area = Column::new("area[mm2]", "area_mm2", &area);
    for c in std::iter::once(&area).chain(columns) {
        let _ = writeln!(out, "SCALARS {} double 1\nLOOKUP_TABLE default", c.vtk_name);
        for v in c.values {
            let _ = writeln!(out, "{v:.6e}");
        }
    }
    out
}
