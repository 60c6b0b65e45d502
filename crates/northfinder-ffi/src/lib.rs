//! # northfinder-ffi
//!
//! The streaming north finder of `northfinder-core` ([`NorthFinder`]) behind a C ABI, built as a
//! `no_std`, allocation-free static library: the shape in which an instrument's firmware would
//! link it. The header `include/northfinder.h` is generated from this crate by cbindgen (in
//! `build.rs`) and committed; `run-c-test.sh` builds the library, checks the header and the
//! library's symbols, and runs a C program on the shared test vectors.
//!
//! ## The API
//!
//! The caller owns the memory: an `nf_finder` is a fixed-size, suitably aligned block of
//! [`NF_FINDER_SIZE`] bytes (declare it `static`; zero-initialised storage reads as "not set up").
//! `nf_finder_init` sets it up from an `nf_setup` (site, geometry, tilt limit, method),
//! `nf_push` feeds one sample (time, encoder angle, gyro rate, accelerometer reading, all SI),
//! `nf_estimate` gives the answer over the whole revolutions so far, and `nf_finish` closes the
//! record and gives the final one (what a batch solve of the same samples gives). Every call
//! returns an `nf_status`; `nf_status_message` names it, and `nf_last_error` tells which sample
//! (0-based) and which value a refusal concerns. A finder that refused a sample (or its setup)
//! keeps returning that refusal until it is set up again: the core's state after an error is
//! unspecified, so it is never used again.
//!
//! ## Why a workspace of its own
//!
//! A `no_std` static library has no unwinder: it must be built with `panic = "abort"` (and a
//! panic must never unwind across the C ABI anyway). Profiles belong to a workspace, and the main
//! workspace's tests need unwinding, so this crate is excluded from it and is a workspace of its
//! own with `panic = "abort"` in both its dev and release profiles, its own `Cargo.lock` and its
//! own `target/`. It depends on `northfinder-core` by path, so it always builds the core as it is
//! in the tree.
//!
//! ## Panics, memory, unsafety
//!
//! - The core returns every refusal as an error; no panic is reachable from the API. The panic
//!   handler that a `no_std` library must still provide calls the C library's `abort()` (which
//!   hosted and embedded C libraries such as newlib and picolibc provide); nothing unwinds.
//! - Nothing allocates: the state lives in the caller's `nf_finder`, the solution in the caller's
//!   `nf_solution`, messages are static strings. `run-c-test.sh` checks with `nm` that the library
//!   needs no `malloc`, `free` or `__rust_alloc`.
//! - The `unsafe` is the C ABI's: turning the caller's pointers into references after checking
//!   them for NULL (and the finder's for alignment and the set-up mark), writing the caller's
//!   out-parameters, and calling `abort()`. Each block says why it is sound.
//! - Not thread-safe: one finder must not be used by two threads (or an interrupt and the main
//!   loop) at once. Distinct finders are independent.
#![cfg_attr(not(test), no_std)]
#![deny(unsafe_op_in_unsafe_fn)]
#![warn(missing_docs, clippy::undocumented_unsafe_blocks)]

use core::ffi::c_char;
use core::mem::{align_of, size_of};
use core::ptr;

use northfinder_core::sensor::MAGIC_SKEW;
use northfinder_core::solve::DEFAULT_MAX_TILT;
use northfinder_core::{
    Config, Error, Geometry, NorthFinder, Reference, Sample, SensorAxis, Site, Solution,
};

mod status;

pub use status::nf_status;
use status::nf_status::*;

/// The size of an `nf_finder` in bytes: room for the north finder's whole state (its size is
/// checked against it when the library is compiled, for every target).
pub const NF_FINDER_SIZE: usize = 20480;

/// The paper's sensor skew from the spin axis, arccos(1/sqrt(3)) = 54.7356 degrees, in rad.
pub const NF_MAGIC_SKEW_RAD: f64 = 0.9553166181245093;

/// The default tilt limit, 30 degrees, in rad: larger pitch or roll is refused.
pub const NF_DEFAULT_MAX_TILT_RAD: f64 = 0.5235987755982988;

/// `nf_error.sample_index` of a refusal that concerns no sample.
const NO_SAMPLE: i64 = -1;

/// Storage for one north finder. Opaque: allocate it (statically, on the stack or inside your
/// own structures), pass its address, and never read or write its bytes. Storage that is zero
/// (a `static`, or `memset` to 0) is refused with `NF_ERR_NOT_INITIALIZED` until `nf_finder_init`
/// sets it up; storage that is neither zero nor set up must not be passed.
#[allow(non_camel_case_types)]
#[repr(C)]
pub union nf_finder {
    /// The state, opaque.
    opaque_bytes: [u8; NF_FINDER_SIZE],
    /// Aligns the storage for the state's 64-bit integers.
    align_u64: u64,
    /// Aligns the storage for the state's doubles.
    align_f64: f64,
}

/// The lock-in method.
#[allow(non_camel_case_types)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(i32)]
pub enum nf_method {
    /// The paper's square-wave lock-in references, switched at the encoder's multiples of 90 deg.
    NF_METHOD_PAPER = 0,
    /// Sine and cosine references: at the Cramer-Rao bound on white noise, deaf to harmonics.
    NF_METHOD_SINE = 1,
    /// Sine references with the encoder-measured cos(skew)*spin rate removed from the gyro
    /// first: also deaf to the platform's rate ripple (relies on the encoder).
    NF_METHOD_OPTIMAL = 2,
}

/// What a north finder is set up with. SI units throughout. `nf_setup_default()` gives the
/// paper's instrument (both sensors at `NF_MAGIC_SKEW_RAD`, no offsets, the default tilt limit,
/// `NF_METHOD_PAPER`) at latitude 0 and height 0: set the site and adjust the rest.
#[allow(non_camel_case_types)]
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C)]
pub struct nf_setup {
    /// Geodetic latitude, rad, north positive; |latitude| <= 89 degrees.
    pub latitude_rad: f64,
    /// Height above the WGS84 ellipsoid, m, in [-1000, 20000].
    pub height_m: f64,
    /// The gyro's sensitive axis: skew from the spin axis, rad, in (0, pi/2].
    pub gyro_skew_rad: f64,
    /// The gyro's azimuth offset on the platform, rad (right-handed about the spin axis).
    pub gyro_azimuth_offset_rad: f64,
    /// The accelerometer's sensitive axis: skew from the spin axis, rad, in (0, pi/2].
    pub accel_skew_rad: f64,
    /// The accelerometer's azimuth offset on the platform, rad.
    pub accel_azimuth_offset_rad: f64,
    /// The largest |pitch| and |roll| accepted, rad, in (0, pi/2).
    pub max_tilt_rad: f64,
    /// The lock-in method: one of the `NF_METHOD_*` values (an `nf_method`).
    pub method: i32,
}

/// A north finder's answer. Angles in rad, rates in rad/s, accelerations in m/s^2.
#[allow(non_camel_case_types)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C)]
pub struct nf_solution {
    /// Azimuth: clockwise seen from above, from true north to the body's forward axis, [0, 2pi).
    pub azimuth_rad: f64,
    /// Pitch, nose up positive.
    pub pitch_rad: f64,
    /// Roll, right side down positive.
    pub roll_rad: f64,
    /// The gyro's constant drift.
    pub gyro_drift_rad_s: f64,
    /// The accelerometer's constant bias.
    pub accel_bias_m_s2: f64,
    /// 1-sigma uncertainty of the azimuth, estimated from the record itself.
    pub azimuth_sigma_rad: f64,
    /// 1-sigma uncertainty of the pitch.
    pub pitch_sigma_rad: f64,
    /// 1-sigma uncertainty of the roll.
    pub roll_sigma_rad: f64,
    /// The horizontal Earth rate the gyro saw over the one the latitude implies: far from 1 means
    /// a wrong latitude, gyro scale, skew or units (the heading is then suspect).
    pub earth_rate_ratio: f64,
    /// The platform's mean rate over the revolutions used (signed: the spin's direction).
    pub mean_rate_rad_s: f64,
    /// The time of the first sample used, s.
    pub start_time_s: f64,
    /// Samples whose arcs lie in the revolutions used.
    pub samples_used: u64,
    /// 0-based index of the first sample used: where the platform's rate was found steady.
    pub first_sample: u64,
    /// Whole revolutions used.
    pub revolutions: u32,
    /// The lock-ins' window: 0 rectangular, 1 tapered at both ends (chosen from the record where
    /// a vehicle's sway or vibration leaks through the rectangular one).
    pub tapered: u32,
    /// The gyro's sigma over what its white noise alone would give: far above 1 (beyond 3, the
    /// toolkit's warning) when a vehicle's motion reaches the heading; NaN where not measured.
    pub base_motion_ratio: f64,
}

/// Why a finder stopped: its refused setup, sample or record.
#[allow(non_camel_case_types)]
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C)]
pub struct nf_error {
    /// The refusal, `NF_OK` while there is none.
    pub status: nf_status,
    /// The 0-based index of the sample refused, -1 if the refusal concerns no sample.
    pub sample_index: i64,
    /// The value the refusal concerns, SI, NaN when none: the encoder step (rad), the revolutions
    /// held, the time the rate was still changing (s), the pitch's or roll's sine, the Earth rate
    /// ratio, the latitude (rad), height (m), skew (rad), offset (rad), tilt limit (rad) or method.
    pub value: f64,
}

impl nf_error {
    const NONE: Self = Self {
        status: NF_OK,
        sample_index: NO_SAMPLE,
        value: f64::NAN,
    };

    fn of(error: &Error) -> Self {
        let (status, value) = status::of_error(error);
        Self {
            status,
            sample_index: error
                .index()
                .map_or(NO_SAMPLE, |i| i64::try_from(i).unwrap_or(i64::MAX)),
            value,
        }
    }

    fn setup(status: nf_status, value: f64) -> Self {
        Self {
            status,
            sample_index: NO_SAMPLE,
            value,
        }
    }
}

/// Marks storage that `nf_finder_init` set up ("NFINDER1").
const MAGIC: u64 = u64::from_le_bytes(*b"NFINDER1");

/// What lives in an `nf_finder`.
#[repr(C)]
struct State {
    /// [`MAGIC`] once set up. First, so that it can be read from storage not yet known to hold a
    /// `State`.
    magic: u64,
    /// What stopped the finder, [`nf_error::NONE`] while nothing has.
    error: nf_error,
    body: Body,
}

// The state's storage is fixed whatever the variant, and there is no heap to box into.
#[allow(clippy::large_enum_variant)]
enum Body {
    /// Taking samples.
    Running(NorthFinder),
    /// Refused its setup or a sample: `State::error` says why.
    Failed,
    /// Finished: the final answer (a refusal is also in `State::error`).
    Finished(Result<Solution, Error>),
}

const _: () = assert!(
    size_of::<State>() <= NF_FINDER_SIZE,
    "the north finder outgrew NF_FINDER_SIZE: raise it (a multiple of 8) and regenerate the header"
);
const _: () = assert!(align_of::<State>() <= align_of::<nf_finder>());
const _: () = assert!(size_of::<nf_finder>() == NF_FINDER_SIZE);
const _: () = assert!(NF_MAGIC_SKEW_RAD == MAGIC_SKEW);
const _: () = assert!(NF_DEFAULT_MAX_TILT_RAD == DEFAULT_MAX_TILT);

/// The state in `finder`, if it is storage that `nf_finder_init` set up.
///
/// # Safety
///
/// `finder` is NULL or points to `NF_FINDER_SIZE` readable bytes that are zero or were set up by
/// `nf_finder_init`.
unsafe fn state(finder: *const nf_finder) -> Result<*mut State, nf_status> {
    if finder.is_null() {
        return Err(NF_ERR_NULL_POINTER);
    }
    if !finder.is_aligned() {
        return Err(NF_ERR_MISALIGNED);
    }
    let state = finder.cast::<State>();
    // SAFETY: the storage is non-null, aligned for a `State` (whose alignment is at most the
    // storage's, checked at compile time) and at least as large; its first 8 bytes are
    // initialised (zero or written by `nf_finder_init`, the caller guarantees) and any bit
    // pattern is a valid u64. Only the `magic` field is read, through a raw place, without
    // claiming that the rest holds a `State` yet.
    let magic = unsafe { ptr::addr_of!((*state).magic).read() };
    if magic != MAGIC {
        return Err(NF_ERR_NOT_INITIALIZED);
    }
    Ok(state.cast_mut())
}

/// Writes `value` to a caller's out-parameter, which may be unaligned; NULL is refused.
///
/// # Safety
///
/// `out` is NULL or valid for writing a `T`.
unsafe fn put<T>(out: *mut T, value: T) -> Result<(), nf_status> {
    if out.is_null() {
        return Err(NF_ERR_NULL_POINTER);
    }
    // SAFETY: non-null and, by the caller's guarantee, writable; `write_unaligned` asks nothing of
    // its alignment, and `T` (plain `repr(C)` data here) has no destructor to skip.
    unsafe { out.write_unaligned(value) };
    Ok(())
}

fn status_of<T>(result: Result<T, nf_status>) -> nf_status {
    match result {
        Ok(_) => NF_OK,
        Err(status) => status,
    }
}

/// The core's configuration for a setup, or the refusal.
fn config(setup: &nf_setup) -> Result<Config, nf_error> {
    let reference = match setup.method {
        m if m == nf_method::NF_METHOD_PAPER as i32 => Reference::Square,
        m if m == nf_method::NF_METHOD_SINE as i32 || m == nf_method::NF_METHOD_OPTIMAL as i32 => {
            Reference::Sine
        }
        m => return Err(nf_error::setup(NF_ERR_BAD_METHOD, f64::from(m))),
    };
    for offset in [
        setup.gyro_azimuth_offset_rad,
        setup.accel_azimuth_offset_rad,
    ] {
        if !offset.is_finite() {
            return Err(nf_error::setup(NF_ERR_AZIMUTH_OFFSET_NOT_FINITE, offset));
        }
    }
    let tilt = setup.max_tilt_rad;
    if !(tilt > 0.0 && tilt < core::f64::consts::FRAC_PI_2) {
        return Err(nf_error::setup(NF_ERR_TILT_LIMIT_OUT_OF_RANGE, tilt));
    }
    let site = Site {
        latitude: setup.latitude_rad,
        height: setup.height_m,
    };
    let geometry = Geometry {
        gyro: SensorAxis {
            skew: setup.gyro_skew_rad,
            azimuth_offset: setup.gyro_azimuth_offset_rad,
        },
        accel: SensorAxis {
            skew: setup.accel_skew_rad,
            azimuth_offset: setup.accel_azimuth_offset_rad,
        },
    };
    // As the toolkit's own solver builds it for each method (northfinder-solve's `Setup::config`).
    let mut config = Config::new(site, geometry, reference).map_err(|e| nf_error::of(&e))?;
    config.problem.max_tilt = tilt;
    config.spin_removal = setup.method == nf_method::NF_METHOD_OPTIMAL as i32;
    Ok(config)
}

fn solution(s: &Solution) -> nf_solution {
    let d = &s.demodulation;
    nf_solution {
        azimuth_rad: s.attitude.azimuth,
        pitch_rad: s.attitude.pitch,
        roll_rad: s.attitude.roll,
        gyro_drift_rad_s: s.gyro_drift,
        accel_bias_m_s2: s.accel_bias,
        azimuth_sigma_rad: s.sigma.azimuth,
        pitch_sigma_rad: s.sigma.pitch,
        roll_sigma_rad: s.sigma.roll,
        earth_rate_ratio: s.earth_rate_ratio,
        mean_rate_rad_s: d.mean_rate,
        start_time_s: d.start_time,
        samples_used: d.samples_used as u64,
        first_sample: d.first_sample as u64,
        revolutions: d.revolutions,
        tapered: u32::from(d.window == northfinder_core::window::Window::Tapered),
        base_motion_ratio: d.base_motion_ratio().unwrap_or(f64::NAN),
    }
}

/// Reports a finished record's answer.
///
/// # Safety
///
/// As [`put`].
unsafe fn report(result: &Result<Solution, Error>, out: *mut nf_solution) -> nf_status {
    match result {
        // SAFETY: passed on from the caller.
        Ok(s) => status_of(unsafe { put(out, solution(s)) }),
        Err(e) => status::of_error(e).0,
    }
}

/// The paper's instrument at latitude 0 and height 0: both sensors at `NF_MAGIC_SKEW_RAD` with
/// no azimuth offset, the tilt limit `NF_DEFAULT_MAX_TILT_RAD`, `NF_METHOD_PAPER`.
#[no_mangle]
pub extern "C" fn nf_setup_default() -> nf_setup {
    nf_setup {
        latitude_rad: 0.0,
        height_m: 0.0,
        gyro_skew_rad: NF_MAGIC_SKEW_RAD,
        gyro_azimuth_offset_rad: 0.0,
        accel_skew_rad: NF_MAGIC_SKEW_RAD,
        accel_azimuth_offset_rad: 0.0,
        max_tilt_rad: NF_DEFAULT_MAX_TILT_RAD,
        method: nf_method::NF_METHOD_PAPER as i32,
    }
}

/// `sizeof(nf_finder)` as the library was built: compare it with the header's to catch a header
/// and a library that do not belong together.
#[no_mangle]
pub extern "C" fn nf_finder_size() -> usize {
    size_of::<nf_finder>()
}

/// The alignment an `nf_finder` needs, as the library was built.
#[no_mangle]
pub extern "C" fn nf_finder_align() -> usize {
    align_of::<nf_finder>()
}

/// The library's version, a static NUL-terminated string.
#[no_mangle]
pub extern "C" fn nf_version() -> *const c_char {
    concat!(env!("CARGO_PKG_VERSION"), "\0").as_ptr().cast()
}

/// The message of a status code: a static, NUL-terminated line of ASCII, never NULL (a code
/// that is no status gets "unknown status code").
#[no_mangle]
pub extern "C" fn nf_status_message(code: i32) -> *const c_char {
    nf_status::from_code(code).map_or(status::UNKNOWN.as_ptr(), nf_status::message_ptr)
}

/// Sets `finder` up for a new record with `setup` (copied: `setup` need not outlive the call).
/// Any earlier state is discarded. On a refusal (a bad method, site, skew, offset or tilt limit,
/// or a NULL `setup`) the finder is left refusing every call with the same status, which
/// `nf_last_error` details, until it is set up again.
///
/// # Safety
///
/// `finder` is NULL or points to writable storage of an `nf_finder` that nothing else uses during
/// the call (its previous contents do not matter); `setup` is NULL or points to a readable
/// `nf_setup`.
#[no_mangle]
pub unsafe extern "C" fn nf_finder_init(
    finder: *mut nf_finder,
    setup: *const nf_setup,
) -> nf_status {
    if finder.is_null() {
        return NF_ERR_NULL_POINTER;
    }
    if !finder.is_aligned() {
        return NF_ERR_MISALIGNED;
    }
    // SAFETY: `setup` is NULL or readable (the caller's guarantee); `read_unaligned` asks nothing
    // of its alignment and copies the plain data out, so the call keeps no reference to it.
    let setup = (!setup.is_null()).then(|| unsafe { setup.read_unaligned() });
    let (error, body) = match setup.as_ref().map(config) {
        None => (nf_error::setup(NF_ERR_NULL_POINTER, f64::NAN), Body::Failed),
        Some(Err(error)) => (error, Body::Failed),
        Some(Ok(config)) => (nf_error::NONE, Body::Running(NorthFinder::new(config))),
    };
    let status = error.status;
    // SAFETY: `finder` is non-null, aligned for a `State` (checked above; its alignment is at most
    // the storage's) and large enough (checked at compile time), and writable with nothing else
    // using it (the caller's guarantee). `ptr::write` does not read or drop the old contents,
    // which may be anything; a `State` owns no resources, so discarding one leaks nothing.
    unsafe {
        ptr::write(
            finder.cast::<State>(),
            State {
                magic: MAGIC,
                error,
                body,
            },
        )
    };
    status
}

/// Feeds one sample: its time (s), the encoder's platform angle (rad, wrapped to [0, 2pi) or
/// unwrapped), the gyro's rate reading (rad/s) and the accelerometer's reading (m/s^2), all at
/// the same instant. Samples must come in time order, the encoder turning one way.
///
/// On `NF_OK`, `*revolutions` (if `revolutions` is not NULL) is the number of whole steady
/// revolutions completed so far: an estimate is available once it is at least 1. A refused sample
/// stops the finder: every later call returns the same status, and `nf_last_error` gives the
/// sample's 0-based index. After `nf_finish`, pushing returns `NF_ERR_FINISHED`.
///
/// # Safety
///
/// `finder` is NULL or a finder as for `nf_finder_init` (zero or set up), used by nothing else
/// during the call; `revolutions` is NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn nf_push(
    finder: *mut nf_finder,
    time_s: f64,
    encoder_rad: f64,
    gyro_rad_s: f64,
    accel_m_s2: f64,
    revolutions: *mut u32,
) -> nf_status {
    // SAFETY: `finder` is NULL, zero or set up (the caller's guarantee).
    let state = match unsafe { state(finder) } {
        Ok(state) => state,
        Err(status) => return status,
    };
    // SAFETY: `state` found it set up: a whole, valid `State`, writable, and used by nothing else
    // during the call (the caller's guarantee).
    let state = unsafe { &mut *state };
    let finder = match &mut state.body {
        Body::Running(finder) => finder,
        Body::Failed => return state.error.status,
        Body::Finished(_) => return NF_ERR_FINISHED,
    };
    let sample = Sample {
        time: time_s,
        encoder: encoder_rad,
        gyro: gyro_rad_s,
        accel: accel_m_s2,
    };
    match finder.push(sample) {
        Ok(_) => {
            if !revolutions.is_null() {
                // SAFETY: non-null, so writable by the caller's guarantee.
                let _ = unsafe { put(revolutions, finder.revolutions()) };
            }
            NF_OK
        }
        Err(e) => {
            state.error = nf_error::of(&e);
            state.body = Body::Failed;
            state.error.status
        }
    }
}

/// The estimate over the whole steady revolutions so far, into `*out` (written only on `NF_OK`).
/// Before the first whole revolution it returns `NF_ERR_TOO_FEW_REVOLUTIONS`, which does not stop
/// the finder. After `nf_finish` it gives the final answer.
///
/// # Safety
///
/// `finder` is NULL or a finder as for `nf_push`; `out` is NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn nf_estimate(finder: *const nf_finder, out: *mut nf_solution) -> nf_status {
    // SAFETY: `finder` is NULL, zero or set up (the caller's guarantee).
    let state = match unsafe { state(finder) } {
        Ok(state) => state,
        Err(status) => return status,
    };
    // SAFETY: `state` found it set up: a whole, valid `State`, only read here.
    let state = unsafe { &*state };
    if out.is_null() {
        return NF_ERR_NULL_POINTER;
    }
    match &state.body {
        Body::Running(finder) => match finder.estimate() {
            // SAFETY: `out` is non-null, so writable by the caller's guarantee.
            Ok(s) => status_of(unsafe { put(out, solution(&s)) }),
            Err(e) => status::of_error(&e).0,
        },
        Body::Failed => state.error.status,
        // SAFETY: as above.
        Body::Finished(result) => unsafe { report(result, out) },
    }
}

/// Closes the record and writes the final answer over all its whole steady revolutions (a
/// trailing part-revolution is left out) into `*out` (written only on `NF_OK`). The finder then
/// takes no more samples; calling `nf_finish` or `nf_estimate` again gives the same answer. A
/// refusal is also kept for `nf_last_error`.
///
/// # Safety
///
/// `finder` is NULL or a finder as for `nf_push`; `out` is NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn nf_finish(finder: *mut nf_finder, out: *mut nf_solution) -> nf_status {
    // SAFETY: `finder` is NULL, zero or set up (the caller's guarantee).
    let state = match unsafe { state(finder) } {
        Ok(state) => state,
        Err(status) => return status,
    };
    // SAFETY: as in `nf_push`.
    let state = unsafe { &mut *state };
    if out.is_null() {
        return NF_ERR_NULL_POINTER;
    }
    if matches!(state.body, Body::Running(_)) {
        if let Body::Running(finder) = core::mem::replace(&mut state.body, Body::Failed) {
            let result = finder.finish();
            if let Err(e) = &result {
                state.error = nf_error::of(e);
            }
            state.body = Body::Finished(result);
        }
    }
    match &state.body {
        // SAFETY: passed on from the caller.
        Body::Finished(result) => unsafe { report(result, out) },
        _ => state.error.status,
    }
}

/// What stopped the finder, into `*out`: its refused setup, sample or record, with the sample's
/// 0-based index and the value concerned; `status` is `NF_OK` while nothing has. Returns the
/// call's own status (`NF_OK` when `*out` was written).
///
/// # Safety
///
/// `finder` is NULL or a finder as for `nf_push`; `out` is NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn nf_last_error(finder: *const nf_finder, out: *mut nf_error) -> nf_status {
    // SAFETY: `finder` is NULL, zero or set up (the caller's guarantee).
    let state = match unsafe { state(finder) } {
        Ok(state) => state,
        Err(status) => return status,
    };
    // SAFETY: `state` found it set up: a whole, valid `State`, only read here.
    let state = unsafe { &*state };
    // SAFETY: passed on from the caller.
    status_of(unsafe { put(out, state.error) })
}

/// A `no_std` library must name its panic handler. None is reachable from the API (the core
/// returns every refusal as an error); were one reached, it must not unwind into C: abort.
#[cfg(not(test))]
#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    // SAFETY: C's `abort()` takes nothing and has no preconditions; it ends the program.
    unsafe { abort() }
}

#[cfg(not(test))]
extern "C" {
    /// The C library's `abort()` (C89 `<stdlib.h>`; newlib and picolibc have it too).
    fn abort() -> !;
}

/// The unwinder's personality routine, which nothing here ever needs: this library is built with
/// `panic = "abort"`, but the precompiled `core` and `compiler_builtins` it bundles were built for
/// unwinding and still name `rust_eh_personality` (rust-lang/rust#106864). Their members that do
/// are pulled into a C program's link when it uses one of the math functions that
/// `compiler_builtins` defines weakly (`fmod`, `sqrt`, `floor`, ...) and the library comes before
/// `-lm` on the command line; without this definition that link fails. Were it ever called, it
/// aborts. (A program that also links Rust's `std` gets its own: link one Rust library only.)
#[cfg(not(test))]
#[no_mangle]
extern "C" fn rust_eh_personality() -> ! {
    // SAFETY: as in the panic handler.
    unsafe { abort() }
}

#[cfg(test)]
mod tests;
