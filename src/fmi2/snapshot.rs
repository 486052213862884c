//! What an FMU state holds (`fmi2GetFMUstate`, `fmi2SetFMUstate`) and its bytes
//! (`fmi2SerializeFMUstate`, `fmi2DeSerializeFMUstate`): the instance's state, parameters,
//! inputs, experiment and model, so that a restored instance continues bit for bit.

use super::state::FmiState;
use crate::gait::host::{HOST_INPUTS, MAX_INPUT_ORDER};
use crate::model::HipModel;
use crate::params::Params;

/// The input derivatives a host set for the next step, `[input][order - 1]`: orders 1 to
/// [`MAX_INPUT_ORDER`] of the six inputs, `None` where not set.
pub type InputDerivativesSet = [[Option<f64>; MAX_INPUT_ORDER]; HOST_INPUTS];

/// The threads an instance's surface kernel uses: every core of the machine (the sums are
/// bit-identical for any thread count).
pub(super) fn kernel_threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// Everything of an instance that an FMU state snapshot saves.
pub struct Snapshot {
    pub(super) state: FmiState,
    pub(super) params: Params,
    pub(super) inputs: [f64; 6],
    pub(super) input_derivatives: InputDerivativesSet,
    pub(super) experiment: Experiment,
    pub(super) model: Option<HipModel>,
    pub(super) last_successful_time: f64,
    pub(super) run_time: f64,
}

impl Clone for Snapshot {
    fn clone(&self) -> Snapshot {
        Snapshot {
            state: self.state,
            params: self.params.clone(),
            inputs: self.inputs,
            input_derivatives: self.input_derivatives,
            experiment: self.experiment,
            model: self.model.clone(),
            last_successful_time: self.last_successful_time,
            run_time: self.run_time,
        }
    }

    /// The state of `source` in this one's model (see `HipModel::clone_from`): a state
    /// overwritten in place, or restored into a running instance, reuses the sums' buffers.
    fn clone_from(&mut self, source: &Snapshot) {
        let Snapshot {
            state,
            params,
            inputs,
            input_derivatives,
            experiment,
            model,
            last_successful_time,
            run_time,
        } = source;
        self.state = *state;
        self.params.clone_from(params);
        self.inputs = *inputs;
        self.input_derivatives = *input_derivatives;
        self.experiment = *experiment;
        self.model.clone_from(model);
        self.last_successful_time = *last_successful_time;
        self.run_time = *run_time;
    }
}

/// What `fmi2SetupExperiment` said.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Experiment {
    /// Start time, s.
    pub start: f64,
    /// Stop time if defined, s.
    pub stop: Option<f64>,
    /// Tolerance if defined (overrides `relative_tolerance`), 1.
    pub tolerance: Option<f64>,
}

/// The serialisable form of a [`Snapshot`].
#[derive(serde::Serialize, serde::Deserialize)]
struct SerialSnapshot {
    state: FmiState,
    params: Params,
    inputs: [f64; 6],
    input_derivatives: InputDerivativesSet,
    experiment: Experiment,
    model: Option<Vec<u8>>,
    last_successful_time: f64,
    run_time: f64,
}

const SERIAL_MAGIC: &[u8; 8] = b"HWFMU2S2";

impl Snapshot {
    /// The snapshot as bytes (`fmi2SerializeFMUstate`).
    pub fn to_bytes(&self) -> Vec<u8> {
        let s = SerialSnapshot {
            state: self.state,
            params: self.params.clone(),
            inputs: self.inputs,
            input_derivatives: self.input_derivatives,
            experiment: self.experiment,
            model: self.model.as_ref().map(HipModel::to_bytes),
            last_successful_time: self.last_successful_time,
            run_time: self.run_time,
        };
        let mut bytes = SERIAL_MAGIC.to_vec();
        bincode::serialize_into(&mut bytes, &s).expect("serialising to memory cannot fail");
        bytes
    }

    /// A snapshot from bytes (`fmi2DeSerializeFMUstate`).
    pub fn from_bytes(bytes: &[u8]) -> Result<Snapshot, String> {
        let body = bytes
            .strip_prefix(SERIAL_MAGIC.as_slice())
            .ok_or("the bytes are not a serialized HipWear FMU state")?;
        let s: SerialSnapshot =
            bincode::deserialize(body).map_err(|e| format!("the serialized state is damaged: {e}"))?;
        let model = match s.model {
            Some(bytes) => {
                let mut model = HipModel::from_bytes(&bytes).map_err(|e| e.to_string())?;
                // As an instance's own model: set into one, it keeps that instance's threads.
                model.set_kernel_threads(kernel_threads());
                Some(model)
            }
            None => None,
        };
        if matches!(s.state, FmiState::Error | FmiState::Fatal) {
            return Err("the serialized state is an error state".into());
        }
        Ok(Snapshot {
            state: s.state,
            params: s.params,
            inputs: s.inputs,
            input_derivatives: s.input_derivatives,
            experiment: s.experiment,
            model,
            last_successful_time: s.last_successful_time,
            run_time: s.run_time,
        })
    }
}
