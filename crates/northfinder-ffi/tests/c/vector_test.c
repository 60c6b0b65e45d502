/*
 * vector_test: feeds a shared vector record (a CSV of vectors/) to the north finder through its C API,
 * sample by sample, as firmware would, and checks the answer against the vector's.
 *
 *   vector_test --record FILE --latitude-deg PHI --height-m H --method paper|sine|optimal
 *               --azimuth-deg A --pitch-deg P --roll-deg R --revolutions N
 *               [--drift-deg-h D] [--bias-ug B]
 *               [--tol-azimuth-arcsec T] [--tol-tilt-arcsec T] [--tol-drift-deg-h T] [--tol-bias-ug T]
 *
 * Exit status: 0 when every quantity is within its tolerance, 1 on a mismatch, 2 on bad arguments,
 * an unreadable record or a refusal by the library. No heap: the finder is a static nf_finder.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "northfinder.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)
#define ARCSEC (DEG / 3600.0)
#define DEG_PER_HOUR (DEG / 3600.0)
#define MICRO_G 9.80665e-6

static const char HEADER[] = "time_s,encoder_rad,gyro_rad_s,accel_m_s2";

/* Zero-initialised, as every static is: nf_finder_init sets it up. */
static nf_finder finder;

static void usage(void) {
    fprintf(stderr,
            "usage: vector_test --record FILE --latitude-deg PHI --height-m H\n"
            "                   --method paper|sine|optimal --azimuth-deg A --pitch-deg P\n"
            "                   --roll-deg R --revolutions N [--drift-deg-h D] [--bias-ug B]\n"
            "                   [--tol-azimuth-arcsec T] [--tol-tilt-arcsec T]\n"
            "                   [--tol-drift-deg-h T] [--tol-bias-ug T]\n");
}

static int number(const char *text, double *out) {
    char *end;
    errno = 0;
    *out = strtod(text, &end);
    return end != text && *end == '\0' && errno == 0;
}

/* Strips a line's end (\n, \r\n). */
static void chomp(char *line) {
    size_t n = strlen(line);
    while (n > 0 && (line[n - 1] == '\n' || line[n - 1] == '\r')) {
        line[--n] = '\0';
    }
}

/* Parses "a,b,c,d" into four doubles; 0 if the row is not that. */
static int row(const char *line, double v[4]) {
    const char *p = line;
    int i;
    for (i = 0; i < 4; i++) {
        char *end;
        errno = 0;
        v[i] = strtod(p, &end);
        if (end == p || errno != 0) {
            return 0;
        }
        if (i < 3) {
            if (*end != ',') {
                return 0;
            }
            p = end + 1;
        } else if (*end != '\0') {
            return 0;
        }
    }
    return 1;
}

/* The azimuth difference wrapped to (-pi, pi]. */
static double wrap_pi(double a) {
    while (a > PI) {
        a -= 2.0 * PI;
    }
    while (a <= -PI) {
        a += 2.0 * PI;
    }
    return a;
}

static int failures = 0;

static void check(const char *what, double got, double want, double diff, double tol,
                  const char *unit, double scale, const char *diff_unit, double diff_scale) {
    int ok = fabs(diff) <= tol;
    printf("  %-11s %17.9f %-5s expected %17.9f  diff %+9.2e%s (tol %g%s)  %s\n", what,
           got / scale, unit, want / scale, diff / diff_scale, diff_unit, tol / diff_scale,
           diff_unit, ok ? "ok" : "MISMATCH");
    if (!ok) {
        failures++;
    }
}

static int refused(const char *what, nf_status status) {
    nf_error e;
    fprintf(stderr, "vector_test: %s: %s (status %d)", what, nf_status_message(status),
            (int)status);
    if (nf_last_error(&finder, &e) == NF_OK && e.status != NF_OK) {
        if (e.sample_index >= 0) {
            /* Record line = sample index + 2 (the header is line 1). */
            fprintf(stderr, " at sample %lld (line %lld)", (long long)e.sample_index,
                    (long long)e.sample_index + 2);
        }
        if (!isnan(e.value)) {
            fprintf(stderr, ", value %g", e.value);
        }
    }
    fprintf(stderr, "\n");
    return 2;
}

int main(int argc, char **argv) {
    const char *record = NULL, *method_name = NULL;
    double latitude_deg = NAN, height_m = NAN, azimuth_deg = NAN, pitch_deg = NAN, roll_deg = NAN;
    double drift_deg_h = NAN, bias_ug = NAN, revolutions_want = NAN;
    double tol_azimuth_arcsec = 0.001, tol_tilt_arcsec = 0.001;
    double tol_drift_deg_h = 1e-6, tol_bias_ug = 0.001;
    nf_setup setup;
    nf_solution sol;
    nf_status status;
    char line[512];
    FILE *file;
    unsigned long long samples = 0, lineno = 1;
    uint32_t revolutions = 0, reported = 0;
    int i;

    for (i = 1; i < argc; i++) {
        const char *key = argv[i];
        const char *value = i + 1 < argc ? argv[i + 1] : NULL;
        double *target = NULL;
        if (value == NULL) {
            usage();
            return 2;
        }
        if (strcmp(key, "--record") == 0) {
            record = value;
        } else if (strcmp(key, "--method") == 0) {
            method_name = value;
        } else if (strcmp(key, "--latitude-deg") == 0) {
            target = &latitude_deg;
        } else if (strcmp(key, "--height-m") == 0) {
            target = &height_m;
        } else if (strcmp(key, "--azimuth-deg") == 0) {
            target = &azimuth_deg;
        } else if (strcmp(key, "--pitch-deg") == 0) {
            target = &pitch_deg;
        } else if (strcmp(key, "--roll-deg") == 0) {
            target = &roll_deg;
        } else if (strcmp(key, "--drift-deg-h") == 0) {
            target = &drift_deg_h;
        } else if (strcmp(key, "--bias-ug") == 0) {
            target = &bias_ug;
        } else if (strcmp(key, "--revolutions") == 0) {
            target = &revolutions_want;
        } else if (strcmp(key, "--tol-azimuth-arcsec") == 0) {
            target = &tol_azimuth_arcsec;
        } else if (strcmp(key, "--tol-tilt-arcsec") == 0) {
            target = &tol_tilt_arcsec;
        } else if (strcmp(key, "--tol-drift-deg-h") == 0) {
            target = &tol_drift_deg_h;
        } else if (strcmp(key, "--tol-bias-ug") == 0) {
            target = &tol_bias_ug;
        } else {
            fprintf(stderr, "vector_test: unknown option %s\n", key);
            usage();
            return 2;
        }
        if (target != NULL && !number(value, target)) {
            fprintf(stderr, "vector_test: %s: `%s` is not a number\n", key, value);
            return 2;
        }
        i++;
    }
    if (record == NULL || method_name == NULL || isnan(latitude_deg) || isnan(height_m) ||
        isnan(azimuth_deg) || isnan(pitch_deg) || isnan(roll_deg) || isnan(revolutions_want)) {
        usage();
        return 2;
    }

    if (nf_finder_size() != sizeof(nf_finder)) {
        fprintf(stderr, "vector_test: the header's nf_finder is %lu bytes, the library's %lu\n",
                (unsigned long)sizeof(nf_finder), (unsigned long)nf_finder_size());
        return 2;
    }

    setup = nf_setup_default();
    setup.latitude_rad = latitude_deg * DEG;
    setup.height_m = height_m;
    if (strcmp(method_name, "paper") == 0) {
        setup.method = NF_METHOD_PAPER;
    } else if (strcmp(method_name, "sine") == 0) {
        setup.method = NF_METHOD_SINE;
    } else if (strcmp(method_name, "optimal") == 0) {
        setup.method = NF_METHOD_OPTIMAL;
    } else {
        fprintf(stderr, "vector_test: unknown method `%s`\n", method_name);
        return 2;
    }
    status = nf_finder_init(&finder, &setup);
    if (status != NF_OK) {
        return refused("setup", status);
    }

    file = fopen(record, "r");
    if (file == NULL) {
        fprintf(stderr, "vector_test: cannot open %s: %s\n", record, strerror(errno));
        return 2;
    }
    if (fgets(line, sizeof line, file) == NULL) {
        fprintf(stderr, "vector_test: %s is empty\n", record);
        fclose(file);
        return 2;
    }
    chomp(line);
    if (strcmp(line, HEADER) != 0) {
        fprintf(stderr, "vector_test: %s: header `%s`, expected `%s`\n", record, line, HEADER);
        fclose(file);
        return 2;
    }

    printf("vector_test: %s, method %s, latitude %g deg, height %g m (library %s, nf_finder %lu "
           "bytes)\n",
           record, method_name, latitude_deg, height_m, nf_version(),
           (unsigned long)sizeof(nf_finder));
    while (fgets(line, sizeof line, file) != NULL) {
        double v[4];
        lineno++;
        chomp(line);
        if (line[0] == '\0') {
            continue;
        }
        if (!row(line, v)) {
            fprintf(stderr, "vector_test: %s, line %llu: not four numbers: `%s`\n", record, lineno,
                    line);
            fclose(file);
            return 2;
        }
        status = nf_push(&finder, v[0], v[1], v[2], v[3], &revolutions);
        if (status != NF_OK) {
            fclose(file);
            return refused("push", status);
        }
        samples++;
        /* As the instrument spins: each whole revolution's estimate. */
        if (revolutions > reported) {
            nf_solution e;
            reported = revolutions;
            status = nf_estimate(&finder, &e);
            if (status != NF_OK) {
                fclose(file);
                return refused("estimate", status);
            }
            printf("  after revolution %lu (sample %llu): azimuth %.9f deg +- %.4f arcmin\n",
                   (unsigned long)revolutions, samples - 1, e.azimuth_rad / DEG,
                   e.azimuth_sigma_rad / (DEG / 60.0));
        }
    }
    fclose(file);

    status = nf_finish(&finder, &sol);
    if (status != NF_OK) {
        return refused("finish", status);
    }
    printf("  %llu samples pushed; %lu whole revolution(s) used: %llu samples from sample %llu "
           "(t = %.3f s)\n",
           samples, (unsigned long)sol.revolutions, (unsigned long long)sol.samples_used,
           (unsigned long long)sol.first_sample, sol.start_time_s);
    check("azimuth", sol.azimuth_rad, azimuth_deg * DEG,
          wrap_pi(sol.azimuth_rad - azimuth_deg * DEG), tol_azimuth_arcsec * ARCSEC, "deg", DEG,
          "\"", ARCSEC);
    check("pitch", sol.pitch_rad, pitch_deg * DEG, sol.pitch_rad - pitch_deg * DEG,
          tol_tilt_arcsec * ARCSEC, "deg", DEG, "\"", ARCSEC);
    check("roll", sol.roll_rad, roll_deg * DEG, sol.roll_rad - roll_deg * DEG,
          tol_tilt_arcsec * ARCSEC, "deg", DEG, "\"", ARCSEC);
    if (!isnan(drift_deg_h)) {
        check("gyro drift", sol.gyro_drift_rad_s, drift_deg_h * DEG_PER_HOUR,
              sol.gyro_drift_rad_s - drift_deg_h * DEG_PER_HOUR, tol_drift_deg_h * DEG_PER_HOUR,
              "deg/h", DEG_PER_HOUR, " deg/h", DEG_PER_HOUR);
    }
    if (!isnan(bias_ug)) {
        check("accel bias", sol.accel_bias_m_s2, bias_ug * MICRO_G,
              sol.accel_bias_m_s2 - bias_ug * MICRO_G, tol_bias_ug * MICRO_G, "ug", MICRO_G,
              " ug", MICRO_G);
    }
    printf("  sigma       azimuth %.4f arcmin, pitch %.4f arcsec, roll %.4f arcsec\n",
           sol.azimuth_sigma_rad / (DEG / 60.0), sol.pitch_sigma_rad / ARCSEC,
           sol.roll_sigma_rad / ARCSEC);
    printf("  spin        %.6f deg/s (mean); Earth rate %.6f x expected\n",
           sol.mean_rate_rad_s / DEG, sol.earth_rate_ratio);
    printf("  window      %s; base-motion ratio %.3f\n", sol.tapered ? "tapered" : "rectangular",
           sol.base_motion_ratio);
    /* The shared vectors are noise-free or white: a window is one or the other, and the ratio,
       where measured, is no vehicle's (a NaN compares false: it is let through). */
    if (sol.tapered > 1 || sol.base_motion_ratio > 3.0) {
        printf("  window %lu or base-motion ratio %g out of range  MISMATCH\n",
               (unsigned long)sol.tapered, sol.base_motion_ratio);
        failures++;
    }
    if ((double)sol.revolutions != revolutions_want) {
        printf("  revolutions %lu, expected %g  MISMATCH\n", (unsigned long)sol.revolutions,
               revolutions_want);
        failures++;
    }
    printf("  %s\n", failures == 0 ? "PASS" : "FAIL");
    return failures == 0 ? 0 : 1;
}
