//! Javelin flight simulator: the core as a library.
//!
//! The flight model ([`flight`], and many flights at once: [`batch`]), the aerodynamic models ([`aero`],
//! [`table`], [`plugin`] and its C ABI), model lookup ([`catalog`]), the release inputs and the implement rules
//! ([`inputs`], [`rules`]); the questions asked of them: the best release ([`optimise`]), release variability
//! ([`spread`]), the manufacturer's bench ([`evaluate`]), measured throws ([`throws`]), a javelin from its
//! outline ([`profile`]) and the best the rules allow ([`design`]), the release from a tracked flight
//! ([`track`]); the reports of their answers ([`report`]), and a screen of the program rendered to PNG
//! ([`screenshot`]). [`files`] and [`progress`] are there for the types those take and give.
//!
//! The screens, the command line and the window are the program's, not the library's interface (they are
//! private; the `javelin` binary runs them through `run_binary`). Only the window imports macroquad, behind
//! the `gui` feature, so `cargo test --no-default-features` proves the rest stands without it.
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

// The library's interface: public and documented (ARCHITECTURE.md, the public surface).
pub mod aero;
pub mod batch;
pub mod catalog;
pub mod design;
pub mod evaluate;
pub mod files;
pub mod flight;
pub mod inputs;
pub mod optimise;
pub mod plugin;
pub mod profile;
pub mod progress;
pub mod report;
pub mod rules;
pub mod screenshot;
pub mod spread;
pub mod table;
pub mod throws;
pub mod track;

// Internals, private to the crate: the binary's command line and window, the screens and their host, and the
// parts a library user meets only through the modules above. The tests reach them through `testing`; a test
// (tests/suite/architecture.rs) fails if one of them is declared `pub` again. Some of their items only the tests
// use (through `testing`), so they are dead code in a build without it.
mod cli;
#[cfg_attr(not(feature = "testing"), allow(dead_code))]
mod driver;
#[cfg_attr(not(feature = "testing"), allow(dead_code))]
mod dsc;
#[cfg_attr(not(feature = "testing"), allow(dead_code))]
mod fb;
#[cfg_attr(not(feature = "testing"), allow(dead_code))]
mod headless;
#[cfg_attr(not(feature = "testing"), allow(dead_code))]
mod kernel;
#[cfg_attr(not(feature = "testing"), allow(dead_code, unused_imports))]
mod lanes;
#[cfg(feature = "gui")]
#[cfg_attr(not(feature = "testing"), allow(dead_code))]
mod panel;
#[cfg_attr(not(feature = "testing"), allow(dead_code))]
mod prefs;
#[cfg_attr(not(feature = "testing"), allow(dead_code, unused_imports))]
mod screens;
#[cfg_attr(not(feature = "testing"), allow(dead_code))]
mod script;
#[cfg_attr(not(feature = "testing"), allow(dead_code))]
mod sha256;
#[cfg_attr(not(feature = "testing"), allow(dead_code))]
mod text;
// The window (feature `gui`): the only macroquad code.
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
/// dev-dependency on itself, and the benchmarks through the feature `bench`): each a re-export of a private
/// module's public items. Not part of the library's interface.
#[cfg(feature = "testing")]
#[doc(hidden)]
pub mod testing {
    /// The screens as a state machine (`crate::screens`).
    pub mod screens {
        pub use crate::screens::*;
    }
    /// The host without a window (`crate::headless`).
    pub mod headless {
        pub use crate::headless::*;
    }
    /// One frame of the program (`crate::driver`).
    pub mod driver {
        pub use crate::driver::*;
    }
    /// Keystroke scripts (`crate::script`).
    pub mod script {
        pub use crate::script::*;
    }
    /// The framebuffer (`crate::fb`).
    pub mod fb {
        pub use crate::fb::*;
    }
    /// The number types of the right-hand side (`crate::lanes`).
    pub mod lanes {
        pub use crate::lanes::*;
    }
    /// The direct search (`crate::dsc`).
    pub mod dsc {
        pub use crate::dsc::*;
    }
    /// The inline table lookup (`crate::kernel`).
    pub mod kernel {
        pub use crate::kernel::*;
    }
    /// The settings file (`crate::prefs`).
    pub mod prefs {
        pub use crate::prefs::*;
    }
    /// SHA-256 (`crate::sha256`).
    pub mod sha256 {
        pub use crate::sha256::*;
    }
    /// Names and numbers for messages (`crate::text`).
    pub mod text {
        pub use crate::text::*;
    }
    /// The window's egui workshop panel (`crate::panel`), laid out headless by the tests.
    #[cfg(feature = "gui")]
    pub mod panel {
        pub use crate::panel::*;
    }
}
