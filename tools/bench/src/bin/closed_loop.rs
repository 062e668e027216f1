//! The paper's closed loop (100,000 communication steps at h = 1e-4) five ways, interleaved
//! in blocks of 2,000 steps in one process so that their ratios hold on a loaded machine: the
//! model crates' Rust API (the floor), and for FMI 2.0 and for FMI 3.0 the layer's generic C
//! functions in process and the packaged shared libraries through their C ABI, loaded and
//! called by rust-fmi's importer (`fmi` crate).
//! Checks that the five end in the very same state, prints medians, spreads, rates and the
//! per-round ratios, and writes them as JSON.
//!
//!     cargo run --profile bench -p bench --bin closed_loop -- \
//!         [--rounds 9] [--json target/bench/closed_loop.json]
//!     ... --bin closed_loop -- --only 0|1|2|3|4   (one way once, BENCH_STEPS steps: for callgrind)
//!
//! (The bench profile is the release profile; its fat LTO cannot link the two model crates
//! into one binary, since both export the `fmi2*` symbols, hence `LTO=false` here: thin local
//! LTO with one codegen unit per crate. The C ABI side loads the release libraries, built with
//! fat LTO, as shipped.)

use bench::closed_loop::{Direct, Imports, Master, Pair, H, STEPS};
use fmi::fmi2::instance::InstanceCS;
use fmi::fmi3::instance::InstanceCS as InstanceCS3;
use fmu_host::Instance3;
use std::time::Instant;

/// Steps per block of the interleaving.
const BLOCK: usize = 2_000;

const WAYS: [&str; 5] = [
    "direct Rust API",
    "in-process C functions",
    "C ABI (dlopen)",
    "FMI 3.0 in-process C functions",
    "FMI 3.0 C ABI (dlopen)",
];

/// One of the five loops, set up (not timed).
enum Loop<'a> {
    Direct(Box<Direct>),
    Fmi2(Master<'a>),
    Fmi3(Master<'a, Instance3<'a>>),
    // rust-fmi's instances hold their whole function tables.
    Imported(Box<Master<'a, InstanceCS>>),
    Imported3(Box<Master<'a, InstanceCS3>>),
}

impl<'a> Loop<'a> {
    fn new(
        way: usize,
        c_abi: &'a Imports,
        in_process: &'a Pair,
        steps: usize,
    ) -> Result<Self, String> {
        let stop = Some(steps as f64 * H);
        Ok(match way {
            0 => Self::Direct(Box::new(Direct::new())),
            1 => Self::Fmi2(Master::new(in_process, stop)?),
            2 => Self::Imported(Box::new(Master::imported(c_abi, stop)?)),
            3 => Self::Fmi3(Master::new3(in_process, stop)?),
            _ => Self::Imported3(Box::new(Master::imported3(c_abi, stop)?)),
        })
    }

    fn run(&mut self, steps: usize) -> Result<(), String> {
        match self {
            Self::Direct(d) => d.run(steps, H),
            Self::Fmi2(m) => m.run(steps, H),
            Self::Fmi3(m) => m.run(steps, H),
            Self::Imported(m) => m.run(steps, H),
            Self::Imported3(m) => m.run(steps, H),
        }
    }

    fn state(&self) -> [f64; 4] {
        match self {
            Self::Direct(d) => d.state(),
            Self::Fmi2(m) => m.state(),
            Self::Fmi3(m) => m.state(),
            Self::Imported(m) => m.state(),
            Self::Imported3(m) => m.state(),
        }
    }
}

fn run(
    way: usize,
    c_abi: &Imports,
    in_process: &Pair,
    steps: usize,
) -> Result<(f64, [f64; 4]), String> {
    let mut l = Loop::new(way, c_abi, in_process, steps)?;
    let start = Instant::now();
    l.run(steps)?;
    Ok((start.elapsed().as_secs_f64(), l.state()))
}

fn median(xs: &[f64]) -> f64 {
    let mut v = xs.to_vec();
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn stats(xs: &[f64]) -> (f64, f64, f64) {
    let min = xs.iter().copied().fold(f64::INFINITY, f64::min);
    let max = xs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    (median(xs), min, max)
}

fn main() -> Result<(), String> {
    let mut rounds = 9usize;
    let mut json = bench::workspace_root().join("target/bench/closed_loop.json");
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--rounds" => {
                rounds = args
                    .next()
                    .and_then(|s| s.parse().ok())
                    .ok_or("--rounds N")?;
            }
            "--json" => json = args.next().ok_or("--json PATH")?.into(),
            // For a profiler: one way (0 direct, 1 in process, 2 C ABI, 3 and 4 the same
            // through FMI 3.0), once, BENCH_STEPS steps.
            "--only" => {
                let way: usize = args
                    .next()
                    .and_then(|s| s.parse().ok())
                    .filter(|w| *w < WAYS.len())
                    .ok_or("--only 0|1|2|3|4")?;
                let steps: usize = std::env::var("BENCH_STEPS")
                    .ok()
                    .and_then(|s| s.parse().ok())
                    .unwrap_or(STEPS);
                let (t, state) = run(way, &Imports::load()?, &Pair::in_process(), steps)?;
                println!(
                    "{}: {steps} steps in {t} s, final state {state:?}",
                    WAYS[way]
                );
                return Ok(());
            }
            // `cargo bench` passes --bench to every target.
            "--bench" => {}
            _ => return Err(format!("unknown argument {a}")),
        }
    }
    let c_abi = Imports::load()?;
    let in_process = Pair::in_process();
    // Warm-up round (pages, caches, the GUID cache), not counted.
    let (_, reference) = run(0, &c_abi, &in_process, STEPS)?;
    for (way, name) in WAYS.iter().enumerate().skip(1) {
        let (_, state) = run(way, &c_abi, &in_process, STEPS)?;
        if state != reference {
            return Err(format!(
                "{name} ends in {state:?}, the direct loop in {reference:?}"
            ));
        }
    }
    // Each round runs the five whole loops side by side in blocks of BLOCK steps, rotating
    // which goes first, and sums each way's block times: a burst of load from elsewhere hits
    // the five alike, so the per-round ratios stay meaningful on a shared machine.
    let n = WAYS.len();
    let mut times = vec![vec![]; n];
    for r in 0..rounds {
        let mut loops = (0..n)
            .map(|way| Loop::new(way, &c_abi, &in_process, STEPS))
            .collect::<Result<Vec<_>, _>>()?;
        let mut total = vec![0.0; n];
        for b in 0..STEPS / BLOCK {
            for k in 0..n {
                let way = (r + b + k) % n;
                let start = Instant::now();
                loops[way].run(BLOCK)?;
                total[way] += start.elapsed().as_secs_f64();
            }
        }
        if loops.iter().any(|l| l.state() != reference) {
            return Err("the five ways ended in different states".into());
        }
        for (w, t) in total.iter().enumerate() {
            times[w].push(*t);
        }
    }
    let ratio = |a: usize, b: usize| -> Vec<f64> {
        times[a].iter().zip(&times[b]).map(|(x, y)| x / y).collect()
    };
    let ratios = [
        ("in-process / direct", ratio(1, 0)),
        ("C ABI / direct", ratio(2, 0)),
        ("FMI 3.0 in-process / direct", ratio(3, 0)),
        ("FMI 3.0 C ABI / direct", ratio(4, 0)),
    ];
    println!(
        "closed loop, paper scenario, {STEPS} communication steps at h = {H}, {rounds} rounds \
         (interleaved in blocks of {BLOCK} steps), final state {reference:?} (identical all five ways)"
    );
    println!(
        "{:<32} {:>12} {:>12} {:>12} {:>14} {:>10}",
        "way", "median ms", "min ms", "max ms", "steps/s", "ns/step"
    );
    let mut out = String::from("{\n  \"steps\": 100000,\n  \"h\": 1e-4,\n");
    out += &format!("  \"rounds\": {rounds},\n  \"ways\": {{\n");
    for (w, name) in WAYS.iter().enumerate() {
        let (med, min, max) = stats(&times[w]);
        println!(
            "{name:<32} {:>12.2} {:>12.2} {:>12.2} {:>14.0} {:>10.1}",
            med * 1e3,
            min * 1e3,
            max * 1e3,
            STEPS as f64 / med,
            med / STEPS as f64 * 1e9
        );
        out += &format!(
            "    \"{name}\": {{\"median_s\": {med:e}, \"min_s\": {min:e}, \"max_s\": {max:e}, \"steps_per_s\": {:.0}, \"times_s\": {:?}}}{}\n",
            STEPS as f64 / med,
            times[w],
            if w + 1 < WAYS.len() { "," } else { "" }
        );
    }
    out += "  },\n  \"ratios\": {\n";
    for (i, (name, r)) in ratios.iter().enumerate() {
        let (med, min, max) = stats(r);
        println!("ratio {name:<30} median {med:.3} (min {min:.3}, max {max:.3})");
        out += &format!(
            "    \"{name}\": {{\"median\": {med:.4}, \"min\": {min:.4}, \"max\": {max:.4}}}{}\n",
            if i + 1 < ratios.len() { "," } else { "" }
        );
    }
    out += "  }\n}\n";
    if let Some(dir) = json.parent() {
        std::fs::create_dir_all(dir).map_err(|e| e.to_string())?;
    }
    std::fs::write(&json, out).map_err(|e| format!("{}: {e}", json.display()))?;
    println!("wrote {}", json.display());
    Ok(())
}
