/* A minimal hand-written FMI 2.0 co-simulation FMU of the SyncController: the C peer of the project's
 * controller in tools/bench/fmu_vs_c.sh. Same value references and the same law (fmu-controller/src/law.rs):
 * u = [0, zm e1 + xs e3, -ym e1 - xs e2] + (k . e) [1, 1, 1], e = slave - master, outputs brought up to date
 * on the first get after a set. Checks: the instance, the state, each value reference and type, finite values.
 * fmi2GetRealOutputDerivatives: u's derivatives of orders 1..6 along the continuous closed loop, alpha held, by
 * the Taylor recursion of fmu-controller/src/jet.rs (the same products in the same order), up to the highest
 * order asked for. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "fmi2Functions.h"

#define MAX(a, b) ((a) > (b) ? (a) : (b))
#define GUID "{c-peer-SyncController}"
enum { XM, YM, ZM, XS, YS, ZS, ENABLE, K1, K2, K3, U1, U2, U3, E1, E2, E3, E_NORM, ALPHA, N_VARS };
#define MAX_ORDER 6
enum { INSTANTIATED = 1, INIT = 2, DONE = 4 };

typedef struct {
    double v[N_VARS];
    int state, dirty;
    double time;
} Controller;

static const double START[N_VARS] = {0, 0, 0, 0, 0, 0, 1, -8.3652, -40.0038, -0.2767};

static inline void evaluate(Controller *c) {
    double *v = c->v;
    double e1 = v[XS] - v[XM], e2 = v[YS] - v[YM], e3 = v[ZS] - v[ZM];
    if (v[ENABLE] != 0.0) {
        double linear = v[K1] * e1 + v[K2] * e2 + v[K3] * e3;
        v[U1] = linear;
        v[U2] = v[ZM] * e1 + v[XS] * e3 + linear;
        v[U3] = -v[YM] * e1 - v[XS] * e2 + linear;
    } else {
        v[U1] = v[U2] = v[U3] = 0.0;
    }
    v[E1] = e1, v[E2] = e2, v[E3] = e3;
    v[E_NORM] = sqrt(e1 * e1 + e2 * e2 + e3 * e3);
    c->dirty = 0;
}

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String resources,
                              const fmi2CallbackFunctions *functions, fmi2Boolean visible, fmi2Boolean logging) {
    (void)resources, (void)visible, (void)logging;
    if (!name || !*name || type != fmi2CoSimulation || !guid || strcmp(guid, GUID) != 0 || !functions) return NULL;
    Controller *c = calloc(1, sizeof *c);
    if (!c) return NULL;
    memcpy(c->v, START, sizeof START);
    c->state = INSTANTIATED;
    c->dirty = 1;
    return c;
}

void fmi2FreeInstance(fmi2Component c) { free(c); }

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean td, fmi2Real tol, fmi2Real start, fmi2Boolean sd,
                               fmi2Real stop) {
    Controller *p = c;
    (void)td, (void)tol, (void)sd, (void)stop;
    if (!p || p->state != INSTANTIATED) return fmi2Error;
    p->time = start;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
    Controller *p = c;
    if (!p || p->state != INSTANTIATED) return fmi2Error;
    p->state = INIT;
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    Controller *p = c;
    if (!p || p->state != INIT) return fmi2Error;
    p->state = DONE;
    p->dirty = 1;
    return fmi2OK;
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real value[]) {
    Controller *p = c;
    size_t i;
    if (!p || !(p->state & (INIT | DONE))) return fmi2Error;
    if (n && (!vr || !value)) return fmi2Error;
    for (i = 0; i < n; i++)
        if (vr[i] >= N_VARS || vr[i] == ENABLE) return fmi2Error;
    if (p->dirty) evaluate(p);
    for (i = 0; i < n; i++) value[i] = p->v[vr[i]];
    return fmi2OK;
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real value[]) {
    Controller *p = c;
    size_t i;
    if (!p || !(p->state & (INSTANTIATED | INIT | DONE))) return fmi2Error;
    if (n && (!vr || !value)) return fmi2Error;
    for (i = 0; i < n; i++)
        if ((vr[i] >= U1 && vr[i] != ALPHA) || vr[i] == ENABLE || !isfinite(value[i])) return fmi2Error;
    for (i = 0; i < n; i++) p->v[vr[i]] = value[i];
    p->dirty = 1;
    return fmi2OK;
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean no_prior) {
    Controller *p = c;
    (void)no_prior;
    if (!p || p->state != DONE || !(h > 0.0) || fabs(t - p->time) > 1e-9 * MAX(fabs(p->time), h)) return fmi2Error;
    p->time = t + h;
    return fmi2OK;
}

/* The Cauchy coefficient of order j of a b (the sum from its first term, as jet.rs). */
static inline double product(const double *a, const double *b, int j) {
    double sum = a[0] * b[j];
    int i;
    for (i = 1; i <= j; i++) sum += a[i] * b[j - i];
    return sum;
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                        const fmi2Integer order[], fmi2Real value[]) {
    Controller *p = c;
    double x[MAX_ORDER + 1], y[MAX_ORDER + 1], z[MAX_ORDER + 1], e1[MAX_ORDER + 1], e2[MAX_ORDER + 1],
        e3[MAX_ORDER + 1], xs[MAX_ORDER + 1], u[MAX_ORDER + 1][3];
    const double *v;
    double sigma, rho, nu, beta, factorial;
    size_t i;
    int j, top = 0;
    if (!p || p->state != DONE) return fmi2Error;
    if (n && (!vr || !order || !value)) return fmi2Error;
    for (i = 0; i < n; i++) {
        if (vr[i] < U1 || vr[i] > U3 || order[i] < 1 || order[i] > MAX_ORDER) return fmi2Error;
        top = order[i] > top ? order[i] : top;
    }
    v = p->v;
    if (v[ENABLE] == 0.0) {
        for (i = 0; i < n; i++) value[i] = 0.0;
        return fmi2OK;
    }
    x[0] = v[XM], y[0] = v[YM], z[0] = v[ZM];
    e1[0] = v[XS] - v[XM], e2[0] = v[YS] - v[YM], e3[0] = v[ZS] - v[ZM];
    xs[0] = v[XS];
    sigma = 25.0 * v[ALPHA] + 10.0, rho = 28.0 - 35.0 * v[ALPHA], nu = 29.0 * v[ALPHA] - 1.0;
    beta = (v[ALPHA] + 8.0) / 3.0;
    for (j = 0; j <= top; j++) {
        double linear = v[K1] * e1[j] + v[K2] * e2[j] + v[K3] * e3[j], next = j + 1;
        u[j][0] = linear;
        u[j][1] = product(z, e1, j) + product(xs, e3, j) + linear;
        u[j][2] = -product(y, e1, j) - product(xs, e2, j) + linear;
        if (j == top) break;
        x[j + 1] = sigma * (y[j] - x[j]) / next;
        y[j + 1] = (rho * x[j] + nu * y[j] - product(x, z, j)) / next;
        z[j + 1] = (product(x, y, j) - beta * z[j]) / next;
        e1[j + 1] = (sigma * (e2[j] - e1[j]) + linear) / next;
        e2[j + 1] = (rho * e1[j] + nu * e2[j] + linear) / next;
        e3[j + 1] = (-beta * e3[j] + linear) / next;
        xs[j + 1] = x[j + 1] + e1[j + 1];
    }
    /* u^(j) = j! (u)_j, the factorial built as jet.rs builds it. */
    for (i = 0; i < n; i++) {
        factorial = 1.0;
        for (j = 1; j <= order[i]; j++) factorial *= j;
        value[i] = u[order[i]][vr[i] - U1] * factorial;
    }
    return fmi2OK;
}
