//! What the benches share: an FMU instance driven through the C interface as a co-simulation
//! host drives it.
// Each bench uses a part of it.
#![allow(dead_code, unsafe_code)]

use hipwear::fmi2::exports::*;
use hipwear::fmi2::variables::{variables, Causality, Output, Role, VarType};
use std::ffi::{c_void, CString};

/// Communication steps of a walking cycle at 1 ms (the builtin cycle is 1.1 s long).
pub const CYCLE_STEPS: usize = 1100;

/// An FMU instance of the builtin walking cycle at the default settings (the grid of accuracy
/// 1e-3: rho 138, 3.89e-4 s for the default implant, docs/accuracy.md), made
/// through `fmi2Instantiate` and initialized at t = 0; freed when dropped.
pub struct FmuInstance {
    component: *mut c_void,
    /// Every real output, as FMPy records them by default.
    outputs: Vec<u32>,
    values: Vec<f64>,
}

/// The value reference of the variable `name`.
fn reference(name: &str) -> u32 {
    variables()
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .value_reference
}

impl FmuInstance {
    /// A new instance at the default settings, initialized.
    pub fn new() -> FmuInstance {
        FmuInstance::with_resolution(None)
    }

    /// A new instance at `mesh_resolution` `rho` where given (its wear samples then 1e-4 s
    /// apart, the fixed grid of docs/accuracy.md), else at the default settings; initialized.
    pub fn with_resolution(rho: Option<i32>) -> FmuInstance {
        let name = CString::new("bench").unwrap();
        let guid = CString::new(hipwear::fmi2::xml::guid()).unwrap();
        // SAFETY: valid strings for the call; no callbacks (the FMU accepts none).
        let component = unsafe {
            fmi2Instantiate(
                name.as_ptr(),
                1,
                guid.as_ptr(),
                std::ptr::null(),
                std::ptr::null(),
                0,
                0,
            )
        };
        assert!(!component.is_null(), "fmi2Instantiate failed");
        // SAFETY: a live instance, and arguments of the lengths given.
        unsafe {
            assert_eq!(fmi2SetInteger(component, &reference("input_source"), 1, &2), 0);
            if let Some(rho) = rho {
                assert_eq!(fmi2SetInteger(component, &reference("mesh_resolution"), 1, &rho), 0);
            }
            assert_eq!(fmi2SetupExperiment(component, 0, 0.0, 0.0, 1, 1.1), 0);
            assert_eq!(fmi2EnterInitializationMode(component), 0);
            assert_eq!(fmi2ExitInitializationMode(component), 0);
        }
        let outputs: Vec<u32> = variables()
            .iter()
            .filter(|v| matches!((v.causality, v.ty), (Causality::Output, VarType::Real)))
            .map(|v| v.value_reference)
            .collect();
        let values = vec![0.0; outputs.len()];
        FmuInstance {
            component,
            outputs,
            values,
        }
    }

    /// The value references of the real outputs of the instant (force, penetration,
    /// eccentricity, patch, sliding, friction moment): those the variable table gives the
    /// role [`Output::Now`].
    pub fn instantaneous_outputs(&self) -> Vec<u32> {
        variables()
            .iter()
            .filter(|v| v.ty == VarType::Real && matches!(v.role, Role::Output(Output::Now(_))))
            .map(|v| v.value_reference)
            .collect()
    }

    /// One `fmi2GetReal` of `refs` (at most every real output); returns their sum.
    pub fn read(&mut self, refs: &[u32]) -> f64 {
        let values = &mut self.values[..refs.len()];
        // SAFETY: a live instance, and buffers of the length given.
        unsafe { fmi2GetReal(self.component, refs.as_ptr(), refs.len(), values.as_mut_ptr()) };
        values.iter().sum()
    }

    /// The instance, for the calls the benches make themselves.
    pub fn component(&self) -> *mut c_void {
        self.component
    }

    /// Steps `steps` of 1 ms (step k from k ms), reading every real output after every
    /// `read_every` steps (never for `None`).
    pub fn step_through(&mut self, steps: std::ops::Range<usize>, read_every: Option<usize>) {
        // SAFETY: a live instance, and buffers of the lengths given.
        unsafe {
            for k in steps {
                assert_eq!(fmi2DoStep(self.component, k as f64 * 1e-3, 1e-3, 1), 0);
                if read_every.is_some_and(|n| (k + 1) % n == 0) {
                    fmi2GetReal(
                        self.component,
                        self.outputs.as_ptr(),
                        self.outputs.len(),
                        self.values.as_mut_ptr(),
                    );
                }
            }
        }
    }

    /// Steps one walking cycle at 1 ms (see [`FmuInstance::step_through`]) and returns the
    /// annual wear volume (m^3/yr) plus the outputs read last, so that nothing is optimised
    /// away.
    pub fn cycle(&mut self, read_every: Option<usize>) -> f64 {
        self.step_through(0..CYCLE_STEPS, read_every);
        let mut volume = 0.0;
        // SAFETY: a live instance, and a buffer of one value.
        unsafe { fmi2GetReal(self.component, &reference("annual_wear_volume"), 1, &mut volume) };
        volume + self.values.iter().sum::<f64>()
    }
}

impl Drop for FmuInstance {
    fn drop(&mut self) {
        // SAFETY: the instance is live and freed once.
        unsafe { fmi2FreeInstance(self.component) }
    }
}
