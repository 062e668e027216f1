//! The exported FMI 2.0 C functions. (Being written: the macro below only type-checks the model
//! for now.)

/// Exports every FMI 2.0 co-simulation function for model type `$model` from the calling
/// `cdylib` crate. Call it once, at the crate root: `fmu::export_fmu!(MyModel);`.
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        const _: fn() = || {
            fn assert_model<M: $crate::Model>() {}
            assert_model::<$model>();
        };
    };
}
