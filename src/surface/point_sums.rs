//! A run's kept samples in vector lanes, and the surface kernel's sums at any point of the cup
//! (docs/accuracy.md, "Maxima between the element centres").
//!
//! The kernel evaluates each sample's pressure, slip and slip direction at the element
//! centres; all three are closed forms of the position on the cup (Eq. 11 and the head
//! surface's velocity, docs/model.md sections 2 and 5), so the same sums can be taken at any
//! unit direction `u` of the cup frame from the samples alone: `sum P ds`, `sum P dt`,
//! `sum dt`, the orientation tensor's `sum P ds dx^2` and `sum P ds dx dy`, and `sum ds`.
//! Either every sample counts as in contact (inside the region that every patch holds, where
//! [`super::peak_search`] searches), or a point lies `depth` outside the original sphere and
//! counts where its compression less the depth is positive, as an element of the updated
//! surface does ([`crate::surface::engine::kernel`]).
//!
//! The sums run in the kernel's vector lanes (`crate::surface::engine::lanes`), eight samples
//! a block, with additions, differences, products, quotients and square roots only, which
//! every instruction set rounds alike: the same bits on AVX-512, AVX2 and the portable lanes
//! (tested).

use super::engine::kernel::InstructionSet;
#[cfg(target_arch = "x86_64")]
use super::engine::lanes::{Avx2, Avx512};
use super::engine::lanes::{Lanes, Portable};
use super::peak_search::PeakSample;
use crate::contact::ContactLaw;
use nalgebra::Vector3;

/// Samples a [`SampleBlock`] holds: the lanes the sums run in.
const LANES: usize = 8;

/// A block of [`LANES`] samples, a lane each (a block's tail past the samples has zeros,
/// which add nothing).
#[derive(Debug, Clone, Copy, Default)]
struct SampleBlock {
    /// Contact normal, 1.
    normal: [[f64; LANES]; 3],
    /// Eccentricity `e`, m.
    eccentricity: [f64; LANES],
    /// Sample weight, s.
    dt: [f64; LANES],
    /// `w = R_c omega`, m/s.
    w: [[f64; LANES]; 3],
    /// `o = x' - omega x x`, m/s.
    o: [[f64; LANES]; 3],
    /// Contact-path mode: the path's slip speed `|v_c|` (m/s) and unit direction in (e1, e2).
    path_speed: [f64; LANES],
    path_direction: [[f64; LANES]; 2],
}

/// The kernel's sums at one point of the cup over a run's samples.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct PointSums {
    /// `sum P ds`, N/m.
    pub(crate) work: f64,
    /// `sum P dt`, Pa s.
    pub(crate) pressure_time: f64,
    /// `sum dt` in contact, s.
    pub(crate) time: f64,
    /// `sum P ds dx^2` in the point's tangent frame, N/m.
    pub(crate) tensor_xx: f64,
    /// `sum P ds dx dy`, N/m.
    pub(crate) tensor_xy: f64,
    /// `sum ds` in contact, m.
    pub(crate) distance: f64,
}

/// Which samples count at a point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Counted {
    /// Every sample, as if in contact.
    Every,
    /// Those that compress a surface lying the given depth (m) outside the original sphere.
    InContactAtDepth(f64),
}

/// A run's samples in blocks of lanes.
#[derive(Debug, Clone, Default)]
pub(crate) struct SampleLanes {
    blocks: Vec<SampleBlock>,
    /// Samples held, 1.
    len: usize,
    /// Whether the slip is the contact path's.
    contact_path: bool,
}

impl SampleLanes {
    /// Room for `samples` samples, so that pushing that many does not allocate.
    pub(crate) fn with_capacity(samples: usize) -> SampleLanes {
        SampleLanes {
            blocks: Vec::with_capacity(samples.div_ceil(LANES)),
            ..SampleLanes::default()
        }
    }

    /// The lanes of `samples`, in order.
    pub(crate) fn of(samples: &[PeakSample]) -> SampleLanes {
        let mut lanes = SampleLanes::with_capacity(samples.len());
        for s in samples {
            lanes.push(s);
        }
        lanes
    }

    /// Samples held, 1.
    pub(crate) fn len(&self) -> usize {
        self.len
    }

    /// Appends one sample.
    pub(crate) fn push(&mut self, s: &PeakSample) {
        let l = self.len % LANES;
        if l == 0 {
            self.blocks.push(SampleBlock::default());
        }
        if self.len == 0 {
            self.contact_path = s.path.is_some();
        }
        self.len += 1;
        let b = self.blocks.last_mut().expect("a block was pushed");
        for i in 0..3 {
            (b.normal[i][l], b.w[i][l], b.o[i][l]) = (s.normal[i], s.w[i], s.o[i]);
        }
        (b.eccentricity[l], b.dt[l]) = (s.eccentricity, s.dt);
        if let Some(p) = s.path.filter(|_| s.dt > 0.0) {
            b.path_speed[l] = p.ds / s.dt;
            (b.path_direction[0][l], b.path_direction[1][l]) = p.direction;
        }
    }

    /// The sums at the unit direction `u` with tangent frame `(e_theta, e_phi)`, over the
    /// samples that `counted` takes, for the best instruction set of this CPU (the same sums
    /// on each: element-wise arithmetic, neither fused nor reordered).
    pub(crate) fn sums(
        &self,
        law: &ContactLaw,
        u: &Vector3<f64>,
        frame: (&Vector3<f64>, &Vector3<f64>),
        counted: Counted,
    ) -> PointSums {
        match (self.contact_path, counted) {
            (false, Counted::Every) => self.sums_for::<false, false>(law, u, frame, 0.0),
            (true, Counted::Every) => self.sums_for::<true, false>(law, u, frame, 0.0),
            (false, Counted::InContactAtDepth(d)) => self.sums_for::<false, true>(law, u, frame, d),
            (true, Counted::InContactAtDepth(d)) => self.sums_for::<true, true>(law, u, frame, d),
        }
    }

    /// [`SampleLanes::sums_with`] in the lanes of the best instruction set of this CPU.
    fn sums_for<const PATH: bool, const WORN: bool>(
        &self,
        law: &ContactLaw,
        u: &Vector3<f64>,
        frame: (&Vector3<f64>, &Vector3<f64>),
        depth: f64,
    ) -> PointSums {
        self.sums_on::<PATH, WORN>(InstructionSet::detect(), law, u, frame, depth)
    }

    /// [`SampleLanes::sums_with`] in the lanes of `set`, or in the portable lanes where this
    /// CPU lacks it.
    fn sums_on<const PATH: bool, const WORN: bool>(
        &self,
        set: InstructionSet,
        law: &ContactLaw,
        u: &Vector3<f64>,
        frame: (&Vector3<f64>, &Vector3<f64>),
        depth: f64,
    ) -> PointSums {
        match set {
            #[cfg(target_arch = "x86_64")]
            #[allow(unsafe_code)]
            // SAFETY: the CPU has AVX-512F (tested here), the requirement of
            // `target_feature(enable = "avx512f")` and of the `Avx512` lanes.
            InstructionSet::Avx512 if set.available() => unsafe {
                self.sums_avx512::<PATH, WORN>(law, u, frame, depth)
            },
            #[cfg(target_arch = "x86_64")]
            #[allow(unsafe_code)]
            // SAFETY: the CPU has AVX2 and FMA (tested here), the requirement of
            // `target_feature(enable = "avx2,fma")` and of the `Avx2` lanes.
            InstructionSet::Avx2 if set.available() => unsafe { self.sums_avx2::<PATH, WORN>(law, u, frame, depth) },
            _ => self.sums_with::<Portable, PATH, WORN>(law, u, frame, depth),
        }
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f")]
    fn sums_avx512<const PATH: bool, const WORN: bool>(
        &self,
        law: &ContactLaw,
        u: &Vector3<f64>,
        frame: (&Vector3<f64>, &Vector3<f64>),
        depth: f64,
    ) -> PointSums {
        self.sums_with::<Avx512, PATH, WORN>(law, u, frame, depth)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    fn sums_avx2<const PATH: bool, const WORN: bool>(
        &self,
        law: &ContactLaw,
        u: &Vector3<f64>,
        frame: (&Vector3<f64>, &Vector3<f64>),
        depth: f64,
    ) -> PointSums {
        self.sums_with::<Avx2, PATH, WORN>(law, u, frame, depth)
    }

    /// The sums at `u`, the slip the contact path's with `PATH`, else the head surface's;
    /// with `WORN`, only the samples whose compression exceeds `depth` (m), else every one.
    /// Each lane of a block accumulates into its own sum, whatever the width of `L` (a block
    /// is one vector of eight lanes or two of four), and the eight are added in lane order at
    /// the end: the same sums on every instruction set.
    #[inline(always)]
    fn sums_with<L: Lanes, const PATH: bool, const WORN: bool>(
        &self,
        law: &ContactLaw,
        u: &Vector3<f64>,
        (e_theta, e_phi): (&Vector3<f64>, &Vector3<f64>),
        depth: f64,
    ) -> PointSums {
        debug_assert!(LANES.is_multiple_of(L::WIDTH), "a block is whole vectors");
        let parts = LANES / L::WIDTH;
        let mut acc = [[L::splat(0.0); 6]; 2];
        let (r, c, stiffness) = (
            L::splat(law.head_radius),
            L::splat(law.clearance),
            L::splat(law.stiffness),
        );
        let (one, depth, tiny) = (L::splat(1.0), L::splat(depth), L::splat(f64::MIN_POSITIVE));
        for b in &self.blocks {
            for (part, sums) in acc.iter_mut().enumerate().take(parts) {
                // No closures here: a closure does not take its function's target features.
                let (e, dt): (L, L) = (load(&b.eccentricity, part), load(&b.dt, part));
                // Eq. 11: S = e cos psi - c - r (1 - sqrt(1 - (e/r)^2 sin^2 psi)).
                let cos_psi: L = dot(&b.normal, u, part);
                let sin2 = one.sub(cos_psi.mul(cos_psi));
                let e_r = e.div(r);
                let x = e_r.mul(e_r).mul(sin2.or_zero(sin2.positive()));
                let compression = e.mul(cos_psi).sub(c).sub(r.mul(x).div(one.add(one.sub(x).sqrt())));
                let pressure_dt = stiffness.mul(compression.sub(depth)).mul(dt);
                let (pressure_dt, counted_dt) = if WORN {
                    let inside = pressure_dt.positive();
                    (pressure_dt.or_zero(inside), dt.or_zero(inside))
                } else {
                    (pressure_dt, dt)
                };
                let (work, dx, dy, ds) = if PATH {
                    let speed: L = load(&b.path_speed, part);
                    (
                        pressure_dt.mul(speed),
                        load(&b.path_direction[0], part),
                        load(&b.path_direction[1], part),
                        speed.mul(counted_dt),
                    )
                } else {
                    // v = w x u + o along e_theta and e_phi (u x e_theta = e_phi, u x e_phi
                    // = -e_theta); the smallest normal number keeps 1/|v| finite.
                    let a = dot::<L>(&b.w, e_phi, part).add(dot(&b.o, e_theta, part));
                    let d = dot::<L>(&b.o, e_phi, part).sub(dot(&b.w, e_theta, part));
                    let speed2 = a.mul(a).add(d.mul(d)).add(tiny);
                    let inverse_speed = one.div(speed2.sqrt());
                    let speed = speed2.mul(inverse_speed);
                    (
                        pressure_dt.mul(speed2).mul(inverse_speed),
                        a.mul(inverse_speed),
                        d.mul(inverse_speed),
                        speed.mul(counted_dt),
                    )
                };
                let terms = [
                    work,
                    pressure_dt,
                    counted_dt,
                    work.mul(dx).mul(dx),
                    work.mul(dx).mul(dy),
                    ds,
                ];
                for (sum, term) in sums.iter_mut().zip(terms) {
                    *sum = sum.add(term);
                }
            }
        }
        let mut lanes = [[0.0; LANES]; 6];
        for (part, sums) in acc.iter().enumerate().take(parts) {
            for (lane, sum) in lanes.iter_mut().zip(sums) {
                sum.store(&mut lane[part * L::WIDTH..(part + 1) * L::WIDTH]);
            }
        }
        let [work, pressure_time, time, tensor_xx, tensor_xy, distance] = lanes.map(|s| s.iter().sum::<f64>());
        PointSums {
            work,
            pressure_time,
            time,
            tensor_xx,
            tensor_xy,
            distance,
        }
    }
}

/// Part `part` of a block's lanes, `L::WIDTH` of them.
#[inline(always)]
fn load<L: Lanes>(a: &[f64; LANES], part: usize) -> L {
    L::load(&a[part * L::WIDTH..(part + 1) * L::WIDTH])
}

/// `v . a` in part `part` of a block's lanes, the components added in order.
#[inline(always)]
fn dot<L: Lanes>(v: &[[f64; LANES]; 3], a: &Vector3<f64>, part: usize) -> L {
    load::<L>(&v[0], part)
        .mul(L::splat(a.x))
        .add(load::<L>(&v[1], part).mul(L::splat(a.y)))
        .add(load::<L>(&v[2], part).mul(L::splat(a.z)))
}

/// The tangent frame `(e_theta, e_phi)` of the unit direction `u` of the cup frame, the
/// element's own at an element centre; at the pole, `e_phi = e2`.
pub(crate) fn tangent_frame(u: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let e_phi = Vector3::new(-u.y, u.x, 0.0)
        .try_normalize(1e-300)
        .unwrap_or_else(Vector3::y);
    (e_phi.cross(u), e_phi)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::Params;
    use crate::surface::peak_search::PathSlip;

    /// Twenty samples about one normal, their penetrations rising, their slips turning.
    fn samples(path: bool) -> Vec<PeakSample> {
        let law = ContactLaw::from_params(&Params::default());
        let n = Vector3::new(0.2, -0.1, 1.0).normalize();
        (0..20)
            .map(|k| {
                let f = k as f64 / 20.0;
                PeakSample {
                    normal: n,
                    cos_edge: 0.9,
                    w: Vector3::new(0.01 * f, 0.02, -0.01) * law.cup_radius,
                    o: Vector3::new(1e-3, -2e-3 * f, 0.0),
                    dt: 1e-3,
                    eccentricity: law.clearance + 5e-6 * (1.0 + f),
                    path: path.then_some(PathSlip {
                        ds: 1e-5 * (1.0 + f),
                        direction: (f.cos(), f.sin()),
                    }),
                }
            })
            .collect()
    }

    #[test]
    fn every_instruction_set_gives_the_same_sums() {
        let law = ContactLaw::from_params(&Params::default());
        for path in [false, true] {
            let kept = samples(path);
            let run = SampleLanes::of(&kept);
            let u = (kept[0].normal + Vector3::new(0.01, -0.02, 0.0)).normalize();
            let (e_theta, e_phi) = tangent_frame(&u);
            let frame = (&e_theta, &e_phi);
            let all = |set| {
                [
                    run.sums_on::<false, false>(set, &law, &u, frame, 0.0),
                    run.sums_on::<true, false>(set, &law, &u, frame, 0.0),
                    run.sums_on::<false, true>(set, &law, &u, frame, 3e-6),
                    run.sums_on::<true, true>(set, &law, &u, frame, 3e-6),
                ]
            };
            let portable = all(InstructionSet::Portable);
            for set in [InstructionSet::Avx2, InstructionSet::Avx512] {
                if set.available() {
                    assert_eq!(all(set), portable, "{set:?}");
                }
            }
            // The sums of the run's own slip (the other mode's have no slip to weigh).
            for s in [portable[usize::from(path)], portable[2 + usize::from(path)]] {
                assert!(s.work > 0.0 && s.time > 0.0 && s.distance > 0.0, "{s:?}");
            }
        }
    }

    #[test]
    fn a_depth_leaves_out_the_samples_it_lifts_the_surface_above() {
        let law = ContactLaw::from_params(&Params::default());
        let kept = samples(false);
        let run = SampleLanes::of(&kept);
        let u = kept[0].normal;
        let (e_theta, e_phi) = tangent_frame(&u);
        let frame = (&e_theta, &e_phi);
        // At the patch centre the compression is the penetration, 5 to 9.75 um: a depth of
        // 7.4 um leaves the samples with f >= 0.5 in contact, ten of the twenty, each
        // pressed by its compression less the depth.
        let depth = 7.4e-6;
        let got = run.sums(&law, &u, frame, Counted::InContactAtDepth(depth));
        let (mut time, mut pressure_time) = (0.0, 0.0);
        for s in &kept {
            let compression = s.eccentricity - law.clearance;
            if compression > depth {
                time += s.dt;
                pressure_time += law.stiffness * (compression - depth) * s.dt;
            }
        }
        assert!((time - 10.0 * 1e-3).abs() < 1e-15, "{time}");
        assert!((got.time - time).abs() < 1e-15, "{} against {time}", got.time);
        assert!(
            (got.pressure_time - pressure_time).abs() < 1e-9 * pressure_time,
            "{} against {pressure_time}",
            got.pressure_time
        );
        let every = run.sums(&law, &u, frame, Counted::Every);
        assert!((every.time - 20.0 * 1e-3).abs() < 1e-15);
    }
}
