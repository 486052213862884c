//! The cup surface of one model as one owner ([`Surface`]): its mesh, the per-element sums, the
//! batch of samples being filled and the one being applied, and the kernel threads that apply
//! them. The model fills a batch while the stepping runs and hands a full one over; the
//! damage is read from the sums once every sample is applied (docs/model.md sections 4-7).

use super::accumulate::{flush, flush_while, Accumulators, Batch};
use super::damage::{damage_figures_threaded, selected_law_figures_threaded, DamageFigures, DamageSettings};
use super::engine::threads::KernelThreads;
use super::mesh::CupMesh;
use super::peak_search::{PeakSample, MAX_RECORDED_SAMPLES};
use crate::params::Params;

/// The surface of a model: mesh, sums, pending samples and kernel threads.
#[derive(Debug)]
pub struct Surface {
    mesh: CupMesh,
    accumulators: Accumulators,
    /// Whether samples go into the batch (false: a model of the dynamics alone).
    enabled: bool,
    /// The batch the stepping fills.
    filling: Batch,
    /// The batch being applied to the sums while `filling` fills (empty between).
    applying: Batch,
    /// The threads of the kernel and the damage evaluation (a copy gets its own).
    threads: KernelThreads,
    /// The samples applied to the sums, for the largest sliding distance between the element
    /// centres ([`super::peak_search`]).
    record: SampleRecord,
}

/// The parts of a [`Surface`] that apply a full batch, borrowed apart from the batch being
/// filled, so that the stepping fills one while the other is applied.
pub struct Applier<'a> {
    applying: &'a mut Batch,
    accumulators: &'a mut Accumulators,
    mesh: &'a CupMesh,
    threads: &'a KernelThreads,
    record: &'a mut SampleRecord,
}

/// The samples a surface keeps of its run.
#[derive(Debug, Clone, PartialEq)]
pub enum SampleRecord {
    /// Every sample applied to the sums from zero, in time order, and how many the run is
    /// expected to take (reserved when the first batch is kept, so that a model that stops
    /// recording before it steps allocates nothing).
    Whole(Vec<PeakSample>, usize),
    /// None kept: sums read back from a serialized model, or a model whose summary is never
    /// taken ([`Surface::stop_recording`]).
    Off,
    /// The run took more than [`MAX_RECORDED_SAMPLES`] samples.
    Full,
}

impl SampleRecord {
    /// Why a summary of this record's run takes the largest elements' sliding distance and
    /// Kang 2009 wear instead of the surface's ([`super::peak_search::RECORD_FULL`],
    /// [`super::peak_search::RECORD_OFF`]); `None` when every sample is kept.
    pub fn shortfall_note(&self) -> Option<&'static str> {
        match self {
            SampleRecord::Whole(..) => None,
            SampleRecord::Full => Some(super::peak_search::RECORD_FULL),
            SampleRecord::Off => Some(super::peak_search::RECORD_OFF),
        }
    }

    /// Keeps the samples of `batch` (the next ones applied).
    fn keep(&mut self, batch: &Batch) {
        if let SampleRecord::Whole(kept, expected) = self {
            if kept.len() + batch.terms.len() > MAX_RECORDED_SAMPLES {
                *self = SampleRecord::Full;
            } else {
                if kept.capacity() == 0 {
                    kept.reserve(*expected);
                }
                kept.extend(batch.terms.iter().map(PeakSample::of));
            }
        }
    }
}

impl Applier<'_> {
    /// Takes the full batch `filling` to apply, and leaves it the emptied one.
    pub fn take(&mut self, filling: &mut Batch) {
        self.record.keep(filling);
        std::mem::swap(filling, self.applying);
    }

    /// Applies the batch taken while `run` runs on the calling thread; returns what `run`
    /// returns.
    pub fn apply_while<R>(&mut self, run: impl FnOnce() -> R) -> R {
        flush_while(self.applying, self.accumulators, self.mesh, self.threads, None, run)
    }
}

impl Surface {
    /// The surface of `params`: its mesh (`mesh_resolution`, the cup radius and opening
    /// angle), zero sums, empty batches and one kernel thread.
    pub fn new(params: &Params) -> Surface {
        let mesh = CupMesh::new(params.mesh_resolution, params.cup_radius(), params.cup_opening_angle);
        Surface::with_sums(
            Accumulators::new(mesh.len()),
            mesh,
            true,
            SampleRecord::Whole(Vec::new(), 0),
        )
    }

    /// The surface of `params` with sums read back (a serialized model); an error when they do
    /// not fit its mesh.
    pub fn from_sums(params: &Params, accumulators: Accumulators, enabled: bool) -> Result<Surface, String> {
        let mesh = CupMesh::new(params.mesh_resolution, params.cup_radius(), params.cup_opening_angle);
        if accumulators.pressure_distance.len() != mesh.len() {
            return Err("its surface does not match its mesh resolution".into());
        }
        // Sums read back have no samples behind them to keep.
        Ok(Surface::with_sums(accumulators, mesh, enabled, SampleRecord::Off))
    }

    fn with_sums(accumulators: Accumulators, mesh: CupMesh, enabled: bool, record: SampleRecord) -> Surface {
        Surface {
            filling: Batch::for_mesh(&mesh),
            applying: Batch::for_mesh(&mesh),
            threads: KernelThreads::single(),
            accumulators,
            mesh,
            enabled,
            record,
        }
    }

    /// The cup mesh.
    pub fn mesh(&self) -> &CupMesh {
        &self.mesh
    }

    /// The per-element sums of the samples applied so far.
    pub fn accumulators(&self) -> &Accumulators {
        &self.accumulators
    }

    /// The kernel threads.
    pub fn threads(&self) -> &KernelThreads {
        &self.threads
    }

    /// Whether samples go into the sums.
    pub fn enabled(&self) -> bool {
        self.enabled
    }

    /// Stops taking samples: the dynamics and run figures alone.
    pub fn disable(&mut self) {
        self.enabled = false;
    }

    /// Threads the kernel may use (see `HipModel::set_kernel_threads`).
    pub fn set_threads(&mut self, threads: usize) {
        if threads.max(1) != self.threads.count() {
            self.threads = KernelThreads::new(threads);
        }
    }

    /// Whether samples wait to be applied.
    pub fn has_pending(&self) -> bool {
        !self.filling.is_empty()
    }

    /// Applies the samples waiting in the batch being filled.
    pub fn flush(&mut self) {
        self.record.keep(&self.filling);
        flush(
            &mut self.filling,
            &mut self.accumulators,
            &self.mesh,
            &self.threads,
            None,
        );
    }

    /// The sums with the pending samples applied to a copy (the same bits as applying them
    /// here); a surface whose helper thread never started applies them on this thread.
    pub fn sums_with_pending(&self) -> Accumulators {
        let mut sums = self.accumulators.clone();
        if self.has_pending() {
            let single = KernelThreads::single();
            let threads = if self.threads.started() { &self.threads } else { &single };
            flush(&mut self.filling.clone(), &mut sums, &self.mesh, threads, None);
        }
        sums
    }

    /// The batch being filled and, apart, what applies a full one.
    pub fn parts(&mut self) -> (&mut Batch, Applier<'_>) {
        (
            &mut self.filling,
            Applier {
                applying: &mut self.applying,
                accumulators: &mut self.accumulators,
                mesh: &self.mesh,
                threads: &self.threads,
                record: &mut self.record,
            },
        )
    }

    /// The samples kept of the run so far.
    pub fn sample_record(&self) -> &SampleRecord {
        &self.record
    }

    /// Stops keeping the samples (a model whose summary is never taken, such as the FMU's):
    /// the largest sliding distance is then the largest element's.
    pub fn stop_recording(&mut self) {
        self.record = SampleRecord::Off;
    }

    /// A run of `samples` samples is expected: the record takes room for them with its first
    /// batch, so that keeping them allocates nothing after; a run of more than
    /// [`MAX_RECORDED_SAMPLES`] keeps none.
    pub fn expect_samples(&mut self, samples: usize) {
        if let SampleRecord::Whole(_, expected) = &mut self.record {
            if samples > MAX_RECORDED_SAMPLES {
                self.record = SampleRecord::Full;
            } else {
                *expected = samples;
            }
        }
    }

    /// The damage figures after one year under `settings`, every law (all samples applied).
    pub fn damage(&self, settings: &DamageSettings) -> DamageFigures {
        debug_assert!(!self.has_pending(), "the damage is read with samples pending");
        damage_figures_threaded(&self.accumulators, &self.mesh, settings, &self.threads)
    }

    /// [`Surface::damage`] for the selected law only.
    pub fn selected_law_damage(&self, settings: &DamageSettings) -> DamageFigures {
        debug_assert!(!self.has_pending(), "the damage is read with samples pending");
        selected_law_figures_threaded(&self.accumulators, &self.mesh, settings, &self.threads)
    }
}

impl Clone for Surface {
    fn clone(&self) -> Surface {
        Surface {
            mesh: self.mesh.clone(),
            accumulators: self.accumulators.clone(),
            enabled: self.enabled,
            filling: self.filling.clone(),
            applying: self.applying.clone(),
            threads: self.threads.clone(),
            record: self.record.clone(),
        }
    }

    /// The state of `source` in this surface's buffers (reused where large enough) and its
    /// threads kept where the count is the same.
    fn clone_from(&mut self, source: &Surface) {
        self.mesh.clone_from(&source.mesh);
        self.accumulators.clone_from(&source.accumulators);
        self.enabled = source.enabled;
        self.filling.clone_from(&source.filling);
        self.applying.clone_from(&source.applying);
        self.threads.clone_from(&source.threads);
        self.record.clone_from(&source.record);
    }
}
