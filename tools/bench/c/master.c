/* The side-by-side benchmark master: loads the hand-written C FMUs (the yardstick) and one or more builds
 * of the project's packaged FMUs (extracted), and times the same calls on each, interleaved: in every
 * repetition each build runs once, in rotating order. Prints min and median ns per call and the ratio of
 * medians to the first build (the C peer). Run: tools/bench/fmu_vs_c.sh (results: BENCHMARKS.md).
 *
 * usage: master LABEL=DIR [LABEL=DIR ...]   DIR/<model>/modelDescription.xml and the binary of this platform:
 *        binaries/linux64/<model>.so, or built with MinGW binaries/win64/<model>.dll (tools/bench/wine.sh)
 * environment: REPS (repetitions, default 51), ONLY=ROW (one row, 0-based: for a profiler), CLOCK=wall (the
 * monotonic wall clock instead of the thread's CPU time; on Windows always: under Wine a thread's CPU time
 * advances in steps of 10 ms and more) */
#define _GNU_SOURCE
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#ifdef _WIN32
#include <windows.h>
#endif
#include "fmu.h"

#define MAX_BUILDS 8
#define MAX_REPS 101

typedef struct {
    const char *label;
    Fmu plant, controller;
} Build;

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status, fmi2String category,
                   fmi2String message, ...) {
    va_list args;
    (void)env;
    fprintf(stderr, "[%s] %d %s: ", name, (int)status, category);
    va_start(args, message);
    vfprintf(stderr, message, args);
    va_end(args);
    fputc('\n', stderr);
}

static const fmi2CallbackFunctions CALLBACKS = {logger, calloc, free, NULL, NULL};

static void die(const char *what, const char *detail) {
    fprintf(stderr, "master: %s: %s\n", what, detail);
    exit(1);
}

static void ok(fmi2Status s, const char *call) {
    if (s != fmi2OK) die(call, "status is not fmi2OK");
}

/* The thread's CPU time, not the wall clock: on a shared machine a batch that other processes preempt
 * would otherwise count their time too (a 300-s run, ~10 ms a batch, is always preempted under load). */
static int wall_clock;

static double now_ns(void) {
#ifdef _WIN32
    static LARGE_INTEGER frequency;
    LARGE_INTEGER count;
    if (!frequency.QuadPart) QueryPerformanceFrequency(&frequency);
    QueryPerformanceCounter(&count);
    return (double)count.QuadPart * (1e9 / (double)frequency.QuadPart);
#else
    struct timespec ts;
    clock_gettime(wall_clock ? CLOCK_MONOTONIC : CLOCK_THREAD_CPUTIME_ID, &ts);
    return ts.tv_sec * 1e9 + ts.tv_nsec;
#endif
}

static void load(Fmu *f, const char *dir, const char *model) {
    char error[1400];
    if (fmu_load(f, dir, model, error, sizeof error)) die("load", error);
    if (!f->Instantiate || !f->FreeInstance || !f->SetupExperiment || !f->EnterInitializationMode
        || !f->ExitInitializationMode || !f->GetReal || !f->SetReal || !f->DoStep)
        die(f->library, "lacks a function this master calls");
}

/* The value reference of a variable, -1 if the FMU has none of that name. */
static long vr_of(const Fmu *f, const char *name) {
    const FmuVariable *v = fmu_variable(f, name);
    return v ? (long)v->vr : -1;
}

static unsigned need(const Fmu *f, const char *name) {
    long vr = vr_of(f, name);
    if (vr < 0) die("no variable", name);
    return (unsigned)vr;
}

static fmi2Component instantiate(const Fmu *f, const char *name) {
    fmi2Component c = f->Instantiate(name, fmi2CoSimulation, f->guid, f->resources, &CALLBACKS, fmi2False, fmi2False);
    if (!c) die("fmi2Instantiate", name);
    return c;
}

/* A plant ready to step: alpha = 1 (Chen), solver 0 (Dormand-Prince) or 1 (RK4, fixed_step 1 ms). NULL if
 * this build has no such solver (the C peer is RK4 only). */
static fmi2Component plant(const Fmu *f, int solver) {
    long solver_vr = vr_of(f, "solver");
    fmi2Component c;
    fmi2ValueReference vr;
    fmi2Real alpha = 1.0;
    fmi2Integer s = solver;
    if (solver_vr < 0 && solver != 1) return NULL;
    c = instantiate(f, "plant");
    ok(f->SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0), "fmi2SetupExperiment");
    ok(f->EnterInitializationMode(c), "fmi2EnterInitializationMode");
    if (solver_vr >= 0) {
        vr = (fmi2ValueReference)solver_vr;
        ok(f->SetInteger(c, &vr, 1, &s), "fmi2SetInteger(solver)");
    }
    vr = need(f, "alpha");
    ok(f->SetReal(c, &vr, 1, &alpha), "fmi2SetReal(alpha)");
    ok(f->ExitInitializationMode(c), "fmi2ExitInitializationMode");
    return c;
}

static double final_state[MAX_BUILDS][3], final_state_dp[MAX_BUILDS][3];

/* ns per doStep + getReal(x, y, z) over `steps` steps of 1 ms from t = 0; NAN if not available. */
static double plant_steps(const Fmu *f, int solver, long steps, double *state) {
    const double h = 1e-3;
    fmi2ValueReference xyz[3] = {need(f, "x"), need(f, "y"), need(f, "z")};
    fmi2Component c = plant(f, solver);
    double t0, t1;
    long i;
    if (!c) return NAN;
    t0 = now_ns();
    for (i = 0; i < steps; i++) {
        if (f->DoStep(c, i * h, h, fmi2True) != fmi2OK) die("fmi2DoStep", "failed");
        if (f->GetReal(c, xyz, 3, state) != fmi2OK) die("fmi2GetReal", "failed");
    }
    t1 = now_ns();
    f->FreeInstance(c);
    return (t1 - t0) / steps;
}

/* ns per setReal(xm..zs) + getReal(u1..e_norm). */
static double controller_calls(const Fmu *f, long calls) {
    static const char *in[6] = {"xm", "ym", "zm", "xs", "ys", "zs"};
    static const char *out[7] = {"u1", "u2", "u3", "e1", "e2", "e3", "e_norm"};
    fmi2ValueReference vin[6], vout[7];
    double x[6] = {1.0, 2.0, 3.0, 4.0, 5.0, 6.0}, y[7], sink = 0.0, t0, t1;
    fmi2Component c = instantiate(f, "controller");
    long i;
    int j;
    for (j = 0; j < 6; j++) vin[j] = need(f, in[j]);
    for (j = 0; j < 7; j++) vout[j] = need(f, out[j]);
    ok(f->SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0), "fmi2SetupExperiment");
    ok(f->EnterInitializationMode(c), "fmi2EnterInitializationMode");
    ok(f->ExitInitializationMode(c), "fmi2ExitInitializationMode");
    t0 = now_ns();
    for (i = 0; i < calls; i++) {
        x[i % 6] += 1e-6;
        if (f->SetReal(c, vin, 6, x) != fmi2OK) die("fmi2SetReal", "failed");
        if (f->GetReal(c, vout, 7, y) != fmi2OK) die("fmi2GetReal", "failed");
        sink += y[6];
    }
    t1 = now_ns();
    f->FreeInstance(c);
    if (!(sink > 0.0)) die("controller", "e_norm not positive");
    return (t1 - t0) / calls;
}

/* ns per fmi2Instantiate of the plant (the instances are freed outside the timing). */
static double instantiations(const Fmu *f, long n) {
    fmi2Component c[256];
    double t0, t1;
    long i;
    if (n > 256) n = 256;
    t0 = now_ns();
    for (i = 0; i < n; i++) c[i] = instantiate(f, "plant");
    t1 = now_ns();
    for (i = 0; i < n; i++) f->FreeInstance(c[i]);
    return (t1 - t0) / n;
}

static int by_value(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

enum { PLANT_RK4, PLANT_RK4_LONG, PLANT_DP, CONTROLLER, INSTANTIATE, N_ROWS };
static const char *ROW_NAMES[N_ROWS] = {
    "plant doStep + getReal(3), RK4, h = 1 ms (2-s runs)",
    "the same over a 300-s run",
    "plant doStep + getReal(3), default Dormand-Prince, h = 1 ms (2-s runs)",
    "controller setReal(6) + getReal(7)",
    "fmi2Instantiate of the plant",
};

static double measure(int row, const Build *b, int index) {
    switch (row) {
    case PLANT_RK4: return plant_steps(&b->plant, 1, 2000, final_state[index]);
    case PLANT_RK4_LONG: { double s[3]; return plant_steps(&b->plant, 1, 300000, s); }
    case PLANT_DP: return plant_steps(&b->plant, 0, 2000, final_state_dp[index]);
    case CONTROLLER: return controller_calls(&b->controller, 20000);
    default: return instantiations(&b->plant, 100);
    }
}

int main(int argc, char **argv) {
    static Build builds[MAX_BUILDS];
    static double samples[MAX_BUILDS][MAX_REPS];
    int n = 0, row, rep, k, reps_short = 51, reps_long = 11;
    const char *env = getenv("REPS"), *only = getenv("ONLY"), *clock_kind = getenv("CLOCK");
    wall_clock = clock_kind && strcmp(clock_kind, "wall") == 0;
    if (env) reps_short = atoi(env), reps_long = reps_short < 11 ? reps_short : 11;
    if (reps_short < 1 || reps_short > MAX_REPS) die("REPS", "must be 1 to 101");
    for (k = 1; k < argc && n < MAX_BUILDS; k++, n++) {
        char *eq = strchr(argv[k], '=');
        if (!eq) die("usage", "master LABEL=DIR [LABEL=DIR ...]");
        *eq = 0;
        builds[n].label = argv[k];
        load(&builds[n].plant, eq + 1, "UnifiedChaoticSystem");
        load(&builds[n].controller, eq + 1, "SyncController");
    }
    if (n < 1) die("usage", "master LABEL=DIR [LABEL=DIR ...]");
    printf("| call | build | min | median | median / %s |\n|---|---|---|---|---|\n", builds[0].label);
    for (row = 0; row < N_ROWS; row++) {
        if (only && atoi(only) != row) continue;
        int reps = row == PLANT_RK4_LONG ? reps_long : reps_short;
        double unit = row == INSTANTIATE ? 1e3 : 1.0, reference = NAN;
        for (rep = 0; rep < reps; rep++)
            for (k = 0; k < n; k++) {
                int b = (k + rep) % n;
                samples[b][rep] = measure(row, &builds[b], b);
            }
        for (k = 0; k < n; k++) {
            double median;
            qsort(samples[k], reps, sizeof(double), by_value);
            median = samples[k][reps / 2];
            if (k == 0) reference = median;
            if (isnan(median)) {
                printf("| %s | %s | n/a | n/a | |\n", ROW_NAMES[row], builds[k].label);
                continue;
            }
            if (unit > 1)
                printf("| %s | %s | %.2f us | %.2f us |", ROW_NAMES[row], builds[k].label, samples[k][0] / unit,
                       median / unit);
            else
                printf("| %s | %s | %.1f ns | %.1f ns |", ROW_NAMES[row], builds[k].label, samples[k][0], median);
            if (k > 0 && !isnan(reference)) printf(" %.2fx |\n", median / reference);
            else printf(" |\n");
        }
        fflush(stdout);
    }
    /* The C peer and the project's RK4 do the same arithmetic in the same order: the same bits. Builds of
     * the project (an older one, this one) should agree on Dormand-Prince too. */
    for (k = 1; k < n && (!only || atoi(only) == PLANT_RK4); k++) {
        int same = memcmp(final_state[k], final_state[0], sizeof final_state[0]) == 0;
        printf("\nRK4 state after 2 s, %s against %s: %s (x = %.17g / %.17g)", builds[k].label, builds[0].label,
               same ? "bit for bit the same" : "DIFFERENT", final_state[k][0], final_state[0][0]);
    }
    for (k = 2; k < n && (!only || atoi(only) == PLANT_DP); k++) {
        int same = memcmp(final_state_dp[k], final_state_dp[1], sizeof final_state_dp[0]) == 0;
        printf("\nDormand-Prince state after 2 s, %s against %s: %s (x = %.17g / %.17g)", builds[k].label,
               builds[1].label, same ? "bit for bit the same" : "DIFFERENT", final_state_dp[k][0],
               final_state_dp[1][0]);
    }
    printf("\nmedians of %d repetitions (%d for the 300-s run), builds interleaved; %s binaries, clock: %s\n",
           reps_short, reps_long, FMU_PLATFORM,
#ifdef _WIN32
           "QueryPerformanceCounter (wall)"
#else
           wall_clock ? "CLOCK_MONOTONIC (wall)" : "the thread's CPU time"
#endif
    );
    return 0;
}
