//! `export_fmu!` exports the standard's C names: this test binary expands it for the test
//! model and calls the exported symbols by their C names (resolved by the linker, as a host's
//! `dlsym` would), checking that each forwards to the layer.
// The expansion must compile under the strictest unsafe lint a caller may set.
#![deny(unsafe_op_in_unsafe_fn)]

mod common;

use common::{callbacks, guid, vr, Osc, Sink, DISCARD, ERROR, OK};
use fmu::c::*;
use std::ffi::{CStr, CString};
use std::ptr::{null, null_mut};

fmu::export_fmu!(Osc);

extern "C" {
    fn fmi2GetVersion() -> *const std::os::raw::c_char;
    fn fmi2GetTypesPlatform() -> *const std::os::raw::c_char;
    fn fmi2Instantiate(
        name: fmi2String,
        fmu_type: fmi2Type,
        guid: fmi2String,
        location: fmi2String,
        functions: *const fmi2CallbackFunctions,
        visible: fmi2Boolean,
        logging_on: fmi2Boolean,
    ) -> fmi2Component;
    fn fmi2FreeInstance(c: fmi2Component);
    fn fmi2SetupExperiment(
        c: fmi2Component,
        tolerance_defined: fmi2Boolean,
        tolerance: fmi2Real,
        start: fmi2Real,
        stop_defined: fmi2Boolean,
        stop: fmi2Real,
    ) -> fmi2Status;
    fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status;
    fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status;
    fn fmi2SetReal(c: fmi2Component, vr: *const u32, n: usize, v: *const f64) -> fmi2Status;
    fn fmi2GetReal(c: fmi2Component, vr: *const u32, n: usize, v: *mut f64) -> fmi2Status;
    fn fmi2DoStep(c: fmi2Component, t: f64, h: f64, no_prior: fmi2Boolean) -> fmi2Status;
    fn fmi2GetFMUstate(c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status;
    fn fmi2SetFMUstate(c: fmi2Component, s: fmi2FMUstate) -> fmi2Status;
    fn fmi2FreeFMUstate(c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status;
    fn fmi2GetStatus(c: fmi2Component, k: fmi2StatusKind, v: *mut fmi2Status) -> fmi2Status;
    fn fmi2CancelStep(c: fmi2Component) -> fmi2Status;
    fn fmi2Terminate(c: fmi2Component) -> fmi2Status;
}

#[test]
fn the_exported_symbols_forward_to_the_layer() {
    unsafe {
        assert_eq!(CStr::from_ptr(fmi2GetVersion()).to_bytes(), b"2.0");
        assert_eq!(
            CStr::from_ptr(fmi2GetTypesPlatform()).to_bytes(),
            b"default"
        );
        let log = Sink::recording();
        let cb = callbacks(&log);
        let name = CString::new("exported").unwrap();
        let g = guid::<Osc>();
        let c = fmi2Instantiate(
            name.as_ptr(),
            fmi2Type_fmi2CoSimulation,
            g.as_ptr(),
            null(),
            &cb,
            0,
            0,
        );
        assert!(!c.is_null());
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 1, 1.0), OK);
        assert_eq!(fmi2EnterInitializationMode(c), OK);
        assert_eq!(fmi2ExitInitializationMode(c), OK);
        let u = 0.5;
        assert_eq!(fmi2SetReal(c, &vr::u, 1, &u), OK);
        let mut state: fmi2FMUstate = null_mut();
        assert_eq!(fmi2GetFMUstate(c, &mut state), OK);
        assert_eq!(fmi2DoStep(c, 0.0, 0.5, 1), OK);
        let mut x = [0.0];
        assert_eq!(fmi2GetReal(c, &vr::x, 1, x.as_mut_ptr()), OK);
        assert_eq!(fmi2SetFMUstate(c, state), OK);
        assert_eq!(fmi2DoStep(c, 0.0, 0.5, 1), OK);
        let mut again = [0.0];
        assert_eq!(fmi2GetReal(c, &vr::x, 1, again.as_mut_ptr()), OK);
        assert_eq!(x[0].to_bits(), again[0].to_bits());
        assert_eq!(fmi2FreeFMUstate(c, &mut state), OK);
        let mut s = OK;
        assert_eq!(
            fmi2GetStatus(c, fmi2StatusKind_fmi2DoStepStatus, &mut s),
            DISCARD
        );
        assert_eq!(fmi2Terminate(c), OK);
        assert_eq!(fmi2CancelStep(c), ERROR);
        fmi2FreeInstance(c);
        let records = log.records();
        assert_eq!(records.len(), 1, "{records:?}");
        assert!(records[0]
            .message
            .starts_with("fmi2CancelStep: not allowed in state terminated"));
    }
}
