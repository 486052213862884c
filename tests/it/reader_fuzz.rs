//! The file readers on arbitrary and mutated input: CSV gaits, OpenSim storages, parameter
//! TOML and JSON. No input may panic; each gets a value or one error sentence.

use hipwear::gait::readers::{csv, opensim};
use hipwear::gait::LoadSpec;
use hipwear::params::{LoadConvention, LoadFrame, Params};
use std::panic::{catch_unwind, AssertUnwindSafe};

const SPEC: LoadSpec = LoadSpec {
    convention: LoadConvention::Drive,
    frame: LoadFrame::Pelvis,
};

use crate::support::fuzz::Rng;

/// A number in `0..n` as an index.
fn below(rng: &mut Rng, n: usize) -> usize {
    rng.below(n as u64) as usize
}

const CSV: &str = "time[s],hip_force_x[N],hip_force_y[N],hip_force_z[N],hip_flexion[deg],hip_adduction[deg],hip_rotation[deg]\n0,10,2000,-500,20,5,-4\n0.5,12,1800,-480,10,4,-3\n1.0,10,2000,-500,20,5,-4\n";
const MOT: &str = "ik\nversion=1\ninDegrees=yes\nendheader\ntime\thip_flexion_r\thip_adduction_r\thip_rotation_r\tpelvis_tilt\tpelvis_list\tpelvis_rotation\n0\t20\t5\t-4\t0\t0\t0\n0.5\t10\t4\t-3\t1\t0\t0\n1\t20\t5\t-4\t0\t0\t0\n";
const TOML: &str = "head_diameter = 0.032\nradial_clearance = 4e-5\nwear_law = \"kang2009\"\nmesh_resolution = 90\n";
const JSON: &str = "{\"head_diameter\": 0.032, \"side\": \"left\", \"service_years\": 2}";
const PIECES: &[&str] = &[
    ",",
    "\n",
    "\t",
    "nan",
    "inf",
    "-",
    "1e308",
    "1e-308",
    "[",
    "]",
    "endheader",
    "time",
    "[%BW]",
    "=",
    "\"",
    "{",
    "}",
    "\u{0}",
    "é",
    "0",
    "  ",
    "#",
];

fn mutate(rng: &mut Rng, text: &str) -> String {
    let mut bytes: Vec<u8> = text.as_bytes().to_vec();
    for _ in 0..1 + below(rng, 6) {
        let at = below(rng, bytes.len() + 1);
        match below(rng, 4) {
            0 if !bytes.is_empty() => {
                let end = (at + below(rng, 8)).min(bytes.len());
                bytes.drain(at.min(end)..end);
            }
            1 => {
                let piece = PIECES[below(rng, PIECES.len())];
                bytes.splice(at..at, piece.bytes());
            }
            2 if !bytes.is_empty() => {
                let k = at.min(bytes.len() - 1);
                bytes[k] = rng.next() as u8;
            }
            _ => bytes.truncate(at),
        }
    }
    String::from_utf8_lossy(&bytes).into_owned()
}

fn random_text(rng: &mut Rng) -> String {
    (0..below(rng, 200))
        .map(|_| PIECES[below(rng, PIECES.len())])
        .collect::<Vec<_>>()
        .join(if below(rng, 2) == 0 { "" } else { "," })
}

fn no_panic(what: &str, input: &str, f: impl FnOnce()) {
    if catch_unwind(AssertUnwindSafe(f)).is_err() {
        panic!("{what} panicked on input {input:?}");
    }
}

#[test]
fn readers_never_panic_on_arbitrary_input() {
    let mut rng = Rng(99);
    let (mut accepted, mut rejected) = (0, 0);
    for k in 0..6000 {
        let (csv_text, mot_text, toml_text, json_text) = if k % 3 == 0 {
            (
                random_text(&mut rng),
                random_text(&mut rng),
                random_text(&mut rng),
                random_text(&mut rng),
            )
        } else {
            (
                mutate(&mut rng, CSV),
                mutate(&mut rng, MOT),
                mutate(&mut rng, TOML),
                mutate(&mut rng, JSON),
            )
        };
        no_panic("the CSV reader", &csv_text, || {
            match csv::parse_table("fuzz.csv", &csv_text).and_then(|t| csv::gait_from_table(&t, 833.85, SPEC)) {
                Ok(_) => accepted += 1,
                Err(e) => {
                    rejected += 1;
                    assert!(e.to_string().starts_with("fuzz.csv"), "{e}");
                }
            }
        });
        no_panic("the OpenSim reader", &mot_text, || {
            let _ = opensim::parse_storage("fuzz.mot", &mot_text);
        });
        no_panic("the TOML reader", &toml_text, || {
            let _ = Params::from_toml_str(&toml_text);
        });
        no_panic("the JSON reader", &json_text, || {
            let _ = Params::from_json_str(&json_text);
        });
    }
    assert!(
        accepted > 50 && rejected > 1000,
        "accepted {accepted}, rejected {rejected}"
    );
}

#[test]
fn the_opensim_pair_reader_never_panics_on_mutated_files() {
    let dir = std::env::temp_dir().join(format!("hipwear-fuzz-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let sto = "jr\nendheader\ntime\thip_r_on_femur_r_in_femur_r_fx\thip_r_on_femur_r_in_femur_r_fy\thip_r_on_femur_r_in_femur_r_fz\n0\t-10\t-2000\t500\n0.5\t-12\t-1800\t480\n1\t-10\t-2000\t500\n";
    let mut rng = Rng(5);
    let options = opensim::OpenSimOptions {
        side: Some(hipwear::params::Side::Right),
        force_columns: None,
        frame: None,
        on: None,
        window: (Some(0.1), None),
    };
    for _ in 0..500 {
        let (m, s) = (dir.join("ik.mot"), dir.join("jr.sto"));
        std::fs::write(&m, mutate(&mut rng, MOT)).unwrap();
        std::fs::write(&s, mutate(&mut rng, sto)).unwrap();
        no_panic("the OpenSim pair reader", "files", || {
            let _ = opensim::read(m.to_str().unwrap(), s.to_str().unwrap(), &options);
        });
    }
    std::fs::remove_dir_all(&dir).ok();
}
