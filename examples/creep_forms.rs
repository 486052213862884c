//! Ten years of the paper's implant on the updated cup surface, with creep from the totals
//! (the CLI's form) and by time hardening, side by side (docs/multiyear.md).
//! Run: `cargo run --release --example creep_forms -- [YEARS] [UPDATE_CYCLES]`
use hipwear::model::evolution::CreepForm;
use hipwear::model::HipModel;
use hipwear::params::Params;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let years: u32 = args.next().map_or(Ok(10), |a| a.parse())?;
    let interval: u32 = args.next().map_or(Ok(250_000), |a| a.parse())?;
    let params = Params {
        mesh_resolution: 90,
        wear_sample_interval: 7e-4,
        service_years: years,
        geometry_update_cycles: interval,
        ..Params::default()
    };
    let mut model = HipModel::builtin_walking(params, 1.0)?;
    model.set_kernel_threads(std::thread::available_parallelism().map_or(1, |n| n.get()));
    model.advance_to(1.1)?;
    let totals = model.evolve_service(CreepForm::Totals)?.years;
    let hardening = model.evolve_service(CreepForm::TimeHardening)?.years;
    println!("year  linear wear [mm]   creep, totals [mm]   creep, time hardening [mm]   (and its linear wear)");
    for (t, h) in totals.iter().zip(&hardening) {
        println!(
            "{:>4}  {:>16.4}   {:>18.4}   {:>26.4}   {:>8.4}",
            t.year,
            t.linear_wear * 1e3,
            t.creep * 1e3,
            h.creep * 1e3,
            h.linear_wear * 1e3
        );
    }
    Ok(())
}
