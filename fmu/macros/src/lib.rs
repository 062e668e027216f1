//! `#[fmu_macros::exports(fmi2)]` on the inline module of one FMI version's C functions (in
//! `fmu`): each `pub unsafe extern "C" fn` of the module stays as it is, and from its own
//! signature the attribute writes two hidden `macro_rules!` beside the module:
//!
//! - `__fmi2_exports!(Model)`: a `#[no_mangle]` one-line forward per function, to
//!   `$crate::fmi2::<name>` (with `::<Model>` where the function is generic), which
//!   `fmu::export_fmu!` expands in an FMU crate;
//! - `__fmi2_functions!(then; extra...)`: the list of the functions, handed to `then!` as
//!   `[extra] plain { name() -> T; } raw { name<M>(a: A, ..) -> T; } guarded { .. }` (`plain`:
//!   not generic; `guarded`: returns a status; `raw`: the others), for tests and the test host.
//!
//! The signatures' types are resolved with `$crate::fmi2::c::*` in scope.

#![forbid(unsafe_code)]

use proc_macro::TokenStream;
use quote::{format_ident, quote};
use syn::{parse_macro_input, FnArg, Ident, Item, ItemMod, ReturnType, Type, Visibility};

#[proc_macro_attribute]
pub fn exports(attr: TokenStream, item: TokenStream) -> TokenStream {
    let version = parse_macro_input!(attr as Ident);
    let module = parse_macro_input!(item as ItemMod);
    let Some((_, items)) = &module.content else {
        let message = "#[exports] needs an inline module";
        return syn::Error::new_spanned(&module, message)
            .to_compile_error()
            .into();
    };
    let (mut forwards, mut plain, mut raw, mut guarded) = (vec![], vec![], vec![], vec![]);
    for item in items {
        let Item::Fn(f) = item else { continue };
        if f.sig.abi.is_none() || !matches!(f.vis, Visibility::Public(_)) {
            continue;
        }
        let (name, ret) = (&f.sig.ident, &f.sig.output);
        // Names of their own, as the function's may be `_`.
        let (names, types): (Vec<_>, Vec<_>) = (f.sig.inputs.iter())
            .filter_map(|a| match a {
                FnArg::Typed(t) => Some(&t.ty),
                FnArg::Receiver(_) => None,
            })
            .enumerate()
            .map(|(i, t)| (format_ident!("a{i}"), t))
            .unzip();
        let generic = !f.sig.generics.params.is_empty();
        let model = generic.then(|| quote!(::<$model>));
        forwards.push(quote! {
            #[no_mangle]
            #[allow(non_snake_case, clippy::too_many_arguments, clippy::missing_safety_doc)]
            pub unsafe extern "C" fn #name(#(#names: #types),*) #ret {
                unsafe { $crate::#version::#name #model (#(#names),*) }
            }
        });
        let marker = generic.then(|| quote!(<M>));
        let entry = quote!(#name #marker (#(#names: #types),*) #ret;);
        match (generic, returns_status(ret)) {
            (false, _) => plain.push(entry),
            (true, true) => guarded.push(entry),
            (true, false) => raw.push(entry),
        }
    }
    let exports = format_ident!("__{}_exports", version);
    let functions = format_ident!("__{}_functions", version);
    quote! {
        #module

        #[doc(hidden)]
        #[macro_export]
        macro_rules! #exports {
            ($model:ty) => {
                const _: () = {
                    #[allow(unused_imports)]
                    use $crate::#version::c::*;
                    #(#forwards)*
                };
            };
        }

        #[doc(hidden)]
        #[macro_export]
        macro_rules! #functions {
            ($then:path; $($extra:tt)*) => {
                $then! {
                    [$($extra)*]
                    plain { #(#plain)* }
                    raw { #(#raw)* }
                    guarded { #(#guarded)* }
                }
            };
        }
    }
    .into()
}

/// Whether a function returns `fmi2Status` or `fmi3Status`.
fn returns_status(ret: &ReturnType) -> bool {
    match ret {
        ReturnType::Type(_, t) => match &**t {
            Type::Path(p) => p
                .path
                .segments
                .last()
                .is_some_and(|s| s.ident.to_string().ends_with("Status")),
            _ => false,
        },
        ReturnType::Default => false,
    }
}
