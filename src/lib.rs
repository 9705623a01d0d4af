//! Javelin flight simulator: the pure core.
//!
//! The flight model ([`flight`]), the aerodynamic models ([`aero`], [`table`], [`plugin`]), model lookup
//! ([`catalog`]) and the release inputs ([`inputs`]). Nothing here imports macroquad: the window lives in the
//! binary behind the `gui` feature, so `cargo test --no-default-features` proves the core stands alone.
#![warn(missing_docs)]

/// Defines `fn $name(args) -> R` that runs `$generic(args)` compiled for AVX2 and FMA when the CPU has them
/// (checked at run time, once per call: an atomic load), and as built otherwise. The flight's arithmetic is a
/// chain of dependent operations: fused multiply-adds and a rounding instruction instead of a call to libm's
/// `floor` shorten it. `$generic` should be `#[inline(always)]`, so that all of it is compiled for the CPU.
///
/// With `=> $fast, $base` the two builds call different functions: the batch path's AVX2 build uses the
/// AVX lane type, which only code compiled for AVX2 may touch (`lanes::avx`).
macro_rules! fma_dispatch {
    ($(#[$m:meta])* $vis:vis fn $name:ident($($arg:ident: $ty:ty),* $(,)?) -> $ret:ty => $generic:ident) => {
        fma_dispatch! { $(#[$m])* $vis fn $name($($arg: $ty),*) -> $ret => $generic, $generic }
    };
    ($(#[$m:meta])* $vis:vis fn $name:ident($($arg:ident: $ty:ty),* $(,)?) -> $ret:ty => $fast:path, $base:path) => {
        $(#[$m])*
        $vis fn $name($($arg: $ty),*) -> $ret {
            #[cfg(target_arch = "x86_64")]
            {
                #[target_feature(enable = "avx2,fma")]
                fn fast($($arg: $ty),*) -> $ret {
                    $fast($($arg),*)
                }
                if std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma") {
                    // SAFETY: the CPU has AVX2 and FMA (checked just above), all that `fast` needs.
                    return unsafe { fast($($arg),*) };
                }
            }
            $base($($arg),*)
        }
    };
}

pub mod aero;
pub mod batch;
pub mod catalog;
// The command line (the binary's words), crate-private: the binary reaches it through `run_binary`.
mod cli;
pub mod design;
pub mod driver;
// Internals: public only to the tests, through `testing` (below).
#[cfg(not(feature = "testing"))]
mod dsc;
#[cfg(feature = "testing")]
#[doc(hidden)]
pub mod dsc;
pub mod evaluate;
pub mod fb;
pub mod files;
pub mod flight;
pub mod headless;
pub mod inputs;
// Some of its functions only the tests call (`row_of`).
#[cfg(not(feature = "testing"))]
#[allow(dead_code)]
mod kernel;
#[cfg(feature = "testing")]
#[doc(hidden)]
pub mod kernel;
pub mod lanes;
pub mod optimise;
#[cfg(feature = "gui")]
#[doc(hidden)]
pub mod panel;
pub mod plugin;
#[doc(hidden)]
pub mod prefs;
pub mod profile;
pub mod progress;
pub mod report;
pub mod rules;
pub mod screens;
pub mod script;
#[doc(hidden)]
pub mod sha256;
pub mod spread;
pub mod table;
#[doc(hidden)]
pub mod text;
pub mod throws;
pub mod track;
// The window (feature `gui`): the only macroquad code, crate-private.
#[cfg(feature = "gui")]
mod window;

/// The `javelin` binary's whole program (src/main.rs calls it): the command line read, a subcommand run or the
/// window opened, an error on stderr with its exit code (docs/command-line.md). Not part of the library's
/// interface.
#[doc(hidden)]
pub fn run_binary() -> std::process::ExitCode {
    cli::main()
}

/// Internals only the tests reach (feature `testing`, which `cargo test` turns on through the crate's
/// dev-dependency on itself): the direct search and the inline table lookup, which a library user meets only
/// through `optimise`, `design` and `flight`. Not part of the library's interface.
#[cfg(feature = "testing")]
#[doc(hidden)]
pub mod testing {
    pub use crate::{dsc, kernel};
}
