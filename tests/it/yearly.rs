//! Years of service under the paper's constant geometry: every year wears like the first, and
//! creep follows Lee-Pienkowski's log law of the accumulated loaded time. (The updated surface:
//! tests/it/multiyear.rs.)

use std::process::Command;

fn summary(args: &[&str]) -> serde_json::Value {
    let out = Command::new(env!("CARGO_BIN_EXE_hipwear"))
        .args(["simulate", "--json", "--quiet", "--set", "mesh_resolution=90"])
        .args(args)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn ten_years_follow_the_papers_method() {
    let one = summary(&[]);
    assert!(one.get("yearly").is_none(), "no yearly array for one year");
    let ten = summary(&["--set", "service_years=10"]);
    let years = ten["yearly"].as_array().unwrap();
    assert_eq!(years.len(), 10);
    let f = |y: &serde_json::Value, k: &str| y[k].as_f64().unwrap();
    let (wear1, creep1, total1) = (
        f(&years[0], "linear_wear_mm"),
        f(&years[0], "creep_mm"),
        f(&years[0], "total_penetration_mm"),
    );
    assert!((wear1 - one["linear_wear_mm_per_year"]["kang2008"].as_f64().unwrap()).abs() < 1e-12);
    assert!((creep1 - one["creep_mm"].as_f64().unwrap()).abs() < 1e-12);
    assert!((total1 - one["total_penetration_mm"].as_f64().unwrap()).abs() < 1e-12);
    // Creep after n years minus after one: liner * 7.996e-4 * log10(n) * p_mean of the element
    // with the most creep, whose mean pressure is the largest (4.27 MPa here) when the loaded
    // times are alike: bounded above by the largest mean pressure.
    let p_max = f(&ten, "mean_pressure_max_MPa");
    for (k, y) in years.iter().enumerate() {
        let n = (k + 1) as f64;
        assert!(
            (f(y, "linear_wear_mm") - wear1).abs() < 1e-15,
            "every year wears like the first"
        );
        let growth = f(y, "creep_mm") - creep1;
        let bound = 8.0 * 7.996e-4 * n.log10() * p_max;
        assert!(
            growth <= bound * (1.0 + 1e-9) && growth >= 0.9 * bound,
            "year {n}: creep grew {growth} mm, the log law gives at most {bound}"
        );
        assert!(f(y, "total_penetration_mm") <= n * wear1 + f(y, "creep_mm") + 1e-12);
    }
}
