/* The benchmark's calls through FMI 3.0 (fmu3.h), the same as master.c's through FMI 2.0: the plant's step
 * and get, the controller's set and get, the plant's instantiation, each timed by fmu3_clock. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "fmu3.h"

double (*fmu3_clock)(void);

static void die(const char *what, const char *detail) {
    fprintf(stderr, "master: %s: %s\n", what, detail);
    exit(1);
}

static void log3(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category, fmi3String message) {
    (void)env;
    fprintf(stderr, "[fmi3] %d %s: %s\n", (int)status, category, message);
}

static void ok3(fmi3Status s, const char *call) {
    if (s != fmi3OK) die(call, "status is not fmi3OK");
}

void load3(Fmu3 *f, const char *dir, const char *model) {
    char error[1400];
    if (fmu3_load(f, dir, model, error, sizeof error)) die("load", error);
}

static unsigned need3(const Fmu3 *f, const char *name) {
    long vr = fmu3_vr(f, name);
    if (vr < 0) die("no variable", name);
    return (unsigned)vr;
}

static fmi3Instance instantiate3(const Fmu3 *f, const char *name) {
    fmi3Instance c = f->InstantiateCoSimulation(name, f->token, f->resources, fmi3False, fmi3False, fmi3False,
                                                fmi3False, NULL, 0, NULL, log3, NULL);
    if (!c) die("fmi3InstantiateCoSimulation", name);
    return c;
}

/* As plant(): alpha = 1, the solver's Int32 set in Initialization Mode. */
static fmi3Instance plant3(const Fmu3 *f, int solver) {
    fmi3ValueReference vr = need3(f, "solver");
    fmi3Float64 alpha = 1.0;
    fmi3Int32 s = solver;
    fmi3Instance c = instantiate3(f, "plant");
    ok3(f->EnterInitializationMode(c, fmi3False, 0.0, 0.0, fmi3False, 0.0), "fmi3EnterInitializationMode");
    ok3(f->SetInt32(c, &vr, 1, &s, 1), "fmi3SetInt32(solver)");
    vr = need3(f, "alpha");
    ok3(f->SetFloat64(c, &vr, 1, &alpha, 1), "fmi3SetFloat64(alpha)");
    ok3(f->ExitInitializationMode(c), "fmi3ExitInitializationMode");
    return c;
}

/* ns per fmi3DoStep + fmi3GetFloat64(x, y, z), as plant_steps. */
double plant_steps3(const Fmu3 *f, int solver, long steps, double *state) {
    const double h = 1e-3;
    fmi3ValueReference xyz[3] = {need3(f, "x"), need3(f, "y"), need3(f, "z")};
    fmi3Instance c = plant3(f, solver);
    fmi3Boolean event, terminate, early;
    fmi3Float64 last;
    double t0, t1;
    long i;
    t0 = fmu3_clock();
    for (i = 0; i < steps; i++) {
        if (f->DoStep(c, i * h, h, fmi3True, &event, &terminate, &early, &last) != fmi3OK) die("fmi3DoStep", "failed");
        if (f->GetFloat64(c, xyz, 3, state, 3) != fmi3OK) die("fmi3GetFloat64", "failed");
    }
    t1 = fmu3_clock();
    f->FreeInstance(c);
    return (t1 - t0) / steps;
}

/* ns per fmi3SetFloat64(xm..zs) + fmi3GetFloat64(u1..e_norm), as controller_calls. */
double controller_calls3(const Fmu3 *f, long calls) {
    static const char *in[6] = {"xm", "ym", "zm", "xs", "ys", "zs"};
    static const char *out[7] = {"u1", "u2", "u3", "e1", "e2", "e3", "e_norm"};
    fmi3ValueReference vin[6], vout[7];
    double x[6] = {1.0, 2.0, 3.0, 4.0, 5.0, 6.0}, y[7], sink = 0.0, t0, t1;
    fmi3Instance c = instantiate3(f, "controller");
    long i;
    int j;
    for (j = 0; j < 6; j++) vin[j] = need3(f, in[j]);
    for (j = 0; j < 7; j++) vout[j] = need3(f, out[j]);
    ok3(f->EnterInitializationMode(c, fmi3False, 0.0, 0.0, fmi3False, 0.0), "fmi3EnterInitializationMode");
    ok3(f->ExitInitializationMode(c), "fmi3ExitInitializationMode");
    t0 = fmu3_clock();
    for (i = 0; i < calls; i++) {
        x[i % 6] += 1e-6;
        if (f->SetFloat64(c, vin, 6, x, 6) != fmi3OK) die("fmi3SetFloat64", "failed");
        if (f->GetFloat64(c, vout, 7, y, 7) != fmi3OK) die("fmi3GetFloat64", "failed");
        sink += y[6];
    }
    t1 = fmu3_clock();
    f->FreeInstance(c);
    if (!(sink > 0.0)) die("controller", "e_norm not positive");
    return (t1 - t0) / calls;
}

/* ns per fmi3InstantiateCoSimulation of the plant, as instantiations. */
double instantiations3(const Fmu3 *f, long n) {
    fmi3Instance c[256];
    double t0, t1;
    long i;
    if (n > 256) n = 256;
    t0 = fmu3_clock();
    for (i = 0; i < n; i++) c[i] = instantiate3(f, "plant");
    t1 = fmu3_clock();
    for (i = 0; i < n; i++) f->FreeInstance(c[i]);
    return (t1 - t0) / n;
}
