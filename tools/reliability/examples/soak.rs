//! The soak run (`scripts/soak`): the plant and the controller FMUs, loaded from their
//! `.fmu` archives by rust-fmi's importer (`fmi` crate: unpacked, the shared libraries
//! `dlopen`ed), in closed loop for 10^7 communication steps.
//!
//! Checks, and reports: memory stays flat (RSS from `/proc/self/statm` every 10^6 steps), and
//! time does not drift: communication points are `t0 + n h` (never summed), and after every
//! step each FMU's `fmi2LastSuccessfulTime` must be exactly `tc + h` and within 2 ulp of
//! `(n + 1) h`. For contrast it also reports how far a master summing `t += h` would have
//! drifted.
//!
//! `cargo run --release -p reliability --example soak -- PLANT.fmu CONTROLLER.fmu [STEPS] [H]`

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::traits::{FmiImport, FmiInstance};
use std::process::ExitCode;
use std::time::Instant;

fn load(fmu: &str) -> Result<Fmi2Import, String> {
    fmi::import::from_path(fmu).map_err(|e| format!("{fmu}: {e}"))
}

/// An initialized instance (rust-fmi's logger, logging off).
fn instantiate(import: &Fmi2Import, name: &str) -> Result<InstanceCS, String> {
    let mut instance = import
        .instantiate_cs(name, false, false)
        .map_err(|e| format!("{name}: {e}"))?;
    FmiInstance::enter_initialization_mode(&mut instance, None, 0.0, None)
        .map_err(|e| format!("{name}: {e}"))?;
    FmiInstance::exit_initialization_mode(&mut instance).map_err(|e| format!("{name}: {e}"))?;
    Ok(instance)
}

/// The value references of the variables `names`.
fn vrs(import: &Fmi2Import, names: &[&str]) -> Result<Vec<u32>, String> {
    let variables = &import.model_description().model_variables.variables;
    names
        .iter()
        .map(|name| {
            variables
                .iter()
                .find(|v| v.name == *name)
                .map(|v| v.value_reference)
                .ok_or(format!("no variable {name}"))
        })
        .collect()
}

fn rss_bytes() -> usize {
    std::fs::read_to_string("/proc/self/statm")
        .ok()
        .and_then(|s| s.split_whitespace().nth(1)?.parse::<usize>().ok())
        .map_or(0, |pages| pages * 4096)
}

/// `|a - b|` in units of the last place of `b`.
fn ulps(a: f64, b: f64) -> f64 {
    let ulp = f64::from_bits(b.abs().to_bits() + 1) - b.abs();
    (a - b).abs() / ulp
}

fn run(args: &[String]) -> Result<(), String> {
    let [plant_fmu, ctl_fmu, rest @ ..] = args else {
        return Err("usage: soak PLANT.fmu CONTROLLER.fmu [STEPS] [H]".into());
    };
    let steps: u64 = match rest.first() {
        Some(s) => s.parse::<f64>().map_err(|e| format!("STEPS: {e}"))? as u64,
        None => 10_000_000,
    };
    let h: f64 = match rest.get(1) {
        Some(s) => s.parse().map_err(|e| format!("H: {e}"))?,
        None => 1e-3,
    };
    let (plant_fmu, ctl_fmu) = (load(plant_fmu)?, load(ctl_fmu)?);
    let states = ["theta1", "dtheta1", "theta2", "dtheta2"];
    let plant_out = vrs(&plant_fmu, &states)?;
    let ctl_in = vrs(&ctl_fmu, &states)?;
    let ctl_out = vrs(&ctl_fmu, &["U1", "U2"])?;
    let plant_in = vrs(&plant_fmu, &["U1", "U2"])?;
    let mut plant = instantiate(&plant_fmu, "plant")?;
    let mut ctl = instantiate(&ctl_fmu, "controller")?;

    let t0 = 0.0;
    let mut x = [0.0; 4];
    let mut u = [0.0; 2];
    let mut summed = t0;
    let mut worst_ulps: f64 = 0.0;
    let mut max_abs_state: f64 = 0.0;
    let chunk = (steps / 10).max(1);
    let mut rss = vec![(0, rss_bytes())];
    let clock = Instant::now();
    if plant.get_real(&plant_out, &mut x).is_err() {
        return Err("fmi2GetReal of the plant's initial state failed".into());
    }
    for n in 0..steps {
        // Communication points from the step count, never summed.
        let tc = t0 + n as f64 * h;
        let expected_end = t0 + (n + 1) as f64 * h;
        if ctl.set_real(&ctl_in, &x).is_err()
            || ctl.do_step(tc, h, true).is_err()
            || ctl.get_real(&ctl_out, &mut u).is_err()
        {
            return Err(format!("controller failed at step {n} (t = {tc})"));
        }
        if plant.set_real(&plant_in, &u).is_err() {
            return Err(format!("plant refused U = {u:?} at step {n} (t = {tc})"));
        }
        if let Err(e) = plant.do_step(tc, h, true) {
            return Err(format!("plant fmi2DoStep: {e} at step {n} (t = {tc})"));
        }
        if plant.get_real(&plant_out, &mut x).is_err() {
            return Err(format!("plant fmi2GetReal failed at step {n}"));
        }
        for fmu in [&mut plant, &mut ctl] {
            let t = fmu.last_successful_time().map_err(|e| e.to_string())?;
            if t.to_bits() != (tc + h).to_bits() {
                return Err(format!(
                    "step {n}: fmi2LastSuccessfulTime {t} != tc + h = {}",
                    tc + h
                ));
            }
            worst_ulps = worst_ulps.max(ulps(t, expected_end));
        }
        max_abs_state = x.iter().fold(max_abs_state, |m, v| m.max(v.abs()));
        summed += h;
        if (n + 1) % chunk == 0 {
            rss.push((n + 1, rss_bytes()));
        }
    }
    let wall = clock.elapsed();
    let end = plant.last_successful_time().map_err(|e| e.to_string())?;
    FmiInstance::terminate(&mut plant).map_err(|e| e.to_string())?;
    FmiInstance::terminate(&mut ctl).map_err(|e| e.to_string())?;
    let exact = t0 + steps as f64 * h;
    println!("steps: {steps} of h = {h} (closed loop plant + controller, through rust-fmi)");
    println!(
        "wall time: {:.1} s ({:.2} us per closed-loop step)",
        wall.as_secs_f64(),
        wall.as_secs_f64() * 1e6 / steps as f64
    );
    println!("final fmi2LastSuccessfulTime: {end:.17e}; t0 + N h = {exact:.17e}; difference {:.3e} s ({:.1} ulp)", (end - exact).abs(), ulps(end, exact));
    println!("worst |fmi2LastSuccessfulTime - (n+1) h| over all steps: {worst_ulps:.1} ulp");
    println!(
        "a master summing t += h would end at {summed:.17e}: off by {:.3e} s ({:.0} ulp)",
        (summed - exact).abs(),
        ulps(summed, exact)
    );
    println!("max |state| over the run: {max_abs_state:.3e}");
    let first = rss[1.min(rss.len() - 1)].1;
    let last = rss[rss.len() - 1].1;
    println!(
        "RSS (steps: bytes): {}",
        rss.iter()
            .map(|(n, b)| format!("{n}: {b}"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    println!(
        "RSS growth after the first {chunk} steps: {} bytes",
        last as i64 - first as i64
    );
    if worst_ulps > 2.0 {
        return Err(format!("time drifted: {worst_ulps} ulp"));
    }
    if last > first + (1 << 20) {
        return Err(format!("memory grew by {} bytes", last - first));
    }
    Ok(())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
        Ok(()) => {
            println!("soak: OK");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("soak: FAILED: {e}");
            ExitCode::FAILURE
        }
    }
}
