//! The FMI 3.0 misuse matrix, for any model (each test file links one): every function with a
//! NULL instance and with an FMI 2.0 instance (and the FMI 2.0 functions with an FMI 3.0
//! instance), NULL arrays with nonzero counts, NULL out-arguments, unknown value references,
//! `nValues` that do not match the value references, values of the wrong type, and calls in
//! states that do not allow them; and for Model Exchange (FMI 3.0.2 chapter 3): NULL arrays
//! and out-arguments, wrong `nContinuousStates` and `nEventIndicators`, non-finite times and
//! states, the functions in states of section 3.2 that do not allow them, Model Exchange
//! functions given a Co-Simulation instance and the reverse, and `fmi3InstantiateModelExchange`
//! refused by a model without Model Exchange. Each refusal is `fmi3Error` with a message `"<function>:
//! <reason>"` in `logStatusError`, leaves the instance in the error state (FMI 3.0.2 section
//! 2.2.3: `fmi3Error` for an invalid argument, and the error state's way out is `fmi3Reset`),
//! and never crashes; a refusal for a wrong instance touches no instance at all.

use fmu::fmi3::c::*;
use fmu::state::{Interface, State};
use fmu::{Causality, Kind, Model};
use fmu_host::{FmuStates, Functions, Functions3, Instance, Instance3, StateArg};

/// A call with an instance.
type Call = Box<dyn Fn(&Instance3<'static>) -> fmi3Status>;

/// One misuse: the function, a fragment of the reason it must give, the call.
struct Case {
    function: &'static str,
    reason: String,
    call: Call,
}

fn case(
    function: &'static str,
    reason: impl Into<String>,
    call: impl Fn(&Instance3<'static>) -> fmi3Status + 'static,
) -> Case {
    Case {
        function,
        reason: reason.into(),
        call: Box::new(call),
    }
}

/// Checks one refusal by `instance` (in `before`): the status, the state it leaves and the
/// message; then `fmi3Reset` recovers.
fn refused(instance: &Instance3<'static>, before: State, case: &Case) {
    let Case {
        function, reason, ..
    } = case;
    instance.take_records();
    let status = (case.call)(instance);
    let records = instance.take_records();
    assert_eq!(
        status, fmi3Status_fmi3Error,
        "{function} ({reason}) in {before:?}: {records:?}"
    );
    assert_eq!(instance.state(), Some(State::Error), "{function}");
    let prefix = format!("{function}: ");
    assert!(
        records.iter().any(|r| r.status == fmi3Status_fmi3Error
            && r.category == "logStatusError"
            && r.message.starts_with(&prefix)
            && r.message.contains(reason.as_str())),
        "{function} in {before:?}: no message with '{reason}': {records:?}"
    );
    assert_eq!(instance.fmi3Reset(), fmi3Status_fmi3OK, "{function}: reset");
    assert_eq!(instance.state(), Some(State::Instantiated));
}

/// A Co-Simulation instance of `M` with a recording logger and logging off (refusals are
/// logged all the same), brought to `state`.
fn instance_in<M: Model>(state: State) -> Instance3<'static> {
    instance_of::<M>(Interface::CoSimulation, state)
}

/// An instance of `M` of `interface`, as [`instance_in`], brought to `state`.
fn instance_of<M: Model>(interface: Interface, state: State) -> Instance3<'static> {
    let i = match interface {
        Interface::CoSimulation => {
            Instance3::with_sink::<M>("misuse", Some(fmu_host::Sink::recording()), false)
        }
        Interface::ModelExchange => {
            let token = std::ffi::CString::new(fmu::xml::instantiation_token::<M>()).unwrap();
            let strings = (Some(c"misuse-me"), Some(token.as_c_str()), None);
            let sink = Some(Box::new(fmu_host::Sink::recording()));
            let f = Functions3::in_process::<M>();
            Instance3::fmi3InstantiateModelExchange(f, strings, (false, false), sink)
                .unwrap_or_else(|records| panic!("fmi3InstantiateModelExchange: {records:?}"))
        }
    };
    let ok = |status| assert_eq!(status, fmi3Status_fmi3OK, "{state:?}");
    match state {
        State::Instantiated => {}
        State::InitializationMode => ok(i.fmi3EnterInitializationMode(false, 0.0, 0.0, false, 0.0)),
        State::ReadyToStep | State::EventMode => i.initialize(),
        State::ContinuousTimeMode => {
            i.initialize();
            ok(i.fmi3EnterContinuousTimeMode());
        }
        State::Terminated => {
            i.initialize();
            ok(i.fmi3Terminate());
        }
        _ => unreachable!("{state:?}"),
    }
    assert_eq!(i.state(), Some(state));
    i
}

/// The first variable of `M` that `pick` accepts.
fn vr_of<M: Model>(pick: impl Fn(&fmu::Variable) -> bool) -> Option<u32> {
    M::variables()
        .iter()
        .position(pick)
        .map(|i| u32::try_from(i).unwrap())
}

/// The whole matrix.
pub fn matrix<M: Model>() {
    null_instance::<M>();
    wrong_version::<M>();
    bad_arguments::<M>();
    wrong_states::<M>();
    interfaces_apart::<M>();
    if M::INFO.capabilities.model_exchange {
        model_exchange::<M>();
    } else {
        no_model_exchange::<M>();
    }
}

/// `fmi3DoStep(t, h)`, the out-argument `null` (0 to 3) NULL if any.
fn step(t: f64, h: f64, null: Option<usize>) -> impl Fn(&Instance3<'static>) -> fmi3Status {
    move |i| {
        let (mut e, mut ts, mut er, mut last) = (false, false, false, 0.0);
        let given = |k| null != Some(k);
        i.fmi3DoStep(
            (t, h, false),
            given(0).then_some(&mut e),
            given(1).then_some(&mut ts),
            given(2).then_some(&mut er),
            given(3).then_some(&mut last),
        )
    }
}

/// The directional (or `adjoint`) derivative of one unknown by one known (each NULL for
/// `None`) with `n_seed` seeds and `n_sensitivity` sensitivities.
fn partial(
    adjoint: bool,
    (unknown, known): (Option<u32>, Option<u32>),
    n_seed: usize,
    n_sensitivity: usize,
) -> impl Fn(&Instance3<'static>) -> fmi3Status {
    move |i| {
        let (u, k) = (unknown.map(|u| [u]), known.map(|k| [k]));
        let seed = vec![1.0; n_seed];
        let mut sensitivity = vec![0.0; n_sensitivity];
        let f = if adjoint {
            Instance3::fmi3GetAdjointDerivative
        } else {
            Instance3::fmi3GetDirectionalDerivative
        };
        let out = (n_sensitivity > 0).then_some(&mut sensitivity[..]);
        let (u, k) = (u.as_ref().map(|u| &u[..]), k.as_ref().map(|k| &k[..]));
        f(
            i,
            (u, 1),
            (k, 1),
            (Some(&seed), n_seed),
            (out, n_sensitivity),
        )
    }
}

/// Every function that takes an instance, with a NULL one: `fmi3Error`, nothing else.
fn null_instance<M: Model>() {
    let calls = Functions3::in_process::<M>().each_with_null_instance();
    assert!(calls.len() >= 70, "{} functions", calls.len());
    assert!(calls.iter().any(|(name, _)| *name == "fmi3DoStep"));
    for (name, status) in calls {
        assert_eq!(status, fmi3Status_fmi3Error, "{name}(NULL, ...)");
    }
}

/// Every FMI 3.0 function with an FMI 2.0 instance of the same FMU, and the FMI 2.0 ones
/// with an FMI 3.0 instance: refused by the instance tag, nothing logged, both instances as
/// they were (neither freed), stepping on.
fn wrong_version<M: Model>() {
    let two = Instance::of::<M>("fmi2");
    two.initialize();
    let three = Instance3::of::<M>("fmi3");
    three.initialize();
    two.take_records();
    three.take_records();
    let calls = two.fmi3_calls_with_this(Functions3::in_process::<M>());
    assert!(calls.len() >= 70);
    for (name, status) in calls {
        assert_eq!(
            status, fmi3Status_fmi3Error,
            "{name} with an FMI 2.0 instance"
        );
    }
    let calls = three.fmi2_calls_with_this(Functions::in_process::<M>());
    assert!(calls.len() > 15);
    for (name, status) in calls {
        assert_eq!(
            status,
            fmu::c::fmi2Status_fmi2Error,
            "{name} with an FMI 3.0 instance"
        );
    }
    assert!(two.records().is_empty(), "{:?}", two.records());
    assert!(three.records().is_empty(), "{:?}", three.records());
    assert_eq!(two.state(), Some(State::ReadyToStep));
    assert_eq!(three.state(), Some(State::ReadyToStep));
    assert_eq!(two.do_step(0.0, 1e-3), fmu::c::fmi2Status_fmi2OK);
    assert_eq!(three.do_step(0.0, 1e-3), fmi3Status_fmi3OK);
}

/// Bad arguments in Step Mode, each on a fresh instance.
#[allow(clippy::too_many_lines)]
fn bad_arguments<M: Model>() {
    let real = |c: Causality| {
        move |v: &fmu::Variable| v.causality == c && matches!(v.kind, Kind::Real { .. })
    };
    let input = vr_of::<M>(real(Causality::Input)).expect("a Float64 input");
    let output = vr_of::<M>(real(Causality::Output)).expect("a Float64 output");
    let output_name = M::variables()[output as usize].name;
    let time = fmu::fmi3::time_vr::<M>();
    let mut cases = vec![
        case(
            "fmi3GetFloat64",
            "valueReferences[] is NULL but its length is 2",
            |i| i.fmi3GetFloat64(None, 2, Some(&mut [0.0; 2]), 2),
        ),
        case(
            "fmi3GetFloat64",
            "values[] is NULL but its length is 1",
            move |i| i.fmi3GetFloat64(Some(&[output]), 1, None, 1),
        ),
        case("fmi3GetFloat64", "nValues was 3", move |i| {
            i.fmi3GetFloat64(Some(&[output]), 1, Some(&mut [0.0; 3]), 3)
        }),
        case("fmi3GetFloat64", "nValues was 0", move |i| {
            i.fmi3GetFloat64(Some(&[output, input]), 2, None, 0)
        }),
        case(
            "fmi3GetFloat64",
            "unknown value reference 4294967295",
            |i| i.fmi3GetFloat64(Some(&[u32::MAX]), 1, Some(&mut [0.0]), 1),
        ),
        case(
            "fmi3GetFloat64",
            format!("unknown value reference {}", time + 1),
            move |i| i.fmi3GetFloat64(Some(&[time + 1]), 1, Some(&mut [0.0]), 1),
        ),
        case("fmi3SetFloat64", "cannot set 'time'", move |i| {
            i.fmi3SetFloat64(Some(&[time]), 1, Some(&[1.0]), 1)
        }),
        case("fmi3SetFloat64", format!("'{output_name}'"), move |i| {
            i.fmi3SetFloat64(Some(&[output]), 1, Some(&[1.0]), 1)
        }),
        case(
            "fmi3SetFloat64",
            "expected a finite value but was NaN",
            move |i| i.fmi3SetFloat64(Some(&[input]), 1, Some(&[f64::NAN]), 1),
        ),
        case("fmi3SetFloat64", "nValues was 2", move |i| {
            i.fmi3SetFloat64(Some(&[input]), 1, Some(&[1.0, 2.0]), 2)
        }),
        case(
            "fmi3SetFloat64",
            "values[] is NULL but its length is 1",
            move |i| i.fmi3SetFloat64(Some(&[input]), 1, None, 1),
        ),
        case("fmi3SetInt32", "nValues was 0", move |i| {
            i.fmi3SetInt32(Some(&[input]), 1, None, 0)
        }),
        case(
            "fmi3SetBoolean",
            "valueReferences[] is NULL but its length is 1",
            |i| i.fmi3SetBoolean(None, 1, Some(&[true]), 1),
        ),
        case("fmi3GetInt8", "nValues was 1", |i| {
            i.fmi3GetInt8(Some(&[]), 0, Some(&mut [0]), 1)
        }),
        case(
            "fmi3DoStep",
            "expected a finite communicationStepSize > 0 but was 0",
            step(0.0, 0.0, None),
        ),
        case(
            "fmi3DoStep",
            "expected a finite communicationStepSize > 0 but was NaN",
            step(0.0, f64::NAN, None),
        ),
        case(
            "fmi3DoStep",
            "expected currentCommunicationPoint = 0 but was 1",
            step(1.0, 1e-3, None),
        ),
        case("fmi3GetFMUState", "FMUState is NULL", |i| {
            i.get_fmu_state(StateArg::Null).0
        }),
        case("fmi3SetFMUState", "NULL", |i| i.set_fmu_state(None)),
        case("fmi3FreeFMUState", "FMUState is NULL", |i| {
            i.free_fmu_state(StateArg::Null).0
        }),
        case("fmi3SerializedFMUStateSize", "size is NULL", |i| {
            let (_, state) = i.get_fmu_state(StateArg::New);
            i.serialized_fmu_state_size(state, None)
        }),
        case("fmi3SerializeFMUState", "", |i| {
            let (_, state) = i.get_fmu_state(StateArg::New);
            i.serialize_fmu_state(state, 4, Some(&mut [0; 4]))
        }),
        case(
            "fmi3DeserializeFMUState",
            "serializedState[] is NULL but its length is 8",
            |i| i.deserialize_fmu_state(None, 8, StateArg::New).0,
        ),
        case(
            "fmi3DeserializeFMUState",
            "(64 bytes; header unreadable",
            |i| {
                i.deserialize_fmu_state(Some(&[0x5a; 64]), 64, StateArg::New)
                    .0
            },
        ),
        case(
            "fmi3DeserializeFMUState",
            "(wrong magic FMI2STAT, expected FMI3STAT)",
            |i| {
                // A state of this FMU's FMI 2.0 side, which says so.
                let two = Instance::quiet::<M>();
                let blob = two.serialize(two.get_state());
                i.deserialize_fmu_state(Some(&blob), blob.len(), StateArg::New)
                    .0
            },
        ),
        case(
            "fmi3GetDirectionalDerivative",
            "knowns[] is NULL but its length is 1",
            partial(false, (Some(output), None), 1, 1),
        ),
        case(
            "fmi3GetDirectionalDerivative",
            "nValues was 2",
            partial(false, (Some(output), Some(input)), 2, 1),
        ),
        case(
            "fmi3GetDirectionalDerivative",
            "'time'",
            partial(false, (Some(output), Some(time)), 1, 1),
        ),
        case(
            "fmi3GetAdjointDerivative",
            "nValues was 0",
            partial(true, (Some(output), Some(input)), 1, 0),
        ),
        case(
            "fmi3GetAdjointDerivative",
            "unknowns[] is NULL but its length is 1",
            partial(true, (None, Some(input)), 1, 1),
        ),
        case(
            "fmi3GetOutputDerivatives",
            "orders[] is NULL but its length is 1",
            move |i| i.fmi3GetOutputDerivatives(Some(&[output]), 1, None, Some(&mut [0.0]), 1),
        ),
        case("fmi3GetOutputDerivatives", "nValues was 2", move |i| {
            i.fmi3GetOutputDerivatives(Some(&[output]), 1, Some(&[1]), Some(&mut [0.0; 2]), 2)
        }),
        case(
            "fmi3GetNumberOfVariableDependencies",
            "nDependencies is NULL",
            move |i| i.fmi3GetNumberOfVariableDependencies(output, None),
        ),
        case(
            "fmi3GetNumberOfVariableDependencies",
            "unknown value reference",
            |i| i.fmi3GetNumberOfVariableDependencies(u32::MAX, Some(&mut 0)),
        ),
        case(
            "fmi3GetVariableDependencies",
            "independents[] is NULL but its length is 1",
            move |i| {
                i.fmi3GetVariableDependencies(
                    output,
                    (Some(&mut [0]), None, Some(&mut [0]), Some(&mut [0])),
                    1,
                )
            },
        ),
        case(
            "fmi3SetDebugLogging",
            "categories[] is NULL but its length is 2",
            |i| i.fmi3SetDebugLogging(true, 2, None),
        ),
        case("fmi3SetDebugLogging", "logBogus", |i| {
            i.fmi3SetDebugLogging(true, 1, Some(&[Some(c"logBogus")]))
        }),
        case("fmi3EnterEventMode", "not offered", |i| {
            i.fmi3EnterEventMode()
        }),
        case("fmi3EnterStepMode", "not offered", |i| {
            i.fmi3EnterStepMode()
        }),
        case("fmi3EnterConfigurationMode", "not offered", |i| {
            i.fmi3EnterConfigurationMode()
        }),
    ];
    let outs = [
        "eventHandlingNeeded",
        "terminateSimulation",
        "earlyReturn",
        "lastSuccessfulTime",
    ];
    cases.extend(outs.iter().enumerate().map(|(k, out)| {
        case(
            "fmi3DoStep",
            format!("{out} is NULL"),
            step(0.0, 1e-3, Some(k)),
        )
    }));
    // A value reference of another type than the function's.
    macro_rules! of_float64 {
        ($($f:ident($vr:ident, $values:expr, $t:literal)),*) => {[$(
            case(stringify!($f), concat!("is of type Float64, expected ", $t), move |i| {
                i.$f(Some(&[$vr]), 1, $values, 1)
            })
        ),*]};
    }
    cases.extend(of_float64!(
        fmi3GetInt32(output, Some(&mut [0]), "Int32"),
        fmi3GetInt64(output, Some(&mut [0]), "Int64"),
        fmi3SetInt64(input, Some(&[1]), "Int64"),
        fmi3GetBoolean(output, Some(&mut [false]), "Boolean"),
        fmi3GetFloat32(output, Some(&mut [0.0]), "Float32"),
        fmi3SetUInt64(input, Some(&[1]), "UInt64")
    ));
    if let Some(e) = vr_of::<M>(|v| matches!(v.kind, Kind::Enumeration { .. })) {
        let name = M::variables()[e as usize].name;
        cases.push(case(
            "fmi3SetInt64",
            format!("cannot set '{name}': 4294967296 is no item"),
            move |i| i.fmi3SetInt64(Some(&[e]), 1, Some(&[1 << 32]), 1),
        ));
        cases.push(case("fmi3GetInt32", "expected Int32", move |i| {
            i.fmi3GetInt32(Some(&[e]), 1, Some(&mut [0]), 1)
        }));
        cases.push(case("fmi3GetFloat64", "expected Float64", move |i| {
            i.fmi3GetFloat64(Some(&[e]), 1, Some(&mut [0.0]), 1)
        }));
    }
    for c in &cases {
        refused(&instance_in::<M>(State::ReadyToStep), State::ReadyToStep, c);
    }
}

/// Calls in states that do not allow them: refused with the state named.
fn wrong_states<M: Model>() {
    let output = vr_of::<M>(|v| v.causality == Causality::Output).expect("an output");
    let step = |i: &Instance3| i.do_step(0.0, 1e-3);
    let get = move |i: &Instance3| i.fmi3GetFloat64(Some(&[output]), 1, Some(&mut [0.0]), 1);
    let table: Vec<(State, Case)> = vec![
        (
            State::Instantiated,
            case("fmi3DoStep", "not allowed in state Instantiated", step),
        ),
        (
            State::Instantiated,
            case("fmi3GetFloat64", "not allowed in state Instantiated", get),
        ),
        (
            State::Instantiated,
            case(
                "fmi3ExitInitializationMode",
                "not allowed in state Instantiated",
                |i| i.fmi3ExitInitializationMode(),
            ),
        ),
        (
            State::Instantiated,
            case("fmi3Terminate", "not allowed in state Instantiated", |i| {
                i.fmi3Terminate()
            }),
        ),
        (
            State::InitializationMode,
            case(
                "fmi3DoStep",
                "not allowed in state Initialization Mode",
                step,
            ),
        ),
        (
            State::InitializationMode,
            case(
                "fmi3EnterInitializationMode",
                "not allowed in state Initialization Mode",
                |i| i.fmi3EnterInitializationMode(false, 0.0, 0.0, false, 0.0),
            ),
        ),
        (
            State::ReadyToStep,
            case(
                "fmi3EnterInitializationMode",
                "not allowed in state Step Mode",
                |i| i.fmi3EnterInitializationMode(false, 0.0, 0.0, false, 0.0),
            ),
        ),
        (
            State::ReadyToStep,
            case(
                "fmi3ExitInitializationMode",
                "not allowed in state Step Mode",
                |i| i.fmi3ExitInitializationMode(),
            ),
        ),
        (
            State::Terminated,
            case("fmi3DoStep", "not allowed in state Terminated", step),
        ),
        (
            State::Terminated,
            case("fmi3Terminate", "not allowed in state Terminated", |i| {
                i.fmi3Terminate()
            }),
        ),
    ];
    for (state, c) in &table {
        refused(&instance_in::<M>(*state), *state, c);
    }
}

/// The number of continuous states of `M`.
fn nx<M: Model>() -> usize {
    fmu::core::continuous_states::<M>().len()
}

/// A Model Exchange read (`fmi3GetContinuousStates` and the like) of `n` values into an
/// array of `n` (NULL for `null`).
fn read(f: Read, n: usize, null: bool) -> impl Fn(&Instance3<'static>) -> fmi3Status {
    move |i| {
        let mut out = vec![0.0; n];
        f(i, (!null).then_some(&mut out[..]), n)
    }
}

/// `fmi3UpdateDiscreteStates` with the out-argument `null` (0 to 5) NULL if any.
fn update(null: Option<usize>) -> impl Fn(&Instance3<'static>) -> fmi3Status {
    move |i| {
        let (mut flags, mut next) = ([false; 5], 0.0);
        let mut given = flags
            .iter_mut()
            .enumerate()
            .map(|(k, f)| (null != Some(k)).then_some(f));
        let outs = std::array::from_fn(|_| given.next().flatten());
        i.fmi3UpdateDiscreteStates(outs, (null != Some(5)).then_some(&mut next))
    }
}

/// `fmi3CompletedIntegratorStep` with `enterEventMode` (0) or `terminateSimulation` (1) NULL.
fn completed(null: Option<usize>) -> impl Fn(&Instance3<'static>) -> fmi3Status {
    move |i| {
        let (mut enter, mut end) = (false, false);
        i.fmi3CompletedIntegratorStep(
            true,
            (null != Some(0)).then_some(&mut enter),
            (null != Some(1)).then_some(&mut end),
        )
    }
}

/// Every Model Exchange function, valid in itself: name, call, a state of Model Exchange that
/// allows it.
fn me_calls<M: Model>() -> Vec<(&'static str, Call, State)> {
    let n = nx::<M>();
    let x = vec![0.0; n];
    let continuous = State::ContinuousTimeMode;
    vec![
        (
            "fmi3EnterEventMode",
            Box::new(|i: &Instance3| i.fmi3EnterEventMode()),
            continuous,
        ),
        (
            "fmi3UpdateDiscreteStates",
            Box::new(update(None)),
            State::EventMode,
        ),
        (
            "fmi3EnterContinuousTimeMode",
            Box::new(|i: &Instance3| i.fmi3EnterContinuousTimeMode()),
            State::EventMode,
        ),
        (
            "fmi3CompletedIntegratorStep",
            Box::new(completed(None)),
            continuous,
        ),
        (
            "fmi3SetTime",
            Box::new(|i: &Instance3| i.fmi3SetTime(0.5)),
            continuous,
        ),
        (
            "fmi3SetContinuousStates",
            Box::new(move |i: &Instance3| i.fmi3SetContinuousStates(Some(&x), x.len())),
            continuous,
        ),
        (
            "fmi3GetContinuousStateDerivatives",
            Box::new(read(Instance3::fmi3GetContinuousStateDerivatives, n, false)),
            continuous,
        ),
        (
            "fmi3GetContinuousStates",
            Box::new(read(Instance3::fmi3GetContinuousStates, n, false)),
            continuous,
        ),
        (
            "fmi3GetNominalsOfContinuousStates",
            Box::new(read(Instance3::fmi3GetNominalsOfContinuousStates, n, false)),
            continuous,
        ),
        (
            "fmi3GetEventIndicators",
            Box::new(read(Instance3::fmi3GetEventIndicators, 0, false)),
            continuous,
        ),
        (
            "fmi3GetNumberOfContinuousStates",
            Box::new(|i: &Instance3| i.fmi3GetNumberOfContinuousStates(Some(&mut 0))),
            State::EventMode,
        ),
        (
            "fmi3GetNumberOfEventIndicators",
            Box::new(|i: &Instance3| i.fmi3GetNumberOfEventIndicators(Some(&mut 0))),
            State::Instantiated,
        ),
    ]
}

/// Each Model Exchange function given a Co-Simulation instance (in Step Mode and Instantiated),
/// and with a Model Exchange instance (where the function is allowed) first OK, so that the
/// refusal is the interface's; the Co-Simulation functions given a Model Exchange instance.
fn interfaces_apart<M: Model>() {
    for (name, call, allowed_in) in me_calls::<M>() {
        if M::INFO.capabilities.model_exchange {
            let me = instance_of::<M>(Interface::ModelExchange, allowed_in);
            assert_eq!(call(&me), fmi3Status_fmi3OK, "{name} in {allowed_in:?}");
        }
        let c = case(name, "not offered", call);
        for state in [State::ReadyToStep, State::Instantiated] {
            refused(&instance_in::<M>(state), state, &c);
        }
    }
    if !M::INFO.capabilities.model_exchange {
        return;
    }
    let output = vr_of::<M>(|v| v.causality == Causality::Output).expect("an output");
    let cs_only = [
        case("fmi3DoStep", "not offered", step(0.0, 1e-3, None)),
        case("fmi3GetOutputDerivatives", "not offered", move |i| {
            i.fmi3GetOutputDerivatives(Some(&[output]), 1, Some(&[1]), Some(&mut [0.0]), 1)
        }),
        case("fmi3EnterStepMode", "not offered", |i| {
            i.fmi3EnterStepMode()
        }),
    ];
    for c in &cs_only {
        for state in [State::EventMode, State::ContinuousTimeMode] {
            refused(&instance_of::<M>(Interface::ModelExchange, state), state, c);
        }
    }
}

/// A Model Exchange read (`fmi3GetContinuousStates` and the like) of an instance.
type Read = fn(&Instance3<'static>, Option<&mut [f64]>, usize) -> fmi3Status;

/// A state's name as FMI 3.0 writes it, for the expected messages.
fn state_name(state: State) -> &'static str {
    match state {
        State::Instantiated => "Instantiated",
        State::EventMode => "Event Mode",
        State::ContinuousTimeMode => "Continuous-Time Mode",
        _ => unreachable!("{state:?}"),
    }
}

/// The bad arguments and wrong states of Model Exchange, each on a fresh instance.
fn model_exchange<M: Model>() {
    use State::{ContinuousTimeMode as Ctm, EventMode as Em, Instantiated as In};
    let n = nx::<M>();
    let first = M::variables()[fmu::core::continuous_states::<M>()[0].0 as usize].name;
    let set = move |x: Vec<f64>, told: usize, null: bool| {
        move |i: &Instance3<'static>| i.fmi3SetContinuousStates((!null).then_some(&x[..]), told)
    };
    let sets = [
        (vec![], n, true, format!("is NULL but its length is {n}")),
        (
            vec![0.0; n - 1],
            n - 1,
            false,
            format!("= {n} but was {}", n - 1),
        ),
        (
            vec![0.0; n + 1],
            n + 1,
            false,
            format!("= {n} but was {}", n + 1),
        ),
        (
            [f64::NAN].repeat(n),
            n,
            false,
            format!("('{first}') was NaN"),
        ),
        (vec![f64::INFINITY; n], n, false, "was inf".into()),
    ];
    let mut table: Vec<(State, Case)> = sets
        .into_iter()
        .map(|(x, told, null, reason)| {
            (
                Ctm,
                case("fmi3SetContinuousStates", reason, set(x, told, null)),
            )
        })
        .collect();
    table.extend([
        (Ctm, case("fmi3SetTime", "NaN", |i| i.fmi3SetTime(f64::NAN))),
        (
            Ctm,
            case("fmi3SetTime", "-inf", |i| i.fmi3SetTime(f64::NEG_INFINITY)),
        ),
        (
            Ctm,
            case(
                "fmi3GetEventIndicators",
                "= 0 but was 1",
                read(Instance3::fmi3GetEventIndicators, 1, false),
            ),
        ),
        (
            In,
            case(
                "fmi3GetNumberOfContinuousStates",
                "nContinuousStates is NULL",
                |i| i.fmi3GetNumberOfContinuousStates(None),
            ),
        ),
        (
            Em,
            case(
                "fmi3GetNumberOfEventIndicators",
                "nEventIndicators is NULL",
                |i| i.fmi3GetNumberOfEventIndicators(None),
            ),
        ),
    ]);
    // Calls in states of Model Exchange that do not allow them.
    let wrong: Vec<(State, &'static str, Call)> = vec![
        (
            Ctm,
            "fmi3GetNumberOfContinuousStates",
            Box::new(|i| i.fmi3GetNumberOfContinuousStates(Some(&mut 0))),
        ),
        (
            Ctm,
            "fmi3EnterContinuousTimeMode",
            Box::new(|i| i.fmi3EnterContinuousTimeMode()),
        ),
        (
            Em,
            "fmi3EnterEventMode",
            Box::new(|i| i.fmi3EnterEventMode()),
        ),
        (Em, "fmi3SetTime", Box::new(|i| i.fmi3SetTime(0.0))),
        (Em, "fmi3CompletedIntegratorStep", Box::new(completed(None))),
        (Ctm, "fmi3UpdateDiscreteStates", Box::new(update(None))),
        (
            In,
            "fmi3SetContinuousStates",
            Box::new(set(vec![0.0; n], n, false)),
        ),
        (
            In,
            "fmi3GetContinuousStateDerivatives",
            Box::new(read(Instance3::fmi3GetContinuousStateDerivatives, n, false)),
        ),
        (
            Em,
            "fmi3ExitInitializationMode",
            Box::new(|i| i.fmi3ExitInitializationMode()),
        ),
        (In, "fmi3Terminate", Box::new(|i| i.fmi3Terminate())),
    ];
    table.extend(wrong.into_iter().map(|(state, name, call)| {
        let reason = format!("not allowed in state {}", state_name(state));
        (
            state,
            Case {
                function: name,
                reason,
                call,
            },
        )
    }));
    let reads: [(&str, Read); 3] = [
        (
            "fmi3GetContinuousStateDerivatives",
            Instance3::fmi3GetContinuousStateDerivatives,
        ),
        (
            "fmi3GetContinuousStates",
            Instance3::fmi3GetContinuousStates,
        ),
        (
            "fmi3GetNominalsOfContinuousStates",
            Instance3::fmi3GetNominalsOfContinuousStates,
        ),
    ];
    for (name, f) in reads {
        table.push((
            Ctm,
            case(
                name,
                format!("is NULL but its length is {n}"),
                read(f, n, true),
            ),
        ));
        table.push((
            Em,
            case(
                name,
                format!("= {n} but was {}", n + 1),
                read(f, n + 1, false),
            ),
        ));
    }
    let outs = [
        "discreteStatesNeedUpdate",
        "terminateSimulation",
        "nominalsOfContinuousStatesChanged",
        "valuesOfContinuousStatesChanged",
        "nextEventTimeDefined",
        "nextEventTime",
    ];
    for (k, out) in outs.iter().enumerate() {
        table.push((
            Em,
            case(
                "fmi3UpdateDiscreteStates",
                format!("{out} is NULL"),
                update(Some(k)),
            ),
        ));
    }
    for (k, out) in ["enterEventMode", "terminateSimulation"].iter().enumerate() {
        table.push((
            Ctm,
            case(
                "fmi3CompletedIntegratorStep",
                format!("{out} is NULL"),
                completed(Some(k)),
            ),
        ));
    }
    for (state, c) in &table {
        refused(
            &instance_of::<M>(Interface::ModelExchange, *state),
            *state,
            c,
        );
    }
    // Refused instantiations: no name, a wrong token; each logged.
    for (name, token, reason) in [
        (
            None,
            Some(c"{00000000-0000-0000-0000-000000000000}"),
            "instanceName",
        ),
        (
            Some(c"me"),
            Some(c"{00000000-0000-0000-0000-000000000000}"),
            "instantiationToken",
        ),
    ] {
        instantiation_refused::<M>((name, token), reason);
    }
}

/// `fmi3InstantiateModelExchange` of a model without Model Exchange: NULL, with the reason.
fn no_model_exchange<M: Model>() {
    let token = std::ffi::CString::new(fmu::xml::instantiation_token::<M>()).unwrap();
    instantiation_refused::<M>((Some(c"me"), Some(&token)), "Co-Simulation only");
}

/// `fmi3InstantiateModelExchange(name, token)` returns NULL, logging `"<function>: ..."` with
/// `reason` in `logStatusError`.
fn instantiation_refused<M: Model>(
    (name, token): (Option<&std::ffi::CStr>, Option<&std::ffi::CStr>),
    reason: &str,
) {
    let f = Functions3::in_process::<M>();
    let sink = Some(Box::new(fmu_host::Sink::recording()));
    let Err(records) =
        Instance3::fmi3InstantiateModelExchange(f, (name, token, None), (false, false), sink)
    else {
        panic!("fmi3InstantiateModelExchange accepted {name:?}, {token:?}");
    };
    assert!(
        records.iter().any(|r| r.status == fmi3Status_fmi3Error
            && r.category == "logStatusError"
            && r.message.starts_with("fmi3InstantiateModelExchange: ")
            && r.message.contains(reason)),
        "fmi3InstantiateModelExchange: no message with '{reason}': {records:?}"
    );
}
