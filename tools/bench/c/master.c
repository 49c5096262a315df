/* The side-by-side benchmark master: loads the hand-written C FMUs (the yardstick) and one or more builds
 * of the project's packaged FMUs (extracted), and times the same calls on each, interleaved: in every
 * repetition each build runs once, in rotating order. Prints min and median ns per call and the ratio of
 * medians to the first build (the C peer). Run: tools/bench/fmu_vs_c.sh (results: BENCHMARKS.md). A build
 * whose descriptions say fmiVersion 3.0 (DIST/fmi3/) is timed through FMI 3.0's functions (fmu3.c): the
 * same calls in FMI 3.0's words (fmi3DoStep, fmi3GetFloat64, fmi3SetFloat64, fmi3InstantiateCoSimulation).
 *
 * usage: master LABEL=DIR [LABEL=DIR ...]   DIR/<model>/modelDescription.xml and the binary of this platform:
 *        binaries/linux64/<model>.so, or built with MinGW binaries/win64/<model>.dll (tools/bench/wine.sh);
 *        FMI 3.0: binaries/x86_64-linux/<model>.so (the Taylor rows: n/a, FMI 3.0 has no input derivatives)
 * environment: REPS (repetitions, default 51), ONLY=ROW (one row, 0-based: for a profiler), ROWS=taylor (the
 * rows of the Taylor hold instead, issue 19: the controller's output derivatives and the plant's step with input
 * derivatives, by order; tools/bench/taylor_hold.sh), CLOCK=wall (the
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
#ifndef _WIN32
#include "fmu3.h"
#endif

#define MAX_BUILDS 8
#define MAX_REPS 101

typedef struct {
    const char *label;
    Fmu plant, controller;
#ifndef _WIN32
    int fmi3; /* timed through FMI 3.0's functions: plant3 and controller3 */
    Fmu3 plant3, controller3;
#endif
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

/* ns per doStep + getReal(x, y, z) over `steps` steps of 1 ms from t = 0; NAN if not available. With
 * order >= 0 (the Taylor hold's plant step, issue 19, RK4) each step also begins with setReal(u1..u3) and, at
 * order > 0, setRealInputDerivatives(u1..u3 at orders 1..order); NAN if the build takes no input derivatives
 * (the C peer's plant lacks it). The input is u0 (1 + tau/ms + (tau/ms)^2 + ... + (tau/ms)^order), u0 small,
 * the same every step: every order moves the state's bits (the checks below), and the state stays on the
 * attractor. */
static double plant_steps(const Fmu *f, int solver, int order, long steps, double *state) {
    const double h = 1e-3;
    fmi2ValueReference xyz[3] = {need(f, "x"), need(f, "y"), need(f, "z")}, vu[3], vd[18];
    fmi2Integer orders[18];
    double u[3] = {0.1, -0.2, 0.3}, du[18], scale = 1.0, t0, t1;
    fmi2Component c;
    long i;
    int j, k, n = 0;
    if (order > 0 && !f->SetRealInputDerivatives) return NAN;
    if (order >= 0) vu[0] = need(f, "u1"), vu[1] = need(f, "u2"), vu[2] = need(f, "u3");
    for (k = 1; k <= order; k++) {
        scale *= k / h; /* k! / ms^k: u^(k) / k! = u0 / ms^k */
        for (j = 0; j < 3; j++, n++) vd[n] = vu[j], orders[n] = k, du[n] = u[j] * scale;
    }
    if (!(c = plant(f, solver))) return NAN;
    t0 = now_ns();
    for (i = 0; i < steps; i++) {
        if (order >= 0 && f->SetReal(c, vu, 3, u) != fmi2OK) die("fmi2SetReal", "failed");
        if (n && f->SetRealInputDerivatives(c, vd, n, orders, du) != fmi2OK)
            die("fmi2SetRealInputDerivatives", "failed");
        if (f->DoStep(c, i * h, h, fmi2True) != fmi2OK) die("fmi2DoStep", "failed");
        if (f->GetReal(c, xyz, 3, state) != fmi2OK) die("fmi2GetReal", "failed");
    }
    t1 = now_ns();
    f->FreeInstance(c);
    return (t1 - t0) / steps;
}

/* The Taylor hold's controller call (issue 19): ns per setReal(xm..zs) + getRealOutputDerivatives(u1..u3 at
 * orders 1..order, 3 order values in one call), alpha = 1, the last call's values kept in `jet`. The gain is
 * set to the C peer's start (the paper's, 4 decimals; the packaged default has full precision) so that the
 * jets can be compared bit for bit. */
static double controller_derivatives(const Fmu *f, int order, long calls, double *jet) {
    static const char *in[6] = {"xm", "ym", "zm", "xs", "ys", "zs"};
    fmi2ValueReference vin[6], vd[18], valpha = need(f, "alpha"), vk[3] = {need(f, "k1"), need(f, "k2"), need(f, "k3")};
    const double k_paper[3] = {-8.3652, -40.0038, -0.2767};
    fmi2Integer orders[18];
    double x[6] = {1.0, 2.0, 3.0, 4.0, 5.0, 6.0}, alpha = 1.0, sink = 0.0, t0, t1;
    fmi2Component c = instantiate(f, "controller");
    long i;
    int j, k, n = 0;
    if (!f->GetRealOutputDerivatives) die(f->library, "lacks fmi2GetRealOutputDerivatives");
    for (j = 0; j < 6; j++) vin[j] = need(f, in[j]);
    for (k = 1; k <= order; k++)
        for (j = 0; j < 3; j++, n++) vd[n] = need(f, j == 0 ? "u1" : j == 1 ? "u2" : "u3"), orders[n] = k;
    ok(f->SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0), "fmi2SetupExperiment");
    ok(f->EnterInitializationMode(c), "fmi2EnterInitializationMode");
    ok(f->SetReal(c, &valpha, 1, &alpha), "fmi2SetReal(alpha)");
    ok(f->SetReal(c, vk, 3, k_paper), "fmi2SetReal(k1..k3)");
    ok(f->ExitInitializationMode(c), "fmi2ExitInitializationMode");
    t0 = now_ns();
    for (i = 0; i < calls; i++) {
        x[i % 6] += 1e-6;
        if (f->SetReal(c, vin, 6, x) != fmi2OK) die("fmi2SetReal", "failed");
        if (f->GetRealOutputDerivatives(c, vd, n, orders, jet) != fmi2OK)
            die("fmi2GetRealOutputDerivatives", "failed");
        sink += jet[0];
    }
    t1 = now_ns();
    f->FreeInstance(c);
    if (!isfinite(sink)) die("controller", "derivative not finite");
    return (t1 - t0) / calls;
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

enum { PLANT_RK4, PLANT_RK4_LONG, PLANT_DP, CONTROLLER, INSTANTIATE, N_CLASSIC };
/* The Taylor rows (ROWS=taylor): the controller's call at orders 1..6, then the plant's step at orders 0..6. */
enum { DERIV_1 = N_CLASSIC, TAYLOR_0 = DERIV_1 + 6, N_ROWS = TAYLOR_0 + 7 };
static const char *ROW_NAMES[N_ROWS] = {
    "plant doStep + getReal(3), RK4, h = 1 ms (2-s runs)",
    "the same over a 300-s run",
    "plant doStep + getReal(3), default Dormand-Prince, h = 1 ms (2-s runs)",
    "controller setReal(6) + getReal(7)",
    "fmi2Instantiate (FMI 3.0: fmi3InstantiateCoSimulation) of the plant",
    "controller setReal(6) + getRealOutputDerivatives(u1..u3, orders 1..1)",
    "controller setReal(6) + getRealOutputDerivatives(u1..u3, orders 1..2)",
    "controller setReal(6) + getRealOutputDerivatives(u1..u3, orders 1..3)",
    "controller setReal(6) + getRealOutputDerivatives(u1..u3, orders 1..4)",
    "controller setReal(6) + getRealOutputDerivatives(u1..u3, orders 1..5)",
    "controller setReal(6) + getRealOutputDerivatives(u1..u3, orders 1..6)",
    "plant setReal(u) + doStep + getReal(3), RK4, h = 1 ms, order 0 (2-s runs)",
    "plant setReal(u) + setRealInputDerivatives(orders 1..1) + doStep + getReal(3)",
    "plant setReal(u) + setRealInputDerivatives(orders 1..2) + doStep + getReal(3)",
    "plant setReal(u) + setRealInputDerivatives(orders 1..3) + doStep + getReal(3)",
    "plant setReal(u) + setRealInputDerivatives(orders 1..4) + doStep + getReal(3)",
    "plant setReal(u) + setRealInputDerivatives(orders 1..5) + doStep + getReal(3)",
    "plant setReal(u) + setRealInputDerivatives(orders 1..6) + doStep + getReal(3)",
};

/* The last repetition's results of the Taylor rows, for the checks after the tables. */
static double jet_of[MAX_BUILDS][6][18], taylor_state[MAX_BUILDS][7][3];

#ifndef _WIN32
/* The same rows through FMI 3.0 (calls3.c). */
static double measure3(int row, const Build *b, int index) {
    switch (row) {
    case PLANT_RK4: return plant_steps3(&b->plant3, 1, 2000, final_state[index]);
    case PLANT_RK4_LONG: { double s[3]; return plant_steps3(&b->plant3, 1, 300000, s); }
    case PLANT_DP: return plant_steps3(&b->plant3, 0, 2000, final_state_dp[index]);
    case CONTROLLER: return controller_calls3(&b->controller3, 20000);
    case INSTANTIATE: return instantiations3(&b->plant3, 100);
    default: return NAN; /* the Taylor rows: FMI 3.0 has no input derivatives */
    }
}
#endif

static double measure(int row, const Build *b, int index) {
#ifndef _WIN32
    if (b->fmi3) return measure3(row, b, index);
#endif
    switch (row) {
    case PLANT_RK4: return plant_steps(&b->plant, 1, -1, 2000, final_state[index]);
    case PLANT_RK4_LONG: { double s[3]; return plant_steps(&b->plant, 1, -1, 300000, s); }
    case PLANT_DP: return plant_steps(&b->plant, 0, -1, 2000, final_state_dp[index]);
    case CONTROLLER: return controller_calls(&b->controller, 20000);
    case INSTANTIATE: return instantiations(&b->plant, 100);
    default:
        if (row < TAYLOR_0)
            return controller_derivatives(&b->controller, row - DERIV_1 + 1, 20000, jet_of[index][row - DERIV_1]);
        return plant_steps(&b->plant, 1, row - TAYLOR_0, 2000, taylor_state[index][row - TAYLOR_0]);
    }
}

/* Whether a row runs: the classic rows by default, the Taylor rows with ROWS=taylor (and the controller's
 * setReal + getReal, the call they compare with), one row with ONLY. */
static int runs(int row, const char *only, int taylor) {
    if (only) return atoi(only) == row;
    return taylor ? row >= N_CLASSIC || row == CONTROLLER : row < N_CLASSIC;
}

int main(int argc, char **argv) {
    static Build builds[MAX_BUILDS];
    static double samples[MAX_BUILDS][MAX_REPS];
    int n = 0, row, rep, k, reps_short = 51, reps_long = 11;
    const char *env = getenv("REPS"), *only = getenv("ONLY"), *clock_kind = getenv("CLOCK"), *rows = getenv("ROWS");
    int taylor = rows && strcmp(rows, "taylor") == 0;
    wall_clock = clock_kind && strcmp(clock_kind, "wall") == 0;
#ifndef _WIN32
    fmu3_clock = now_ns;
#endif
    if (env) reps_short = atoi(env), reps_long = reps_short < 11 ? reps_short : 11;
    if (reps_short < 1 || reps_short > MAX_REPS) die("REPS", "must be 1 to 101");
    for (k = 1; k < argc && n < MAX_BUILDS; k++, n++) {
        char *eq = strchr(argv[k], '=');
        if (!eq) die("usage", "master LABEL=DIR [LABEL=DIR ...]");
        *eq = 0;
        builds[n].label = argv[k];
#ifndef _WIN32
        if ((builds[n].fmi3 = fmu3_is_fmi3(eq + 1, "UnifiedChaoticSystem"))) {
            load3(&builds[n].plant3, eq + 1, "UnifiedChaoticSystem");
            load3(&builds[n].controller3, eq + 1, "SyncController");
            continue;
        }
#endif
        load(&builds[n].plant, eq + 1, "UnifiedChaoticSystem");
        load(&builds[n].controller, eq + 1, "SyncController");
    }
    if (n < 1) die("usage", "master LABEL=DIR [LABEL=DIR ...]");
    printf("| call | build | min | median | median / %s |\n|---|---|---|---|---|\n", builds[0].label);
    for (row = 0; row < N_ROWS; row++) {
        if (!runs(row, only, taylor)) continue;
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
    for (k = 1; k < n && runs(PLANT_RK4, only, taylor); k++) {
        int same = memcmp(final_state[k], final_state[0], sizeof final_state[0]) == 0;
        printf("\nRK4 state after 2 s, %s against %s: %s (x = %.17g / %.17g)", builds[k].label, builds[0].label,
               same ? "bit for bit the same" : "DIFFERENT", final_state[k][0], final_state[0][0]);
    }
    for (k = 2; k < n && runs(PLANT_DP, only, taylor); k++) {
        int same = memcmp(final_state_dp[k], final_state_dp[1], sizeof final_state_dp[0]) == 0;
        printf("\nDormand-Prince state after 2 s, %s against %s: %s (x = %.17g / %.17g)", builds[k].label,
               builds[1].label, same ? "bit for bit the same" : "DIFFERENT", final_state_dp[k][0],
               final_state_dp[1][0]);
    }
    /* The C peer's jet is the project's recursion with the same products in the same order: the same bits.
     * Its plant holds u, so only order 0 of the Taylor step compares with it; builds of the project compare
     * at every order. */
    for (k = 1; k < n; k++) {
        int p, same = 1, compared = 0;
        for (p = 0; p < 6; p++)
            if (runs(DERIV_1 + p, only, taylor))
                compared = 1, same &= memcmp(jet_of[k][p], jet_of[0][p], 3 * (p + 1) * sizeof(double)) == 0;
        if (compared)
            printf("\nu's derivatives (last call, orders 1..6), %s against %s: %s", builds[k].label, builds[0].label,
                   same ? "bit for bit the same" : "DIFFERENT");
        for (p = 0; p < 7; p++) {
            int ref = p == 0 || builds[0].plant.SetRealInputDerivatives ? 0 : 1;
            if (p > 0 && k == 1 && runs(TAYLOR_0, only, taylor) && runs(TAYLOR_0 + p, only, taylor))
                printf("\n%s's state after 2 s, order %d against order 0: %s (x = %.17g / %.17g)", builds[k].label, p,
                       memcmp(taylor_state[k][p], taylor_state[k][0], sizeof taylor_state[0][0]) == 0
                           ? "the same (the derivatives were not used)" : "different, as it should be",
                       taylor_state[k][p][0], taylor_state[k][0][0]);
            if (!runs(TAYLOR_0 + p, only, taylor) || k <= ref) continue;
            printf("\nRK4 state after 2 s with input derivatives to order %d, %s against %s: %s (x = %.17g / %.17g)",
                   p, builds[k].label, builds[ref].label,
                   memcmp(taylor_state[k][p], taylor_state[ref][p], sizeof taylor_state[0][0]) == 0
                       ? "bit for bit the same" : "DIFFERENT",
                   taylor_state[k][p][0], taylor_state[ref][p][0]);
        }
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
