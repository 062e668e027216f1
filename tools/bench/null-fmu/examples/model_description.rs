//! Prints `NullFmu`'s `modelDescription.xml` (scripts/bench packages it with the library).
//!
//!     cargo run -q -p null-fmu --example model_description > modelDescription.xml

#![forbid(unsafe_code)]

fn main() {
    print!("{}", fmu::xml::model_description::<null_fmu::NullModel>());
}
