/*
 * api_test: the C API's contract, from C: storage and header agree, NULL and never-set-up
 * finders are refused, bad setups and samples are refused with their status, sample index and
 * value, refusals stick, estimates wait for a whole revolution, and a finished record stays
 * finished. The records are made here: a platform spinning at 5 deg/s, sampled at 100 Hz.
 *
 * Prints one line per check and "N passed, N failed"; exits 1 if any failed.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "northfinder.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

static int passed = 0, failed = 0;

static void expect(int ok, const char *what) {
    printf("  %-4s %s\n", ok ? "ok" : "FAIL", what);
    if (ok) {
        passed++;
    } else {
        failed++;
    }
}

static void expect_status(nf_status got, nf_status want, const char *what) {
    char text[256];
    snprintf(text, sizeof text, "%s: %d (%s)", what, (int)got, nf_status_message(got));
    expect(got == want, text);
}

/* Sample k of a record spinning at 5 deg/s, 100 Hz, encoder wrapped to [0, 2pi). The readings
 * are plausible magnitudes, not a model: these checks do not solve. */
static void sample(unsigned k, double s[4]) {
    double alpha = fmod(k * 0.05 * DEG, 2.0 * PI);
    s[0] = k * 0.01;
    s[1] = alpha;
    s[2] = 5.0 * DEG * 0.57735 + 1e-5 * cos(alpha);
    s[3] = 5.66 + 0.01 * cos(alpha);
}

static nf_status push_range(nf_finder *f, unsigned from, unsigned to, uint32_t *revolutions) {
    unsigned k;
    for (k = from; k < to; k++) {
        double s[4];
        nf_status st;
        sample(k, s);
        st = nf_push(f, s[0], s[1], s[2], s[3], revolutions);
        if (st != NF_OK) {
            return st;
        }
    }
    return NF_OK;
}

/* Zero-initialised: never set up. */
static nf_finder never_set_up;
static nf_finder finder;

int main(void) {
    nf_setup setup = nf_setup_default();
    nf_setup bad;
    nf_solution sol;
    nf_error err;
    uint32_t revolutions = 12345;
    double s[4];
    int code, all_named = 1;

    printf("api_test: library %s, nf_finder %lu bytes, aligned to %lu\n", nf_version(),
           (unsigned long)nf_finder_size(), (unsigned long)nf_finder_align());
    expect(nf_finder_size() == sizeof(nf_finder), "nf_finder_size() == sizeof(nf_finder)");
    expect(sizeof(nf_finder) == NF_FINDER_SIZE, "sizeof(nf_finder) == NF_FINDER_SIZE");
    expect(nf_finder_align() <= sizeof(double), "alignment at most a double's");

    /* Messages: every code gets a static string, unknown ones a fixed text. */
    for (code = -2; code < 45; code++) {
        const char *m = nf_status_message(code);
        if (m == NULL || m[0] == '\0') {
            all_named = 0;
        }
    }
    expect(all_named, "nf_status_message never NULL or empty");
    expect(strcmp(nf_status_message(NF_OK), "success") == 0, "NF_OK is \"success\"");
    expect(strcmp(nf_status_message(9999), "unknown status code") == 0, "unknown code");

    /* NULL pointers and storage never set up. */
    expect_status(nf_finder_init(NULL, &setup), NF_ERR_NULL_POINTER, "init NULL finder");
    expect_status(nf_push(NULL, 0, 0, 0, 0, &revolutions), NF_ERR_NULL_POINTER, "push NULL");
    expect_status(nf_estimate(NULL, &sol), NF_ERR_NULL_POINTER, "estimate NULL");
    expect_status(nf_finish(NULL, &sol), NF_ERR_NULL_POINTER, "finish NULL");
    expect_status(nf_last_error(NULL, &err), NF_ERR_NULL_POINTER, "last_error NULL");
    expect_status(nf_push(&never_set_up, 0, 0, 0, 0, &revolutions), NF_ERR_NOT_INITIALIZED,
                  "push to a zero static");
    expect_status(nf_finish(&never_set_up, &sol), NF_ERR_NOT_INITIALIZED,
                  "finish a zero static");
    expect(revolutions == 12345, "a refused push leaves *revolutions alone");

    /* Bad setups: refused, and kept until set up again. */
    setup.latitude_rad = 30.0 * DEG;
    setup.height_m = 50.0;
    bad = setup;
    bad.method = 7;
    expect_status(nf_finder_init(&finder, &bad), NF_ERR_BAD_METHOD, "method 7");
    expect_status(nf_push(&finder, 0, 0, 0, 9.8, NULL), NF_ERR_BAD_METHOD,
                  "a finder with a bad setup keeps refusing");
    expect(nf_last_error(&finder, &err) == NF_OK && err.status == NF_ERR_BAD_METHOD &&
               err.sample_index == -1 && err.value == 7.0,
           "last_error: bad method, no sample, value 7");
    bad = setup;
    bad.latitude_rad = 90.0 * DEG;
    expect_status(nf_finder_init(&finder, &bad), NF_ERR_LATITUDE_OUT_OF_RANGE, "latitude 90");
    bad = setup;
    bad.height_m = NAN;
    expect_status(nf_finder_init(&finder, &bad), NF_ERR_HEIGHT_OUT_OF_RANGE, "height NaN");
    bad = setup;
    bad.gyro_skew_rad = 0.0;
    expect_status(nf_finder_init(&finder, &bad), NF_ERR_SKEW_OUT_OF_RANGE, "skew 0");
    bad = setup;
    bad.accel_azimuth_offset_rad = INFINITY;
    expect_status(nf_finder_init(&finder, &bad), NF_ERR_AZIMUTH_OFFSET_NOT_FINITE,
                  "offset infinite");
    bad = setup;
    bad.max_tilt_rad = -1.0;
    expect_status(nf_finder_init(&finder, &bad), NF_ERR_TILT_LIMIT_OUT_OF_RANGE,
                  "tilt limit -1");
    expect_status(nf_finder_init(&finder, NULL), NF_ERR_NULL_POINTER, "init NULL setup");

    /* A good setup; an estimate waits for a whole revolution (7200 samples here) and does not
     * stop the finder. */
    expect_status(nf_finder_init(&finder, &setup), NF_OK, "init");
    expect(nf_last_error(&finder, &err) == NF_OK && err.status == NF_OK, "no error after init");
    expect_status(nf_estimate(&finder, &sol), NF_ERR_TOO_FEW_REVOLUTIONS,
                  "estimate before any sample");
    expect_status(push_range(&finder, 0, 3600, &revolutions), NF_OK, "half a revolution");
    expect(revolutions == 0, "no whole revolution yet");
    expect_status(nf_estimate(&finder, &sol), NF_ERR_TOO_FEW_REVOLUTIONS,
                  "estimate after half a revolution");
    expect_status(nf_estimate(&finder, NULL), NF_ERR_NULL_POINTER, "estimate into NULL");

    /* A sample whose time does not increase: refused with its index, and the refusal sticks. */
    sample(3600, s);
    expect_status(nf_push(&finder, s[0] - 0.02, s[1], s[2], s[3], &revolutions),
                  NF_ERR_TIME_NOT_INCREASING, "time going back");
    expect(nf_last_error(&finder, &err) == NF_OK && err.status == NF_ERR_TIME_NOT_INCREASING &&
               err.sample_index == 3600,
           "last_error names sample 3600");
    expect_status(nf_push(&finder, s[0], s[1], s[2], s[3], &revolutions),
                  NF_ERR_TIME_NOT_INCREASING, "the next, good sample: still refused");
    expect_status(nf_finish(&finder, &sol), NF_ERR_TIME_NOT_INCREASING, "finish: the same");

    /* The other sample checks, each at sample 40 of a fresh record (the spin's direction is
     * known after 1 degree, 20 samples): a value replaced (field 0-3: time, encoder, gyro,
     * accel), or the encoder moved by `value` from sample 39's (field 4; 3.4 degrees back is
     * beyond the 2 degrees of noise a step back may be). */
    {
        struct {
            int field;
            double value;
            nf_status want;
            const char *what;
        } cases[] = {
            {0, NAN, NF_ERR_TIME_NOT_FINITE, "time NaN"},
            {1, INFINITY, NF_ERR_ENCODER_NOT_FINITE, "encoder infinite"},
            {2, NAN, NF_ERR_GYRO_NOT_FINITE, "gyro NaN"},
            {3, -INFINITY, NF_ERR_ACCEL_NOT_FINITE, "accel -infinite"},
            {4, -0.06, NF_ERR_ENCODER_REVERSED, "encoder backwards"},
            {4, 1.0, NF_ERR_ENCODER_STEP_TOO_LARGE, "encoder step of 57 deg"},
        };
        unsigned c;
        for (c = 0; c < sizeof cases / sizeof cases[0]; c++) {
            double previous[4];
            char what[128];
            nf_finder_init(&finder, &setup);
            push_range(&finder, 0, 40, NULL);
            sample(39, previous);
            sample(40, s);
            if (cases[c].field == 4) {
                s[1] = previous[1] + cases[c].value;
            } else {
                s[cases[c].field] = cases[c].value;
            }
            expect_status(nf_push(&finder, s[0], s[1], s[2], s[3], NULL), cases[c].want,
                          cases[c].what);
            snprintf(what, sizeof what, "%s: last_error names sample 40", cases[c].what);
            expect(nf_last_error(&finder, &err) == NF_OK && err.status == cases[c].want &&
                       err.sample_index == 40,
                   what);
        }
    }
    /* A repeated encoder reading is a coarse encoder's resolution; 1001 of them a stopped
     * platform. */
    nf_finder_init(&finder, &setup);
    push_range(&finder, 0, 40, NULL);
    sample(39, s);
    {
        int k, taken = 0;
        for (k = 1; k <= 1000; k++) {
            taken += nf_push(&finder, s[0] + 0.01 * k, s[1], s[2], s[3], NULL) == NF_OK;
        }
        expect(taken == 1000, "1000 repeated encoder readings taken");
    }
    expect_status(nf_push(&finder, s[0] + 10.01, s[1], s[2], s[3], NULL), NF_ERR_ENCODER_STALLED,
                  "encoder stalled for 1001 samples");

    /* A record too short: finish refuses it, with the revolutions it held, and stays finished. */
    nf_finder_init(&finder, &setup);
    expect_status(push_range(&finder, 0, 1800, NULL), NF_OK, "a quarter revolution");
    expect_status(nf_finish(&finder, NULL), NF_ERR_NULL_POINTER, "finish into NULL");
    expect_status(push_range(&finder, 1800, 1801, NULL), NF_OK,
                  "a NULL output did not finish the record");
    expect_status(nf_finish(&finder, &sol), NF_ERR_TOO_FEW_REVOLUTIONS, "finish: too short");
    expect(nf_last_error(&finder, &err) == NF_OK && err.status == NF_ERR_TOO_FEW_REVOLUTIONS &&
               err.sample_index == -1 && fabs(err.value - 0.25) < 0.01,
           "last_error: 0.25 revolutions");
    expect_status(nf_push(&finder, 100, 0, 0, 0, NULL), NF_ERR_FINISHED, "push after finish");
    expect_status(nf_finish(&finder, &sol), NF_ERR_TOO_FEW_REVOLUTIONS, "finish again: the same");

    printf("api_test: %d passed, %d failed\n", passed, failed);
    return failed == 0 ? 0 : 1;
}
