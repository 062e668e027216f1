//! `tcipc._native`: the native closed-loop master (`tcipc-engine`) for Python. A [`Pair`] owns
//! a plant and a controller instance on a thread of its own, where they are made, stepped and
//! freed, so that no instance ever crosses a thread; a run is handed to that thread and waited
//! for with the GIL released. The typed wrapper is `tcipc.native`.

#![forbid(unsafe_code)]

use std::sync::mpsc;
use std::thread;

use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyBytes;
use tcipc_engine::{
    run, End, Failure, Fallen, Kind, Layout, Order, Outcome, PlantInputTable, Slave, Spec, Value,
};

pyo3::create_exception!(
    _native,
    FmiCallError,
    pyo3::exceptions::PyException,
    "An FMI call returned a status the master cannot go on after: args are (instance, \
     function, status, messages)."
);

type Reply = Result<(Outcome, Vec<f64>), Failure>;

/// `Pair.run`'s answer: the data, the completed steps, how the run ended, the read-back values.
type RunReply<'py> = (
    Bound<'py, PyBytes>,
    usize,
    Bound<'py, PyAny>,
    Vec<Bound<'py, PyAny>>,
);

struct Job {
    spec: Spec,
    data: Vec<f64>,
    reply: mpsc::Sender<Reply>,
}

/// A plant and a controller FMU, instantiated once, run any number of times.
#[pyclass(module = "tcipc._native")]
struct Pair {
    jobs: Option<mpsc::Sender<Job>>,
    worker: Option<thread::JoinHandle<()>>,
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
                    let reply = run(&mut p, &mut c, &job.spec, &mut job.data)
                        .map(|outcome| (outcome, job.data));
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
        })
    }

    /// Runs one scenario; see `tcipc.native` for the arguments. Returns
    /// `(data, n_done, end, readback)` with `end` one of `("completed",)`,
    /// `("nonfinite", row)`, `("discard", slave, function, status, step, last_time, messages)`.
    #[allow(clippy::too_many_arguments)]
    #[pyo3(signature = (data, ncol, t0, h, n_steps, tolerance, order, plant_settings,
                        controller_settings, vr_meas, vr_other, vr_u, vr_cin, vr_cout,
                        c_meas, c_other, c_ctrl, readback, plant_inputs=None, fallen=None))]
    fn run<'py>(
        &self,
        py: Python<'py>,
        data: &[u8],
        ncol: usize,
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
        plant_inputs: Option<(Vec<u32>, Vec<u8>)>,
        fallen: Option<(usize, f64, Vec<usize>)>,
    ) -> PyResult<RunReply<'py>> {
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
            plant_inputs: plant_inputs.map(|(vrs, values)| PlantInputTable {
                vrs,
                values: floats(&values),
            }),
            readback: readback
                .into_iter()
                .map(|(vr, k)| Ok((vr, kind(&k)?)))
                .collect::<PyResult<_>>()?,
            layout: Layout {
                ncol,
                c_meas,
                c_other,
                c_ctrl,
            },
            fallen: fallen.map(|(every, bound, columns)| Fallen {
                every,
                bound,
                columns,
            }),
        };
        let (reply, answer) = mpsc::channel();
        let job = Job {
            spec,
            data: floats(data),
            reply,
        };
        self.jobs
            .as_ref()
            .ok_or_else(closed)?
            .send(job)
            .map_err(|_| closed())?;
        let (outcome, data) = py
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
        let bytes = PyBytes::new_with(py, data.len() * 8, |buf| {
            for (chunk, x) in buf.chunks_exact_mut(8).zip(&data) {
                chunk.copy_from_slice(&x.to_ne_bytes());
            }
            Ok(())
        })?;
        Ok((bytes, outcome.n_done, end, readback))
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
