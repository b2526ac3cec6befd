/* Replays a spacearm run through the C ABI: creates the run's controller from its scenario,
 * feeds it the recorded state of every control sample, and compares its torques with the
 * recorded ones bit for bit.
 *
 *   replay SCENARIO.toml LABEL TIMESERIES.csv [--structs]
 *
 * With --structs the controller under test is built instead from parameter structs filled in
 * here, as flight code without a text parser builds it, in a static storage (no allocation):
 * Case 3's NFTSMC-WNN on the paper's planar robot, or spatial-case3's NFTSMC on the shipped
 * 7-joint satellite arm (satellite_7dof.h). The scenario's controller then only gives the
 * reference q_d, qdot_d, qddot_d at each sample (flight code computes its own).
 *
 * The run must record every sample (`spacearm run ... --set record.every=1`): the controller's
 * adaptive states advance at each one. The CSV's numbers are shortest round-trip decimals, so
 * strtod gives back the exact doubles. Exit status 0 when every torque is identical. */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "spacearm.h"
#include "satellite_7dof.h"

/* The paper's NFTSM surface (docs/SPEC.md §3): b1 = b2 = 1, g1 = 2, g2 = 5/3. */
static const SpacearmNftsm PAPER_SURFACE = {.b1 = 1.0, .b2 = 1.0, .g1 = 2.0, .g2 = 5.0 / 3.0};
static const SpacearmBoundary SIGN = {.kind = SPACEARM_BOUNDARY_SIGN, .phi = 0.0};

/* Room for the controller built from structs: a static, as on a flight computer. */
static SpacearmStorage storage;

/* Case 3's NFTSMC-WNN: the paper's robot with D0 = 0.8 D, Table 5's network, Tc = 1e-4 s. */
static SpacearmController *case3_nftsmc_wnn(void) {
    static SpacearmModel model;
    model.kind = SPACEARM_MODEL_PLANAR;
    model.kappa = 0.8;
    model.planar = (SpacearmPlanarChain){.n = 3,
                                         .masses = {40.0, 4.0, 3.0},
                                         .inertias = {16.67, 1.5, 1.5},
                                         .lengths = {1.0, 1.0, 1.0},
                                         .com_offsets = {0.0, 0.5, 0.5}};
    SpacearmNftsmcWnnParams params = {
        .n = 3,
        .surface = PAPER_SURFACE,
        .reaching = {.eps = 0.5, .boundary = SIGN},
        .wnn = {.levels = 3,
                .centres = {-1.0, 0.0, 1.0},
                .dilation = 2.0,
                .learning_rate = 0.01,
                .initial_weights = {0.1, 0.2, 0.5},
                .leakage = 0.0,
                .weight_min = -INFINITY,
                .weight_max = INFINITY,
                .n_hat_initial = {20.0, 20.0, 20.0},
                .n_learning_rate = 0.01,
                .n_leakage = 0.0,
                .n_hat_min = -INFINITY,
                .n_hat_max = INFINITY,
                .rho_min = -INFINITY,
                .freeze_when_saturated = 0},
        .torque_limit = {INFINITY, INFINITY, INFINITY},
    };
    return spacearm_controller_init_nftsmc_wnn(&storage, &params, &model, 1e-4);
}

/* spatial-case3's NFTSMC: the free-floating satellite arm with D0 = 0.8 D, the paper's gains,
 * Tc = 1e-3 s. */
static SpacearmController *spatial_case3_nftsmc(void) {
    static SpacearmModel model;
    model.kind = SPACEARM_MODEL_SPATIAL;
    model.kappa = 0.8;
    model.spatial = SATELLITE_7DOF;
    SpacearmNftsmcParams params = {
        .n = 7,
        .surface = PAPER_SURFACE,
        .reaching = {.eps = 0.5, .boundary = SIGN},
        .bound = {.a0 = 1.0, .a1 = 2.2, .a2 = 2.8},
    };
    for (size_t i = 0; i < 7; i++) {
        params.reaching.n_gain[i] = 20.0;
        params.torque_limit[i] = INFINITY;
    }
    return spacearm_controller_init_nftsmc(&storage, &params, &model, 1e-3);
}

static char *read_file(const char *path) {
    FILE *f = fopen(path, "rb");
    if (!f) {
        fprintf(stderr, "replay: cannot open %s: %s\n", path, strerror(errno));
        exit(2);
    }
    fseek(f, 0, SEEK_END);
    long size = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *text = malloc((size_t)size + 1);
    if (!text || fread(text, 1, (size_t)size, f) != (size_t)size) {
        fprintf(stderr, "replay: cannot read %s\n", path);
        exit(2);
    }
    text[size] = '\0';
    fclose(f);
    return text;
}

/* The index of column `name` in the comma-separated header `header`, or -1. */
static int column(const char *header, const char *name) {
    int index = 0;
    size_t len = strlen(name);
    for (const char *p = header; *p; index++) {
        const char *end = strpbrk(p, ",\n");
        size_t field = end ? (size_t)(end - p) : strlen(p);
        if (field == len && strncmp(p, name, len) == 0) return index;
        if (!end || *end == '\n') break;
        p = end + 1;
    }
    return -1;
}

static uint64_t bits(double x) {
    uint64_t b;
    memcpy(&b, &x, sizeof b);
    return b;
}

int main(int argc, char **argv) {
    int structs = argc == 5 && strcmp(argv[4], "--structs") == 0;
    if (argc != 4 && !structs) {
        fprintf(stderr, "usage: replay SCENARIO.toml LABEL TIMESERIES.csv [--structs]\n");
        return 2;
    }
    char *scenario = read_file(argv[1]);
    SpacearmController *c = spacearm_controller_from_scenario(scenario, argv[2]);
    free(scenario);
    if (!c) {
        fprintf(stderr, "replay: %s\n", spacearm_last_error());
        return 2;
    }
    size_t n = spacearm_controller_coordinates(c);
    /* The controller under test: the scenario's, or the one built from structs. */
    SpacearmController *u = c;
    if (structs) {
        if (strcmp(argv[2], "NFTSMC-WNN") == 0 && n == 3) {
            u = case3_nftsmc_wnn();
        } else if (strcmp(argv[2], "NFTSMC") == 0 && n == 7) {
            u = spatial_case3_nftsmc();
        } else {
            fprintf(stderr, "replay: no struct form for %s of %zu coordinates\n", argv[2], n);
            return 2;
        }
        if (!u) {
            fprintf(stderr, "replay: %s\n", spacearm_last_error());
            return 2;
        }
    }
    char *csv = read_file(argv[3]);
    char *line = csv;
    int t_col = column(line, "t"), q_col[SPACEARM_MAX_COORDINATES], qdot_col[SPACEARM_MAX_COORDINATES],
        tau_col[SPACEARM_MAX_COORDINATES];
    char name[32];
    for (size_t i = 0; i < n; i++) {
        snprintf(name, sizeof name, "q%zu", i);
        q_col[i] = column(line, name);
        snprintf(name, sizeof name, "qdot%zu", i);
        qdot_col[i] = column(line, name);
        snprintf(name, sizeof name, "tau%zu", i);
        tau_col[i] = column(line, name);
        if (q_col[i] < 0 || qdot_col[i] < 0 || tau_col[i] < 0) {
            fprintf(stderr, "replay: %s has no column q%zu, qdot%zu or tau%zu\n", argv[3], i, i, i);
            return 2;
        }
    }
    double row[1024];
    double q[SPACEARM_MAX_COORDINATES], qdot[SPACEARM_MAX_COORDINATES], tau[SPACEARM_MAX_COORDINATES];
    double q_d[SPACEARM_MAX_COORDINATES], qdot_d[SPACEARM_MAX_COORDINATES], qddot_d[SPACEARM_MAX_COORDINATES];
    long samples = 0, differ = 0;
    double period = spacearm_controller_period(c), previous_t = -1.0;
    line = strchr(line, '\n');
    while (line && line[1]) {
        line++;
        char *next = strchr(line, '\n');
        if (!next || !next[1]) break; /* the final sample repeats the last torque: no update */
        int k = 0;
        for (char *p = line; p < next && k < 1024; k++) {
            row[k] = strtod(p, &p);
            if (*p == ',') p++;
        }
        double t = row[t_col];
        if (previous_t >= 0.0 && (t - previous_t) > 1.5 * period) {
            fprintf(stderr, "replay: samples are %g s apart: record every sample (record.every=1)\n",
                    t - previous_t);
            return 2;
        }
        previous_t = t;
        for (size_t i = 0; i < n; i++) {
            q[i] = row[q_col[i]];
            qdot[i] = row[qdot_col[i]];
        }
        if (spacearm_controller_reference(c, t, q_d, qdot_d, qddot_d) != SPACEARM_OK ||
            spacearm_controller_update(u, t, q, qdot, q_d, qdot_d, qddot_d, tau) != SPACEARM_OK) {
            fprintf(stderr, "replay: at t = %.17g s: %s\n", t, spacearm_last_error());
            return 1;
        }
        for (size_t i = 0; i < n; i++) {
            if (bits(tau[i]) != bits(row[tau_col[i]])) {
                if (differ++ < 5)
                    fprintf(stderr, "t = %.17g s: tau%zu = %.17g, the run's %.17g\n", t, i, tau[i],
                            row[tau_col[i]]);
            }
        }
        samples++;
        line = next;
    }
    if (u != c) spacearm_controller_free(u);
    spacearm_controller_free(c);
    free(csv);
    if (samples == 0) {
        fprintf(stderr, "replay: no samples in %s\n", argv[3]);
        return 2;
    }
    printf("%ld samples of %zu coordinates%s: %ld torques differ from the run's\n", samples, n,
           structs ? " (controller from structs)" : "", differ);
    return differ == 0 ? 0 : 1;
}
