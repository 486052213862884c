//! The cup surface against closed forms and invariants: the discrete force balance, the
//! convergence of the damage figures in the sample interval and the mesh, the sliding and
//! cross-shear modes, and the sanity bands of issue 3 on the builtin walking cycle.

use hipwear::contact::ContactLaw;
use hipwear::model::HipModel;
use hipwear::params::{CrossShearModel, Params, SlidingModel, WearLaw};
use hipwear::summary::Summary;
use hipwear::surface::patch::{chord2, inside, Patch};
use hipwear::surface::CupMesh;
use nalgebra::Vector3;

/// `sum_j P_j A_j cos(psi_j)` over the patch of penetration `delta` centred on `normal`.
fn discrete_force(mesh: &CupMesh, law: &ContactLaw, normal: Vector3<f64>, delta: f64) -> f64 {
    let patch = Patch {
        normal,
        half_angle: law.half_angle(delta),
        chord2_limit: 2.0 * law.one_minus_cos_half_angle(delta),
    };
    let mut force = 0.0;
    mesh.patch_spans(&patch, |row, cols| {
        for col in cols {
            let u = mesh.direction(row, col);
            if inside(&u, &patch) {
                let p = law.stiffness * law.compression_from_chord2(delta, chord2(&u, &normal));
                force += p * mesh.area(row * mesh.cols() + col) * u.dot(&normal);
            }
        }
    });
    force
}

#[test]
fn discrete_force_balance_matches_eq_15_and_converges_with_rho() {
    let params = Params::default();
    let law = ContactLaw::from_params(&params);
    let normal = Vector3::new(0.3, -0.2, 0.9).normalize();
    for delta in [2e-6, 1e-5] {
        let exact = law.elastic_force(delta);
        let mut previous = f64::MAX;
        for rho in [45, 90, 180, 360, 720] {
            let mesh = CupMesh::new(rho, params.cup_radius(), params.cup_opening_angle);
            let error = (discrete_force(&mesh, &law, normal, delta) - exact).abs() / exact;
            assert!(
                error < previous,
                "rho {rho}, delta {delta}: error {error:e} did not fall"
            );
            previous = error;
            if rho >= 360 {
                assert!(error < 2e-3, "rho {rho}, delta {delta}: {error:e}");
            }
        }
    }
}

fn run(params: Params) -> Summary {
    let mut model = HipModel::builtin_walking(params, 1.0).unwrap();
    model.advance_to(1.1).unwrap();
    Summary::of(&model, 0.0)
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn halving_the_sample_interval_changes_wear_and_creep_by_under_one_percent() {
    let base = run(Params::default());
    let fine = run(Params {
        wear_sample_interval: 5e-5,
        ..Params::default()
    });
    let law = "kang2008";
    for (name, a, b) in [
        (
            "linear wear",
            base.linear_wear_mm_per_year[law],
            fine.linear_wear_mm_per_year[law],
        ),
        (
            "volume",
            base.volumetric_wear_mm3_per_year[law],
            fine.volumetric_wear_mm3_per_year[law],
        ),
        ("creep", base.creep_mm, fine.creep_mm),
    ] {
        assert!(rel(a, b) < 0.01, "{name}: {a} at 1e-4 s vs {b} at 5e-5 s");
    }
    // The paper's interval runs too, and stays near.
    let paper = run(Params {
        wear_sample_interval: 7e-4,
        ..Params::default()
    });
    assert!(
        rel(
            paper.volumetric_wear_mm3_per_year[law],
            base.volumetric_wear_mm3_per_year[law]
        ) < 0.05
    );
}

#[test]
fn rho_180_and_360_agree_in_volume_within_two_percent() {
    let coarse = run(Params {
        mesh_resolution: 180,
        ..Params::default()
    });
    let fine = run(Params::default());
    for law in ["kang2008", "kang2009"] {
        let (a, b) = (
            coarse.volumetric_wear_mm3_per_year[law],
            fine.volumetric_wear_mm3_per_year[law],
        );
        assert!(rel(a, b) < 0.02, "{law}: {a} at rho 180 vs {b} at 360");
    }
}

#[test]
fn builtin_walking_lies_in_the_sanity_bands() {
    let s = run(Params::default());
    let linear = s.linear_wear_mm_per_year["kang2008"];
    let volume = s.volumetric_wear_mm3_per_year["kang2008"];
    assert!(linear > 0.0 && linear < 0.3, "linear wear {linear} mm/yr");
    assert!(volume > 5.0 && volume < 60.0, "volume {volume} mm^3/yr");
    assert!(s.creep_mm > 0.05 && s.creep_mm < 0.3, "creep {} mm", s.creep_mm);
    assert!(
        s.max_sliding_distance_mm > 15.0 && s.max_sliding_distance_mm < 35.0,
        "{}",
        s.max_sliding_distance_mm
    );
    assert!(!s.edge_loading);
    // Total penetration is wear plus creep per element: at most the sum of the two maxima.
    assert!(s.total_penetration_mm <= linear + s.creep_mm + 1e-12);
    assert!(s.total_penetration_mm >= linear.max(s.creep_mm));
    assert!(s.cross_shear_ratio > 0.0 && s.cross_shear_ratio < 0.5);
    assert!(s.pmo_angle_deg > -90.0 && s.pmo_angle_deg <= 90.0);
    assert!(s.linear_wear_mm_per_year.len() == 2 && !s.linear_wear_mm_per_year.contains_key("constant"));
}

#[test]
fn the_papers_contact_path_model_shares_one_sliding_distance() {
    let s = run(Params {
        sliding_model: SlidingModel::ContactPath,
        cross_shear_model: CrossShearModel::Global,
        mesh_resolution: 90,
        ..Params::default()
    });
    // Every element in contact slides the contact centre's path, so no element exceeds it and
    // the elements in contact for the whole cycle reach it.
    assert!(s.max_sliding_distance_mm <= s.contact_path_length_mm * (1.0 + 1e-9));
    assert!(
        s.max_sliding_distance_mm > 0.99 * s.contact_path_length_mm,
        "{} vs {}",
        s.max_sliding_distance_mm,
        s.contact_path_length_mm
    );
}

#[test]
fn the_constant_law_scales_with_its_factor_and_is_reported() {
    let base = Params {
        mesh_resolution: 90,
        wear_law: WearLaw::Constant,
        ..Params::default()
    };
    let a = run(base.clone());
    let b = run(Params {
        constant_wear_factor: 2.0 * base.constant_wear_factor,
        ..base
    });
    let (va, vb) = (
        a.volumetric_wear_mm3_per_year["constant"],
        b.volumetric_wear_mm3_per_year["constant"],
    );
    assert!(rel(vb, 2.0 * va) < 1e-12);
    assert!(
        rel(a.wear_factor_mm3_per_nm, 1.15e-6) < 1e-12,
        "{}",
        a.wear_factor_mm3_per_nm
    );
    // The Kang columns do not depend on the selected law.
    let k = run(Params {
        mesh_resolution: 90,
        ..Params::default()
    });
    assert_eq!(
        a.volumetric_wear_mm3_per_year["kang2008"],
        k.volumetric_wear_mm3_per_year["kang2008"]
    );
}

#[test]
fn annual_figures_do_not_depend_on_the_number_of_cycles_simulated() {
    let p = Params {
        mesh_resolution: 90,
        ..Params::default()
    };
    let one = run(p.clone());
    let mut model = HipModel::builtin_walking(p, 2.0).unwrap();
    model.advance_to(2.2).unwrap();
    let two = Summary::of(&model, 0.0);
    assert!(
        rel(
            two.volumetric_wear_mm3_per_year["kang2008"],
            one.volumetric_wear_mm3_per_year["kang2008"]
        ) < 0.01
    );
    assert!(rel(two.contact_path_length_mm, one.contact_path_length_mm) < 0.01);
}
