//! One builtin walking cycle with the paper's implant, printing the run figures.
//! Run: `cargo run --release --example walking_cycle`
use hipwear::model::HipModel;
use hipwear::params::Params;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut model = HipModel::builtin_walking(Params::default(), 1.0)?;
    let start = std::time::Instant::now();
    model.advance_to(1.1)?;
    let elapsed = start.elapsed();
    let s = model.stats();
    let (accepted, rejected) = model.dynamics().stepper.step_counts();
    println!("peak load            {:.1} N", s.peak_load);
    println!("peak pressure        {:.3} MPa", s.peak_pressure / 1e6);
    println!(
        "contact radius       {:.2} to {:.2} mm",
        s.contact_radius_min * 1e3,
        s.contact_radius_max * 1e3
    );
    println!("contact path length  {:.2} mm", s.contact_path_length * 1e3);
    println!(
        "rim angle max        {:.2} deg (edge loading: {})",
        s.rim_angle_max.to_degrees(),
        s.edge_loading
    );
    println!(
        "steps                {accepted} accepted, {rejected} rejected, {} impacts",
        model.dynamics().impacts
    );
    println!("wall time            {:.1} ms", elapsed.as_secs_f64() * 1e3);
    Ok(())
}
