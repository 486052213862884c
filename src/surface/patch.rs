//! The contact-patch search (docs/model.md section 4): the rows the patch spans and, in each, the
//! column span found directly from spherical trigonometry, so that only the elements inside
//! the patch are touched. Never a scan of the whole mesh.

use super::mesh::CupMesh;
use crate::math::PortableMath;
use nalgebra::Vector3;
use std::ops::Range;

/// A patch: its centre direction in the cup frame and its size.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Patch {
    /// Unit normal `n` in the cup frame `(e1, e2, p)`.
    pub normal: Vector3<f64>,
    /// Half-angle `psi_max`, rad.
    pub half_angle: f64,
    /// `|u - n|^2` bound of the patch, `2 (1 - cos psi_max)`, 1.
    pub chord2_limit: f64,
}

/// Whether the unit direction `u` lies inside the patch: `|u - n|^2 < 2 (1 - cos psi_max)`.
/// The one predicate of the patch search and of its brute-force check.
pub fn inside(u: &Vector3<f64>, patch: &Patch) -> bool {
    chord2(u, &patch.normal) < patch.chord2_limit
}

/// `|u - n|^2 = 2 (1 - u.n)` of two unit vectors, 1.
pub fn chord2(u: &Vector3<f64>, n: &Vector3<f64>) -> f64 {
    2.0 * (1.0 - u.dot(n))
}

impl CupMesh {
    /// Calls `visit(row, columns)` for every run of candidate columns of the patch (at most
    /// two per row, where it wraps past azimuth 0). Candidates are the exact span widened by
    /// one column each side; test each with [`inside`].
    pub fn patch_spans(&self, patch: &Patch, visit: impl FnMut(usize, Range<usize>)) {
        self.patch_spans_in(patch, 0..self.rows(), visit)
    }

    /// [`CupMesh::patch_spans`] on the rows `within` only.
    pub fn patch_spans_in(&self, patch: &Patch, within: Range<usize>, mut visit: impl FnMut(usize, Range<usize>)) {
        let n = &patch.normal;
        let theta_n = n.xy().norm().atan2_p(n.z);
        let phi_n = n.y.atan2_p(n.x).rem_euclid(std::f64::consts::TAU);
        let (sin_n, cos_n) = theta_n.sin_cos_p();
        let step = self.polar_step;
        let first = ((theta_n - patch.half_angle) / step).floor() - 1.0;
        let last = ((theta_n + patch.half_angle) / step).ceil() + 1.0;
        let rows = self.rows();
        let first = first.max(0.0) as usize;
        let last = (last.max(0.0) as usize).min(rows.saturating_sub(1));
        let cols = self.cols();
        let cos_limit = 1.0 - 0.5 * patch.chord2_limit;
        for row in first.max(within.start)..(last + 1).min(within.end).min(rows) {
            let (sin_r, cos_r) = self.row_trig[row];
            let denominator = sin_r * sin_n;
            let half_width = if denominator < 1e-12 {
                if cos_r * cos_n >= cos_limit - 1e-9 {
                    std::f64::consts::PI
                } else {
                    continue;
                }
            } else {
                let x = (cos_limit - cos_r * cos_n) / denominator;
                if x > 1.0 + 1e-9 {
                    continue;
                }
                x.clamp(-1.0, 1.0).acos_p()
            };
            // Columns whose centre azimuth (j + 1/2) step lies within half_width of phi_n.
            let lo = floor_to_int((phi_n - half_width) / self.azimuth_step - 0.5) - 1;
            let hi = ceil_to_int((phi_n + half_width) / self.azimuth_step - 0.5) + 1;
            if hi - lo + 1 >= cols as i64 {
                visit(row, 0..cols);
                continue;
            }
            let start = wrap_column(lo, cols as i64) as usize;
            let count = (hi - lo + 1) as usize;
            if start + count <= cols {
                visit(row, start..start + count);
            } else {
                visit(row, start..cols);
                visit(row, 0..start + count - cols);
            }
        }
    }
}

/// `floor(x)` as an integer, for `|x| < 2^62`: `f64::floor` and `f64::ceil` are library
/// calls on the baseline x86_64 target (no SSE4.1), which took a fifth of the patch search's
/// time (`perf`, one walking cycle).
#[inline(always)]
fn floor_to_int(x: f64) -> i64 {
    let t = x as i64;
    t - i64::from(t as f64 > x)
}

/// `ceil(x)` as an integer, for `|x| < 2^62`.
#[inline(always)]
fn ceil_to_int(x: f64) -> i64 {
    let t = x as i64;
    t + i64::from((t as f64) < x)
}

/// `column mod cols` in `0..cols`: `rem_euclid` without its integer division (about a
/// twentieth of the patch search's time) where `column` lies in `-cols..2 cols`, as the first
/// column of a span does (the patch's azimuth in `[0, 2 pi)`, its half-width at most pi).
#[inline(always)]
fn wrap_column(column: i64, cols: i64) -> i64 {
    if column < 0 {
        if column >= -cols {
            column + cols
        } else {
            column.rem_euclid(cols)
        }
    } else if column >= cols {
        if column < 2 * cols {
            column - cols
        } else {
            column.rem_euclid(cols)
        }
    } else {
        column
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn found(mesh: &CupMesh, patch: &Patch) -> Vec<usize> {
        let mut hits = Vec::new();
        mesh.patch_spans(patch, |row, cols| {
            for col in cols {
                if inside(&mesh.direction(row, col), patch) {
                    hits.push(row * mesh.cols() + col);
                }
            }
        });
        hits.sort_unstable();
        hits
    }

    fn brute_force(mesh: &CupMesh, patch: &Patch) -> Vec<usize> {
        (0..mesh.rows())
            .flat_map(|row| (0..mesh.cols()).map(move |col| (row, col)))
            .filter(|&(row, col)| inside(&mesh.direction(row, col), patch))
            .map(|(row, col)| row * mesh.cols() + col)
            .collect()
    }

    #[test]
    fn the_search_finds_exactly_what_a_brute_force_scan_finds() {
        let mut rand = crate::testing::uniform(7);
        for rho in [8, 36, 90, 180] {
            let mesh = CupMesh::new(rho, 0.01408, 80f64.to_radians() + 0.3 * PI / f64::from(rho));
            let mut cases: Vec<(f64, f64, f64)> = (0..40)
                .map(|_| (rand() * 1.7, rand() * 2.0 * PI, 0.02 + rand() * 1.2))
                .collect();
            // At the pole, on the rim, beyond the rim, across azimuth 0, tiny and huge patches.
            cases.extend([
                (0.0, 0.0, 0.3),
                (1e-9, 1.0, 0.05),
                (80f64.to_radians(), 0.0, 0.4),
                (PI / 2.0, 2.0 * PI - 1e-3, 0.3),
                (1.6, 3.0, 0.2),
                (0.4, 0.001, 1e-3),
                (0.7, 2.0, 1.5),
            ]);
            for (theta, phi, half_angle) in cases {
                let normal = Vector3::new(theta.sin() * phi.cos(), theta.sin() * phi.sin(), theta.cos());
                let patch = Patch {
                    normal,
                    half_angle,
                    chord2_limit: 2.0 * (1.0 - half_angle.cos()),
                };
                assert_eq!(
                    found(&mesh, &patch),
                    brute_force(&mesh, &patch),
                    "rho {rho}, theta {theta}, phi {phi}, psi {half_angle}"
                );
            }
        }
    }

    #[test]
    fn spans_within_rows_are_the_spans_of_those_rows() {
        let mesh = CupMesh::new(90, 0.01408, 80f64.to_radians() + 0.3 * PI / 90.0);
        let normal = Vector3::new(0.5f64.sin(), 0.0, 0.5f64.cos());
        let patch = Patch {
            normal,
            half_angle: 0.4,
            chord2_limit: 2.0 * (1.0 - 0.4f64.cos()),
        };
        let mut all = Vec::new();
        mesh.patch_spans(&patch, |row, cols| all.push((row, cols)));
        let rows = all.first().unwrap().0..all.last().unwrap().0 + 1;
        assert!(rows.len() > 10);
        for within in [
            0..mesh.rows(),
            rows.start + 3..rows.end - 4,
            0..rows.start,
            rows.end..mesh.rows() + 5,
        ] {
            let mut got = Vec::new();
            mesh.patch_spans_in(&patch, within.clone(), |row, cols| got.push((row, cols)));
            let expected: Vec<_> = all.iter().filter(|(row, _)| within.contains(row)).cloned().collect();
            assert_eq!(got, expected, "rows {within:?}");
        }
    }

    #[test]
    fn wrapped_columns_are_the_remainders() {
        for cols in [16i64, 720] {
            for column in -3 * cols..3 * cols {
                assert_eq!(wrap_column(column, cols), column.rem_euclid(cols), "{column} of {cols}");
            }
        }
    }

    #[test]
    fn integer_floor_and_ceiling_are_the_library_ones() {
        let mut rand = crate::testing::uniform(11);
        let mut cases: Vec<f64> = (0..10_000).map(|_| (rand() - 0.5) * 2e4).collect();
        cases.extend([
            0.0,
            -0.0,
            1.0,
            -1.0,
            0.5,
            -0.5,
            1e-300,
            -1e-300,
            719.999999999,
            -720.0,
            3.0e15,
        ]);
        for x in cases {
            assert_eq!(floor_to_int(x), x.floor() as i64, "floor {x}");
            assert_eq!(ceil_to_int(x), x.ceil() as i64, "ceil {x}");
        }
    }
}
