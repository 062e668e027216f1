//! Placeholder while the benches are written.
use fmu::Model;
fn main() {
    let p = tcipc_plant::Plant::new();
    let c = ftsmc_controller::Controller::new();
    std::hint::black_box((p, c));
}
