//! The cup mesh (docs/model.md section 4): a spherical grid about the cup pole, polar and
//! azimuthal steps of pi/rho, a partial last row where the opening angle is not a multiple of
//! the step, exact element areas.

use crate::math::PortableMath;
use nalgebra::Vector3;
use std::f64::consts::PI;

/// The grid's rows (polar bands) and columns (azimuthal sectors), with per-row and
/// per-column tables so that no element stores its own geometry.
#[derive(Debug, Clone, PartialEq)]
pub struct CupMesh {
    /// Mesh resolution `rho`, 1.
    pub resolution: u32,
    /// Cup radius `R_c`, m.
    pub radius: f64,
    /// Polar step `pi/rho`, rad.
    pub polar_step: f64,
    /// Azimuthal step `pi/rho`, rad.
    pub azimuth_step: f64,
    /// Polar bounds of each row `(theta_1, theta_2)`, rad.
    pub row_bounds: Vec<(f64, f64)>,
    /// Polar angle of each row's centre, rad.
    pub row_theta: Vec<f64>,
    /// `(sin, cos)` of each row's centre angle.
    pub row_trig: Vec<(f64, f64)>,
    /// Area of one element of each row, `R_c^2 dphi (cos theta_1 - cos theta_2)`, m^2.
    pub row_area: Vec<f64>,
    /// Azimuth of each column's centre, rad.
    pub col_phi: Vec<f64>,
    /// `(sin, cos)` of each column's centre azimuth.
    pub col_trig: Vec<(f64, f64)>,
    /// Sine of each column's centre azimuth (contiguous, for the accumulation kernel).
    pub col_sin: Vec<f64>,
    /// Cosine of each column's centre azimuth.
    pub col_cos: Vec<f64>,
}

impl CupMesh {
    /// The mesh of resolution `rho` on a cup of radius `radius` (m) spanning polar angles up to
    /// `opening_angle` (rad).
    pub fn new(resolution: u32, radius: f64, opening_angle: f64) -> CupMesh {
        let step = PI / f64::from(resolution);
        let whole = (opening_angle / step * (1.0 + 1e-12)).floor() as usize;
        let mut row_bounds: Vec<(f64, f64)> = (0..whole).map(|i| (i as f64 * step, (i + 1) as f64 * step)).collect();
        if let Some(last) = row_bounds.last_mut() {
            if (last.1 - opening_angle).abs() < 1e-12 * step.max(opening_angle) {
                last.1 = opening_angle;
            }
        }
        let covered = row_bounds.last().map_or(0.0, |b| b.1);
        if opening_angle - covered > 1e-12 * step {
            row_bounds.push((covered, opening_angle));
        }
        let n_phi = 2 * resolution as usize;
        let col_phi: Vec<f64> = (0..n_phi).map(|j| (j as f64 + 0.5) * step).collect();
        let row_theta: Vec<f64> = row_bounds.iter().map(|(a, b)| 0.5 * (a + b)).collect();
        CupMesh {
            resolution,
            radius,
            polar_step: step,
            azimuth_step: step,
            row_area: row_bounds
                .iter()
                .map(|(a, b)| radius * radius * step * 2.0 * (0.5 * (a + b)).sin_p() * (0.5 * (b - a)).sin_p())
                .collect(),
            row_trig: row_theta.iter().map(|t| t.sin_cos_p()).collect(),
            col_trig: col_phi.iter().map(|p| p.sin_cos_p()).collect(),
            col_sin: col_phi.iter().map(|p| p.sin_p()).collect(),
            col_cos: col_phi.iter().map(|p| p.cos_p()).collect(),
            row_theta,
            row_bounds,
            col_phi,
        }
    }

    /// Number of rows (polar bands).
    pub fn rows(&self) -> usize {
        self.row_bounds.len()
    }

    /// Number of columns (azimuthal sectors), `2 rho`.
    pub fn cols(&self) -> usize {
        self.col_phi.len()
    }

    /// Number of elements.
    pub fn len(&self) -> usize {
        self.rows() * self.cols()
    }

    /// Whether the mesh has no element (never: rho >= 8).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Area of element `index` (row-major: `row * cols + col`), m^2.
    pub fn area(&self, index: usize) -> f64 {
        self.row_area[index / self.cols()]
    }

    /// Unit direction of an element's centre in the cup frame `(e1, e2, p)`.
    pub fn direction(&self, row: usize, col: usize) -> Vector3<f64> {
        let (st, ct) = self.row_trig[row];
        let (sp, cp) = self.col_trig[col];
        Vector3::new(st * cp, st * sp, ct)
    }

    /// Cosine of the cup's opening angle (the last row's outer bound): a unit direction `u`
    /// of the cup frame lies on the cup where `u.z` is above it, 1.
    pub fn cos_opening(&self) -> f64 {
        self.row_bounds.last().map_or(1.0, |b| b.1.cos_p())
    }

    /// Exact area of the cap `2 pi R_c^2 (1 - cos opening)`, m^2.
    pub fn cap_area(&self) -> f64 {
        let opening = self.row_bounds.last().map_or(0.0, |b| b.1);
        4.0 * PI * self.radius * self.radius * (0.5 * opening).sin_p().powi(2)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn areas_sum_to_the_cap_for_every_resolution() {
        for rho in [8, 9, 45, 90, 180, 360, 720] {
            for opening in [PI / 2.0, 80f64.to_radians(), 100f64.to_radians()] {
                let mesh = CupMesh::new(rho, 0.01408, opening);
                let mut sum = 0.0;
                let mut compensation = 0.0;
                for i in 0..mesh.len() {
                    // Kahan summation, so that the test measures the areas, not the sum.
                    let y = mesh.area(i) - compensation;
                    let t = sum + y;
                    compensation = (t - sum) - y;
                    sum = t;
                }
                let rel = (sum - mesh.cap_area()).abs() / mesh.cap_area();
                assert!(rel < 1e-12, "rho {rho}, opening {opening}: {rel:e}");
            }
        }
    }

    #[test]
    fn hemisphere_has_rho_rows_and_a_partial_row_otherwise() {
        let mesh = CupMesh::new(360, 0.014, PI / 2.0);
        assert_eq!((mesh.rows(), mesh.cols(), mesh.len()), (180, 720, 129_600));
        let mesh = CupMesh::new(8, 0.014, 80f64.to_radians());
        // 80 deg / 22.5 deg = 3.56 rows: three whole and a partial one ending at 80 deg.
        assert_eq!(mesh.rows(), 4);
        assert!((mesh.row_bounds[3].1 - 80f64.to_radians()).abs() < 1e-15);
        assert!((mesh.row_theta[3] - 0.5 * (67.5f64 + 80.0).to_radians()).abs() < 1e-15);
    }
}
