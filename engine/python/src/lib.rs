//! `tcipc._native`: the native closed-loop master (`tcipc-engine`) for Python. A [`Pair`] owns
//! a plant and a controller instance on a thread of its own, where they are made, stepped and
//! freed, so that no instance ever crosses a thread; a run is handed to that thread and waited
//! for with the GIL released. The typed wrapper is `tcipc.native`.

#![forbid(unsafe_code)]

use std::sync::{mpsc, Mutex};
use std::thread;

use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyByteArray;
use tcipc_engine::{
    run, study_metrics, End, Failure, Fallen, Kind, Layout, MetricColumns, Order, Outcome,
    PlantInputTable, Slave, Spec, StudyMetrics, Value,
};

pyo3::create_exception!(
    _native,
    FmiCallError,
    pyo3::exceptions::PyException,
    "An FMI call returned a status the master cannot go on after: args are (instance, \
     function, status, messages)."
);

type Reply = Result<(Outcome, Vec<f64>, Option<StudyMetrics>), Failure>;

/// The study metrics as Python gets them: the settling times to 1e-2 and 1e-3 rad, the peak
/// |U|, the ultimate bound.
type MetricsRow = (Option<f64>, Option<f64>, f64, Option<f64>);

/// `Pair.run`'s answer: the data, the completed steps, how the run ended, the read-back values,
/// the study metrics if asked for.
type RunReply<'py> = (
    Bound<'py, PyByteArray>,
    usize,
    Bound<'py, PyAny>,
    Vec<Bound<'py, PyAny>>,
    Option<MetricsRow>,
);

struct Job {
    spec: Spec,
    data: Vec<f64>,
    /// The tail of the ultimate bound and the metrics' columns, for a metrics row.
    metrics: Option<(f64, MetricColumns)>,
    reply: mpsc::Sender<Reply>,
}

/// A plant and a controller FMU, instantiated once, run any number of times.
#[pyclass(module = "tcipc._native")]
struct Pair {
    jobs: Option<mpsc::Sender<Job>>,
    worker: Option<thread::JoinHandle<()>>,
    /// The data array, kept from run to run: its pages stay mapped (a fresh array of a
    /// 100,000-step run costs thousands of page faults, more than its copying).
    buffer: Mutex<Vec<f64>>,
}

/// One FMU to load: the archive's bytes, whether it is FMI 3.0, its instance name, the log
/// categories to switch on.
type Load = (Vec<u8>, bool, String, Vec<String>);

fn load((archive, fmi3, name, categories): &Load) -> Result<Slave, Failure> {
    Slave::load(archive, *fmi3, name, categories.clone())
}

fn failure_err(f: Failure) -> PyErr {
    FmiCallError::new_err((f.instance, f.function, f.status, f.messages))
}

fn closed() -> PyErr {
    PyRuntimeError::new_err("the pair's thread has ended")
}

#[pymethods]
impl Pair {
    #[new]
    fn new(py: Python<'_>, plant: Load, controller: Load) -> PyResult<Self> {
        let (jobs, rx) = mpsc::channel::<Job>();
        let (ready_tx, ready) = mpsc::channel::<Result<(), Failure>>();
        let worker = thread::Builder::new()
            .name(format!("tcipc-pair-{}-{}", plant.2, controller.2))
            .spawn(move || {
                let slaves = load(&plant).and_then(|p| Ok((p, load(&controller)?)));
                let (mut p, mut c) = match slaves {
                    Ok(pair) => {
                        let _ = ready_tx.send(Ok(()));
                        pair
                    }
                    Err(f) => {
                        let _ = ready_tx.send(Err(f));
                        return;
                    }
                };
                for mut job in rx {
                    let reply = run(&mut p, &mut c, &job.spec, &mut job.data).map(|outcome| {
                        let metrics = job.metrics.map(|(tail, cols)| {
                            let completed = outcome.end == End::Completed;
                            let ncol = job.spec.layout.ncol;
                            study_metrics(&job.data, ncol, outcome.n_done, completed, cols, tail)
                        });
                        (outcome, job.data, metrics)
                    });
                    let _ = job.reply.send(reply);
                }
            })
            .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
        py.detach(move || ready.recv())
            .map_err(|_| closed())?
            .map_err(failure_err)?;
        Ok(Pair {
            jobs: Some(jobs),
            worker: Some(worker),
            buffer: Mutex::new(Vec::new()),
        })
    }

    /// Runs one scenario; see `tcipc.native` for the arguments. The data array is laid out
    /// here: the times `t0 + n h` in column 0, the `references` (`n_steps + 1` rows of 6, zeros
    /// if None) from column `c_ref` (default `c_meas + 4`), NaN elsewhere. Returns
    /// `(data, n_done, end, readback, metrics)`, `data` the columns `out_columns` of the array,
    /// row-major (where they are its first ones, without a delay: the whole array, of which
    /// they are the first of each row), `end` one of
    /// `("completed",)`, `("nonfinite", row)`, `("fallen", row)`,
    /// `("discard", slave, function, status, step, last_time, messages)`. `metrics`:
    /// `(tail, [e1, e2, U1, U2] columns)` asks for the study metrics of the run
    /// (`tcipc.sim.metrics.run_metrics`), `(settle_1e-2, settle_1e-3, peak_abs_U, ultimate_bound)`
    /// as a fifth element (else None); a run that wants only them passes no `out_columns`.
    #[allow(clippy::too_many_arguments)]
    #[pyo3(signature = (ncol, references, out_columns, t0, h, n_steps, tolerance, order,
                        plant_settings, controller_settings, vr_meas, vr_other, vr_u, vr_cin,
                        vr_cout, c_meas, c_other, c_ctrl, readback, plant_inputs=None,
                        fallen=None, noise=None, input_delay=0, metrics=None, c_ref=None))]
    fn run<'py>(
        &self,
        py: Python<'py>,
        ncol: usize,
        references: Option<&[u8]>,
        out_columns: Vec<usize>,
        t0: f64,
        h: f64,
        n_steps: usize,
        tolerance: Option<f64>,
        order: &str,
        plant_settings: Vec<(u32, String, Bound<'py, PyAny>)>,
        controller_settings: Vec<(u32, String, Bound<'py, PyAny>)>,
        vr_meas: Vec<u32>,
        vr_other: Vec<u32>,
        vr_u: Vec<u32>,
        vr_cin: Vec<u32>,
        vr_cout: Vec<u32>,
        c_meas: usize,
        c_other: usize,
        c_ctrl: usize,
        readback: Vec<(u32, String)>,
        plant_inputs: Option<(Vec<u32>, Vec<u8>, bool)>,
        fallen: Option<(usize, f64, Vec<usize>)>,
        noise: Option<&[u8]>,
        input_delay: usize,
        metrics: Option<(f64, [usize; 4])>,
        c_ref: Option<usize>,
    ) -> PyResult<RunReply<'py>> {
        let c_ref = c_ref.unwrap_or(c_meas + 4);
        let order = match order {
            "gauss-seidel" => Order::GaussSeidel,
            "jacobi" => Order::Jacobi,
            other => return Err(PyValueError::new_err(format!("unknown order {other:?}"))),
        };
        let spec = Spec {
            t0,
            h,
            n_steps,
            tolerance,
            order,
            plant_settings: settings(plant_settings)?,
            controller_settings: settings(controller_settings)?,
            vr_meas,
            vr_other,
            vr_u,
            vr_cin,
            vr_cout,
            plant_inputs: plant_inputs.map(|(vrs, values, before_initialization)| {
                PlantInputTable {
                    vrs,
                    values: floats(&values),
                    before_initialization,
                }
            }),
            noise: noise.map(floats),
            input_delay,
            readback: readback
                .into_iter()
                .map(|(vr, k)| Ok((vr, kind(&k)?)))
                .collect::<PyResult<_>>()?,
            layout: Layout {
                ncol,
                c_meas,
                c_ref,
                c_other,
                c_ctrl,
            },
            fallen: fallen.map(|(every, bound, columns)| Fallen {
                every,
                bound,
                columns,
            }),
        };
        let rows = n_steps + 1;
        if c_ref + 6 > ncol
            || out_columns.iter().any(|&c| c >= ncol)
            || metrics.is_some_and(|(_, cols)| cols.iter().any(|&c| c >= ncol))
            || references.is_some_and(|r| r.len() != rows * 6 * 8)
        {
            return Err(PyValueError::new_err(
                "the layout, the references and the output columns do not fit",
            ));
        }
        let mut data = std::mem::take(&mut *self.buffer.lock().map_err(|_| closed())?);
        // an earlier run's values stay where this run writes or clears its rows
        data.truncate(rows * ncol);
        data.resize(rows * ncol, f64::NAN);
        for (n, row) in data.chunks_exact_mut(ncol).enumerate() {
            // t_n = t0 + n h, as the Python master's t0 + arange(N + 1) * h
            row[0] = t0 + n as f64 * h;
        }
        if let Some(refs) = references {
            for (row, r) in data.chunks_exact_mut(ncol).zip(refs.chunks_exact(48)) {
                for (x, b) in row[c_ref..c_ref + 6].iter_mut().zip(r.chunks_exact(8)) {
                    *x = f64::from_ne_bytes(b.try_into().expect("8 bytes"));
                }
            }
        } else {
            for row in data.chunks_exact_mut(ncol) {
                row[c_ref..c_ref + 6].fill(0.0);
            }
        }
        let (reply, answer) = mpsc::channel();
        let job = Job {
            spec,
            data,
            metrics: metrics.map(|(tail, [e1, e2, u1, u2])| {
                (
                    tail,
                    MetricColumns {
                        e: [e1, e2],
                        u: [u1, u2],
                    },
                )
            }),
            reply,
        };
        self.jobs
            .as_ref()
            .ok_or_else(closed)?
            .send(job)
            .map_err(|_| closed())?;
        let (outcome, data, metrics) = py
            .detach(move || answer.recv())
            .map_err(|_| closed())?
            .map_err(failure_err)?;

        let end = match outcome.end {
            End::Completed => ("completed",).into_pyobject(py)?.into_any(),
            End::NonFinite(row) => ("nonfinite", row).into_pyobject(py)?.into_any(),
            End::Fallen(row) => ("fallen", row).into_pyobject(py)?.into_any(),
            End::Discarded(d) => (
                "discard",
                d.slave,
                d.function,
                d.status,
                d.step,
                d.last_successful_time,
                d.messages,
            )
                .into_pyobject(py)?
                .into_any(),
        };
        let readback = outcome
            .readback
            .into_iter()
            .map(|v| value_object(py, v))
            .collect::<PyResult<_>>()?;
        // the columns in the caller's order, then the applied U of a delay, gathered into a
        // vector kept from run to run, copied into the bytearray in one piece
        let applied = &outcome.applied;
        let n_applied = applied.len().min(2);
        let width = out_columns.len() + n_applied;
        // the columns 0, 1, 2, ...: a copy of each row's first values
        let prefix = out_columns.iter().enumerate().all(|(i, &c)| i == c);
        let fill = |out: &mut [f64]| {
            if width == 0 {
                return;
            }
            for (n, (dst, row)) in out
                .chunks_exact_mut(width)
                .zip(data.chunks_exact(ncol))
                .enumerate()
            {
                let (own, late) = dst.split_at_mut(out_columns.len());
                if prefix {
                    own.copy_from_slice(&row[..own.len()]);
                } else {
                    for (x, &c) in own.iter_mut().zip(&out_columns) {
                        *x = row[c];
                    }
                }
                if n_applied > 0 {
                    late.copy_from_slice(&applied[2 * n..2 * n + 2]);
                }
            }
        };
        // the Result's columns the first of each row, no delay: the whole array in one copy
        // (the caller views the first `width` columns of its rows)
        let whole = prefix && n_applied == 0 && width > 0;
        let bytes = if whole {
            PyByteArray::new(py, bytemuck::cast_slice(&data))
        } else {
            PyByteArray::new_with(py, rows * width * 8, |buf| {
                match bytemuck::try_cast_slice_mut::<u8, f64>(buf) {
                    // in place where the buffer is aligned for f64, as the allocator's are
                    Ok(out) => fill(out),
                    Err(_) => {
                        let mut out = vec![0.0; rows * width];
                        fill(&mut out);
                        buf.copy_from_slice(bytemuck::cast_slice(&out));
                    }
                }
                Ok(())
            })?
        };
        *self.buffer.lock().map_err(|_| closed())? = data;
        let metrics = metrics.map(|m| (m.settle[0], m.settle[1], m.peak_abs_u, m.ultimate_bound));
        Ok((bytes, outcome.n_done, end, readback, metrics))
    }

    /// Frees both instances (also when the pair is collected).
    fn close(&mut self, py: Python<'_>) {
        self.jobs = None;
        if let Some(worker) = self.worker.take() {
            py.detach(|| {
                let _ = worker.join();
            });
        }
    }
}

impl Drop for Pair {
    fn drop(&mut self) {
        self.jobs = None;
        if let Some(worker) = self.worker.take() {
            let _ = worker.join();
        }
    }
}

fn floats(bytes: &[u8]) -> Vec<f64> {
    bytes
        .chunks_exact(8)
        .map(|c| f64::from_ne_bytes(c.try_into().expect("8 bytes")))
        .collect()
}

fn kind(k: &str) -> PyResult<Kind> {
    Ok(match k {
        "f64" => Kind::Float64,
        "i32" => Kind::Int32,
        "i64" => Kind::Int64,
        "bool" => Kind::Boolean,
        other => return Err(PyValueError::new_err(format!("unknown kind {other:?}"))),
    })
}

fn settings(items: Vec<(u32, String, Bound<'_, PyAny>)>) -> PyResult<Vec<(u32, Value)>> {
    items
        .into_iter()
        .map(|(vr, k, v)| {
            let value = match k.as_str() {
                "f64" => Value::Float64(v.extract()?),
                "i32" => Value::Int32(v.extract()?),
                "i64" => Value::Int64(v.extract()?),
                "bool" => Value::Boolean(v.extract()?),
                "str" => Value::String(v.extract()?),
                other => return Err(PyValueError::new_err(format!("unknown kind {other:?}"))),
            };
            Ok((vr, value))
        })
        .collect()
}

fn value_object(py: Python<'_>, v: Value) -> PyResult<Bound<'_, PyAny>> {
    Ok(match v {
        Value::Float64(x) => x.into_pyobject(py)?.into_any(),
        Value::Int32(x) => x.into_pyobject(py)?.into_any(),
        Value::Int64(x) => x.into_pyobject(py)?.into_any(),
        Value::Boolean(x) => x.into_pyobject(py)?.to_owned().into_any(),
        Value::String(x) => x.into_pyobject(py)?.into_any(),
    })
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Pair>()?;
    m.add("FmiCallError", m.py().get_type::<FmiCallError>())?;
    Ok(())
}
