//! The FTSMC controller of the TCIPC (two connected inverted pendulums on carts), with the
//! conventional SMC baseline, as an FMI 2.0 co-simulation FMU (`FtsmcController`).
//!
//! - [`laws`]: the equations of `docs/model.md` as pure functions (paper eq. 7, 9; CSMC); the
//!   plant's eq. (1) and `Xi_i` of eq. (2) come from [`tcipc_dynamics`].
//! - [`vars`]: the one declaration of the FMU's variables.
//! - [`Controller`]: the sampled controller the FMI layer drives.
//!
//! See `controller/README.md` for the equations, the interface and the sampled semantics.

#![forbid(unsafe_code)]

mod controller;
pub mod laws;
pub mod vars;

pub use controller::Controller;
