/* The bad-input matrix (master.h): what a hostile or careless importer sends, one call after another, each
 * printed with its status and the log lines it produced. Run on linux64 and on win64 the two transcripts
 * must be the same, line for line (tests/test_windows.py); docs/reliability.md holds the rules. Values are
 * printed with their bits. */
#include "master.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static void report(const char *call, fmi2Status s) {
    printf("%s -> %s\n", call, (unsigned)s < 6 ? STATUS_NAME[s] : "(not a status)");
}

#define CALL(expr) report(#expr, (expr))

static void section(const char *name) {
    printf("== %s\n", name);
}

static void instance(const char *call, fmi2Component c) {
    printf("%s -> %s\n", call, c ? "an instance" : "NULL");
}

#define MAKE(c, expr) instance(#expr, (c) = (expr))

static void values(const char *what, const double *x, int n) {
    int i;
    printf("  %s:", what);
    for (i = 0; i < n; i++) printf(" %016llx (%.17g)", bits(x[i]), x[i]);
    printf("\n");
}

static fmi2Component co_simulation(const Fmu *f, const char *name) {
    fmi2Component c = f->Instantiate(name, fmi2CoSimulation, f->guid, f->resources, &CALLBACKS, fmi2False,
                                     fmi2False);
    if (!c) die("fmi2Instantiate", name);
    return c;
}

static fmi2Component initialized(const Fmu *f, const char *name) {
    fmi2Component c = co_simulation(f, name);
    CALL(f->SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0));
    CALL(f->EnterInitializationMode(c));
    CALL(f->ExitInitializationMode(c));
    return c;
}

/* The overlap guard: a logger that calls back into the instance that is logging. */
static const Fmu *reenter_fmu;
static fmi2Component reenter_component;

static void reenter(void) {
    fmi2ValueReference vr = 7;
    double x;
    const Fmu *f = reenter_fmu;
    reenter_fmu = NULL; /* once: the refusal's own message comes through this logger too */
    if (f) report("  (from inside the logger) P->GetReal(p, x, 1, &x)", f->GetReal(reenter_component, &vr, 1, &x));
}

static void instantiation(const Fmu *P) {
    static const fmi2CallbackFunctions NO_LOGGER = {NULL, calloc, free, NULL, NULL};
    fmi2Component p;
    section("instantiation");
    MAKE(p, P->Instantiate("p", fmi2CoSimulation, P->guid, P->resources, NULL, fmi2False, fmi2False));
    MAKE(p, P->Instantiate("p", fmi2CoSimulation, P->guid, P->resources, &NO_LOGGER, fmi2False, fmi2False));
    if (p) P->FreeInstance(p);
    MAKE(p, P->Instantiate(NULL, fmi2CoSimulation, P->guid, P->resources, &CALLBACKS, fmi2False, fmi2False));
    MAKE(p, P->Instantiate(" ", fmi2CoSimulation, P->guid, P->resources, &CALLBACKS, fmi2False, fmi2False));
    MAKE(p, P->Instantiate("p", fmi2CoSimulation, "{00000000-0000-0000-0000-000000000000}", P->resources,
                           &CALLBACKS, fmi2False, fmi2False));
    MAKE(p, P->Instantiate("p", fmi2CoSimulation, NULL, P->resources, &CALLBACKS, fmi2False, fmi2False));
    MAKE(p, P->Instantiate("p", (fmi2Type)7, P->guid, P->resources, &CALLBACKS, fmi2False, fmi2False));
    /* The FMU reads no resources: any location, a Windows one or none, is accepted. */
    MAKE(p, P->Instantiate("p", fmi2CoSimulation, P->guid, NULL, &CALLBACKS, fmi2False, fmi2False));
    if (p) P->FreeInstance(p);
    MAKE(p, P->Instantiate("p", fmi2CoSimulation, P->guid, "file:///C:/Program%20Files/A%20Tool/resources",
                           &CALLBACKS, fmi2True, fmi2True));
    if (p) P->FreeInstance(p);
    P->FreeInstance(NULL);
    printf("fmi2FreeInstance(NULL) returned\n");
}

static void initialization(const Fmu *P, fmi2Component p) {
    fmi2ValueReference alpha = 0, x0 = 4, x = 7, solver = 10, unknown = 999, xyz[3] = {7, 8, 9};
    /* A refused get writes nothing: got keeps these. */
    double nan = NAN, inf = INFINITY, big = 1.5, negative = -0.1, huge = 1e308, got[3] = {-1.0, -2.0, -3.0};
    fmi2Integer two = 2, minus = -1;
    fmi2Boolean yes = fmi2True;
    fmi2String text = "text", texts[1] = {NULL};
    section("setup and initialization");
    CALL(P->DoStep(p, 0.0, 1e-3, fmi2True));
    CALL(P->SetupExperiment(p, fmi2False, 0.0, 1.0, fmi2True, 0.5));
    CALL(P->SetupExperiment(p, fmi2False, 0.0, nan, fmi2False, 0.0));
    CALL(P->SetupExperiment(p, fmi2True, -1.0, 0.0, fmi2False, 0.0));
    CALL(P->SetupExperiment(p, fmi2False, 0.0, 0.0, fmi2True, 30.0));
    CALL(P->EnterInitializationMode(p));
    CALL(P->SetReal(p, &alpha, 1, &nan));
    CALL(P->SetReal(p, &alpha, 1, &big));
    CALL(P->SetReal(p, &alpha, 1, &negative));
    CALL(P->SetReal(p, &alpha, 1, &inf));
    CALL(P->SetReal(p, &x0, 1, &nan));
    CALL(P->SetReal(p, &x0, 1, &huge));
    CALL(P->SetInteger(p, &solver, 1, &two));
    CALL(P->SetInteger(p, &solver, 1, &minus));
    CALL(P->SetReal(p, &unknown, 1, &big));
    CALL(P->SetReal(p, &solver, 1, &big));
    CALL(P->SetBoolean(p, &alpha, 1, &yes));
    CALL(P->SetReal(p, &x, 1, &big));
    CALL(P->SetString(p, &alpha, 1, &text));
    CALL(P->SetReal(p, NULL, 1, &big));
    CALL(P->SetReal(p, &alpha, 1, NULL));
    CALL(P->SetReal(p, NULL, 0, NULL));
    CALL(P->GetReal(p, &unknown, 1, got));
    CALL(P->GetReal(p, NULL, 1, got));
    CALL(P->GetReal(p, xyz, 3, NULL));
    CALL(P->GetString(p, &alpha, 1, texts));
    CALL(P->GetReal(p, xyz, 3, got));
    values("x y z after the refused get (x0 was set to 1e308)", got, 3);
    CALL(P->ExitInitializationMode(p));
    CALL(P->SetReal(p, &x0, 1, &big));
    CALL(P->EnterInitializationMode(p));
    CALL(P->SetupExperiment(p, fmi2False, 0.0, 0.0, fmi2False, 0.0));
    CALL(P->SetTime(p, 1.0));
    CALL(P->GetDerivatives(p, got, 3));
    CALL(P->EnterEventMode(p));
    CALL(P->Reset(p));
}

static void stepping(const Fmu *P, fmi2Component p) {
    fmi2ValueReference alpha = 0, u1 = 1, xyz[3] = {7, 8, 9};
    fmi2FMUstate busy = NULL;
    double nan = NAN, inf = INFINITY, one = 1.0, too_much = 1e300, before[3], after[3], t;
    fmi2Boolean terminated;
    fmi2Status status;
    fmi2Integer order = 1;
    section("stepping");
    CALL(P->SetupExperiment(p, fmi2False, 0.0, 0.0, fmi2False, 0.0));
    CALL(P->EnterInitializationMode(p));
    CALL(P->SetReal(p, &alpha, 1, &one));
    CALL(P->ExitInitializationMode(p));
    CALL(P->DoStep(p, 0.5, 1e-3, fmi2True));
    CALL(P->DoStep(p, 0.0, -1e-3, fmi2True));
    CALL(P->DoStep(p, 0.0, 0.0, fmi2True));
    CALL(P->DoStep(p, 0.0, nan, fmi2True));
    CALL(P->DoStep(p, 0.0, inf, fmi2True));
    CALL(P->DoStep(p, nan, 1e-3, fmi2True));
    CALL(P->DoStep(p, 0.0, 1e-3, fmi2True));
    CALL(P->GetReal(p, xyz, 3, before));
    values("x y z at 1 ms", before, 3);
    CALL(P->SetReal(p, &u1, 1, &nan));
    CALL(P->SetReal(p, &u1, 1, &inf));
    CALL(P->SetReal(p, &u1, 1, &too_much));
    CALL(P->DoStep(p, 1e-3, 1e-3, fmi2True));
    CALL(P->GetReal(p, xyz, 3, after));
    printf("  checked outputs: after the failed step x y z are %s\n",
           memcmp(before, after, sizeof before) == 0 ? "those before it" : "CHANGED");
    CALL(P->GetRealStatus(p, fmi2LastSuccessfulTime, &t));
    values("last successful time", &t, 1);
    CALL(P->GetBooleanStatus(p, fmi2Terminated, &terminated));
    printf("  terminated: %d\n", terminated);
    CALL(P->DoStep(p, 1e-3, 1e-3, fmi2True));
    CALL(P->Reset(p));
    CALL(P->SetupExperiment(p, fmi2False, 0.0, 0.0, fmi2False, 0.0));
    CALL(P->EnterInitializationMode(p));
    CALL(P->ExitInitializationMode(p));
    /* Bounded steps: a step a million seconds long ends, with fmi2Discard, at the work limit. */
    CALL(P->DoStep(p, 0.0, 1e6, fmi2True));
    CALL(P->GetRealStatus(p, fmi2LastSuccessfulTime, &t));
    values("last successful time", &t, 1);
    CALL(P->GetStatus(p, fmi2DoStepStatus, &status));
    CALL(P->GetStatus(p, (fmi2StatusKind)99, &status));
    CALL(P->CancelStep(p));
    CALL(P->SetRealInputDerivatives(p, &u1, 1, &order, &one));
    CALL(P->GetRealOutputDerivatives(p, xyz, 1, &order, after));
    CALL(P->GetFMUstate(p, &busy));
    CALL(P->FreeFMUstate(p, &busy));
}

static void states(const Fmu *P, fmi2Component p, const Fmu *K, fmi2Component k) {
    fmi2ValueReference xyz[3] = {7, 8, 9};
    fmi2FMUstate s = NULL, back = NULL, foreign = NULL, none = NULL;
    double at[3], later[3], now[3];
    size_t size = 0;
    fmi2Byte *blob, *bad;
    section("FMU states");
    CALL(P->Reset(p));
    CALL(P->SetupExperiment(p, fmi2False, 0.0, 0.0, fmi2False, 0.0));
    CALL(P->EnterInitializationMode(p));
    CALL(P->ExitInitializationMode(p));
    CALL(P->DoStep(p, 0.0, 0.01, fmi2True));
    CALL(P->GetFMUstate(p, &s));
    CALL(P->GetReal(p, xyz, 3, at));
    CALL(P->DoStep(p, 0.01, 0.01, fmi2True));
    CALL(P->GetReal(p, xyz, 3, later));
    CALL(P->SetFMUstate(p, s));
    CALL(P->GetReal(p, xyz, 3, now));
    printf("  restored: x y z %s\n", memcmp(at, now, sizeof at) == 0 ? "as when taken" : "DIFFERENT");
    CALL(P->SerializedFMUstateSize(p, s, &size));
    printf("  size %lu\n", (unsigned long)size);
    blob = malloc(size), bad = malloc(size);
    CALL(P->SerializeFMUstate(p, s, blob, size));
    CALL(P->SerializeFMUstate(p, s, blob, size - 1));
    CALL(P->SerializeFMUstate(p, s, NULL, size));
    CALL(P->SetFMUstate(p, NULL));
    CALL(P->FreeFMUstate(p, NULL));
    CALL(P->FreeFMUstate(p, &none));
    /* A corrupted blob of every kind is refused and changes nothing. */
    CALL(P->DoStep(p, 0.01, 0.01, fmi2True));
    memcpy(bad, blob, size);
    bad[size / 2] ^= 0x10;
    CALL(P->DeSerializeFMUstate(p, bad, size, &back));
    CALL(P->DeSerializeFMUstate(p, blob, size - 1, &back));
    CALL(P->DeSerializeFMUstate(p, blob, 0, &back));
    CALL(P->DeSerializeFMUstate(p, NULL, size, &back));
    CALL(P->DeSerializeFMUstate(p, blob, size, NULL));
    memset(bad, 0, size);
    CALL(P->DeSerializeFMUstate(p, bad, size, &back));
    memcpy(bad, blob, size);
    bad[8] ^= 0x01; /* in the header */
    CALL(P->DeSerializeFMUstate(p, bad, size, &back));
    CALL(P->GetReal(p, xyz, 3, now));
    printf("  after the refusals: x y z %s\n", memcmp(later, now, sizeof later) == 0 ? "unchanged" : "CHANGED");
    CALL(P->DeSerializeFMUstate(p, blob, size, &back));
    CALL(P->SetFMUstate(p, back));
    CALL(P->GetReal(p, xyz, 3, now));
    printf("  deserialized: x y z %s\n", memcmp(at, now, sizeof at) == 0 ? "as when taken" : "DIFFERENT");
    CALL(K->GetFMUstate(k, &foreign));
    CALL(P->SetFMUstate(p, foreign));
    CALL(P->FreeFMUstate(p, &foreign));
    CALL(K->FreeFMUstate(k, &foreign));
    CALL(P->FreeFMUstate(p, &back));
    CALL(P->FreeFMUstate(p, &s));
    free(blob);
    free(bad);
}

static void logging(const Fmu *P, fmi2Component p) {
    fmi2String bogus[1] = {"bogus"}, all[1] = {"logAll"}, errors[1] = {"logStatusError"};
    fmi2ValueReference x = 7, unknown = 999;
    double got;
    section("debug logging and the overlap guard");
    CALL(P->SetDebugLogging(p, fmi2True, 1, bogus));
    CALL(P->SetDebugLogging(p, fmi2True, 1, NULL));
    CALL(P->SetDebugLogging(p, fmi2True, 1, errors));
    CALL(P->SetDebugLogging(p, fmi2True, 1, all));
    CALL(P->DoStep(p, 0.03, 0.01, fmi2True));
    CALL(P->SetDebugLogging(p, fmi2False, 0, NULL));
    /* A logger that calls into the instance while it logs is refused, and the instance is unharmed. */
    reenter_fmu = P, reenter_component = p, log_hook = reenter;
    CALL(P->GetReal(p, &unknown, 1, &got));
    log_hook = NULL;
    CALL(P->GetReal(p, &x, 1, &got));
}

static void the_end(const Fmu *P, fmi2Component p) {
    fmi2ValueReference x = 7;
    double got;
    section("after fmi2Terminate, and no instance");
    CALL(P->Terminate(p));
    CALL(P->DoStep(p, 0.04, 0.01, fmi2True));
    CALL(P->GetReal(p, &x, 1, &got));
    CALL(P->Terminate(p));
    P->FreeInstance(p);
    CALL(P->GetReal(NULL, &x, 1, &got));
    CALL(P->DoStep(NULL, 0.0, 1e-3, fmi2True));
    CALL(P->Terminate(NULL));
}

static void controller(const Fmu *K, fmi2Component k) {
    fmi2ValueReference xm = 0, enable = 6, k1 = 7, u1 = 10, e_norm = 16, unknown = 999;
    double nan = NAN, inf = INFINITY, seed = 1.0, got[7];
    fmi2Boolean seven = 7;
    section("controller");
    CALL(K->SetReal(k, &xm, 1, &nan));
    CALL(K->SetReal(k, &xm, 1, &inf));
    CALL(K->SetReal(k, &k1, 1, &nan));
    CALL(K->SetBoolean(k, &enable, 1, &seven));
    CALL(K->SetReal(k, &e_norm, 1, &seed));
    CALL(K->GetDirectionalDerivative(k, &unknown, 1, &xm, 1, &seed, got));
    CALL(K->GetDirectionalDerivative(k, &u1, 1, &unknown, 1, &seed, got));
    CALL(K->GetDirectionalDerivative(k, &u1, 1, &xm, 1, NULL, got));
    CALL(K->GetDirectionalDerivative(k, &u1, 1, &k1, 1, &seed, got));
    CALL(K->DoStep(k, 0.0, 1e-3, fmi2True));
    CALL(K->GetReal(k, &u1, 1, got));
    values("u1", got, 1);
}

static void law(const Fmu *L) {
    fmi2ValueReference kind = 2, sample = 25, alpha = 0;
    fmi2Integer nine = 9, random = 4;
    double minus = -1.0, got;
    fmi2Component l = co_simulation(L, "law");
    section("switching law");
    CALL(L->SetupExperiment(l, fmi2False, 0.0, 0.0, fmi2False, 0.0));
    CALL(L->EnterInitializationMode(l));
    CALL(L->SetInteger(l, &kind, 1, &nine));
    CALL(L->SetReal(l, &sample, 1, &minus));
    CALL(L->SetInteger(l, &kind, 1, &random));
    CALL(L->ExitInitializationMode(l));
    CALL(L->GetReal(l, &alpha, 1, &got));
    CALL(L->SetReal(l, &alpha, 1, &got));
    CALL(L->DoStep(l, 0.0, 1e-3, fmi2True));
    L->FreeInstance(l);
}

static void model_exchange(const Fmu *P) {
    fmi2Component m = P->Instantiate("me", fmi2ModelExchange, P->guid, P->resources, &CALLBACKS, fmi2False,
                                     fmi2False);
    double x[4] = {1.0, 2.0, 3.0, 4.0}, nan3[3] = {NAN, 0.0, 0.0}, dx[4], indicator;
    fmi2EventInfo info;
    fmi2Boolean enter, terminate;
    section("model exchange");
    if (!m) die("fmi2Instantiate", "model exchange");
    CALL(P->DoStep(m, 0.0, 1e-3, fmi2True));
    CALL(P->SetupExperiment(m, fmi2False, 0.0, 0.0, fmi2False, 0.0));
    CALL(P->EnterInitializationMode(m));
    CALL(P->ExitInitializationMode(m));
    CALL(P->GetDerivatives(m, dx, 3));
    CALL(P->EnterContinuousTimeMode(m));
    CALL(P->NewDiscreteStates(m, &info));
    CALL(P->NewDiscreteStates(m, NULL));
    CALL(P->EnterContinuousTimeMode(m));
    CALL(P->NewDiscreteStates(m, &info));
    CALL(P->SetContinuousStates(m, x, 2));
    CALL(P->SetContinuousStates(m, x, 4));
    CALL(P->SetContinuousStates(m, nan3, 3));
    CALL(P->SetContinuousStates(m, NULL, 3));
    CALL(P->SetTime(m, NAN));
    CALL(P->SetTime(m, -1.0));
    CALL(P->GetDerivatives(m, dx, 4));
    CALL(P->GetEventIndicators(m, &indicator, 1));
    CALL(P->GetContinuousStates(m, dx, 3));
    values("states", dx, 3);
    CALL(P->CompletedIntegratorStep(m, fmi2True, NULL, &terminate));
    CALL(P->CompletedIntegratorStep(m, fmi2True, &enter, &terminate));
    CALL(P->DoStep(m, 0.0, 1e-3, fmi2True));
    P->FreeInstance(m);
}

void probe(void) {
    const Fmu *P = &FMUS.plant, *K = &FMUS.controller;
    fmi2Component p, k;
    instantiation(P);
    p = co_simulation(P, "p");
    initialization(P, p);
    stepping(P, p);
    k = initialized(K, "k");
    states(P, p, K, k);
    logging(P, p);
    the_end(P, p);
    controller(K, k);
    K->FreeInstance(k);
    law(&FMUS.law);
    model_exchange(P);
}
