//! Each year's largest in-contact mean pressure on the updated surface, located between the
//! element centres (docs/accuracy.md, "Years on an updated surface").
//!
//! On a worn surface an element's pressure is `(K/Gamma) (S - depth_j)`, the small difference
//! between the spherical compression and the element's own depth, so the mean pressure
//! follows every bend of the depth magnified some 30 times, and the year's largest lies on a
//! bend narrower than a coarse grid's rows: the largest element misses it by an amount that
//! depends on where the nearest centre falls.
//!
//! Every element's service is its own: its depth is the sum of its own blocks' wear and creep,
//! each from the samples' pressures at its centre less its depth before the block; the
//! elements share only the head's placement, which the whole surface decides and which
//! converges with the grid as the cycle's figures do. So the service of any point of the cup
//! follows from the kept samples of every block: `ServicePoint::add` of the kernel's sums at
//! that point (`crate::surface::point_sums`), block after block, exactly as an element at
//! that point would have served. From the year's largest element, a pattern search walks to
//! the highest point of the year's mean pressure: the eight neighbours at a spacing of one
//! polar step, the spacing halved whenever the centre is the highest, down to
//! `SMALLEST_SPACING` of a polar step.

use super::evolution::{BlockRule, CreepForm, CycleLoad, ServicePoint};
use crate::contact::ContactLaw;
use crate::params::Params;
use crate::surface::cross_shear::OrientationTensor;
use crate::surface::damage::{element_damage, Activity, DamageSettings};
use crate::surface::point_sums::{tangent_frame, Counted, SampleLanes};
use crate::surface::{Accumulators, CupMesh, KernelThreads};
use nalgebra::Vector3;

/// Most samples a multi-year run keeps for the search (112 bytes each in lanes, 117 MB in
/// all: some 370 simulated cycles at the default accuracy's 3.9e-4 s); a longer run's yearly
/// largest mean pressures are the largest elements', and its summary says so
/// ([`YEARS_RECORD_FULL`]).
pub const MAX_KEPT_YEAR_SAMPLES: usize = 1 << 20;

/// The warning of a multi-year run whose samples were too many to keep.
pub const YEARS_RECORD_FULL: &str = "the run's surface updates simulate more than 1048576 wear samples, too many to keep, so each year's largest mean pressure is the largest element's, which falls short of the surface's on a bend of the worn depth narrower than the grid's rows (docs/accuracy.md, \"Years on an updated surface\"); run fewer years or fewer updates for the surface's";

/// The search's last spacing, in polar steps.
const SMALLEST_SPACING: f64 = 1e-3;
/// Most moves of the search at one spacing.
const MOVES: usize = 64;

/// One block of a multi-year run as the search needs it: its cycle's samples, its cycles,
/// its per-cycle damage settings (`super::evolution::per_cycle_settings`) and its contact
/// path's tensor (the global cross-shear mode).
#[derive(Debug, Clone)]
pub(crate) struct KeptBlock {
    pub(crate) samples: SampleLanes,
    pub(crate) cycles: f64,
    pub(crate) settings: DamageSettings,
    pub(crate) path_tensor: OrientationTensor,
}

/// The kept blocks of a multi-year run, in order, with the blocks each year ends at.
#[derive(Debug, Clone, Default)]
pub(crate) struct ServiceRecord {
    pub(crate) blocks: Vec<KeptBlock>,
    /// Year `y` (from 1) holds `blocks[year_ends[y - 2]..year_ends[y - 1]]`.
    pub(crate) year_ends: Vec<usize>,
}

/// What a point's service is evaluated with.
pub(crate) struct PointRules<'a> {
    pub(crate) params: &'a Params,
    pub(crate) law: ContactLaw,
    pub(crate) form: CreepForm,
    /// `cos` of the cup's opening angle: a point outside it is never loaded.
    pub(crate) cos_opening: f64,
}

impl ServiceRecord {
    /// The blocks of year `year` (from 1).
    fn year_blocks(&self, year: usize) -> std::ops::Range<usize> {
        let start = if year >= 2 { self.year_ends[year - 2] } else { 0 };
        start..self.year_ends[year - 1]
    }

    /// The service of the unit direction `u` (cup frame) up to the end of year `year`, as an
    /// element centred there would have served: its state, and the largest in-contact mean
    /// pressure of the year's cycles there, Pa (0 where none loads it or `u` lies outside the
    /// cup). `scratch` is a one-element sum the damage is evaluated from.
    pub(crate) fn serve_point(
        &self,
        rules: &PointRules,
        u: &Vector3<f64>,
        year: usize,
        scratch: &mut Accumulators,
    ) -> (ServicePoint, f64) {
        let mut point = ServicePoint::default();
        if u.z <= rules.cos_opening {
            return (point, 0.0);
        }
        let (e_theta, e_phi) = tangent_frame(u);
        let of_year = self.year_blocks(year);
        let mut largest = 0.0f64;
        for (k, b) in self.blocks[..of_year.end].iter().enumerate() {
            let s = b.samples.sums(
                &rules.law,
                u,
                (&e_theta, &e_phi),
                Counted::InContactAtDepth(point.depth()),
            );
            let load = (s.time > 0.0).then(|| {
                scratch.pressure_distance[0] = s.work;
                scratch.pressure_time[0] = s.pressure_time;
                scratch.contact_time[0] = s.time;
                scratch.distance[0] = s.distance;
                scratch.tensor_xx[0] = s.tensor_xx;
                scratch.tensor_xy[0] = s.tensor_xy;
                scratch.path_tensor = b.path_tensor;
                CycleLoad {
                    damage: element_damage(&[Activity::new(scratch, b.settings)], 0),
                    contact_time: s.time,
                    pressure_time: s.pressure_time,
                }
            });
            if let Some(l) = load.as_ref().filter(|_| of_year.contains(&k)) {
                largest = largest.max(l.damage.mean_pressure);
            }
            let rule = BlockRule {
                cycles: b.cycles,
                per_cycle: b.settings.year_factor,
                params: rules.params,
                form: rules.form,
            };
            point.add(load.as_ref(), &rule);
        }
        (point, largest)
    }

    /// The largest in-contact mean pressure of year `year` (from 1) on the cup surface, Pa,
    /// and where it lies (a unit direction of the cup frame): the pattern search of the module
    /// docs from the centre of element `start`, each step's neighbours served half on the
    /// helper of `threads` (the same result on one thread or two).
    pub(crate) fn largest_mean_pressure(
        &self,
        rules: &PointRules,
        mesh: &CupMesh,
        year: usize,
        start: usize,
        threads: &KernelThreads,
    ) -> (f64, Vector3<f64>) {
        let (mut mine, mut theirs) = (Accumulators::new(1), Accumulators::new(1));
        let mut centre = mesh.direction(start / mesh.cols(), start % mesh.cols());
        let mut best = self.serve_point(rules, &centre, year, &mut mine).1;
        let mut spacing = mesh.polar_step;
        while spacing >= SMALLEST_SPACING * mesh.polar_step {
            for _ in 0..MOVES {
                let (e_theta, e_phi) = tangent_frame(&centre);
                let points = NEIGHBOURS.map(|(a, b)| (centre + (e_theta * a + e_phi * b) * spacing).normalize());
                let mut values = [0.0; NEIGHBOURS.len()];
                let (first, second) = values.split_at_mut(NEIGHBOURS.len() / 2);
                let (near, far) = points.split_at(NEIGHBOURS.len() / 2);
                let serve = |values: &mut [f64], points: &[Vector3<f64>], scratch: &mut Accumulators| {
                    for (v, u) in values.iter_mut().zip(points) {
                        *v = self.serve_point(rules, u, year, scratch).1;
                    }
                };
                threads.join(|| serve(second, far, &mut theirs), || serve(first, near, &mut mine));
                let mut moved = None;
                for (v, u) in values.into_iter().zip(points) {
                    if v > best {
                        (best, moved) = (v, Some(u));
                    }
                }
                match moved {
                    Some(u) => centre = u,
                    None => break,
                }
            }
            spacing *= 0.5;
        }
        (best, centre)
    }
}

/// The eight neighbours of a point of the search, in its tangent frame's axes.
const NEIGHBOURS: [(f64, f64); 8] = [
    (1.0, 0.0),
    (-1.0, 0.0),
    (0.0, 1.0),
    (0.0, -1.0),
    (1.0, 1.0),
    (1.0, -1.0),
    (-1.0, 1.0),
    (-1.0, -1.0),
];
