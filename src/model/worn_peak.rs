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
//!
//! A point's mean pressure in a year is the largest of the year's blocks' at that point, and a
//! block's falls steeply where the point leaves the patch for part of its cycle, so the field
//! has creases, and on a crease that none of the pattern's directions follows the search stops
//! short of the crease's highest point. So the search goes on from where it stopped with the
//! pattern turned by 22.5 deg, and again unturned, while that gains; and it starts again from
//! each other local maximum of the elements' values within 1% of the largest
//! (`search_starts`). The year's value is the highest any start reaches.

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
/// The search starts from each local maximum of the year's element map at least this share
/// of the largest element value, 1: an element below the surface's highest point by more
/// than 1% of it would need a bend of the depth a few times sharper than any the accuracy
/// study meets (there the largest element falls short by at most 1.5e-3, docs/accuracy.md).
const START_SHARE: f64 = 0.99;
/// Most rounds of a climb ([`ServiceRecord::climb`]).
const ROUNDS: usize = 6;
/// `(cos, sin)` of 22.5 deg, the turned pattern's angle.
const TURNED: (f64, f64) = (0.923_879_532_511_286_7, 0.382_683_432_365_089_8);
/// Most starts of the search in a year.
const MAX_STARTS: usize = 8;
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
    /// and where it lies (a unit direction of the cup frame): the highest of the pattern
    /// searches ([`ServiceRecord::climb`]) from the local maxima of `map`, the year's largest
    /// mean pressure at each element centre, Pa, that [`search_starts`] picks; a start within
    /// a polar step of an earlier search's end is left out. 0 where `map` holds no load.
    pub(crate) fn largest_mean_pressure(
        &self,
        rules: &PointRules,
        mesh: &CupMesh,
        year: usize,
        map: &[f64],
        threads: &KernelThreads,
    ) -> (f64, Vector3<f64>) {
        let mut best = (0.0, Vector3::z());
        let mut ends: Vec<Vector3<f64>> = Vec::new();
        for j in search_starts(mesh, map) {
            let u = mesh.direction(j / mesh.cols(), j % mesh.cols());
            if ends.iter().any(|e| (e - u).norm() < mesh.polar_step) {
                continue;
            }
            let found = self.climb(rules, mesh, year, u, threads);
            ends.push(found.1);
            if found.0 > best.0 {
                best = found;
            }
        }
        best
    }

    /// The highest point of year `year`'s mean pressure that the pattern search of the
    /// module docs reaches from the unit direction `start`, Pa, and where it lies: rounds of
    /// [`ServiceRecord::pattern_pass`], each from where the last ended, the pattern turned
    /// by 22.5 deg every other round (on a crease that no direction of the pattern follows,
    /// the turned pattern's may), until a round after the first gains nothing or
    /// [`ROUNDS`] are done.
    pub(crate) fn climb(
        &self,
        rules: &PointRules,
        mesh: &CupMesh,
        year: usize,
        start: Vector3<f64>,
        threads: &KernelThreads,
    ) -> (f64, Vector3<f64>) {
        let mut scratch = [Accumulators::new(1), Accumulators::new(1)];
        let mut best = (self.serve_point(rules, &start, year, &mut scratch[0]).1, start);
        for round in 0..ROUNDS {
            let turn = if round % 2 == 0 { (1.0, 0.0) } else { TURNED };
            let reached = self.pattern_pass(rules, mesh, year, best, turn, threads, &mut scratch);
            let gained = reached.0 > best.0;
            best = reached;
            if round > 0 && !gained {
                break;
            }
        }
        best
    }

    /// One pass of the pattern search from `from` (its value, Pa, and its unit direction):
    /// the eight neighbours of [`NEIGHBOURS`] turned by `turn` (`(cos, sin)` of the angle)
    /// at a spacing of one polar step, the search moving to the highest while it lies above
    /// the centre and the spacing halved when none does, down to [`SMALLEST_SPACING`]. Each
    /// step's neighbours are served half on the helper of `threads`, with the second of
    /// `scratch`: the same result on one thread or two.
    #[allow(clippy::too_many_arguments)]
    fn pattern_pass(
        &self,
        rules: &PointRules,
        mesh: &CupMesh,
        year: usize,
        from: (f64, Vector3<f64>),
        turn: (f64, f64),
        threads: &KernelThreads,
        scratch: &mut [Accumulators; 2],
    ) -> (f64, Vector3<f64>) {
        let ((mut best, mut centre), (cos, sin)) = (from, turn);
        let [mine, theirs] = scratch;
        let serve = |values: &mut [f64], points: &[Vector3<f64>], scratch: &mut Accumulators| {
            for (v, u) in values.iter_mut().zip(points) {
                *v = self.serve_point(rules, u, year, scratch).1;
            }
        };
        let mut spacing = mesh.polar_step;
        while spacing >= SMALLEST_SPACING * mesh.polar_step {
            for _ in 0..MOVES {
                let (e_theta, e_phi) = tangent_frame(&centre);
                let points = NEIGHBOURS.map(|(a, b)| {
                    let (a, b) = (a * cos - b * sin, a * sin + b * cos);
                    (centre + (e_theta * a + e_phi * b) * spacing).normalize()
                });
                let mut values = [0.0; NEIGHBOURS.len()];
                let (first, second) = values.split_at_mut(NEIGHBOURS.len() / 2);
                let (near, far) = points.split_at(NEIGHBOURS.len() / 2);
                threads.join(|| serve(second, far, theirs), || serve(first, near, mine));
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

/// The elements the yearly search starts from: those of `map` (a value per element of `mesh`)
/// above zero, at least as high as each of their eight neighbours (the azimuth wraps round)
/// and at least [`START_SHARE`] of the largest, highest first, at most [`MAX_STARTS`].
pub(crate) fn search_starts(mesh: &CupMesh, map: &[f64]) -> Vec<usize> {
    let (rows, cols) = (mesh.rows(), mesh.cols());
    debug_assert_eq!(map.len(), rows * cols);
    let largest = map.iter().copied().fold(0.0, f64::max);
    let peak = |j: usize| {
        let (row, col) = (j / cols, j % cols);
        let mut neighbours = (row.saturating_sub(1)..(row + 2).min(rows))
            .flat_map(|r| [cols - 1, 0, 1].map(|c| r * cols + (col + c) % cols))
            .filter(|&k| k != j);
        neighbours.all(|k| map[j] >= map[k])
    };
    let mut starts: Vec<usize> = (0..map.len())
        .filter(|&j| map[j] > 0.0 && map[j] >= START_SHARE * largest && peak(j))
        .collect();
    starts.sort_by(|&a, &b| map[b].total_cmp(&map[a]).then(a.cmp(&b)));
    starts.truncate(MAX_STARTS);
    starts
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
