/*
 * northfinder: the streaming north finder of northfinder-core as a no_std, allocation-free
 * C static library (libnorthfinder_ffi.a). See crates/northfinder-ffi/README.md.
 *
 * Not thread-safe per finder; every call returns an nf_status (0 = NF_OK).
 */

#ifndef NORTHFINDER_H
#define NORTHFINDER_H

/* Generated from crates/northfinder-ffi by cbindgen (build.rs): do not edit by hand. */

#include <stddef.h>
#include <stdint.h>

/**
 * The size of an `nf_finder` in bytes: room for the north finder's whole state (its size is
 * checked against it when the library is compiled, for every target).
 */
#define NF_FINDER_SIZE 20480

/**
 * The paper's sensor skew from the spin axis, arccos(1/sqrt(3)) = 54.7356 degrees, in rad.
 */
#define NF_MAGIC_SKEW_RAD 0.9553166181245093

/**
 * The default tilt limit, 30 degrees, in rad: larger pitch or roll is refused.
 */
#define NF_DEFAULT_MAX_TILT_RAD 0.5235987755982988

/**
 * What a call did: `NF_OK`, or why it refused. Codes are stable; new ones are only ever added.
 *
 * 1-9 are misuse of the API, 10-19 a bad setup, 20-29 a bad sample, 30-39 a record that gives
 * no solution.
 */
enum nf_status
#if defined(__cplusplus) || __STDC_VERSION__ >= 202311L
  : int32_t
#endif // defined(__cplusplus) || __STDC_VERSION__ >= 202311L
 {
    /**
     * Success.
     */
    NF_OK = 0,
    /**
     * A pointer argument that must not be NULL was NULL.
     */
    NF_ERR_NULL_POINTER = 1,
    /**
     * The finder's storage is not aligned for an `nf_finder`.
     */
    NF_ERR_MISALIGNED = 2,
    /**
     * The finder was never set up by `nf_finder_init` (or its storage was overwritten).
     */
    NF_ERR_NOT_INITIALIZED = 3,
    /**
     * A sample was pushed after `nf_finish`: set the finder up again to start a new record.
     */
    NF_ERR_FINISHED = 4,
    /**
     * `nf_setup.method` is none of the `NF_METHOD_*` values.
     */
    NF_ERR_BAD_METHOD = 10,
    /**
     * The latitude is beyond +-89 degrees (or not a number).
     */
    NF_ERR_LATITUDE_OUT_OF_RANGE = 11,
    /**
     * The height is outside [-1000, 20000] m (or not a number).
     */
    NF_ERR_HEIGHT_OUT_OF_RANGE = 12,
    /**
     * A sensor's skew from the spin axis is outside (0, 90] degrees (or not a number).
     */
    NF_ERR_SKEW_OUT_OF_RANGE = 13,
    /**
     * A sensor's azimuth offset on the platform is not a finite number.
     */
    NF_ERR_AZIMUTH_OFFSET_NOT_FINITE = 14,
    /**
     * The tilt limit is outside (0, 90) degrees (or not a number).
     */
    NF_ERR_TILT_LIMIT_OUT_OF_RANGE = 15,
    /**
     * A sample's time is NaN or infinite.
     */
    NF_ERR_TIME_NOT_FINITE = 20,
    /**
     * A sample's encoder angle is NaN or infinite.
     */
    NF_ERR_ENCODER_NOT_FINITE = 21,
    /**
     * A sample's gyro reading is NaN or infinite.
     */
    NF_ERR_GYRO_NOT_FINITE = 22,
    /**
     * A sample's accelerometer reading is NaN or infinite.
     */
    NF_ERR_ACCEL_NOT_FINITE = 23,
    /**
     * A sample's time is not after the previous sample's.
     */
    NF_ERR_TIME_NOT_INCREASING = 24,
    /**
     * The encoder did not move since the previous sample.
     */
    NF_ERR_ENCODER_STALLED = 25,
    /**
     * The encoder turned against the direction of the record's first step.
     */
    NF_ERR_ENCODER_REVERSED = 26,
    /**
     * The encoder moved more than 45 degrees between two samples.
     */
    NF_ERR_ENCODER_STEP_TOO_LARGE = 27,
    /**
     * The record holds less than one whole revolution (so far).
     */
    NF_ERR_TOO_FEW_REVOLUTIONS = 30,
    /**
     * The platform's rate never settled: no steady part long enough for a solution.
     */
    NF_ERR_RATE_NOT_STEADY = 31,
    /**
     * The measured pitch is beyond the tilt limit, or the signal is not a tilt at all.
     */
    NF_ERR_PITCH_OUT_OF_RANGE = 32,
    /**
     * The measured roll is beyond the tilt limit, or the signal is not a tilt at all.
     */
    NF_ERR_ROLL_OUT_OF_RANGE = 33,
    /**
     * The gyro saw (almost) none of the Earth rate the latitude implies.
     */
    NF_ERR_NO_EARTH_RATE = 34,
    /**
     * A refusal of the core that this version of the C API has no code for.
     */
    NF_ERR_OTHER = 39,
};
#ifndef __cplusplus
#if __STDC_VERSION__ >= 202311L
typedef enum nf_status nf_status;
#else
typedef int32_t nf_status;
#endif // __STDC_VERSION__ >= 202311L
#endif // __cplusplus

/**
 * The lock-in method.
 */
enum nf_method
#if defined(__cplusplus) || __STDC_VERSION__ >= 202311L
  : int32_t
#endif // defined(__cplusplus) || __STDC_VERSION__ >= 202311L
 {
    /**
     * The paper's square-wave lock-in references, switched at the encoder's multiples of 90 deg.
     */
    NF_METHOD_PAPER = 0,
    /**
     * Sine and cosine references: at the Cramer-Rao bound on white noise, deaf to harmonics.
     */
    NF_METHOD_SINE = 1,
    /**
     * Sine references with the encoder-measured cos(skew)*spin rate removed from the gyro
     * first: also deaf to the platform's rate ripple (relies on the encoder).
     */
    NF_METHOD_OPTIMAL = 2,
};
#ifndef __cplusplus
#if __STDC_VERSION__ >= 202311L
typedef enum nf_method nf_method;
#else
typedef int32_t nf_method;
#endif // __STDC_VERSION__ >= 202311L
#endif // __cplusplus

/**
 * What a north finder is set up with. SI units throughout. `nf_setup_default()` gives the
 * paper's instrument (both sensors at `NF_MAGIC_SKEW_RAD`, no offsets, the default tilt limit,
 * `NF_METHOD_PAPER`) at latitude 0 and height 0: set the site and adjust the rest.
 */
typedef struct nf_setup {
    /**
     * Geodetic latitude, rad, north positive; |latitude| <= 89 degrees.
     */
    double latitude_rad;
    /**
     * Height above the WGS84 ellipsoid, m, in [-1000, 20000].
     */
    double height_m;
    /**
     * The gyro's sensitive axis: skew from the spin axis, rad, in (0, pi/2].
     */
    double gyro_skew_rad;
    /**
     * The gyro's azimuth offset on the platform, rad (right-handed about the spin axis).
     */
    double gyro_azimuth_offset_rad;
    /**
     * The accelerometer's sensitive axis: skew from the spin axis, rad, in (0, pi/2].
     */
    double accel_skew_rad;
    /**
     * The accelerometer's azimuth offset on the platform, rad.
     */
    double accel_azimuth_offset_rad;
    /**
     * The largest |pitch| and |roll| accepted, rad, in (0, pi/2).
     */
    double max_tilt_rad;
    /**
     * The lock-in method: one of the `NF_METHOD_*` values (an `nf_method`).
     */
    int32_t method;
} nf_setup;

/**
 * Storage for one north finder. Opaque: allocate it (statically, on the stack or inside your
 * own structures), pass its address, and never read or write its bytes. Storage that is zero
 * (a `static`, or `memset` to 0) is refused with `NF_ERR_NOT_INITIALIZED` until `nf_finder_init`
 * sets it up; storage that is neither zero nor set up must not be passed.
 */
typedef union nf_finder {
    /**
     * The state, opaque.
     */
    uint8_t opaque_bytes[NF_FINDER_SIZE];
    /**
     * Aligns the storage for the state's 64-bit integers.
     */
    uint64_t align_u64;
    /**
     * Aligns the storage for the state's doubles.
     */
    double align_f64;
} nf_finder;

/**
 * A north finder's answer. Angles in rad, rates in rad/s, accelerations in m/s^2.
 */
typedef struct nf_solution {
    /**
     * Azimuth: clockwise seen from above, from true north to the body's forward axis, [0, 2pi).
     */
    double azimuth_rad;
    /**
     * Pitch, nose up positive.
     */
    double pitch_rad;
    /**
     * Roll, right side down positive.
     */
    double roll_rad;
    /**
     * The gyro's constant drift.
     */
    double gyro_drift_rad_s;
    /**
     * The accelerometer's constant bias.
     */
    double accel_bias_m_s2;
    /**
     * 1-sigma uncertainty of the azimuth, estimated from the record itself.
     */
    double azimuth_sigma_rad;
    /**
     * 1-sigma uncertainty of the pitch.
     */
    double pitch_sigma_rad;
    /**
     * 1-sigma uncertainty of the roll.
     */
    double roll_sigma_rad;
    /**
     * The horizontal Earth rate the gyro saw over the one the latitude implies: far from 1 means
     * a wrong latitude, gyro scale, skew or units (the heading is then suspect).
     */
    double earth_rate_ratio;
    /**
     * The platform's mean rate over the revolutions used (signed: the spin's direction).
     */
    double mean_rate_rad_s;
    /**
     * The time of the first sample used, s.
     */
    double start_time_s;
    /**
     * Samples whose arcs lie in the revolutions used.
     */
    uint64_t samples_used;
    /**
     * 0-based index of the first sample used: where the platform's rate was found steady.
     */
    uint64_t first_sample;
    /**
     * Whole revolutions used.
     */
    uint32_t revolutions;
    /**
     * The lock-ins' window: 0 rectangular, 1 tapered at both ends (chosen from the record where
     * a vehicle's sway or vibration leaks through the rectangular one).
     */
    uint32_t tapered;
    /**
     * The gyro's sigma over what its white noise alone would give: far above 1 (beyond 3, the
     * toolkit's warning) when a vehicle's motion reaches the heading; NaN where not measured.
     */
    double base_motion_ratio;
} nf_solution;

/**
 * Why a finder stopped: its refused setup, sample or record.
 */
typedef struct nf_error {
    /**
     * The refusal, `NF_OK` while there is none.
     */
    nf_status status;
    /**
     * The 0-based index of the sample refused, -1 if the refusal concerns no sample.
     */
    int64_t sample_index;
    /**
     * The value the refusal concerns, SI, NaN when none: the encoder step (rad), the revolutions
     * held, the time the rate was still changing (s), the pitch's or roll's sine, the Earth rate
     * ratio, the latitude (rad), height (m), skew (rad), offset (rad), tilt limit (rad) or method.
     */
    double value;
} nf_error;

#ifdef __cplusplus
extern "C" {
#endif // __cplusplus

/**
 * The paper's instrument at latitude 0 and height 0: both sensors at `NF_MAGIC_SKEW_RAD` with
 * no azimuth offset, the tilt limit `NF_DEFAULT_MAX_TILT_RAD`, `NF_METHOD_PAPER`.
 */
struct nf_setup nf_setup_default(void);

/**
 * `sizeof(nf_finder)` as the library was built: compare it with the header's to catch a header
 * and a library that do not belong together.
 */
size_t nf_finder_size(void);

/**
 * The alignment an `nf_finder` needs, as the library was built.
 */
size_t nf_finder_align(void);

/**
 * The library's version, a static NUL-terminated string.
 */
const char *nf_version(void);

/**
 * The message of a status code: a static, NUL-terminated line of ASCII, never NULL (a code
 * that is no status gets "unknown status code").
 */
const char *nf_status_message(int32_t code);

/**
 * Sets `finder` up for a new record with `setup` (copied: `setup` need not outlive the call).
 * Any earlier state is discarded. On a refusal (a bad method, site, skew, offset or tilt limit,
 * or a NULL `setup`) the finder is left refusing every call with the same status, which
 * `nf_last_error` details, until it is set up again.
 *
 * # Safety
 *
 * `finder` is NULL or points to writable storage of an `nf_finder` that nothing else uses during
 * the call (its previous contents do not matter); `setup` is NULL or points to a readable
 * `nf_setup`.
 */
nf_status nf_finder_init(union nf_finder *finder, const struct nf_setup *setup);

/**
 * Feeds one sample: its time (s), the encoder's platform angle (rad, wrapped to [0, 2pi) or
 * unwrapped), the gyro's rate reading (rad/s) and the accelerometer's reading (m/s^2), all at
 * the same instant. Samples must come in time order, the encoder turning one way.
 *
 * On `NF_OK`, `*revolutions` (if `revolutions` is not NULL) is the number of whole steady
 * revolutions completed so far: an estimate is available once it is at least 1. A refused sample
 * stops the finder: every later call returns the same status, and `nf_last_error` gives the
 * sample's 0-based index. After `nf_finish`, pushing returns `NF_ERR_FINISHED`.
 *
 * # Safety
 *
 * `finder` is NULL or a finder as for `nf_finder_init` (zero or set up), used by nothing else
 * during the call; `revolutions` is NULL or writable.
 */
nf_status nf_push(union nf_finder *finder,
                  double time_s,
                  double encoder_rad,
                  double gyro_rad_s,
                  double accel_m_s2,
                  uint32_t *revolutions);

/**
 * The estimate over the whole steady revolutions so far, into `*out` (written only on `NF_OK`).
 * Before the first whole revolution it returns `NF_ERR_TOO_FEW_REVOLUTIONS`, which does not stop
 * the finder. After `nf_finish` it gives the final answer.
 *
 * # Safety
 *
 * `finder` is NULL or a finder as for `nf_push`; `out` is NULL or writable.
 */
nf_status nf_estimate(const union nf_finder *finder, struct nf_solution *out);

/**
 * Closes the record and writes the final answer over all its whole steady revolutions (a
 * trailing part-revolution is left out) into `*out` (written only on `NF_OK`). The finder then
 * takes no more samples; calling `nf_finish` or `nf_estimate` again gives the same answer. A
 * refusal is also kept for `nf_last_error`.
 *
 * # Safety
 *
 * `finder` is NULL or a finder as for `nf_push`; `out` is NULL or writable.
 */
nf_status nf_finish(union nf_finder *finder, struct nf_solution *out);

/**
 * What stopped the finder, into `*out`: its refused setup, sample or record, with the sample's
 * 0-based index and the value concerned; `status` is `NF_OK` while nothing has. Returns the
 * call's own status (`NF_OK` when `*out` was written).
 *
 * # Safety
 *
 * `finder` is NULL or a finder as for `nf_push`; `out` is NULL or writable.
 */
nf_status nf_last_error(const union nf_finder *finder, struct nf_error *out);

#ifdef __cplusplus
}  // extern "C"
#endif  // __cplusplus

#endif  /* NORTHFINDER_H */
