//! The grid chosen from `accuracy` against the converged reference figures of the accuracy
//! study (docs/accuracy.md, `docs/accuracy/reference.json`, written by
//! `scripts/accuracy_study.py reference`): every summary figure within the target.

use hipwear::params::{GridChosenBy, Params};
use hipwear::{HipModel, Summary};
use serde_json::Value;

/// The reference figures of one case of the study, by label (`key` or `key[law]`).
fn reference(case: &str) -> Vec<(String, f64)> {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/accuracy/reference.json"))
        .expect("docs/accuracy/reference.json is committed");
    let all: Value = serde_json::from_str(&text).expect("the reference is JSON");
    let figures = all["cases"][case]["figures"]
        .as_object()
        .unwrap_or_else(|| panic!("the reference has the case {case}"));
    figures
        .iter()
        .filter(|(label, _)| !label.starts_with("year"))
        .map(|(label, f)| (label.clone(), f["value"].as_f64().expect("a number")))
        .collect()
}

/// The figure `label` of a summary's JSON.
fn figure(summary: &Value, label: &str) -> f64 {
    let (key, law) = match label.split_once('[') {
        Some((key, law)) => (key, Some(law.trim_end_matches(']'))),
        None => (label, None),
    };
    let v = &summary[key];
    law.map_or(v, |l| &v[l])
        .as_f64()
        .unwrap_or_else(|| panic!("{label} is a number"))
}

/// The largest relative error of a run at `accuracy` against the reference of `case`, with
/// its figure.
fn largest_error(case: &str, edit: impl FnOnce(&mut Params), accuracy: f64) -> (f64, String) {
    let mut params = Params {
        accuracy,
        ..Params::default()
    };
    edit(&mut params);
    let mut model = HipModel::builtin_walking(params, 1.0).expect("valid parameters");
    let end = model.params().cycle_period;
    model.advance_to(end).expect("the cycle runs");
    assert_eq!(model.grid_chosen_by(), GridChosenBy::Accuracy);
    let summary = serde_json::to_value(Summary::of(&model, 0.0)).expect("a summary serialises");
    reference(case)
        .into_iter()
        .map(|(label, r)| ((figure(&summary, &label) - r).abs() / r.abs(), label))
        .fold((0.0, String::new()), |a, b| if b.0 > a.0 { b } else { a })
}

/// A case of the study: its name and how it edits the default parameters.
type Case = (&'static str, fn(&mut Params));

#[test]
fn the_default_accuracy_meets_its_target_on_three_designs_of_the_study() {
    let cases: [Case; 3] = [
        ("table4_head28mm", |_| {}),
        ("head22mm_clearance300um", |p| {
            p.head_diameter = 0.022;
            p.radial_clearance = 300e-6;
        }),
        ("edge_loading_65_25deg", |p| {
            p.cup_inclination = 65f64.to_radians();
            p.cup_anteversion = 25f64.to_radians();
        }),
    ];
    for (case, edit) in cases {
        let (error, label) = largest_error(case, edit, 1e-3);
        assert!(error <= 1e-3, "{case}: {label} is {error:.2e} from the reference");
        assert!(error > 0.0, "{case}: no figure compared");
    }
}

#[test]
fn accuracy_1e_4_meets_its_target_on_the_paper_design() {
    let (error, label) = largest_error("table4_head28mm", |_| {}, 1e-4);
    assert!(error <= 1e-4, "{label} is {error:.2e} from the reference");
}

#[test]
fn a_target_beyond_the_finest_mesh_runs_on_it_and_says_so() {
    let params = Params {
        accuracy: 1e-5,
        radial_clearance: 300e-6,
        ..Params::default()
    };
    let mut model = HipModel::builtin_walking(params, 1.0).expect("a valid design");
    assert_eq!(model.params().mesh_resolution, 1440);
    let warnings = model.take_warnings();
    assert!(
        warnings.len() == 1 && warnings[0].contains("above the finest the rule chooses (1440); the run uses 1440"),
        "{warnings:?}"
    );
    let within = Params {
        accuracy: 1e-4,
        ..Params::default()
    };
    assert!(HipModel::builtin_walking(within, 1.0)
        .expect("valid")
        .take_warnings()
        .is_empty());
}

#[test]
fn accuracy_1e_4_meets_its_target_on_a_design_of_large_clearance() {
    // The largest sliding distance and Eq. 33's largest wear of this design lie on the edge of
    // the always-loaded region; as the largest elements' they missed 1e-4 by 1.35 and 6.9
    // times (docs/accuracy.md).
    let (error, label) = largest_error(
        "head22mm_clearance300um",
        |p| {
            p.head_diameter = 0.022;
            p.radial_clearance = 300e-6;
        },
        1e-4,
    );
    assert!(error <= 1e-4, "{label} is {error:.2e} from the reference");
}

/// The summary of the 22 mm head at 300 um on a mesh of resolution `rho`, wear samples every
/// 2e-4 s.
fn large_clearance_on(rho: u32) -> Summary {
    let params = Params {
        head_diameter: 0.022,
        radial_clearance: 300e-6,
        mesh_resolution: rho,
        wear_sample_interval: 2e-4,
        ..Params::default()
    };
    let mut model = HipModel::builtin_walking(params, 1.0).expect("valid parameters");
    let end = model.params().cycle_period;
    model.advance_to(end).expect("the cycle runs");
    Summary::of(&model, 0.0)
}

#[test]
fn the_largest_sliding_distance_and_eq33_wear_are_the_surfaces_whatever_the_mesh() {
    // The largest element values move by the field's gradient times a share of an element as
    // the mesh changes (5e-4 and 3.5e-3 between these two meshes); the surface's highest
    // points do not.
    let (coarse, fine) = (large_clearance_on(150), large_clearance_on(241));
    let pairs = [
        (coarse.max_sliding_distance_mm, fine.max_sliding_distance_mm),
        (
            coarse.linear_wear_mm_per_year["kang2009"],
            fine.linear_wear_mm_per_year["kang2009"],
        ),
    ];
    for (coarse, fine) in pairs {
        assert!((coarse / fine - 1.0).abs() < 1e-6, "rho 150: {coarse}, rho 241: {fine}");
    }
}

#[test]
fn a_run_of_more_samples_than_the_record_holds_says_its_sliding_distance_is_an_elements() {
    let params = Params {
        wear_sample_interval: 1e-5,
        ..Params::default()
    };
    // 12 cycles of 1.1 s at 1e-5 s: 1.32 million samples.
    let mut model = HipModel::builtin_walking(params, 12.0).expect("valid parameters");
    let warnings = model.take_warnings();
    assert!(
        warnings
            .iter()
            .any(|w| w.starts_with("the run took more than 1048576 wear samples")),
        "{warnings:?}"
    );
    assert_eq!(*model.sample_record(), hipwear::surface::SampleRecord::Full);
}
