//! The FMU against the standard: every exported function has the signature of the standard's
//! typedef (fmi2FunctionTypes.h, as bindgen reads it in `fmi-sys`), the callback struct has the
//! standard's layout.

use fmi_sys::fmi2 as std_fmi2;
use hipwear::fmi2::exports as ours;

/// Assigning each export to the standard's function-pointer typedef fails to compile if a
/// single parameter or return type differs.
#[test]
fn every_export_has_the_standard_signature() {
    let common: [(&str, usize); 24] = [
        (
            "fmi2GetTypesPlatform",
            std_fmi2::fmi2GetTypesPlatformTYPE::Some(ours::fmi2GetTypesPlatform).map_or(0, |f| f as usize),
        ),
        (
            "fmi2GetVersion",
            std_fmi2::fmi2GetVersionTYPE::Some(ours::fmi2GetVersion).map_or(0, |f| f as usize),
        ),
        (
            "fmi2SetDebugLogging",
            std_fmi2::fmi2SetDebugLoggingTYPE::Some(ours::fmi2SetDebugLogging).map_or(0, |f| f as usize),
        ),
        (
            "fmi2FreeInstance",
            std_fmi2::fmi2FreeInstanceTYPE::Some(ours::fmi2FreeInstance).map_or(0, |f| f as usize),
        ),
        (
            "fmi2SetupExperiment",
            std_fmi2::fmi2SetupExperimentTYPE::Some(ours::fmi2SetupExperiment).map_or(0, |f| f as usize),
        ),
        (
            "fmi2EnterInitializationMode",
            std_fmi2::fmi2EnterInitializationModeTYPE::Some(ours::fmi2EnterInitializationMode)
                .map_or(0, |f| f as usize),
        ),
        (
            "fmi2ExitInitializationMode",
            std_fmi2::fmi2ExitInitializationModeTYPE::Some(ours::fmi2ExitInitializationMode).map_or(0, |f| f as usize),
        ),
        (
            "fmi2Terminate",
            std_fmi2::fmi2TerminateTYPE::Some(ours::fmi2Terminate).map_or(0, |f| f as usize),
        ),
        (
            "fmi2Reset",
            std_fmi2::fmi2ResetTYPE::Some(ours::fmi2Reset).map_or(0, |f| f as usize),
        ),
        (
            "fmi2GetReal",
            std_fmi2::fmi2GetRealTYPE::Some(ours::fmi2GetReal).map_or(0, |f| f as usize),
        ),
        (
            "fmi2GetInteger",
            std_fmi2::fmi2GetIntegerTYPE::Some(ours::fmi2GetInteger).map_or(0, |f| f as usize),
        ),
        (
            "fmi2GetBoolean",
            std_fmi2::fmi2GetBooleanTYPE::Some(ours::fmi2GetBoolean).map_or(0, |f| f as usize),
        ),
        (
            "fmi2GetString",
            std_fmi2::fmi2GetStringTYPE::Some(ours::fmi2GetString).map_or(0, |f| f as usize),
        ),
        (
            "fmi2SetReal",
            std_fmi2::fmi2SetRealTYPE::Some(ours::fmi2SetReal).map_or(0, |f| f as usize),
        ),
        (
            "fmi2SetInteger",
            std_fmi2::fmi2SetIntegerTYPE::Some(ours::fmi2SetInteger).map_or(0, |f| f as usize),
        ),
        (
            "fmi2SetBoolean",
            std_fmi2::fmi2SetBooleanTYPE::Some(ours::fmi2SetBoolean).map_or(0, |f| f as usize),
        ),
        (
            "fmi2SetString",
            std_fmi2::fmi2SetStringTYPE::Some(ours::fmi2SetString).map_or(0, |f| f as usize),
        ),
        (
            "fmi2GetFMUstate",
            std_fmi2::fmi2GetFMUstateTYPE::Some(ours::fmi2GetFMUstate).map_or(0, |f| f as usize),
        ),
        (
            "fmi2SetFMUstate",
            std_fmi2::fmi2SetFMUstateTYPE::Some(ours::fmi2SetFMUstate).map_or(0, |f| f as usize),
        ),
        (
            "fmi2FreeFMUstate",
            std_fmi2::fmi2FreeFMUstateTYPE::Some(ours::fmi2FreeFMUstate).map_or(0, |f| f as usize),
        ),
        (
            "fmi2SerializedFMUstateSize",
            std_fmi2::fmi2SerializedFMUstateSizeTYPE::Some(ours::fmi2SerializedFMUstateSize).map_or(0, |f| f as usize),
        ),
        (
            "fmi2SerializeFMUstate",
            std_fmi2::fmi2SerializeFMUstateTYPE::Some(ours::fmi2SerializeFMUstate).map_or(0, |f| f as usize),
        ),
        (
            "fmi2DeSerializeFMUstate",
            std_fmi2::fmi2DeSerializeFMUstateTYPE::Some(ours::fmi2DeSerializeFMUstate).map_or(0, |f| f as usize),
        ),
        (
            "fmi2GetDirectionalDerivative",
            std_fmi2::fmi2GetDirectionalDerivativeTYPE::Some(ours::fmi2GetDirectionalDerivative)
                .map_or(0, |f| f as usize),
        ),
    ];
    let co_simulation: [(&str, usize); 9] = [
        (
            "fmi2SetRealInputDerivatives",
            std_fmi2::fmi2SetRealInputDerivativesTYPE::Some(ours::fmi2SetRealInputDerivatives)
                .map_or(0, |f| f as usize),
        ),
        (
            "fmi2GetRealOutputDerivatives",
            std_fmi2::fmi2GetRealOutputDerivativesTYPE::Some(ours::fmi2GetRealOutputDerivatives)
                .map_or(0, |f| f as usize),
        ),
        (
            "fmi2DoStep",
            std_fmi2::fmi2DoStepTYPE::Some(ours::fmi2DoStep).map_or(0, |f| f as usize),
        ),
        (
            "fmi2CancelStep",
            std_fmi2::fmi2CancelStepTYPE::Some(ours::fmi2CancelStep).map_or(0, |f| f as usize),
        ),
        (
            "fmi2GetStatus",
            std_fmi2::fmi2GetStatusTYPE::Some(ours::fmi2GetStatus).map_or(0, |f| f as usize),
        ),
        (
            "fmi2GetRealStatus",
            std_fmi2::fmi2GetRealStatusTYPE::Some(ours::fmi2GetRealStatus).map_or(0, |f| f as usize),
        ),
        (
            "fmi2GetIntegerStatus",
            std_fmi2::fmi2GetIntegerStatusTYPE::Some(ours::fmi2GetIntegerStatus).map_or(0, |f| f as usize),
        ),
        (
            "fmi2GetBooleanStatus",
            std_fmi2::fmi2GetBooleanStatusTYPE::Some(ours::fmi2GetBooleanStatus).map_or(0, |f| f as usize),
        ),
        (
            "fmi2GetStringStatus",
            std_fmi2::fmi2GetStringStatusTYPE::Some(ours::fmi2GetStringStatus).map_or(0, |f| f as usize),
        ),
    ];
    // fmi2Instantiate takes the callback struct: the same signature up to that struct, whose
    // layout is checked below.
    let instantiate: unsafe extern "C" fn(
        std_fmi2::fmi2String,
        std_fmi2::fmi2Type,
        std_fmi2::fmi2String,
        std_fmi2::fmi2String,
        *const ours::Fmi2CallbackFunctions,
        std_fmi2::fmi2Boolean,
        std_fmi2::fmi2Boolean,
    ) -> std_fmi2::fmi2Component = ours::fmi2Instantiate;
    assert_ne!(instantiate as usize, 0);
    for (name, address) in common.iter().chain(co_simulation.iter()) {
        assert_ne!(*address, 0, "{name}");
    }
    assert_eq!(common.len() + 1, 25);
}

#[test]
fn the_callback_struct_has_the_standard_layout() {
    use std::mem::{align_of, offset_of, size_of};
    assert_eq!(
        size_of::<ours::Fmi2CallbackFunctions>(),
        size_of::<std_fmi2::fmi2CallbackFunctions>()
    );
    assert_eq!(
        align_of::<ours::Fmi2CallbackFunctions>(),
        align_of::<std_fmi2::fmi2CallbackFunctions>()
    );
    assert_eq!(
        offset_of!(ours::Fmi2CallbackFunctions, logger),
        offset_of!(std_fmi2::fmi2CallbackFunctions, logger)
    );
    assert_eq!(
        offset_of!(ours::Fmi2CallbackFunctions, allocate_memory),
        offset_of!(std_fmi2::fmi2CallbackFunctions, allocateMemory)
    );
    assert_eq!(
        offset_of!(ours::Fmi2CallbackFunctions, free_memory),
        offset_of!(std_fmi2::fmi2CallbackFunctions, freeMemory)
    );
    assert_eq!(
        offset_of!(ours::Fmi2CallbackFunctions, step_finished),
        offset_of!(std_fmi2::fmi2CallbackFunctions, stepFinished)
    );
    assert_eq!(
        offset_of!(ours::Fmi2CallbackFunctions, component_environment),
        offset_of!(std_fmi2::fmi2CallbackFunctions, componentEnvironment)
    );
    // The logger's type, including the variadic tail.
    let logger: std_fmi2::fmi2CallbackLogger = None;
    let _same: ours::Fmi2CallbackLogger = logger;
}
