//! The `FtsmcController` FMU: exports the FMI functions of [`ftsmc_controller::Controller`].

fmu::export_fmu!(ftsmc_controller::Controller);
