//! Cost and accuracy of the plant's `do_step` in a closed loop, through the Rust API.
//!
//! A stand-in controller (sampled PD with gravity compensation, computed from the outputs at
//! each communication point and held over the step, as a co-simulation master applies it)
//! drives the plant over the 10 s paper scenario. For each tolerance and communication step it
//! prints the right-hand-side evaluations per step, the largest state error against a
//! reference run (DOPRI5 only, rtol 1e-13), and the wall time per `do_step`.
//!
//!     cargo run --release -p tcipc-plant --example work_precision

#![forbid(unsafe_code)]

use fmu::{InputDerivatives, Model, Step, Values};
use std::time::Instant;
use tcipc_plant::integrator::Policy;
use tcipc_plant::{vr, Plant};

fn closed_loop(h: f64, rtol: f64, policy: Policy) -> (Vec<[f64; 4]>, u64, f64) {
    let mut values = Values::from_start(&vr::VARIABLES);
    values.set_real(vr::rtol, rtol);
    values.set_real(vr::atol, rtol * 1e-2);
    let derivs = InputDerivatives::new(vr::VARIABLES.len());
    let mut plant = Plant::new();
    plant.set_policy(policy);
    plant.initialize(&mut values, 0.0).unwrap();
    let n = (10.0 / h).round() as usize;
    let mut out = Vec::with_capacity(n / 100 + 1);
    let gain = 0.5 * 10.0; // c m l^2
    let start = Instant::now();
    for i in 0..n {
        let x = [vr::theta1, vr::dtheta1, vr::theta2, vr::dtheta2].map(|v| values.real(v));
        values.set_real(vr::U1, -gain * (44.6 * x[0] + 10.0 * x[1]));
        values.set_real(vr::U2, -gain * (44.6 * x[2] + 10.0 * x[3]));
        let step = Step {
            time: i as f64 * h,
            step_size: h,
            input_derivatives: &derivs,
        };
        plant.do_step(&mut values, &step).unwrap();
        if (i + 1) % (n / 100) == 0 {
            out.push(x);
        }
    }
    let per_step = start.elapsed().as_secs_f64() / n as f64;
    (out, plant.stats().evaluations, per_step)
}

fn max_err(a: &[[f64; 4]], b: &[[f64; 4]]) -> f64 {
    a.iter()
        .zip(b)
        .flat_map(|(p, q)| p.iter().zip(q).map(|(x, y)| (x - y).abs()))
        .fold(0.0, f64::max)
}

fn main() {
    println!("h       rtol    policy      evals/step  max error   ns/do_step");
    for h in [1e-4, 1e-3, 1e-2] {
        let (reference, _, _) = closed_loop(h, 1e-13, Policy::Dopri5Only);
        for rtol in [1e-6, 1e-8, 1e-10, 1e-12] {
            for policy in [Policy::Auto, Policy::Dopri5Only, Policy::Rk43Only] {
                let (traj, evals, per_step) = closed_loop(h, rtol, policy);
                let n = (10.0 / h).round();
                println!(
                    "{h:<7} {rtol:<7.0e} {:<11} {:<11.3} {:<11.2e} {:.0}",
                    format!("{policy:?}"),
                    evals as f64 / n,
                    max_err(&traj, &reference),
                    per_step * 1e9
                );
            }
        }
    }
}
