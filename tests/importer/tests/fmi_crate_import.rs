//! The packaged FMU loaded by a real importer, the `fmi` crate: it parses our model
//! description, loads `binaries/linux64/hipwear.so`, and runs one walking cycle.
//! Needs `target/fmu/hipwear.fmu` (`bash fmu/build.sh`, which the test script runs first).

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::traits::FmiImport;
use hipwear::model::HipModel;
use hipwear::params::Params;
use hipwear::summary::Summary;

const FMU: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../target/fmu/hipwear.fmu");

fn import() -> Fmi2Import {
    assert!(
        std::path::Path::new(FMU).exists(),
        "{FMU} is missing: build it with `bash fmu/build.sh`"
    );
    fmi::import::from_path::<Fmi2Import>(FMU).expect("the fmi crate imports hipwear.fmu")
}

#[test]
fn the_fmi_crate_runs_one_walking_cycle() {
    let import = import();
    let md = import.model_description();
    assert_eq!(md.fmi_version, "2.0");
    assert_eq!(md.guid, hipwear::fmi2::xml::guid());
    let vr = |name: &str| {
        md.get_model_variables()
            .find(|v| v.name == name)
            .unwrap_or_else(|| panic!("{name} is in the model description"))
            .value_reference
    };
    let mut cs = import.instantiate_cs("walk", false, true).expect("instantiates");
    cs.setup_experiment(None, 0.0, Some(1.1)).unwrap();
    cs.set_integer(&[vr("input_source"), vr("mesh_resolution")], &[2, 45])
        .unwrap();
    cs.enter_initialization_mode().unwrap();
    cs.exit_initialization_mode().unwrap();
    let h = 1e-3;
    for k in 0..1100 {
        cs.do_step(k as f64 * h, h, true).unwrap();
    }
    let mut out = [0.0; 3];
    cs.get_real(
        &[
            vr("annual_wear_volume"),
            vr("annual_creep_depth"),
            vr("sliding_distance"),
        ],
        &mut out,
    )
    .unwrap();
    cs.terminate().unwrap();

    let mut model = HipModel::builtin_walking(
        Params {
            mesh_resolution: 45,
            ..Params::default()
        },
        1.0,
    )
    .unwrap();
    model.advance_to(1.1).unwrap();
    let cli = Summary::of(&model, 0.0);
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
    assert!(
        rel(out[0] * 1e9, cli.volumetric_wear_mm3_per_year["kang2008"]) < 1e-9,
        "{out:?}"
    );
    assert!(rel(out[1] * 1e3, cli.creep_mm) < 1e-9);
    assert!(rel(out[2] * 1e3, cli.contact_path_length_mm) < 1e-9);
}
