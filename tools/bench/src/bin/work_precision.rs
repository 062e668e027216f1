//! The plant's work-precision data on the paper scenario, for `scripts/bench_work_precision.py`.
//!
//! The test problem is the paper's closed loop itself (FTSMC controller, 10 s, h = 1e-4 and
//! also h = 1e-3, Gauss-Seidel order): the plant is open-loop unstable (eigenvalues up to
//! about +-4.4/s), so replaying a recorded control sequence open loop would amplify any error
//! by e^44 over 10 s and measure nothing but that; in the closed loop the controller keeps the
//! errors bounded, as in every real use. The controller is always the project's own
//! (`ftsmc_controller::Controller`, the same code as the FMU); only the plant's integration
//! differs between the runs:
//!
//! - the plant model's `do_step` (its adaptive RK4(3)/DOPRI5 driver) at `rtol` = 1e-4 .. 1e-12
//!   with `atol = rtol / 100` (the ratio of the plant's defaults), with the RHS evaluations it
//!   counts;
//! - fixed-step classical RK4 with `m` = 1, 2, 4, 8 substeps per communication step on the
//!   plant's own `tcipc_dynamics::rhs`, inputs held (4 m evaluations per step).
//!
//! The reference (the controller FMU with a scipy DOP853 plant at rtol 1e-13) and the plot are
//! the Python script's. Writes, under `--out` (default `target/bench/work_precision`), per step
//! size `h<h>/`: `states_<run>.csv` (the state at every `every`-th communication point),
//! `steps_<run>.csv` (those steps as `t_n, x_n, U_n, x_{n+1}`, for the local error) and
//! `runs.csv` (run, method, rtol, substeps, RHS evaluations per communication step, ns per
//! step of the whole loop).
//!
//!     cargo run --profile bench -p bench --bin work_precision

use bench::closed_loop::{Direct, CONTROLLER_MEASUREMENTS, CONTROLLER_U, PLANT_U};
use fmu::{InputDerivatives, Model, Step, Values};
use ftsmc_controller::{vars::vr as cvr, Controller};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;
use tcipc_dynamics::{Coefficients, Input, Params, State};
use tcipc_plant::{vr, Plant};

const T_END: f64 = 10.0;

/// The closed loop with the plant model at `rtol`: sampled states, evaluations per step, ns
/// per step.
fn plant_run(h: f64, steps: usize, rtol: f64, every: usize) -> Run {
    let mut d = Direct::with_plant_tolerances(rtol, rtol * 1e-2);
    let mut run = Run {
        states: vec![d.state()],
        ..Run::default()
    };
    let start = Instant::now();
    for n in 0..steps {
        let before = (d.state(), PLANT_U.map(|v| d.plant_values.real(v)));
        d.run(1, h).unwrap();
        if (n + 1) % every == 0 {
            run.states.push(d.state());
            run.steps
                .push((n as f64 * h, before.0, before.1, d.state()));
        }
    }
    run.ns_per_step = start.elapsed().as_secs_f64() * 1e9 / steps as f64;
    run.evals_per_step = d.plant.stats().evaluations as f64 / steps as f64;
    run
}

/// One sampled communication step: `(t_n, x_n, U_n, x_{n+1})`.
type SampledStep = (f64, [f64; 4], [f64; 2], [f64; 4]);

/// One run's data: the sampled states, the sampled steps `(t_n, x_n, U_n, x_{n+1})` (for the
/// local error), RHS evaluations and wall time per communication step.
#[derive(Default)]
struct Run {
    states: Vec<[f64; 4]>,
    steps: Vec<SampledStep>,
    evals_per_step: f64,
    ns_per_step: f64,
}

/// The closed loop with fixed-step classical RK4 (`m` substeps per communication step) as
/// the plant.
fn rk4_run(h: f64, steps: usize, m: usize, every: usize) -> Run {
    let co = Coefficients::new(&Params::PAPER);
    let start_values = Values::from_start(&vr::VARIABLES);
    let mut x: State = [vr::theta1_0, vr::dtheta1_0, vr::theta2_0, vr::dtheta2_0]
        .map(|v| start_values.real(v))
        .into();
    let mut controller = Controller::new();
    let mut cv = Values::from_start(&cvr::VARIABLES);
    let derivatives = InputDerivatives::new(cvr::VARIABLES.len());
    let measure = |cv: &mut Values, x: &State| {
        for (&v, &xi) in CONTROLLER_MEASUREMENTS.iter().zip(x.iter()) {
            cv.set_real(v, xi);
        }
    };
    measure(&mut cv, &x);
    controller.initialize(&mut cv, 0.0).unwrap();
    controller.validate(&cv).unwrap();
    let mut run = Run {
        states: vec![x.into()],
        ..Run::default()
    };
    let dt = h / m as f64;
    let start = Instant::now();
    for n in 0..steps {
        let u = CONTROLLER_U.map(|v| cv.real(v));
        let inputs = Input::new(u[0], u[1], 0.0, 0.0);
        let t0 = n as f64 * h;
        let before = x;
        for j in 0..m {
            let t = t0 + j as f64 * dt;
            let k1 = tcipc_dynamics::rhs(&co, t, &x, &inputs);
            let k2 = tcipc_dynamics::rhs(&co, t + 0.5 * dt, &(x + 0.5 * dt * k1), &inputs);
            let k3 = tcipc_dynamics::rhs(&co, t + 0.5 * dt, &(x + 0.5 * dt * k2), &inputs);
            let k4 = tcipc_dynamics::rhs(&co, t + dt, &(x + dt * k3), &inputs);
            x += dt / 6.0 * (k1 + 2.0 * (k2 + k3) + k4);
        }
        measure(&mut cv, &x);
        let step = Step {
            time: t0,
            step_size: h,
            input_derivatives: &derivatives,
        };
        controller.do_step(&mut cv, &step).unwrap();
        if (n + 1) % every == 0 {
            run.states.push(x.into());
            run.steps.push((t0, before.into(), u, x.into()));
        }
    }
    run.ns_per_step = start.elapsed().as_secs_f64() * 1e9 / steps as f64;
    run.evals_per_step = 4.0 * m as f64;
    run
}

fn write(path: &Path, text: &str) {
    std::fs::write(path, text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
}

fn write_states(path: &Path, h: f64, every: usize, xs: &[[f64; 4]]) {
    let mut s = String::from("t,theta1,dtheta1,theta2,dtheta2\n");
    for (i, x) in xs.iter().enumerate() {
        let t = (i * every) as f64 * h;
        writeln!(s, "{t:e},{:e},{:e},{:e},{:e}", x[0], x[1], x[2], x[3]).unwrap();
    }
    write(path, &s);
}

#[allow(clippy::too_many_arguments)]
fn report(
    dir: &Path,
    h: f64,
    every: usize,
    name: &str,
    method: &str,
    rtol: &str,
    substeps: &str,
    run: &Run,
    runs: &mut String,
) {
    write_states(
        &dir.join(format!("states_{name}.csv")),
        h,
        every,
        &run.states,
    );
    write_steps(&dir.join(format!("steps_{name}.csv")), &run.steps);
    let (evals, ns) = (run.evals_per_step, run.ns_per_step);
    writeln!(runs, "{name},{method},{rtol},{substeps},{evals},{ns:.1}").unwrap();
    println!("h={h:e} {name:<18} {evals:>8.5} RHS/step {ns:>8.1} ns/step");
}

fn write_steps(path: &Path, steps: &[SampledStep]) {
    let mut s = String::from("t,x1,x2,x3,x4,U1,U2,y1,y2,y3,y4\n");
    for (t, x, u, y) in steps {
        writeln!(
            s,
            "{t:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e}",
            x[0], x[1], x[2], x[3], u[0], u[1], y[0], y[1], y[2], y[3]
        )
        .unwrap();
    }
    write(path, &s);
}

fn main() {
    let mut out = bench::workspace_root().join("target/bench/work_precision");
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--out" => out = PathBuf::from(args.next().expect("--out DIR")),
            _ => panic!("unknown argument {a} (expected --out DIR)"),
        }
    }
    // A plant instance only to make sure the model's defaults are what this assumes.
    assert_eq!(Plant::variables()[vr::rtol as usize].name, "rtol");
    for (h, every) in [(1e-4, 10), (1e-3, 1)] {
        let steps = (T_END / h).round() as usize;
        let dir = out.join(format!("h{h:e}"));
        std::fs::create_dir_all(&dir).unwrap();
        let mut runs = String::from("run,method,rtol,substeps,evals_per_step,ns_per_step\n");
        for e in 4..=12 {
            let rtol = 10f64.powi(-e);
            let run = plant_run(h, steps, rtol, every);
            report(
                &dir,
                h,
                every,
                &format!("plant_rtol1e-{e}"),
                "plant",
                &format!("{rtol:e}"),
                "",
                &run,
                &mut runs,
            );
        }
        for m in [1, 2, 4, 8] {
            let run = rk4_run(h, steps, m, every);
            report(
                &dir,
                h,
                every,
                &format!("rk4_m{m}"),
                "rk4",
                "",
                &m.to_string(),
                &run,
                &mut runs,
            );
        }
        write(&dir.join("runs.csv"), &runs);
    }
    println!("wrote {}", out.display());
}
