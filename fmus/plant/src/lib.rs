//! The `TcipcPlant` FMU: exports the FMI functions of [`tcipc_plant::Plant`].

fmu::export_fmu!(tcipc_plant::Plant);
