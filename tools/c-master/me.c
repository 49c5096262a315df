/* Model exchange through the binaries (master.h): the plant's derivatives and directional derivatives at a
 * few points, the controller's directional derivatives, and the switching law's time events. Every number
 * is printed with its bits, so that two platforms' transcripts compare exactly. */
#include "master.h"

#include <string.h>

static void reals(const char *what, const double *x, int n) {
    int i;
    printf("  %s:", what);
    for (i = 0; i < n; i++) printf(" %016llx (%.17g)", bits(x[i]), x[i]);
    printf("\n");
}

static void check(fmi2Status s, const char *call) {
    if (s != fmi2OK) printf("  %s -> %s\n", call, STATUS_NAME[(unsigned)s < 6 ? s : 5]);
}

/* An ME instance through initialization into continuous-time mode. */
static fmi2Component continuous(const Fmu *f, const char *name) {
    fmi2Component c = f->Instantiate(name, fmi2ModelExchange, f->guid, f->resources, &CALLBACKS, fmi2False,
                                     fmi2False);
    fmi2EventInfo info;
    if (!c) die("fmi2Instantiate (model exchange)", name);
    check(f->SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0), "fmi2SetupExperiment");
    check(f->EnterInitializationMode(c), "fmi2EnterInitializationMode");
    check(f->ExitInitializationMode(c), "fmi2ExitInitializationMode");
    memset(&info, 0, sizeof info);
    check(f->NewDiscreteStates(c, &info), "fmi2NewDiscreteStates");
    check(f->EnterContinuousTimeMode(c), "fmi2EnterContinuousTimeMode");
    return c;
}

void me_points(void) {
    /* States, alpha and u: an ordinary point of each system of the family, a large and a tiny one. */
    static const double POINTS[][7] = {
        {1.0, 2.0, 3.0, 0.0, 0.0, 0.0, 0.0},
        {15.0, 20.0, 10.0, 0.8, 0.1, -0.2, 0.3},
        {-8.5, 3.25, 27.0, 1.0, -1e3, 5e2, 7.5},
        {1e3, -1e3, 5e2, 0.37, 0.0, 1e-9, -2.0},
        {-1e-7, 3e-8, 1e-12, 0.123456789, 1e-300, 0.0, -0.0},
    };
    const Fmu *p = &FMUS.plant, *k = &FMUS.controller;
    fmi2ValueReference der[3] = {need(p, "der(x)"), need(p, "der(y)"), need(p, "der(z)")},
                       xyz[3] = {need(p, "x"), need(p, "y"), need(p, "z")},
                       inputs[4] = {need(p, "alpha"), need(p, "u1"), need(p, "u2"), need(p, "u3")};
    static const char *const INPUT_NAMES[6] = {"xm", "ym", "zm", "xs", "ys", "zs"},
                             *const OUTPUT_NAMES[7] = {"u1", "u2", "u3", "e1", "e2", "e3", "e_norm"};
    fmi2ValueReference c_in[6], c_out[7];
    fmi2Component plant = continuous(p, "plant"), controller = continuous(k, "controller");
    size_t i;
    int j;
    for (j = 0; j < 6; j++) c_in[j] = need(k, INPUT_NAMES[j]);
    for (j = 0; j < 7; j++) c_out[j] = need(k, OUTPUT_NAMES[j]);
    for (i = 0; i < sizeof POINTS / sizeof POINTS[0]; i++) {
        const double *q = POINTS[i];
        double dx[3], column[7], seed = 1.0, states[6], y[7];
        printf("point %lu\n", (unsigned long)i);
        check(p->SetTime(plant, 0.5 * (double)i), "fmi2SetTime");
        check(p->SetContinuousStates(plant, q, 3), "fmi2SetContinuousStates");
        check(p->SetReal(plant, inputs, 4, q + 3), "fmi2SetReal");
        check(p->GetDerivatives(plant, dx, 3), "fmi2GetDerivatives");
        reals("derivatives", dx, 3);
        /* The Jacobian of the derivatives, one column per state and per input. */
        for (j = 0; j < 3; j++) {
            check(p->GetDirectionalDerivative(plant, der, 3, &xyz[j], 1, &seed, column),
                  "fmi2GetDirectionalDerivative");
            reals(j == 0 ? "d der / dx" : j == 1 ? "d der / dy" : "d der / dz", column, 3);
        }
        for (j = 0; j < 4; j++) {
            check(p->GetDirectionalDerivative(plant, der, 3, &inputs[j], 1, &seed, column),
                  "fmi2GetDirectionalDerivative");
            reals(j == 0 ? "d der / dalpha" : j == 1 ? "d der / du1" : j == 2 ? "d der / du2" : "d der / du3", column,
                  3);
        }
        /* The controller at the plant's point as master and a point beside it as slave. */
        for (j = 0; j < 3; j++) states[j] = q[j], states[3 + j] = q[j] + q[3 + j] + 0.25 * j;
        check(k->SetReal(controller, c_in, 6, states), "fmi2SetReal");
        check(k->GetReal(controller, c_out, 7, y), "fmi2GetReal");
        reals("controller outputs", y, 7);
        for (j = 0; j < 6; j++) {
            char what[32];
            check(k->GetDirectionalDerivative(controller, c_out, 7, &c_in[j], 1, &seed, column),
                  "fmi2GetDirectionalDerivative");
            snprintf(what, sizeof what, "d outputs / d%s", INPUT_NAMES[j]);
            reals(what, column, 7);
        }
    }
    p->FreeInstance(plant);
    k->FreeInstance(controller);
}

void law_events(const Setting *settings, int n, double duration) {
    const Fmu *f = &FMUS.law;
    fmi2ValueReference alpha_vr = need(f, "alpha"), enable_vr = need(f, "enable");
    fmi2Component c = f->Instantiate("law", fmi2ModelExchange, f->guid, f->resources, &CALLBACKS, fmi2False,
                                     fmi2False);
    fmi2EventInfo info;
    double t = 0.0, alpha;
    fmi2Boolean enable;
    long events = 0;
    if (!c) die("fmi2Instantiate (model exchange)", "law");
    check(f->SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2True, duration), "fmi2SetupExperiment");
    check(f->EnterInitializationMode(c), "fmi2EnterInitializationMode");
    apply_settings(f, c, settings, n, LAW);
    check(f->ExitInitializationMode(c), "fmi2ExitInitializationMode");
    /* Event mode after initialization, and at every time event the law announces (python/src/syncfmu/cosim.py's
     * continuous master: enter event mode, set the time, iterate the discrete states). */
    for (;;) {
        memset(&info, 0, sizeof info);
        do check(f->NewDiscreteStates(c, &info), "fmi2NewDiscreteStates");
        while (info.newDiscreteStatesNeeded && !info.terminateSimulation);
        check(f->GetReal(c, &alpha_vr, 1, &alpha), "fmi2GetReal");
        check(f->GetBoolean(c, &enable_vr, 1, &enable), "fmi2GetBoolean");
        printf("event %ld t %016llx (%.17g) alpha %016llx (%.17g) enable %d next %s %016llx (%.17g)\n", events, bits(t),
               t, bits(alpha), alpha, enable, info.nextEventTimeDefined ? "defined" : "none",
               bits(info.nextEventTime), info.nextEventTime);
        check(f->EnterContinuousTimeMode(c), "fmi2EnterContinuousTimeMode");
        if (!info.nextEventTimeDefined || info.nextEventTime > duration || ++events > 100000) break;
        t = info.nextEventTime;
        check(f->EnterEventMode(c), "fmi2EnterEventMode");
        check(f->SetTime(c, t), "fmi2SetTime");
    }
    f->FreeInstance(c);
}
