//! The native closed-loop master: a plant FMU and a controller FMU, FMI 2.0 or 3.0
//! co-simulation, stepped through rust-fmi's importer by the calls of docs/model.md's
//! "Co-simulation semantics", the calls of the Python master (`src/tcipc/sim/master.py`) in the
//! same order, so that both give the same trajectories to the bit; the controller's references
//! are set again only when they change (an FMU keeps an input's value until it is set).
//!
//! The run works on a data array laid out by the caller: one row per communication point
//! `t_n = t0 + n h`, the time and the references filled in by the caller, the FMUs' outputs
//! written in by the run (the exchange of step `n` reads and writes row `n + 1`). The effects
//! of the robustness study (measurement noise, an input delay, a disturbance table set before
//! Initialization Mode too) are applied as the Python master applies them.

#![forbid(unsafe_code)]

mod log_capture;
mod metrics;
mod slave;

pub use metrics::{study_metrics, MetricColumns, StudyMetrics, SETTLE_TOLERANCES};
pub use slave::{Failure, Kind, Slave, Value, DISCARD, ERROR, FATAL, OK, PENDING, WARNING};

/// The exchange order of one communication step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Order {
    /// plant.doStep, plant outputs, controller inputs, controller.doStep, controller outputs,
    /// plant inputs: the controller steps on the plant's new outputs.
    GaussSeidel,
    /// plant.doStep, controller.doStep, plant outputs, controller outputs, plant inputs,
    /// controller inputs: both step from the previous exchange.
    Jacobi,
}

/// Where the values live in a row of the data array.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Layout {
    /// Values per row.
    pub ncol: usize,
    /// The plant's 4 measurements: the controller's first 4 inputs.
    pub c_meas: usize,
    /// The 6 references: the controller's other 6 inputs (`vr_cin[4..]`, in their order).
    pub c_ref: usize,
    /// The plant's other outputs (`vr_other.len()` of them).
    pub c_other: usize,
    /// The controller's outputs (`vr_cout.len()`), U1 and U2 first: the plant's inputs.
    pub c_ctrl: usize,
}

/// A per-step table of plant inputs, set on the plant before each of its steps (row `n`
/// before the step from `t_n`, held over the step), e.g. the disturbances `d1, d2`.
#[derive(Clone, Debug, PartialEq)]
pub struct PlantInputTable {
    pub vrs: Vec<u32>,
    /// Row-major, `vrs.len()` values per row, a row per communication point `0..=n_steps`.
    pub values: Vec<f64>,
    /// Whether row 0 is also set before Initialization Mode, so that the plant's start sees it
    /// (the robustness study's disturbance, as the Python master sets it).
    pub before_initialization: bool,
}

/// Ends a run as failed once the largest magnitude in some columns passes a bound, checked
/// every `every` steps over the rows since the last check (a pendulum fallen that far is not
/// caught again; the plant's own divergence check would take far longer to stop the run).
#[derive(Clone, Debug, PartialEq)]
pub struct Fallen {
    pub every: usize,
    pub bound: f64,
    pub columns: Vec<usize>,
}

/// One run.
#[derive(Clone, Debug, PartialEq)]
pub struct Spec {
    pub t0: f64,
    pub h: f64,
    pub n_steps: usize,
    /// The plant's tolerance for fmi2SetupExperiment / fmi3EnterInitializationMode.
    pub tolerance: Option<f64>,
    pub order: Order,
    /// Set by value reference, in this order, before Initialization Mode.
    pub plant_settings: Vec<(u32, Value)>,
    pub controller_settings: Vec<(u32, Value)>,
    pub vr_meas: Vec<u32>,
    pub vr_other: Vec<u32>,
    pub vr_u: Vec<u32>,
    pub vr_cin: Vec<u32>,
    pub vr_cout: Vec<u32>,
    pub plant_inputs: Option<PlantInputTable>,
    /// Measurement noise, row-major, 4 values per communication point `0..=n_steps`: added to
    /// the plant's 4 measurements the controller reads (the data keeps the plant's values).
    pub noise: Option<Vec<f64>>,
    /// Input delay in samples: the U the plant gets at `t_n` is the controller's output at
    /// `t_(n - delay)`, 0 before the first (see [`Outcome::applied`]).
    pub input_delay: usize,
    /// Controller variables read back in Initialization Mode.
    pub readback: Vec<(u32, Kind)>,
    pub layout: Layout,
    pub fallen: Option<Fallen>,
}

/// A Discard that ended the run.
#[derive(Clone, Debug, PartialEq)]
pub struct Discard {
    /// 0 for the plant, 1 for the controller.
    pub slave: usize,
    pub function: String,
    pub status: i32,
    /// The step whose call was discarded.
    pub step: usize,
    pub last_successful_time: Option<f64>,
    pub messages: Vec<String>,
}

/// How a run ended.
#[derive(Clone, Debug, PartialEq)]
pub enum End {
    Completed,
    Discarded(Discard),
    /// The first row with a non-finite simulated value.
    NonFinite(usize),
    /// The check of [`Fallen`] at this row found the bound passed.
    Fallen(usize),
}

/// The outcome of a run besides the data.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// The completed steps: rows `0..=n_done` hold the run.
    pub n_done: usize,
    pub end: End,
    pub readback: Vec<Value>,
    /// With an input delay, the U1, U2 the plant got at each communication point, row-major,
    /// NaN after row `n_done`; empty without a delay.
    pub applied: Vec<f64>,
}

struct StepStatus {
    slave: usize,
    function: &'static str,
    status: i32,
    step: usize,
}

/// The function names of one FMI version.
struct Names {
    do_step: &'static str,
    get: &'static str,
    set: &'static str,
}

fn names(fmi3: bool) -> Names {
    if fmi3 {
        Names {
            do_step: "fmi3DoStep",
            get: "fmi3GetFloat64",
            set: "fmi3SetFloat64",
        }
    } else {
        Names {
            do_step: "fmi2DoStep",
            get: "fmi2GetReal",
            set: "fmi2SetReal",
        }
    }
}

/// Runs `spec` on the two instances (reset first if they were used), writing into `data`
/// (`(n_steps + 1) * layout.ncol` values). An Error or Fatal status, or a Discard outside the
/// step loop, is a [`Failure`]; a Discard in the loop ends the run ([`End::Discarded`]).
pub fn run(
    plant: &mut Slave,
    controller: &mut Slave,
    spec: &Spec,
    data: &mut [f64],
) -> Result<Outcome, Failure> {
    let l = &spec.layout;
    let rows = spec.n_steps + 1;
    if data.len() != rows * l.ncol
        || spec.vr_meas.len() != 4
        || spec.vr_cin.len() != 10
        || spec.vr_u.len() != 2
        || spec.vr_cout.len() < 2
        || l.c_meas + 4 > l.ncol
        || l.c_ref + 6 > l.ncol
        || l.c_other + spec.vr_other.len() > l.ncol
        || l.c_ctrl + spec.vr_cout.len() > l.ncol
        || spec
            .plant_inputs
            .as_ref()
            .is_some_and(|p| p.values.len() != rows * p.vrs.len())
        || spec.noise.as_ref().is_some_and(|w| w.len() != rows * 4)
        || spec
            .fallen
            .as_ref()
            .is_some_and(|f| f.columns.iter().any(|&c| c >= l.ncol))
    {
        return Err(Failure {
            instance: "master".into(),
            function: "run".into(),
            status: ERROR,
            messages: vec!["the data array, layout and value references do not fit".into()],
        });
    }
    // The array may hold an earlier run's rows: the run writes the rows it makes and clears
    // the simulated columns of the others; the columns no call writes (the outputs a
    // controller lacks) are NaN.
    let (n_other, n_cout) = (spec.vr_other.len(), spec.vr_cout.len());
    let written = |c: usize| {
        c == 0
            || (l.c_meas..l.c_meas + 4).contains(&c)
            || (l.c_ref..l.c_ref + 6).contains(&c)
            || (l.c_other..l.c_other + n_other).contains(&c)
            || (l.c_ctrl..l.c_ctrl + n_cout).contains(&c)
    };
    let unwritten: Vec<usize> = (0..l.ncol).filter(|&c| !written(c)).collect();
    if !unwritten.is_empty() {
        for r in data.chunks_exact_mut(l.ncol) {
            for &c in &unwritten {
                r[c] = f64::NAN;
            }
        }
    }
    plant.begin()?;
    controller.begin()?;
    let stop = spec.t0 + spec.n_steps as f64 * spec.h;
    plant.setup_experiment(spec.t0, stop, spec.tolerance)?;
    controller.setup_experiment(spec.t0, stop, None)?;
    apply_settings(plant, &spec.plant_settings)?;
    apply_settings(controller, &spec.controller_settings)?;
    if let Some(p) = spec
        .plant_inputs
        .as_ref()
        .filter(|p| p.before_initialization)
    {
        let s = plant.set_real(&p.vrs, &p.values[..p.vrs.len()]);
        init_check(plant, names(plant.fmi3()).set, s)?;
    }
    plant.enter_initialization_mode()?;
    controller.enter_initialization_mode()?;
    // row n + delay: the controller's U at t_n, which the plant gets at t_(n + delay)
    let mut u_hist = vec![
        0.0;
        if spec.input_delay > 0 {
            2 * (rows + spec.input_delay)
        } else {
            0
        }
    ];
    // the references set in Initialization Mode, with the measurements of row 0
    let mut refs_set = [0.0; 6];
    let readback = initialize(&mut Exchange {
        plant: &mut *plant,
        controller: &mut *controller,
        spec,
        row: &mut data[..l.ncol],
        u_hist: &mut u_hist,
        refs_set: &mut refs_set,
        n: 0,
    })?;
    // the columns checked for non-finite values: all up to the last of the references and
    // the controller's outputs (what comes after them is not read)
    let end_cols = (l.c_ctrl + spec.vr_cout.len()).max(l.c_ref + 6);
    if !data[1..end_cols].iter().all(|x| x.is_finite()) {
        clear_from(data, l, 1);
        return Ok(finish(
            plant,
            controller,
            0,
            End::NonFinite(0),
            readback,
            &u_hist,
            rows,
        ));
    }
    // The steps in chunks (one chunk without a fallen check), each ended by a Discard within
    // it, else by its first non-finite row, else by the fallen check at its end: the order in
    // which the Python master's chunked loop meets them.
    let chunk = spec
        .fallen
        .as_ref()
        .map_or(spec.n_steps, |f| f.every.max(1));
    let mut n = 0;
    while n < spec.n_steps {
        let n_end = (n + chunk).min(spec.n_steps);
        match advance(
            plant,
            controller,
            spec,
            data,
            &mut u_hist,
            &mut refs_set,
            n,
            n_end,
        ) {
            Ok(()) => {}
            Err(st) if st.status == DISCARD => {
                let n = st.step;
                clear_from(data, l, n + 1);
                let s = if st.slave == 0 {
                    &mut *plant
                } else {
                    &mut *controller
                };
                let discard = Discard {
                    slave: st.slave,
                    function: st.function.to_owned(),
                    status: st.status,
                    step: n,
                    last_successful_time: s.last_successful_time(),
                    messages: s.messages(),
                };
                return Ok(finish(
                    plant,
                    controller,
                    n,
                    End::Discarded(discard),
                    readback,
                    &u_hist,
                    rows,
                ));
            }
            Err(st) => {
                let s = if st.slave == 0 { plant } else { controller };
                return Err(s.failure(st.function, st.status));
            }
        }
        // a plant that does not check its own states: the first non-finite row ends the run
        // (all the chunk's values at once first, the times included, which are finite: a
        // search row by row only when some value is not)
        let block = &data[(n + 1) * l.ncol..(n_end + 1) * l.ncol];
        let bad = if all_finite(block) {
            None
        } else {
            (n + 1..=n_end).find(|&r| !all_finite(&data[r * l.ncol + 1..r * l.ncol + end_cols]))
        };
        if let Some(bad) = bad {
            clear_from(data, l, bad);
            return Ok(finish(
                plant,
                controller,
                bad - 1,
                End::NonFinite(bad),
                readback,
                &u_hist,
                rows,
            ));
        }
        n = n_end;
        if let Some(f) = &spec.fallen {
            if passes(data, l.ncol, n.saturating_sub(chunk), n, f) {
                clear_from(data, l, n + 1);
                return Ok(finish(
                    plant,
                    controller,
                    n,
                    End::Fallen(n),
                    readback,
                    &u_hist,
                    rows,
                ));
            }
        }
    }
    Ok(finish(
        plant,
        controller,
        spec.n_steps,
        End::Completed,
        readback,
        &u_hist,
        rows,
    ))
}

/// Whether every value is finite, without a branch per value: `x * 0` is NaN exactly for an
/// infinite or NaN `x`, and a NaN makes the sum NaN.
#[inline]
fn all_finite(values: &[f64]) -> bool {
    // four sums, so that the additions need not wait for each other
    let mut sums = [0.0f64; 4];
    let mut chunks = values.chunks_exact(4);
    for c in &mut chunks {
        for (s, x) in sums.iter_mut().zip(c) {
            *s += x * 0.0;
        }
    }
    let rest = chunks.remainder().iter().fold(0.0, |sum, x| sum + x * 0.0);
    sums.iter().sum::<f64>() + rest == 0.0
}

/// Whether the largest magnitude of `f.columns` in rows `lo..=hi` is above `f.bound`; a NaN
/// there makes the largest NaN, which is above nothing (numpy's `max` propagates NaN).
fn passes(data: &[f64], ncol: usize, lo: usize, hi: usize, f: &Fallen) -> bool {
    let mut worst = 0.0f64;
    for r in lo..=hi {
        for &c in &f.columns {
            let x = data[r * ncol + c].abs();
            if x.is_nan() {
                return false;
            }
            worst = worst.max(x);
        }
    }
    worst > f.bound
}

fn finish(
    plant: &mut Slave,
    controller: &mut Slave,
    n_done: usize,
    end: End,
    readback: Vec<Value>,
    u_hist: &[f64],
    rows: usize,
) -> Outcome {
    // the run is over either way: a failing fmi2Terminate changes none of its rows
    plant.terminate();
    controller.terminate();
    let mut applied = Vec::new();
    if !u_hist.is_empty() {
        applied.extend_from_slice(&u_hist[..2 * rows]);
        applied[2 * (n_done + 1).min(rows)..].fill(f64::NAN);
    }
    Outcome {
        n_done,
        end,
        readback,
        applied,
    }
}

/// NaN in every simulated column (not time, not the references) from `row` on.
fn clear_from(data: &mut [f64], l: &Layout, row: usize) {
    for r in data.chunks_exact_mut(l.ncol).skip(row) {
        r[1..l.c_ref].fill(f64::NAN);
        r[l.c_ref + 6..].fill(f64::NAN);
    }
}

fn init_check(s: &mut Slave, function: &str, status: i32) -> Result<(), Failure> {
    if status > WARNING {
        return Err(s.failure(function, status));
    }
    Ok(())
}

/// The exchange at `t0` (row 0) in Initialization Mode, which it then leaves; the references
/// it sets into `refs_set`.
fn initialize(x: &mut Exchange<'_>) -> Result<Vec<Value>, Failure> {
    let (spec, l) = (x.spec, &x.spec.layout);
    let (np, nc) = (names(x.plant.fmi3()), names(x.controller.fmi3()));
    let n_other = spec.vr_other.len();
    let n_cout = spec.vr_cout.len();
    let row = &mut *x.row;
    let s = x
        .plant
        .get_real(&spec.vr_meas, &mut row[l.c_meas..l.c_meas + 4]);
    init_check(x.plant, np.get, s)?;
    if n_other > 0 {
        let s = x
            .plant
            .get_real(&spec.vr_other, &mut row[l.c_other..l.c_other + n_other]);
        init_check(x.plant, np.get, s)?;
    }
    let s = x.controller.set_real(&spec.vr_cin, &reading(spec, row, 0));
    init_check(x.controller, nc.set, s)?;
    x.refs_set.copy_from_slice(&row[l.c_ref..l.c_ref + 6]);
    let s = x
        .controller
        .get_real(&spec.vr_cout, &mut row[l.c_ctrl..l.c_ctrl + n_cout]);
    init_check(x.controller, nc.get, s)?;
    let d = spec.input_delay;
    if d > 0 {
        let s = x
            .controller
            .get_real(&spec.vr_cout[..2], &mut x.u_hist[2 * d..2 * d + 2]);
        init_check(x.controller, nc.get, s)?;
        let s = x.plant.set_real(&spec.vr_u, &x.u_hist[..2]);
        init_check(x.plant, np.set, s)?;
    } else {
        let s = x.plant.set_real(&spec.vr_u, &row[l.c_ctrl..l.c_ctrl + 2]);
        init_check(x.plant, np.set, s)?;
    }
    let readback = spec
        .readback
        .iter()
        .map(|&(vr, kind)| x.controller.get_value(vr, kind))
        .collect::<Result<Vec<_>, _>>()?;
    x.plant.exit_initialization_mode()?;
    x.controller.exit_initialization_mode()?;
    Ok(readback)
}

/// Sets the parameters (before Initialization Mode).
fn apply_settings(slave: &mut Slave, settings: &[(u32, Value)]) -> Result<(), Failure> {
    settings
        .iter()
        .try_for_each(|(vr, value)| slave.set_value(*vr, value))
}

/// What the controller reads at communication point `n` (its 10 inputs): the plant's
/// measurements of `row`, plus the noise of row `n` if any, then the references.
#[inline]
fn reading(spec: &Spec, row: &[f64], n: usize) -> [f64; 10] {
    let l = &spec.layout;
    let mut cin = [0.0; 10];
    cin[..4].copy_from_slice(&row[l.c_meas..l.c_meas + 4]);
    cin[4..].copy_from_slice(&row[l.c_ref..l.c_ref + 6]);
    if let Some(w) = &spec.noise {
        for (x, e) in cin[..4].iter_mut().zip(&w[4 * n..4 * n + 4]) {
            *x += e;
        }
    }
    cin
}

/// The U the plant gets at row `n` (the delayed one, or the row's own).
#[inline]
fn applied<'a>(spec: &Spec, row: &'a [f64], u_hist: &'a [f64], n: usize) -> &'a [f64] {
    if spec.input_delay > 0 {
        &u_hist[2 * n..2 * n + 2]
    } else {
        &row[spec.layout.c_ctrl..spec.layout.c_ctrl + 2]
    }
}

/// A status above Warning of one call in the step loop.
macro_rules! check {
    ($slave:expr, $function:expr, $status:expr, $n:expr) => {
        let s = $status;
        if s > WARNING {
            return Err(StepStatus {
                slave: $slave,
                function: $function,
                status: s,
                step: $n,
            });
        }
    };
}

/// The step loop: steps `from..to`, or up to the first call whose status is above Warning.
/// `refs_set` holds the references the controller has: they are set again only when they
/// change (an FMU keeps an input's value until it is set again), the measurements every step.
#[allow(clippy::too_many_arguments)]
fn advance(
    plant: &mut Slave,
    controller: &mut Slave,
    spec: &Spec,
    data: &mut [f64],
    u_hist: &mut [f64],
    refs_set: &mut [f64; 6],
    from: usize,
    to: usize,
) -> Result<(), StepStatus> {
    let ncol = spec.layout.ncol;
    let np = names(plant.fmi3());
    let (t0, h) = (spec.t0, spec.h);
    let table = spec.plant_inputs.as_ref();
    for n in from..to {
        // t_n = t0 + n h: a product, never a running sum
        let t = t0 + n as f64 * h;
        let row = &mut data[(n + 1) * ncol..(n + 2) * ncol];
        if let Some(p) = table {
            let w = p.vrs.len();
            check!(
                0,
                np.set,
                plant.set_real(&p.vrs, &p.values[n * w..(n + 1) * w]),
                n
            );
        }
        let mut x = Exchange {
            plant: &mut *plant,
            controller: &mut *controller,
            spec,
            row,
            u_hist: &mut *u_hist,
            refs_set: &mut *refs_set,
            n,
        };
        match spec.order {
            Order::GaussSeidel => {
                x.plant_step(t, h)?;
                x.plant_outputs()?;
                x.controller_inputs()?;
                x.controller_step(t, h)?;
                x.controller_outputs()?;
                x.plant_inputs()?;
            }
            Order::Jacobi => {
                x.plant_step(t, h)?;
                x.controller_step(t, h)?;
                x.plant_outputs()?;
                x.controller_outputs()?;
                x.plant_inputs()?;
                x.controller_inputs()?;
            }
        }
    }
    Ok(())
}

/// The calls of step `n` of the loop, which writes row `n + 1`; the exchange orders arrange
/// them.
struct Exchange<'a> {
    plant: &'a mut Slave,
    controller: &'a mut Slave,
    spec: &'a Spec,
    row: &'a mut [f64],
    u_hist: &'a mut [f64],
    refs_set: &'a mut [f64; 6],
    n: usize,
}

impl Exchange<'_> {
    #[inline(always)]
    fn plant_step(&mut self, t: f64, h: f64) -> Result<(), StepStatus> {
        let f = names(self.plant.fmi3()).do_step;
        check!(0, f, self.plant.do_step(t, h), self.n);
        Ok(())
    }

    #[inline(always)]
    fn controller_step(&mut self, t: f64, h: f64) -> Result<(), StepStatus> {
        let f = names(self.controller.fmi3()).do_step;
        check!(1, f, self.controller.do_step(t, h), self.n);
        Ok(())
    }

    /// The plant's measurements and other outputs into the row.
    #[inline(always)]
    fn plant_outputs(&mut self) -> Result<(), StepStatus> {
        let (spec, l) = (self.spec, &self.spec.layout);
        let f = names(self.plant.fmi3()).get;
        let meas = &mut self.row[l.c_meas..l.c_meas + 4];
        check!(0, f, self.plant.get_real(&spec.vr_meas, meas), self.n);
        let n_other = spec.vr_other.len();
        if n_other > 0 {
            let out = &mut self.row[l.c_other..l.c_other + n_other];
            check!(0, f, self.plant.get_real(&spec.vr_other, out), self.n);
        }
        Ok(())
    }

    /// The controller's outputs into the row, and with a delay its U into the history.
    #[inline(always)]
    fn controller_outputs(&mut self) -> Result<(), StepStatus> {
        let (spec, l, n) = (self.spec, &self.spec.layout, self.n);
        let f = names(self.controller.fmi3()).get;
        let cout = &mut self.row[l.c_ctrl..l.c_ctrl + spec.vr_cout.len()];
        check!(1, f, self.controller.get_real(&spec.vr_cout, cout), n);
        let d = spec.input_delay;
        if d > 0 {
            let late = &mut self.u_hist[2 * (n + 1 + d)..2 * (n + 2 + d)];
            check!(1, f, self.controller.get_real(&spec.vr_cout[..2], late), n);
        }
        Ok(())
    }

    /// The U the plant gets at row `n + 1`.
    #[inline(always)]
    fn plant_inputs(&mut self) -> Result<(), StepStatus> {
        let f = names(self.plant.fmi3()).set;
        let u = applied(self.spec, self.row, self.u_hist, self.n + 1);
        check!(0, f, self.plant.set_real(&self.spec.vr_u, u), self.n);
        Ok(())
    }

    /// What the controller reads at row `n + 1`: the measurements (plus the noise of the row),
    /// and the references where they changed.
    #[inline(always)]
    fn controller_inputs(&mut self) -> Result<(), StepStatus> {
        let (spec, n) = (self.spec, self.n);
        let f = names(self.controller.fmi3()).set;
        let cin = reading(spec, self.row, n + 1);
        check!(
            1,
            f,
            self.controller.set_real(&spec.vr_cin[..4], &cin[..4]),
            n
        );
        let refs = &cin[4..];
        if refs
            .iter()
            .zip(self.refs_set.iter())
            .any(|(a, b)| a.to_bits() != b.to_bits())
        {
            check!(1, f, self.controller.set_real(&spec.vr_cin[4..], refs), n);
            self.refs_set.copy_from_slice(refs);
        }
        Ok(())
    }
}
