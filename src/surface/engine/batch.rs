//! The batch types of the surface kernel: the samples taken and not yet applied, their
//! constants, their patch spans per row, and the views of the sums a thread applies them to.

use super::terms::ElementTerms;
use crate::surface::mesh::CupMesh;
use crate::surface::patch::Patch;
use nalgebra::Vector3;
use std::ops::Range;

/// Per-sample constants of the kernel, all in the cup frame.
#[derive(Debug, Clone, Copy)]
pub(crate) struct SampleTerms {
    /// Contact normal `n`, 1.
    pub(crate) normal: Vector3<f64>,
    /// Head angular velocity, rad/s.
    pub(crate) omega: Vector3<f64>,
    /// `x' - omega x x`: the head surface velocity at `R_c u` is `R_c omega x u + offset`, m/s.
    pub(crate) offset: Vector3<f64>,
    /// `R_c`, m.
    pub(crate) cup: f64,
    /// The head's eccentricity `e = c + delta` (Eq. 11), m.
    pub(crate) eccentricity: f64,
    /// Whether the sliding model is the contact path's.
    pub(crate) contact_path: bool,
    /// The contact patch, whose spans are found when the batch is applied.
    pub(crate) patch: Patch,
    /// The constants of the per-element arithmetic.
    pub(crate) element: ElementTerms,
    /// The sample's weight in the contact-path tensor, `f_n |v_c| dt`, N m, and the
    /// direction `(g1, g2)` of the contact centre's slip in (e1, e2), added when the batch is
    /// applied.
    pub(crate) path_weight: f64,
    pub(crate) path_direction: (f64, f64),
}

/// One run of candidate columns of a sample's patch on one row.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Span {
    /// Row index.
    pub(crate) row: u32,
    /// First column.
    pub(crate) start: u32,
    /// One past the last column.
    pub(crate) end: u32,
}

/// Samples taken but not yet applied to the sums: their constants, and the buffers their patch
/// spans are found into when the batch is applied. [`Batch::for_mesh`] reserves every buffer
/// for the largest batch its mesh can give, so that taking and applying samples never
/// allocates; a clone keeps the capacities.
#[derive(Debug)]
pub struct Batch {
    /// Each sample's constants.
    pub(crate) terms: Vec<SampleTerms>,
    /// The spans of the rows the calling thread applies (reused).
    pub(crate) mine: BatchSpans,
    /// The spans of the rows the helper thread applies (reused).
    pub(crate) theirs: BatchSpans,
    /// Candidate elements per row of a few samples, to split the batch between threads
    /// (reused).
    row_load: Vec<usize>,
}

/// Every sample's patch spans on a range of rows, sample after sample, each sample's in
/// increasing row order.
#[derive(Debug, Default)]
pub(crate) struct BatchSpans {
    spans: Vec<Span>,
    /// `spans[bounds[k]..bounds[k + 1]]` are sample k's.
    bounds: Vec<usize>,
}

impl BatchSpans {
    /// Empty buffers for `samples` samples of at most `spans_per_sample` spans each.
    fn with_capacity(samples: usize, spans_per_sample: usize) -> BatchSpans {
        BatchSpans {
            spans: Vec::with_capacity(samples * spans_per_sample),
            bounds: Vec::with_capacity(samples + 1),
        }
    }

    /// Finds the spans of `terms`' samples on the rows `rows` (replacing any held).
    ///
    /// The buffers are moved into locals while they fill: the two threads' `BatchSpans` sit
    /// side by side in a [`Batch`], so that pushing through `self` wrote both threads' vector
    /// lengths into one cache line, push after push, where both search at once (with locals
    /// the search is 2.6-3.1% of a two-thread run, `perf record`, against 2.7-6.6% through
    /// `self`); a local's length also stays in a register.
    pub(crate) fn find(&mut self, terms: &[SampleTerms], mesh: &CupMesh, rows: Range<usize>) {
        let mut spans = std::mem::take(&mut self.spans);
        let mut bounds = std::mem::take(&mut self.bounds);
        spans.clear();
        bounds.clear();
        bounds.push(0);
        for t in terms {
            mesh.patch_spans_in(&t.patch, rows.clone(), |row, cols| {
                spans.push(Span {
                    row: row as u32,
                    start: cols.start as u32,
                    end: cols.end as u32,
                })
            });
            bounds.push(spans.len());
        }
        self.spans = spans;
        self.bounds = bounds;
    }

    /// The samples `terms` with these spans, for the kernel.
    pub(crate) fn part<'a>(&'a self, terms: &'a [SampleTerms]) -> BatchPart<'a> {
        BatchPart {
            terms,
            spans: &self.spans,
            bounds: &self.bounds,
        }
    }
}

/// What the kernel applies: the samples' constants and their spans on some rows.
#[derive(Debug, Clone, Copy)]
pub(crate) struct BatchPart<'a> {
    /// Each sample's constants.
    pub(crate) terms: &'a [SampleTerms],
    /// Every sample's spans on the rows, sample after sample.
    pub(crate) spans: &'a [Span],
    /// `spans[bounds[k]..bounds[k + 1]]` are sample k's.
    pub(crate) bounds: &'a [usize],
}

impl BatchPart<'_> {
    /// The rows the spans lie in (empty without spans).
    pub(crate) fn rows(&self) -> Range<usize> {
        let first = self.spans.iter().map(|s| s.row as usize).min().unwrap_or(0);
        let end = self.spans.iter().map(|s| s.row as usize + 1).max().unwrap_or(0);
        first..end.max(first)
    }
}

impl Clone for Batch {
    /// The same samples, in buffers of the same capacities (the spans are found again when the
    /// batch is applied).
    fn clone(&self) -> Batch {
        let mut copy = Batch {
            terms: Vec::new(),
            mine: BatchSpans::default(),
            theirs: BatchSpans::default(),
            row_load: Vec::new(),
        };
        copy.clone_from(self);
        copy
    }

    /// The same samples in this batch's buffers, each reserved to at least the source's
    /// capacity (so that applying them allocates nothing); buffers as large already are
    /// reused, as when an FMU state is overwritten in place.
    fn clone_from(&mut self, source: &Batch) {
        /// Empties `v` and makes room for `capacity` elements, growing it to exactly that
        /// where it is smaller (an amortised `reserve` could double the capacities of a state
        /// and an instance each time one is copied into the other).
        fn emptied_with_room<T>(v: &mut Vec<T>, capacity: usize) {
            v.clear();
            v.reserve_exact(capacity);
        }
        let Batch {
            terms,
            mine,
            theirs,
            row_load,
        } = source;
        emptied_with_room(&mut self.terms, terms.capacity());
        self.terms.extend_from_slice(terms);
        for (to, from) in [(&mut self.mine, mine), (&mut self.theirs, theirs)] {
            emptied_with_room(&mut to.spans, from.spans.capacity());
            emptied_with_room(&mut to.bounds, from.bounds.capacity());
        }
        emptied_with_room(&mut self.row_load, row_load.capacity());
    }
}

/// Samples per batch: a row's sums are read and written once per batch.
pub const BATCH_SAMPLES: usize = 64;

impl Batch {
    /// An empty batch for samples on `mesh`, its buffers reserved for `BATCH_SAMPLES`
    /// samples whose patches cover the whole mesh: a patch gives at most two spans per row
    /// (one row's columns wrap around at most once). The span buffers take
    /// `2 BATCH_SAMPLES rows` spans of 12 bytes each, 276 kB at rho = 360; pages never written
    /// to are never resident.
    pub fn for_mesh(mesh: &CupMesh) -> Batch {
        let spans_per_sample = 2 * mesh.rows();
        Batch {
            terms: Vec::with_capacity(BATCH_SAMPLES),
            mine: BatchSpans::with_capacity(BATCH_SAMPLES, spans_per_sample),
            theirs: BatchSpans::with_capacity(BATCH_SAMPLES, spans_per_sample),
            row_load: Vec::with_capacity(mesh.rows()),
        }
    }

    /// Whether the batch holds no sample.
    pub fn is_empty(&self) -> bool {
        self.terms.is_empty()
    }

    /// Whether the batch is full and should be applied.
    pub fn is_full(&self) -> bool {
        self.terms.len() >= BATCH_SAMPLES
    }

    /// The row where the batch splits between two threads: where the share `caller_share`
    /// of the candidate elements of its first, middle and last samples lies below (the
    /// calling thread takes the rows below, the helper the rest; the patch moves little
    /// within a batch, and the split changes only the balance, never the sums). `None` where
    /// the patches cover fewer than eight rows.
    pub(crate) fn split_row(&mut self, mesh: &CupMesh, caller_share: f64) -> Option<usize> {
        let n = self.terms.len();
        let probes = [0, n / 2, n - 1];
        let (row_load, rows) = (&mut self.row_load, mesh.rows());
        row_load.clear();
        row_load.resize(rows, 0);
        let mut total = 0;
        for k in probes {
            mesh.patch_spans_in(&self.terms[k].patch, 0..rows, |row, cols| {
                row_load[row] += cols.len();
                total += cols.len();
            });
        }
        let first = row_load.iter().position(|&c| c > 0)?;
        let end = row_load.iter().rposition(|&c| c > 0)? + 1;
        if end - first < 8 {
            return None;
        }
        let wanted = caller_share * total as f64;
        let mut running = 0;
        let below = row_load[first..end].iter().position(|&c| {
            running += c;
            running as f64 >= wanted
        })?;
        Some((first + below + 1).clamp(first + 1, end - 1))
    }
}

/// Mutable views of the sums of the rows `first..`, for one thread.
pub(crate) struct RowSums<'a> {
    /// First row of the views.
    pub(crate) first: usize,
    /// Columns per row.
    pub(crate) cols: usize,
    /// The rows' `pressure_distance`.
    pub(crate) pressure_distance: &'a mut [f64],
    /// The rows' `pressure_time`.
    pub(crate) pressure_time: &'a mut [f64],
    /// The rows' `contact_time`.
    pub(crate) contact_time: &'a mut [f64],
    /// The rows' `distance`.
    pub(crate) distance: &'a mut [f64],
    /// The rows' `tensor_xx`.
    pub(crate) tensor_xx: &'a mut [f64],
    /// The rows' `tensor_xy`.
    pub(crate) tensor_xy: &'a mut [f64],
    /// Depth of each element's surface below the original sphere (wear plus creep), m; `None`
    /// on the paper's constant geometry.
    pub(crate) depth: Option<&'a [f64]>,
}

impl<'a> RowSums<'a> {
    /// Splits into the rows before `row` and from `row` on.
    pub(crate) fn split_at_row(self, row: usize) -> (RowSums<'a>, RowSums<'a>) {
        let at = (row - self.first) * self.cols;
        let (a0, b0) = self.pressure_distance.split_at_mut(at);
        let (a1, b1) = self.pressure_time.split_at_mut(at);
        let (a2, b2) = self.contact_time.split_at_mut(at);
        let (a3, b3) = self.distance.split_at_mut(at);
        let (a4, b4) = self.tensor_xx.split_at_mut(at);
        let (a5, b5) = self.tensor_xy.split_at_mut(at);
        let (da, db) = match self.depth {
            Some(d) => {
                let (x, y) = d.split_at(at);
                (Some(x), Some(y))
            }
            None => (None, None),
        };
        (
            RowSums {
                first: self.first,
                cols: self.cols,
                depth: da,
                pressure_distance: a0,
                pressure_time: a1,
                contact_time: a2,
                distance: a3,
                tensor_xx: a4,
                tensor_xy: a5,
            },
            RowSums {
                first: row,
                cols: self.cols,
                depth: db,
                pressure_distance: b0,
                pressure_time: b1,
                contact_time: b2,
                distance: b3,
                tensor_xx: b4,
                tensor_xy: b5,
            },
        )
    }
}
