//! Plugin javelins: aerodynamic models in shared libraries, through a small C ABI (version 1).
//!
//! A library exports `const JavelinModelV1 *javelin_model_v1(void)` (see `examples/c_plugin/javelin_model.h`).
//! The host reads the ABI version before anything else, checks every pointer and number, and probes the
//! coefficients over alpha and air speed before it accepts the model. Rust plugins use
//! [`export_javelin_model!`](crate::export_javelin_model), which catches panics so that none unwinds into
//! the host.
//!
//! *Architecture invariants*: plugins see only the C ABI, never a Rust type with a layout of its own. A
//! library, once loaded, is never unloaded (a Rust plugin's thread-locals would run their destructors in
//! unmapped code: libloading issue 41); loading the same path again reuses it. Plugins are trusted code,
//! loaded only from paths the user gave or from the model directories.

use crate::aero::{
    AeroError, AeroKind, AeroModel, AeroReference, Coefficients, FieldProblem, Javelin, Lookup, ModelSource,
};
use std::collections::HashMap;
use std::ffi::{CStr, c_char};
use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The ABI version this host speaks.
pub const ABI_VERSION: u32 = 1;
/// The symbol a plugin exports.
pub const SYMBOL: &str = "javelin_model_v1";
/// The shared-library extension of this platform.
pub const LIB_EXT: &str = std::env::consts::DLL_EXTENSION;

/// Coefficients as the C ABI passes them.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct JavelinCoefficients {
    /// Lift coefficient.
    pub cl: f64,
    /// Drag coefficient.
    pub cd: f64,
    /// Moment coefficient about `moment_reference_from_tip_m`, nose-up positive.
    pub cm: f64,
}

/// The coefficient function: alpha in radians in (-pi, pi], air speed in m/s; 0 on success.
pub type CoefficientsFn = unsafe extern "C" fn(alpha_rad: f64, airspeed_mps: f64, out: *mut JavelinCoefficients) -> i32;

/// The descriptor a plugin returns, mirrored from `javelin_model.h`.
#[repr(C)]
#[derive(Debug)]
pub struct JavelinModelV1 {
    /// Must be 1; read before any other field.
    pub abi_version: u32,
    /// NUL-terminated UTF-8 name.
    pub name: *const c_char,
    /// NUL-terminated UTF-8 maker.
    pub maker: *const c_char,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Length, m.
    pub length_m: f64,
    /// Largest diameter, m.
    pub diameter_m: f64,
    /// CG from the tip, m.
    pub cg_from_tip_m: f64,
    /// Pitch inertia about the CG, kg m^2.
    pub pitch_inertia_kgm2: f64,
    /// Reference area, m^2.
    pub reference_area_m2: f64,
    /// Reference length, m.
    pub reference_length_m: f64,
    /// Moment reference point from the tip, m.
    pub moment_reference_from_tip_m: f64,
    /// Pitch damping Cmq (0 for none).
    pub pitch_damping_cmq: f64,
    /// The coefficient function (must be thread-safe).
    pub coefficients: Option<CoefficientsFn>,
}

// SAFETY: the descriptor is immutable static data whose pointers refer to static NUL-terminated strings;
// sharing it between threads reads only.
unsafe impl Sync for JavelinModelV1 {}

/// Why a plugin could not be used.
#[derive(Debug, Clone, PartialEq)]
pub enum PluginError {
    /// The file is not a complete shared library for this platform (checked before the loader sees it).
    NotALibrary {
        /// The library.
        path: PathBuf,
        /// What is wrong with the file.
        problem: LibraryProblem,
    },
    /// The dynamic loader could not open the library.
    Open {
        /// The library.
        path: PathBuf,
        /// The loader's own message.
        message: String,
    },
    /// The library does not export `javelin_model_v1`.
    MissingSymbol {
        /// The library.
        path: PathBuf,
    },
    /// Something in the descriptor is wrong.
    Descriptor {
        /// The library.
        path: PathBuf,
        /// What is wrong.
        problem: DescriptorProblem,
    },
}

/// Why a file is not a shared library this program can open ([`check_library_file`]).
#[derive(Debug, Clone, PartialEq)]
pub enum LibraryProblem {
    /// Not a regular file: what is there.
    NotAFile(crate::files::FileProblem),
    /// The system could not read it.
    Unreadable(crate::files::IoCause),
    /// Larger than [`MAX_LIBRARY_BYTES`].
    TooLarge(u64),
    /// No ELF header.
    NoElfHeader,
    /// A 32-bit or other-endian ELF file.
    WrongClass,
    /// An ELF file of another type than a shared object.
    WrongType(u16),
    /// Built for another machine.
    WrongMachine {
        /// The file's ELF machine.
        found: u16,
        /// This program's architecture.
        arch: &'static str,
        /// Its ELF machine.
        machine: u16,
    },
    /// A part of the file lies past its end.
    Truncated {
        /// Which part.
        part: String,
        /// The file's length, bytes.
        len: u64,
    },
}

impl fmt::Display for LibraryProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let not = "not a shared library of this platform";
        match self {
            LibraryProblem::NotAFile(why) => why.fmt(f),
            LibraryProblem::Unreadable(e) => write!(f, "cannot read: {e}"),
            LibraryProblem::TooLarge(n) => {
                write!(f, "{n} bytes is larger than a plugin can be (at most {MAX_LIBRARY_BYTES})")
            }
            LibraryProblem::NoElfHeader => write!(f, "{not}: no ELF header"),
            LibraryProblem::WrongClass => write!(f, "{not}: a 32-bit or other-endian ELF file"),
            LibraryProblem::WrongType(t) => write!(f, "{not}: an ELF file of type {t} (a shared object is type 3)"),
            LibraryProblem::WrongMachine { found, arch, machine } => {
                write!(f, "{not}: built for ELF machine {found} (this is {arch}, machine {machine})")
            }
            LibraryProblem::Truncated { part, len } => {
                write!(f, "truncated or damaged: its {part} lies past the end of the file ({len} bytes)")
            }
        }
    }
}

/// What is wrong in a plugin's descriptor.
#[derive(Debug, Clone, PartialEq)]
pub enum DescriptorProblem {
    /// `javelin_model_v1()` returned null.
    NullDescriptor,
    /// Another ABI version.
    Version(u32),
    /// A string field is a null pointer.
    NullString(&'static str),
    /// A string field is not UTF-8.
    NotUtf8(&'static str),
    /// The coefficient function is null.
    NullFunction,
    /// Physical numbers out of range.
    Fields(Vec<FieldProblem>),
    /// The coefficients failed at a probe point.
    Probe(AeroError),
}

impl fmt::Display for DescriptorProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DescriptorProblem::NullDescriptor => write!(f, "`{SYMBOL}()` returned a null pointer"),
            DescriptorProblem::Version(v) => write!(
                f,
                "plugin ABI version {v}, but this program speaks version {ABI_VERSION}; rebuild the plugin against \
                    javelin_model.h version {ABI_VERSION}"
            ),
            DescriptorProblem::NullString(field) => write!(f, "the descriptor's `{field}` is a null pointer"),
            DescriptorProblem::NotUtf8(field) => write!(f, "the descriptor's `{field}` is not valid UTF-8"),
            DescriptorProblem::NullFunction => {
                f.write_str("the descriptor's `coefficients` is a null function pointer")
            }
            DescriptorProblem::Fields(problems) => {
                let list: Vec<String> = problems
                    .iter()
                    .map(|p| format!("{}: {}", p.field.rsplit('.').next().unwrap_or(&p.field), p.kind))
                    .collect();
                write!(f, "bad descriptor: {}", list.join("; "))
            }
            DescriptorProblem::Probe(e) => write!(f, "probe failed: {e}"),
        }
    }
}

impl fmt::Display for PluginError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PluginError::NotALibrary { path, problem } => {
                write!(f, "{}: cannot load the library: {problem}", path.display())
            }
            PluginError::Open { path, message } => write!(f, "{}: cannot load the library: {message}", path.display()),
            PluginError::MissingSymbol { path } => write!(
                f,
                "{}: not a javelin plugin: it does not export the symbol `{SYMBOL}` (see \
                    examples/c_plugin/javelin_model.h)",
                path.display()
            ),
            PluginError::Descriptor { path, problem } => write!(f, "{}: {problem}", path.display()),
        }
    }
}

impl std::error::Error for PluginError {}

/// A javelin whose coefficients come from a plugin library.
#[derive(Debug)]
pub struct PluginModel {
    javelin: Javelin,
    reference: AeroReference,
    func: CoefficientsFn,
    /// The largest coefficients accepted from the plugin (see [`Javelin::coefficient_bounds`]).
    bounds: Coefficients,
    from: ModelSource,
    /// The ABI version the plugin declared.
    pub abi_version: u32,
    /// How many (alpha, speed) points were probed when it was loaded.
    pub probed_points: usize,
}

/// Libraries loaded so far, by canonical path. Leaked on purpose: see the module's invariants.
static LOADED: Mutex<Option<HashMap<PathBuf, &'static libloading::Library>>> = Mutex::new(None);

fn library(path: &Path) -> Result<&'static libloading::Library, PluginError> {
    let key = crate::files::canonical(path.to_path_buf());
    let mut guard = LOADED.lock().unwrap_or_else(|p| p.into_inner());
    let map = guard.get_or_insert_with(HashMap::new);
    if let Some(lib) = map.get(&key) {
        return Ok(lib);
    }
    // SAFETY: loading a library runs its initialisers; plugins are trusted code that the user chose to load
    // (the guide says so), and this is the documented contract of libloading.
    check_library_file(&key).map_err(|problem| PluginError::NotALibrary { path: path.to_path_buf(), problem })?;
    // SAFETY: as above; the file was checked to be a complete shared library of this platform, so the loader
    // does not map past its end (a truncated library kills the process with SIGBUS inside the loader).
    let lib = unsafe { libloading::Library::new(&key) }
        .map_err(|e| PluginError::Open { path: path.to_path_buf(), message: error_chain(&e) })?;
    let lib: &'static libloading::Library = Box::leak(Box::new(lib));
    map.insert(key, lib);
    Ok(lib)
}

/// An error with its sources: libloading says "dlopen failed" and keeps the loader's reason as the source.
fn error_chain(e: &dyn std::error::Error) -> String {
    let mut out = e.to_string();
    let mut cur = e.source();
    while let Some(s) = cur {
        let m = s.to_string();
        if !out.contains(&m) {
            out += &format!(": {m}");
        }
        cur = s.source();
    }
    out
}

/// The largest plugin library the host opens, bytes.
pub const MAX_LIBRARY_BYTES: u64 = 1 << 30;

/// Checks that `path` is a regular file holding a complete shared library for this platform before the
/// dynamic loader sees it: on ELF systems the header (class, byte order, machine, a shared object) and that
/// every segment and the section table lie inside the file. Elsewhere only that it is a regular file.
pub fn check_library_file(path: &Path) -> Result<(), LibraryProblem> {
    if let Some(why) = crate::files::regular_file_problem(path) {
        return Err(LibraryProblem::NotAFile(why));
    }
    let unreadable = |e: std::io::Error| LibraryProblem::Unreadable(crate::files::IoCause::from(&e));
    let len = crate::files::size(path).map_err(unreadable)?;
    if len > MAX_LIBRARY_BYTES {
        return Err(LibraryProblem::TooLarge(len));
    }
    #[cfg(all(unix, not(target_vendor = "apple"), target_pointer_width = "64"))]
    {
        let head = crate::files::read_head(path, 64 * 1024).map_err(unreadable)?;
        check_elf(&head, len)?;
    }
    Ok(())
}

/// The ELF checks of [`check_library_file`] on the first bytes of a file of `len` bytes.
#[cfg(all(unix, not(target_vendor = "apple"), target_pointer_width = "64"))]
fn check_elf(b: &[u8], len: u64) -> Result<(), LibraryProblem> {
    if b.len() < 64 || b[..4] != [0x7f, b'E', b'L', b'F'] {
        return Err(LibraryProblem::NoElfHeader);
    }
    let little = cfg!(target_endian = "little");
    if b[4] != 2 || b[5] != if little { 1 } else { 2 } {
        return Err(LibraryProblem::WrongClass);
    }
    let u16_at =
        |o: usize| if little { u16::from_le_bytes([b[o], b[o + 1]]) } else { u16::from_be_bytes([b[o], b[o + 1]]) };
    let u64_at = |o: usize| {
        let a: [u8; 8] = b[o..o + 8].try_into().unwrap_or([0; 8]);
        if little { u64::from_le_bytes(a) } else { u64::from_be_bytes(a) }
    };
    if u16_at(16) != 3 {
        return Err(LibraryProblem::WrongType(u16_at(16)));
    }
    let machine = match std::env::consts::ARCH {
        "x86_64" => Some(62),
        "aarch64" => Some(183),
        "riscv64" => Some(243),
        "powerpc64" => Some(21),
        _ => None,
    };
    if let Some(m) = machine
        && u16_at(18) != m
    {
        return Err(LibraryProblem::WrongMachine { found: u16_at(18), arch: std::env::consts::ARCH, machine: m });
    }
    let truncated = |part: &str| LibraryProblem::Truncated { part: part.to_string(), len };
    let (phoff, phentsize, phnum) = (u64_at(32), u64::from(u16_at(54)), u64::from(u16_at(56)));
    let (shoff, shentsize, shnum) = (u64_at(40), u64::from(u16_at(58)), u64::from(u16_at(60)));
    if phoff.saturating_add(phentsize.saturating_mul(phnum)) > len {
        return Err(truncated("program header table"));
    }
    if shnum > 0 && shoff.saturating_add(shentsize.saturating_mul(shnum)) > len {
        return Err(truncated("section header table"));
    }
    for i in 0..phnum {
        let o = (phoff + i * phentsize) as usize;
        if o + 40 > b.len() {
            break; // Headers beyond the first 64 KiB: the section table check above still holds.
        }
        let (offset, filesz) = (u64_at(o + 8), u64_at(o + 32));
        if offset.saturating_add(filesz) > len {
            return Err(truncated(&format!("segment {i}")));
        }
    }
    Ok(())
}

/// Reads a NUL-terminated UTF-8 string field.
///
/// # Safety
/// `p` is null or points to a NUL-terminated string that lives as long as the library.
unsafe fn c_string(p: *const c_char, field: &'static str) -> Result<String, DescriptorProblem> {
    if p.is_null() {
        return Err(DescriptorProblem::NullString(field));
    }
    // SAFETY: non-null, and the caller promises NUL termination.
    let s = unsafe { CStr::from_ptr(p) };
    s.to_str().map(str::to_string).map_err(|_| DescriptorProblem::NotUtf8(field))
}

/// The alphas (deg) and air speeds (m/s) a plugin is probed at before it is accepted.
pub fn probe_grid() -> impl Iterator<Item = (f64, f64)> {
    let alphas = (-36..=36).map(|i| f64::from(i) * 5.0);
    alphas.flat_map(|a| [5.0, 15.0, 25.0, 35.0, 45.0].into_iter().map(move |v| (a, v)))
}

/// Loads, checks and probes a plugin library.
pub fn load(path: &Path) -> Result<PluginModel, PluginError> {
    let bad = |problem: DescriptorProblem| PluginError::Descriptor { path: path.to_path_buf(), problem };
    let lib = library(path)?;
    // SAFETY: the symbol's type is the ABI's: a C function with no arguments returning a pointer.
    let entry: libloading::Symbol<'static, unsafe extern "C" fn() -> *const JavelinModelV1> =
        unsafe { lib.get(SYMBOL.as_bytes()) }.map_err(|_| PluginError::MissingSymbol { path: path.to_path_buf() })?;
    // SAFETY: calling the plugin's entry point is the ABI's contract; it returns a pointer to static data.
    let desc = unsafe { entry() };
    if desc.is_null() {
        return Err(bad(DescriptorProblem::NullDescriptor));
    }
    // The version is read alone first: a later ABI may lay out the rest differently.
    // SAFETY: `desc` is non-null and every version of the ABI starts with a u32 version.
    let version = unsafe { std::ptr::read(desc.cast::<u32>()) };
    if version != ABI_VERSION {
        return Err(bad(DescriptorProblem::Version(version)));
    }
    // SAFETY: version 1 guarantees the whole JavelinModelV1 layout behind the pointer, static for the
    // lifetime of the library, which is never unloaded.
    let d: &'static JavelinModelV1 = unsafe { &*desc };
    // SAFETY: the ABI says these are NUL-terminated static strings (or null, which c_string refuses).
    let name = unsafe { c_string(d.name, "name") }.map_err(bad)?;
    // SAFETY: as above.
    let maker = unsafe { c_string(d.maker, "maker") }.map_err(bad)?;
    let func = d.coefficients.ok_or_else(|| bad(DescriptorProblem::NullFunction))?;
    let javelin = Javelin {
        name,
        maker,
        rules: String::new(),
        rule_set: None,
        mass_kg: d.mass_kg,
        length_m: d.length_m,
        diameter_m: d.diameter_m,
        cg_from_tip_m: d.cg_from_tip_m,
        pitch_inertia_kgm2: d.pitch_inertia_kgm2,
    };
    let reference = AeroReference {
        reference_area_m2: d.reference_area_m2,
        reference_length_m: d.reference_length_m,
        moment_reference_from_tip_m: d.moment_reference_from_tip_m,
        pitch_damping_cmq: d.pitch_damping_cmq,
    };
    let problems: Vec<FieldProblem> =
        javelin.problems().into_iter().chain(reference.problems(javelin.length_m)).collect();
    if !problems.is_empty() {
        return Err(bad(DescriptorProblem::Fields(problems)));
    }
    let bounds = javelin.coefficient_bounds(&reference);
    let mut model = PluginModel {
        bounds,
        javelin,
        reference,
        func,
        from: ModelSource::Plugin { path: path.to_path_buf() },
        abi_version: version,
        probed_points: 0,
    };
    for (alpha_deg, v) in probe_grid() {
        model.coefficients(alpha_deg.to_radians(), v).map_err(|e| bad(DescriptorProblem::Probe(e)))?;
        model.probed_points += 1;
    }
    Ok(model)
}

impl AeroModel for PluginModel {
    fn javelin(&self) -> &Javelin {
        &self.javelin
    }

    fn reference(&self) -> &AeroReference {
        &self.reference
    }

    fn coefficients(&self, alpha_rad: f64, airspeed_mps: f64) -> Result<Lookup, AeroError> {
        let mut out = JavelinCoefficients { cl: f64::NAN, cd: f64::NAN, cm: f64::NAN };
        // SAFETY: `func` came from a version-1 descriptor of a library that is never unloaded; the ABI
        // requires it to be thread-safe and to write only `*out`, which is a valid, exclusive pointer.
        let rc = unsafe { (self.func)(alpha_rad, airspeed_mps, &mut out) };
        let fail = |kind: AeroKind| AeroError {
            model: self.javelin.name.clone(),
            alpha_deg: alpha_rad.to_degrees(),
            airspeed_mps,
            kind: Box::new(kind),
        };
        if rc != 0 {
            return Err(fail(AeroKind::PluginCode { plugin: self.from.to_string(), code: rc }));
        }
        let c = Coefficients { cl: out.cl, cd: out.cd, cm: out.cm };
        if let Some(problem) = c.problem(&self.bounds) {
            return Err(fail(AeroKind::PluginAnswer { plugin: self.from.to_string(), problem }));
        }
        Ok(Lookup { coefficients: c, clamped_alpha: false })
    }

    fn source(&self) -> &ModelSource {
        &self.from
    }

    fn kind(&self) -> &'static str {
        "plugin"
    }

    fn notes(&self) -> Vec<String> {
        vec![format!(
            "ABI version {}, coefficients probed at {} (alpha, speed) points: all finite",
            self.abi_version, self.probed_points
        )]
    }
}

/// The plugin side's helper for [`export_javelin_model!`](crate::export_javelin_model): calls a Rust
/// coefficient function, catching panics and refusing a null `out`.
///
/// # Safety
/// `out` is null or valid for one write of [`JavelinCoefficients`].
pub unsafe fn call_guarded(
    alpha_rad: f64,
    airspeed_mps: f64,
    out: *mut JavelinCoefficients,
    f: fn(f64, f64) -> Result<Coefficients, i32>,
) -> i32 {
    if out.is_null() {
        return -2;
    }
    match std::panic::catch_unwind(|| f(alpha_rad, airspeed_mps)) {
        Ok(Ok(c)) => {
            // SAFETY: non-null, and the caller promises it is valid for a write.
            unsafe { out.write(JavelinCoefficients { cl: c.cl, cd: c.cd, cm: c.cm }) };
            0
        }
        Ok(Err(code)) if code != 0 => code,
        Ok(Err(_)) => -1,
        Err(_) => -99,
    }
}

/// Exports a Rust javelin model through the C ABI, version 1. The coefficient function has the type
/// `fn(alpha_rad: f64, airspeed_mps: f64) -> Result<Coefficients, i32>`; a panic in it returns -99
/// to the host instead of unwinding across the boundary.
///
/// ```ignore
/// javelin::export_javelin_model! {
///     name: "Prototype X", maker: "ACME",
///     mass_kg: 0.8, length_m: 2.7, diameter_m: 0.029, cg_from_tip_m: 1.0, pitch_inertia_kgm2: 0.42,
///     reference_area_m2: 0.0783, reference_length_m: 2.7, moment_reference_from_tip_m: 1.0,
///     pitch_damping_cmq: -0.15,
///     coefficients: my_coefficients,
/// }
/// ```
#[macro_export]
macro_rules! export_javelin_model {
    (
        name: $name:literal, maker: $maker:literal,
        mass_kg: $mass:expr, length_m: $len:expr, diameter_m: $dia:expr, cg_from_tip_m: $cg:expr,
        pitch_inertia_kgm2: $iy:expr, reference_area_m2: $s:expr, reference_length_m: $l:expr,
        moment_reference_from_tip_m: $xref:expr, pitch_damping_cmq: $cmq:expr,
        coefficients: $f:path $(,)?
    ) => {
        unsafe extern "C" fn __javelin_plugin_coefficients(
            alpha_rad: f64,
            airspeed_mps: f64,
            out: *mut $crate::plugin::JavelinCoefficients,
        ) -> i32 {
            // SAFETY: the host passes a pointer valid for one write, or null (which is refused).
            unsafe { $crate::plugin::call_guarded(alpha_rad, airspeed_mps, out, $f) }
        }

        static __JAVELIN_PLUGIN_MODEL: $crate::plugin::JavelinModelV1 = $crate::plugin::JavelinModelV1 {
            abi_version: $crate::plugin::ABI_VERSION,
            name: concat!($name, "\0").as_ptr().cast(),
            maker: concat!($maker, "\0").as_ptr().cast(),
            mass_kg: $mass,
            length_m: $len,
            diameter_m: $dia,
            cg_from_tip_m: $cg,
            pitch_inertia_kgm2: $iy,
            reference_area_m2: $s,
            reference_length_m: $l,
            moment_reference_from_tip_m: $xref,
            pitch_damping_cmq: $cmq,
            coefficients: Some(__javelin_plugin_coefficients),
        };

        /// The plugin's entry point (C ABI version 1).
        #[unsafe(no_mangle)]
        pub extern "C" fn javelin_model_v1() -> *const $crate::plugin::JavelinModelV1 {
            &__JAVELIN_PLUGIN_MODEL
        }
    };
}
