//! The soak run (`scripts/soak`): the plant and the controller FMUs, loaded as the
//! shared libraries they ship as (`dlopen`), in closed loop for 10^7 communication steps.
//!
//! Checks, and reports: memory stays flat (RSS from `/proc/self/statm` every 10^6 steps), and
//! time does not drift: communication points are `t0 + n h` (never summed), and after every
//! step each FMU's `fmi2LastSuccessfulTime` must be exactly `tc + h` and within 2 ulp of
//! `(n + 1) h`. For contrast it also reports how far a master summing `t += h` would have
//! drifted.
//!
//! `cargo run --release -p reliability --example soak -- PLANT.so PLANT.xml CONTROLLER.so
//! CONTROLLER.xml [STEPS] [H]`

use fmu_host::{Instance, Library};
use std::process::ExitCode;
use std::time::Instant;

/// One FMU: its library, its model description's text (for the GUID and value references).
struct Fmu {
    library: Library,
    xml: String,
}

/// `attr="…"` of the first element that contains `key`.
fn attribute(element: &str, attr: &str) -> Option<String> {
    let start = element.find(&format!(" {attr}=\""))? + attr.len() + 3;
    let end = element[start..].find('"')? + start;
    Some(element[start..end].to_string())
}

impl Fmu {
    fn load(so: &str, xml_path: &str) -> Result<Self, String> {
        let xml = std::fs::read_to_string(xml_path).map_err(|e| format!("{xml_path}: {e}"))?;
        let library = Library::load(std::path::Path::new(so))?;
        Ok(Self { library, xml })
    }

    /// An initialized instance (no logger).
    fn instantiate(&self, name: &str) -> Result<Instance<'_>, String> {
        let guid = attribute(&self.xml, "guid").ok_or("no guid in the model description")?;
        let instance = Instance::new(self.library.functions(), name, &guid, None, false)?;
        instance.try_setup(0.0, None)?;
        instance.try_exit()?;
        Ok(instance)
    }

    /// The value reference of variable `name`.
    fn vr(&self, name: &str) -> Result<u32, String> {
        let key = format!("<ScalarVariable name=\"{name}\"");
        let at = self.xml.find(&key).ok_or(format!("no variable {name}"))?;
        let element = &self.xml[at..at + self.xml[at..].find('>').unwrap_or(0)];
        attribute(element, "valueReference")
            .and_then(|v| v.parse().ok())
            .ok_or(format!("no valueReference for {name}"))
    }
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
    let [plant_so, plant_xml, ctl_so, ctl_xml, rest @ ..] = args else {
        return Err(
            "usage: soak PLANT.so PLANT.xml CONTROLLER.so CONTROLLER.xml [STEPS] [H]".into(),
        );
    };
    let steps: u64 = match rest.first() {
        Some(s) => s.parse::<f64>().map_err(|e| format!("STEPS: {e}"))? as u64,
        None => 10_000_000,
    };
    let h: f64 = match rest.get(1) {
        Some(s) => s.parse().map_err(|e| format!("H: {e}"))?,
        None => 1e-3,
    };
    let plant_fmu = Fmu::load(plant_so, plant_xml)?;
    let ctl_fmu = Fmu::load(ctl_so, ctl_xml)?;
    let states = ["theta1", "dtheta1", "theta2", "dtheta2"];
    let plant_out: Vec<u32> = states
        .iter()
        .map(|n| plant_fmu.vr(n))
        .collect::<Result<_, _>>()?;
    let ctl_in: Vec<u32> = states
        .iter()
        .map(|n| ctl_fmu.vr(n))
        .collect::<Result<_, _>>()?;
    let ctl_out = [ctl_fmu.vr("U1")?, ctl_fmu.vr("U2")?];
    let plant_in = [plant_fmu.vr("U1")?, plant_fmu.vr("U2")?];
    let mut plant = plant_fmu.instantiate("plant")?;
    let mut ctl = ctl_fmu.instantiate("controller")?;

    let t0 = 0.0;
    let mut x = [0.0; 4];
    let mut u = [0.0; 2];
    let mut summed = t0;
    let mut worst_ulps: f64 = 0.0;
    let mut max_abs_state: f64 = 0.0;
    let chunk = (steps / 10).max(1);
    let mut rss = vec![(0, rss_bytes())];
    let clock = Instant::now();
    if plant.get_reals_into(&plant_out, &mut x) != 0 {
        return Err("fmi2GetReal of the plant's initial state failed".into());
    }
    for n in 0..steps {
        // Communication points from the step count, never summed.
        let tc = t0 + n as f64 * h;
        let expected_end = t0 + (n + 1) as f64 * h;
        if ctl.set_reals(&ctl_in, &x) != 0
            || ctl.do_step(tc, h) != 0
            || ctl.get_reals_into(&ctl_out, &mut u) != 0
        {
            return Err(format!("controller failed at step {n} (t = {tc})"));
        }
        if plant.set_reals(&plant_in, &u) != 0 {
            return Err(format!("plant refused U = {u:?} at step {n} (t = {tc})"));
        }
        let status = plant.do_step(tc, h);
        if status != 0 {
            return Err(format!(
                "plant fmi2DoStep answered {status} at step {n} (t = {tc})"
            ));
        }
        if plant.get_reals_into(&plant_out, &mut x) != 0 {
            return Err(format!("plant fmi2GetReal failed at step {n}"));
        }
        for fmu in [&mut plant, &mut ctl] {
            let t = fmu.last_successful_time();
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
    let end = plant.last_successful_time();
    plant.terminate();
    ctl.terminate();
    let exact = t0 + steps as f64 * h;
    println!("steps: {steps} of h = {h} (closed loop plant + controller, dlopen'ed)");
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
