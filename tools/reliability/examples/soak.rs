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

use std::ffi::{c_void, CStr, CString};
use std::os::raw::{c_char, c_int, c_uint};
use std::process::ExitCode;
use std::ptr::{null, null_mut};
use std::time::Instant;

#[allow(non_camel_case_types)]
type fmi2Component = *mut c_void;

#[repr(C)]
struct Callbacks {
    logger: Option<unsafe extern "C" fn()>,
    allocate: *const c_void,
    free: *const c_void,
    step_finished: *const c_void,
    env: *mut c_void,
}

extern "C" {
    fn dlopen(filename: *const c_char, flags: c_int) -> *mut c_void;
    fn dlsym(handle: *mut c_void, symbol: *const c_char) -> *mut c_void;
    fn dlerror() -> *const c_char;
}
const RTLD_NOW: c_int = 2;
const RTLD_LOCAL: c_int = 0;

type Instantiate = unsafe extern "C" fn(
    *const c_char,
    c_uint,
    *const c_char,
    *const c_char,
    *const Callbacks,
    c_int,
    c_int,
) -> fmi2Component;
type Setup = unsafe extern "C" fn(fmi2Component, c_int, f64, f64, c_int, f64) -> c_uint;
type Mode = unsafe extern "C" fn(fmi2Component) -> c_uint;
type Reals = unsafe extern "C" fn(fmi2Component, *const c_uint, usize, *mut f64) -> c_uint;
type SetReals = unsafe extern "C" fn(fmi2Component, *const c_uint, usize, *const f64) -> c_uint;
type DoStep = unsafe extern "C" fn(fmi2Component, f64, f64, c_int) -> c_uint;
type RealStatus = unsafe extern "C" fn(fmi2Component, c_uint, *mut f64) -> c_uint;
type Free = unsafe extern "C" fn(fmi2Component);

/// One FMU: its library's functions, its GUID and value references (from its XML).
struct Fmu {
    c: fmi2Component,
    set_real: SetReals,
    get_real: Reals,
    do_step: DoStep,
    real_status: RealStatus,
    terminate: Mode,
    free: Free,
    xml: String,
}

fn symbol<T: Copy>(lib: *mut c_void, name: &str) -> Result<T, String> {
    let cname = CString::new(name).map_err(|e| e.to_string())?;
    // SAFETY: a live handle and a NUL-terminated name.
    let p = unsafe { dlsym(lib, cname.as_ptr()) };
    if p.is_null() {
        return Err(format!("{name} not exported"));
    }
    assert_eq!(std::mem::size_of::<T>(), std::mem::size_of::<*mut c_void>());
    // SAFETY: `T` is the function pointer type of the standard's signature of `name`.
    Ok(unsafe { std::mem::transmute_copy::<*mut c_void, T>(&p) })
}

/// `attr="…"` of the first element that contains `key`.
fn attribute(element: &str, attr: &str) -> Option<String> {
    let start = element.find(&format!(" {attr}=\""))? + attr.len() + 3;
    let end = element[start..].find('"')? + start;
    Some(element[start..end].to_string())
}

impl Fmu {
    fn load(so: &str, xml_path: &str, name: &str) -> Result<Self, String> {
        let xml = std::fs::read_to_string(xml_path).map_err(|e| format!("{xml_path}: {e}"))?;
        let guid = attribute(&xml, "guid").ok_or("no guid in the model description")?;
        let path = CString::new(so).map_err(|e| e.to_string())?;
        // SAFETY: a NUL-terminated path; the library is an FMU of this project.
        let lib = unsafe { dlopen(path.as_ptr(), RTLD_NOW | RTLD_LOCAL) };
        if lib.is_null() {
            // SAFETY: dlerror returns a C string after a failed dlopen.
            return Err(unsafe { CStr::from_ptr(dlerror()) }
                .to_string_lossy()
                .into());
        }
        let instantiate: Instantiate = symbol(lib, "fmi2Instantiate")?;
        let setup: Setup = symbol(lib, "fmi2SetupExperiment")?;
        let enter: Mode = symbol(lib, "fmi2EnterInitializationMode")?;
        let exit: Mode = symbol(lib, "fmi2ExitInitializationMode")?;
        let callbacks = Callbacks {
            logger: None,
            allocate: null(),
            free: null(),
            step_finished: null(),
            env: null_mut(),
        };
        let cname = CString::new(name).map_err(|e| e.to_string())?;
        let cguid = CString::new(guid).map_err(|e| e.to_string())?;
        // SAFETY: valid strings and callbacks (copied by the FMU).
        let c = unsafe { instantiate(cname.as_ptr(), 1, cguid.as_ptr(), null(), &callbacks, 0, 0) };
        if c.is_null() {
            return Err(format!(
                "{so}: fmi2Instantiate failed (GUID of {xml_path}?)"
            ));
        }
        // SAFETY: a live instance.
        unsafe {
            if setup(c, 0, 0.0, 0.0, 0, 0.0) != 0 || enter(c) != 0 || exit(c) != 0 {
                return Err(format!("{so}: initialization failed"));
            }
        }
        Ok(Self {
            c,
            set_real: symbol(lib, "fmi2SetReal")?,
            get_real: symbol(lib, "fmi2GetReal")?,
            do_step: symbol(lib, "fmi2DoStep")?,
            real_status: symbol(lib, "fmi2GetRealStatus")?,
            terminate: symbol(lib, "fmi2Terminate")?,
            free: symbol(lib, "fmi2FreeInstance")?,
            xml,
        })
    }

    /// The value reference of variable `name`.
    fn vr(&self, name: &str) -> Result<c_uint, String> {
        let key = format!("<ScalarVariable name=\"{name}\"");
        let at = self.xml.find(&key).ok_or(format!("no variable {name}"))?;
        let element = &self.xml[at..at + self.xml[at..].find('>').unwrap_or(0)];
        attribute(element, "valueReference")
            .and_then(|v| v.parse().ok())
            .ok_or(format!("no valueReference for {name}"))
    }

    fn set(&self, vrs: &[c_uint], values: &[f64]) -> c_uint {
        // SAFETY: arrays of their true length, a live instance.
        unsafe { (self.set_real)(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    fn get(&self, vrs: &[c_uint], out: &mut [f64]) -> c_uint {
        // SAFETY: arrays of their true length, a live instance.
        unsafe { (self.get_real)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) }
    }

    fn step(&self, tc: f64, h: f64) -> c_uint {
        // SAFETY: a live instance.
        unsafe { (self.do_step)(self.c, tc, h, 1) }
    }

    fn last_successful_time(&self) -> f64 {
        let mut t = f64::NAN;
        // SAFETY: a live instance, a valid out-pointer; 2 = fmi2LastSuccessfulTime.
        unsafe { (self.real_status)(self.c, 2, &mut t) };
        t
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        // SAFETY: a live instance, freed once.
        unsafe {
            (self.terminate)(self.c);
            (self.free)(self.c);
        }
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
    let plant = Fmu::load(plant_so, plant_xml, "plant")?;
    let ctl = Fmu::load(ctl_so, ctl_xml, "controller")?;
    let states = ["theta1", "dtheta1", "theta2", "dtheta2"];
    let plant_out: Vec<c_uint> = states
        .iter()
        .map(|n| plant.vr(n))
        .collect::<Result<_, _>>()?;
    let ctl_in: Vec<c_uint> = states.iter().map(|n| ctl.vr(n)).collect::<Result<_, _>>()?;
    let ctl_out = [ctl.vr("U1")?, ctl.vr("U2")?];
    let plant_in = [plant.vr("U1")?, plant.vr("U2")?];

    let t0 = 0.0;
    let mut x = [0.0; 4];
    let mut u = [0.0; 2];
    let mut summed = t0;
    let mut worst_ulps: f64 = 0.0;
    let mut max_abs_state: f64 = 0.0;
    let chunk = (steps / 10).max(1);
    let mut rss = vec![(0, rss_bytes())];
    let clock = Instant::now();
    if plant.get(&plant_out, &mut x) != 0 {
        return Err("fmi2GetReal of the plant's initial state failed".into());
    }
    for n in 0..steps {
        // Communication points from the step count, never summed.
        let tc = t0 + n as f64 * h;
        let expected_end = t0 + (n + 1) as f64 * h;
        if ctl.set(&ctl_in, &x) != 0 || ctl.step(tc, h) != 0 || ctl.get(&ctl_out, &mut u) != 0 {
            return Err(format!("controller failed at step {n} (t = {tc})"));
        }
        if plant.set(&plant_in, &u) != 0 {
            return Err(format!("plant refused U = {u:?} at step {n} (t = {tc})"));
        }
        let status = plant.step(tc, h);
        if status != 0 {
            return Err(format!(
                "plant fmi2DoStep answered {status} at step {n} (t = {tc})"
            ));
        }
        if plant.get(&plant_out, &mut x) != 0 {
            return Err(format!("plant fmi2GetReal failed at step {n}"));
        }
        for fmu in [&plant, &ctl] {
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
