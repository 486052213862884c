//! A test harness around the exported FMI functions: an instance with a logger that records
//! messages, value references by name, and the usual call sequences.
#![allow(dead_code, unsafe_code)]

pub use hipwear::fmi2::exports::*;
use hipwear::fmi2::variables::variables;
use hipwear::fmi2::xml::guid;
use std::ffi::{c_char, c_void, CStr, CString};
use std::ptr::null;
use std::sync::Mutex;

pub const OK: u32 = 0;
pub const DISCARD: u32 = 2;
pub const ERROR: u32 = 3;
pub const FATAL: u32 = 4;

/// Messages the logger received, per test (the environment pointer points to one of these).
pub type Messages = Mutex<Vec<(u32, String, String)>>;

/// The logger, defined with its fixed arguments plus the one `%s` argument the FMU passes.
/// SysV x86_64 passes these exactly as a variadic call does.
unsafe extern "C" fn logger(
    env: *mut c_void,
    _name: *const c_char,
    status: u32,
    category: *const c_char,
    format: *const c_char,
    message: *const c_char,
) {
    let messages = unsafe { &*(env as *const Messages) };
    let format = unsafe { CStr::from_ptr(format) }.to_string_lossy().into_owned();
    assert_eq!(format, "%s", "messages must be passed as %s arguments");
    let category = unsafe { CStr::from_ptr(category) }.to_string_lossy().into_owned();
    let message = unsafe { CStr::from_ptr(message) }.to_string_lossy().into_owned();
    messages.lock().unwrap().push((status, category, message));
}

pub fn callbacks(messages: &Messages) -> Fmi2CallbackFunctions {
    type Fixed = unsafe extern "C" fn(*mut c_void, *const c_char, u32, *const c_char, *const c_char, *const c_char);
    // SAFETY: see `logger`: on x86_64 SysV a variadic call passes its fixed and its pointer
    // arguments in the same registers as this non-variadic function takes them.
    let variadic = unsafe {
        std::mem::transmute::<
            Fixed,
            unsafe extern "C" fn(*mut c_void, *const c_char, u32, *const c_char, *const c_char, ...),
        >(logger)
    };
    Fmi2CallbackFunctions {
        logger: Some(variadic),
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: messages as *const Messages as *mut c_void,
    }
}

pub fn vr(name: &str) -> u32 {
    variables()
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .value_reference
}

pub struct Fmu {
    pub c: Fmi2Component,
    pub messages: Box<Messages>,
    _functions: Box<Fmi2CallbackFunctions>,
}

impl Fmu {
    pub fn new(guid_text: &str) -> Option<Fmu> {
        let messages = Box::new(Mutex::new(Vec::new()));
        let functions = Box::new(callbacks(&messages));
        let name = CString::new("hip").unwrap();
        let g = CString::new(guid_text).unwrap();
        let c = unsafe { fmi2Instantiate(name.as_ptr(), 1, g.as_ptr(), null(), &*functions, 0, 0) };
        (!c.is_null()).then_some(Fmu {
            c,
            messages,
            _functions: functions,
        })
    }

    pub fn ours() -> Fmu {
        Fmu::new(guid()).expect("instantiates")
    }

    pub fn set_real(&self, name: &str, value: f64) -> u32 {
        unsafe { fmi2SetReal(self.c, &vr(name), 1, &value) }
    }

    pub fn set_integer(&self, name: &str, value: i32) -> u32 {
        unsafe { fmi2SetInteger(self.c, &vr(name), 1, &value) }
    }

    pub fn set_string(&self, name: &str, value: &str) -> u32 {
        let text = CString::new(value).unwrap();
        let p = text.as_ptr();
        unsafe { fmi2SetString(self.c, &vr(name), 1, &p) }
    }

    pub fn real(&self, name: &str) -> f64 {
        let mut v = f64::NAN;
        assert_eq!(unsafe { fmi2GetReal(self.c, &vr(name), 1, &mut v) }, OK, "get {name}");
        v
    }

    pub fn init(&self, start: f64, stop: Option<f64>) {
        unsafe {
            assert_eq!(
                fmi2SetupExperiment(self.c, 0, 0.0, start, i32::from(stop.is_some()), stop.unwrap_or(0.0)),
                OK
            );
            assert_eq!(fmi2EnterInitializationMode(self.c), OK);
            assert_eq!(fmi2ExitInitializationMode(self.c), OK);
        }
    }

    pub fn step(&self, t: f64, h: f64) -> u32 {
        unsafe { fmi2DoStep(self.c, t, h, 1) }
    }

    pub fn errors(&self) -> Vec<String> {
        self.messages
            .lock()
            .unwrap()
            .iter()
            .filter(|m| m.0 >= ERROR)
            .map(|m| m.2.clone())
            .collect()
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        unsafe { fmi2FreeInstance(self.c) }
    }
}

/// Runs the builtin walking cycle through the FMU at 1 ms steps, with the given mesh.
pub fn builtin_cycle(rho: i32) -> Fmu {
    let fmu = Fmu::ours();
    assert_eq!(fmu.set_integer("input_source", 2), OK);
    assert_eq!(fmu.set_integer("mesh_resolution", rho), OK);
    fmu.init(0.0, Some(1.1));
    let h = 1e-3;
    for k in 0..1100 {
        assert_eq!(fmu.step(k as f64 * h, h), OK);
    }
    fmu
}
