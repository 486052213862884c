//! A property-test driver for the exported FMI functions: random sequences of calls with random
//! arguments (NULL arrays, NaN, infinities, huge, negative and zero step sizes, unknown value
//! references, every function in every state), checked against a reference of the standard's
//! state machine. Every pointer passed is NULL or valid: the driver tests the FMU's checks,
//! not undefined behaviour.
#![allow(dead_code, unsafe_code)]

use super::fmu::*;
use hipwear::fmi2::variables::variables;
use std::collections::HashMap;
use std::ffi::{c_char, CString};
use std::ptr::{null, null_mut};

/// The reference state (FMI 2.0 co-simulation state machine).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum State {
    Instantiated,
    Initialization,
    Step,
    Failed,
    Terminated,
    Error,
}

use State::*;

const GET: &[State] = &[Initialization, Step, Failed, Terminated, Error];
const SET: &[State] = &[Instantiated, Initialization, Step];
const STATUS: &[State] = &[Step, Failed, Terminated];
const ANY: &[State] = &[Instantiated, Initialization, Step, Failed, Terminated, Error];

/// What a run of the driver saw.
#[derive(Debug, Default, Clone)]
pub struct Report {
    /// Sequences run.
    pub sequences: u64,
    /// Calls made.
    pub calls: u64,
    /// Calls per returned status (OK, Warning, Discard, Error, Fatal).
    pub statuses: [u64; 5],
    /// Calls in a state where the standard forbids them (all returned fmi2Error).
    pub illegal: u64,
}

/// A seeded 64-bit linear congruential generator (Knuth's MMIX constants): reproducible
/// random cases without a dependency.
pub struct Rng(pub u64);

impl Rng {
    /// The next 53 random bits.
    pub fn next(&mut self) -> u64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        self.0 >> 11
    }
    /// A number uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        self.next() as f64 / (1u64 << 53) as f64
    }
    /// A number in `0..n`.
    pub fn below(&mut self, n: u64) -> u64 {
        self.next() % n.max(1)
    }
    fn pick<T: Copy>(&mut self, items: &[T]) -> T {
        items[self.below(items.len() as u64) as usize]
    }
    fn real(&mut self) -> f64 {
        match self.below(10) {
            0 => f64::NAN,
            1 => f64::INFINITY,
            2 => -f64::INFINITY,
            3 => 1e300,
            4 => -1e6,
            5 => 0.0,
            _ => (self.uniform() - 0.3) * 3000.0,
        }
    }
}

struct Sequence {
    fmu: Fmu,
    state: State,
    time: f64,
    rng: Rng,
    saved: HashMap<usize, State>,
    serialized: Vec<(Vec<c_char>, State, f64)>,
    strings: Vec<CString>,
}

/// The reference's prediction of a call: allowed in the current state or not.
fn allowed(state: State, states: &[State]) -> bool {
    states.contains(&state)
}

impl Sequence {
    fn references(&mut self) -> Vec<u32> {
        let table = variables();
        let n = self.rng.below(4) as usize;
        (0..n)
            .map(|_| {
                if self.rng.below(8) == 0 {
                    self.rng.pick(&[6, 99, 127, 999, 5000, u32::MAX])
                } else {
                    table[self.rng.below(table.len() as u64) as usize].value_reference
                }
            })
            .collect()
    }

    /// One random call; returns (status, whether the reference allowed it in this state).
    fn call(&mut self) -> (u32, bool, u64) {
        let c = self.fmu.c;
        let s = self.state;
        let op = self.rng.below(24);
        let (status, ok_here) = unsafe {
            match op {
                0 => {
                    let stop = self.rng.pick(&[0, 1]);
                    (
                        fmi2SetupExperiment(
                            c,
                            self.rng.pick(&[0, 1]),
                            self.rng.pick(&[1e-6, 0.0, f64::NAN, 1e-3]),
                            self.rng.pick(&[0.0, 0.0, -1.0, f64::NAN]),
                            stop,
                            self.rng.pick(&[1.1, -5.0, f64::INFINITY]),
                        ),
                        allowed(s, &[Instantiated]),
                    )
                }
                1 => (fmi2EnterInitializationMode(c), allowed(s, &[Instantiated])),
                2 => (fmi2ExitInitializationMode(c), allowed(s, &[Initialization])),
                3..=5 => {
                    let h = self
                        .rng
                        .pick(&[1e-3, 1e-3, 1e-6, 1e-9, 0.01, 0.0, -1e-3, f64::NAN, f64::INFINITY]);
                    let t = if self.rng.below(6) == 0 {
                        self.rng.pick(&[self.time + 1.0, -1.0, f64::NAN])
                    } else {
                        self.time
                    };
                    let st = fmi2DoStep(c, t, h, 1);
                    if st == OK || st == 1 {
                        self.time += h;
                    }
                    (st, allowed(s, &[Step]))
                }
                6 => (fmi2Terminate(c), allowed(s, &[Step, Failed])),
                7 => (fmi2Reset(c), allowed(s, ANY)),
                8 | 9 => {
                    let refs = self.references();
                    let mut values = vec![0.0; refs.len()];
                    let nul = self.rng.below(10) == 0 && !refs.is_empty();
                    let st = if nul {
                        fmi2GetReal(c, refs.as_ptr(), refs.len(), null_mut())
                    } else {
                        fmi2GetReal(c, refs.as_ptr(), refs.len(), values.as_mut_ptr())
                    };
                    (st, allowed(s, GET) || refs.is_empty() && allowed(s, GET))
                }
                10 | 11 => {
                    let refs = self.references();
                    let values: Vec<f64> = refs.iter().map(|_| self.rng.real()).collect();
                    (
                        fmi2SetReal(c, refs.as_ptr(), refs.len(), values.as_ptr()),
                        allowed(s, SET),
                    )
                }
                12 => {
                    let refs = self.references();
                    let values: Vec<i32> = refs
                        .iter()
                        .map(|_| self.rng.pick(&[0, 1, 2, 3, 8, 16, -1, i32::MAX]))
                        .collect();
                    (
                        fmi2SetInteger(c, refs.as_ptr(), refs.len(), values.as_ptr()),
                        allowed(s, SET),
                    )
                }
                13 => {
                    let refs = self.references();
                    let mut values = vec![0i32; refs.len()];
                    (
                        fmi2GetInteger(c, refs.as_ptr(), refs.len(), values.as_mut_ptr()),
                        allowed(s, GET),
                    )
                }
                14 => {
                    let refs = self.references();
                    let mut values = vec![0i32; refs.len()];
                    (
                        fmi2GetBoolean(c, refs.as_ptr(), refs.len(), values.as_mut_ptr()),
                        allowed(s, GET),
                    )
                }
                15 => {
                    let refs = self.references();
                    let mut values = vec![null::<c_char>(); refs.len()];
                    (
                        fmi2GetString(c, refs.as_ptr(), refs.len(), values.as_mut_ptr()),
                        allowed(s, GET),
                    )
                }
                16 => {
                    let refs = self.references();
                    self.strings = refs
                        .iter()
                        .map(|_| CString::new(self.rng.pick(&["", "/tmp/hipwear-fuzz-ignored", "x"])).unwrap())
                        .collect();
                    let ptrs: Vec<*const c_char> = self
                        .strings
                        .iter()
                        .map(|s| if self.rng.below(4) == 0 { null() } else { s.as_ptr() })
                        .collect();
                    (
                        fmi2SetString(c, refs.as_ptr(), refs.len(), ptrs.as_ptr()),
                        allowed(s, SET),
                    )
                }
                17 => {
                    let mut st: Fmi2FmuState = null_mut();
                    let r = fmi2GetFMUstate(c, &mut st);
                    if r == OK {
                        self.saved.insert(st as usize, s);
                        let mut size = 0usize;
                        if fmi2SerializedFMUstateSize(c, st, &mut size) == OK && size < 64 << 20 {
                            let mut bytes = vec![0 as c_char; size];
                            if fmi2SerializeFMUstate(c, st, bytes.as_mut_ptr(), size) == OK {
                                self.serialized.push((bytes, s, self.time));
                            }
                        }
                        if self.rng.below(2) == 0 {
                            let target = st;
                            let back = fmi2SetFMUstate(c, target);
                            assert_eq!(back, OK, "setting a state just taken");
                        }
                        self.saved.remove(&(st as usize));
                        assert_eq!(fmi2FreeFMUstate(c, &mut st), OK);
                        assert!(st.is_null());
                    }
                    (r, allowed(s, ANY))
                }
                18 => {
                    // Deserialize bytes we serialized, or damaged ones, and set the state.
                    let Some((bytes, saved_state, saved_time)) = (!self.serialized.is_empty())
                        .then(|| self.serialized[self.rng.below(self.serialized.len() as u64) as usize].clone())
                    else {
                        let r = fmi2GetStatus(c, 0, null_mut());
                        let legal = allowed(s, STATUS);
                        self.update(19, r, legal);
                        return (r, legal, op);
                    };
                    let damaged = self.rng.below(3) == 0;
                    let len = if damaged {
                        self.rng.below(bytes.len() as u64) as usize
                    } else {
                        bytes.len()
                    };
                    let mut st: Fmi2FmuState = null_mut();
                    let r = fmi2DeSerializeFMUstate(c, bytes.as_ptr(), len, &mut st);
                    if r == OK {
                        assert!(!damaged || len == bytes.len(), "damaged bytes were accepted");
                        let set = fmi2SetFMUstate(c, st);
                        assert_eq!(set, OK);
                        self.state = saved_state;
                        self.time = saved_time;
                        fmi2FreeFMUstate(c, &mut st);
                        return (r, true, op);
                    }
                    (r, allowed(s, ANY))
                }
                19 => {
                    let kind = self.rng.pick(&[0u32, 1, 2, 3, 7]);
                    let mut t = 0.0;
                    let mut b = 0;
                    let mut st = 0u32;
                    let r = match self.rng.below(3) {
                        0 => fmi2GetRealStatus(c, kind, &mut t),
                        1 => fmi2GetBooleanStatus(c, kind, &mut b),
                        _ => fmi2GetStatus(c, kind, &mut st),
                    };
                    (r, allowed(s, STATUS))
                }
                20 => {
                    let r = match self.rng.below(3) {
                        0 => fmi2CancelStep(c),
                        1 => fmi2GetDirectionalDerivative(c, null(), 0, null(), 0, null(), null_mut()),
                        _ => fmi2GetRealOutputDerivatives(c, null(), 0, null(), null_mut()),
                    };
                    assert_eq!(r, ERROR, "an unsupported function refuses");
                    return (r, true, op);
                }
                21 => {
                    let refs = self.references();
                    let orders: Vec<i32> = refs.iter().map(|_| self.rng.pick(&[1, 1, 2, 3, 4, 0])).collect();
                    let values: Vec<f64> = refs.iter().map(|_| self.rng.real()).collect();
                    (
                        fmi2SetRealInputDerivatives(c, refs.as_ptr(), refs.len(), orders.as_ptr(), values.as_ptr()),
                        allowed(s, SET),
                    )
                }
                22 => {
                    let names = [
                        CString::new("logAll").unwrap(),
                        CString::new("logEvents").unwrap(),
                        CString::new("bogus").unwrap(),
                    ];
                    let ptrs: Vec<*const c_char> = names.iter().map(|n| n.as_ptr()).collect();
                    let n = self.rng.below(4) as usize;
                    let r = if self.rng.below(8) == 0 {
                        fmi2SetDebugLogging(c, 1, 2, null())
                    } else {
                        fmi2SetDebugLogging(c, self.rng.pick(&[0, 1]), n.min(3), ptrs.as_ptr())
                    };
                    (r, allowed(s, ANY))
                }
                _ => {
                    let refs = self.references();
                    let mut values = vec![0.0; refs.len()];
                    (
                        fmi2GetReal(
                            c,
                            if self.rng.below(5) == 0 { null() } else { refs.as_ptr() },
                            refs.len(),
                            values.as_mut_ptr(),
                        ),
                        allowed(s, GET),
                    )
                }
            }
        };
        self.update(op, status, ok_here);
        (status, ok_here, op)
    }

    /// The reference state after a call that the standard allowed.
    fn update(&mut self, op: u64, status: u32, allowed_here: bool) {
        if !allowed_here {
            self.state = Error;
            return;
        }
        if op == 20 {
            return;
        }
        let good = status == OK || status == 1;
        self.state = match (op, status) {
            (_, 3) if op != 6 => Error,
            (1, _) if good => Initialization,
            (2, _) if good => Step,
            (3..=5, 2) => Failed,
            (6, _) => Terminated,
            (7, _) if good => {
                self.time = 0.0;
                Instantiated
            }
            _ => self.state,
        };
    }
}

/// Runs `sequences` random sequences of up to `calls` calls each from `seed`.
pub fn run(seed: u64, sequences: u64, calls: u64) -> Report {
    let mut report = Report::default();
    for k in 0..sequences {
        let fmu = Fmu::ours();
        // A coarse mesh keeps each step cheap; the fuzzer may change it again.
        assert_eq!(fmu.set_integer("mesh_resolution", 8), OK);
        let mut seq = Sequence {
            fmu,
            state: Instantiated,
            time: 0.0,
            rng: Rng(seed ^ (k.wrapping_mul(0x9E37_79B9_7F4A_7C15) + 1)),
            saved: HashMap::new(),
            serialized: Vec::new(),
            strings: Vec::new(),
        };
        let mut history = Vec::new();
        for _ in 0..calls {
            let before = seq.state;
            let (status, allowed_here, op) = seq.call();
            history.push((op, status, before));
            report.calls += 1;
            assert!(
                status <= 3,
                "sequence {k}: call {op} returned status {status} (fatal) in state {before:?}"
            );
            report.statuses[status as usize] += 1;
            if !allowed_here {
                report.illegal += 1;
                assert_eq!(status, ERROR, "sequence {k}: illegal call {op} in state {before:?} returned {status}; calls (op, status, state before): {history:?}");
            }
        }
        report.sequences += 1;
    }
    report
}
