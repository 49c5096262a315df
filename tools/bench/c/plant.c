/* A minimal hand-written FMI 2.0 co-simulation FMU of the UnifiedChaoticSystem plant, RK4 only: the C peer
 * of the project's plant in tools/bench/fmu_vs_c.sh. Same value references as the project's table, the same
 * right-hand side and RK4 stage sums in the same order (so both agree bit for bit), the same substep rule.
 * It checks what a careful hand-written FMU checks: the instance, the state, each value reference and type,
 * finite inputs in range, the communication point; a failed step keeps the old state.
 * fmi2SetRealInputDerivatives (issue 19): u1..u3's derivatives of orders 1..6 (alpha's accepted and held), for
 * the next step only, u over it the Taylor polynomial evaluated by Horner's rule at RK4's stage times, as
 * fmu-plant/src/ode/input.rs does (the same coefficients, the same stage times, so the same bits). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "fmi2Functions.h"

#define MAX(a, b) ((a) > (b) ? (a) : (b))
#define GUID "{c-peer-UnifiedChaoticSystem}"
enum { ALPHA, U1, U2, U3, X0, Y0, Z0, X, Y, Z, SOLVER, REL_TOL, ABS_TOL, FIXED_STEP, N_VARS };
enum { INSTANTIATED = 1, INIT = 2, DONE = 4, FAILED = 8, TERMINATED = 16 };

#define MAX_ORDER 6

typedef struct {
    double v[N_VARS];
    int state;
    double time;
    double derivative[MAX_ORDER + 1][3]; /* derivative[j][i]: u_i^(j) at the next step's start */
    int order;                           /* the highest order set for the next step, 0: u held */
} Plant;

static const double START[N_VARS] = {0, 0, 0, 0, 15, 20, 10, 0, 0, 0, 1, 1e-11, 1e-12, 1e-3};

static inline void rhs(double a, const double *s, const double *u, double *d) {
    d[0] = (25.0 * a + 10.0) * (s[1] - s[0]) + u[0];
    d[1] = (28.0 - 35.0 * a) * s[0] + (29.0 * a - 1.0) * s[1] - s[0] * s[2] + u[1];
    d[2] = s[0] * s[1] - (a + 8.0) / 3.0 * s[2] + u[2];
}

static inline void rk4(double a, const double *u, double *x, double h) {
    double k1[3], k2[3], k3[3], k4[3], s[3];
    int i;
    rhs(a, x, u, k1);
    for (i = 0; i < 3; i++) s[i] = x[i] + h * (0.5 * k1[i]);
    rhs(a, s, u, k2);
    for (i = 0; i < 3; i++) s[i] = x[i] + h * (0.5 * k2[i]);
    rhs(a, s, u, k3);
    for (i = 0; i < 3; i++) s[i] = x[i] + h * (1.0 * k3[i]);
    rhs(a, s, u, k4);
    for (i = 0; i < 3; i++)
        x[i] = x[i] + h * ((((1.0 / 6.0) * k1[i] + (1.0 / 3.0) * k2[i]) + (1.0 / 3.0) * k3[i]) + (1.0 / 6.0) * k4[i]);
}

/* u(t_k + tau) by Horner's rule over coefficient[0..order]. */
static inline void horner(const double (*coefficient)[3], int order, double tau, double *u) {
    int i, j;
    for (i = 0; i < 3; i++) {
        u[i] = coefficient[order][i];
        for (j = order - 1; j >= 0; j--) u[i] = u[i] * tau + coefficient[j][i];
    }
}

/* RK4 with u the polynomial, over [ti, ti + h] of the step that starts at t. */
static inline void rk4_taylor(double a, const double (*coefficient)[3], int order, double t, double ti, double *x,
                              double h) {
    double k1[3], k2[3], k3[3], k4[3], s[3], u[3];
    int i;
    horner(coefficient, order, ti - t, u);
    rhs(a, x, u, k1);
    horner(coefficient, order, (ti + h / 2.0) - t, u);
    for (i = 0; i < 3; i++) s[i] = x[i] + h * (0.5 * k1[i]);
    rhs(a, s, u, k2);
    for (i = 0; i < 3; i++) s[i] = x[i] + h * (0.5 * k2[i]);
    rhs(a, s, u, k3);
    horner(coefficient, order, (ti + h) - t, u);
    for (i = 0; i < 3; i++) s[i] = x[i] + h * (1.0 * k3[i]);
    rhs(a, s, u, k4);
    for (i = 0; i < 3; i++)
        x[i] = x[i] + h * ((((1.0 / 6.0) * k1[i] + (1.0 / 3.0) * k2[i]) + (1.0 / 3.0) * k3[i]) + (1.0 / 6.0) * k4[i]);
}

/* Substeps of at most `substep` from t0 to t1; a span that is a whole multiple of the substep up to the
 * rounding of t takes exactly that many (the project's fmu-plant/src/ode/rk4.rs rule). */
static long substeps(double t0, double t1, double substep) {
    double slack = 8.0 * 2.220446049250313e-16 * MAX(fabs(t0), fabs(t1));
    double n = ceil((t1 - t0 - slack) / substep);
    return n < 1.0 ? 1 : (long)n;
}

/* The step's substeps with u the polynomial of the derivatives set: out of line, so that the held step
 * (fmu_vs_c.sh's rows) compiles as it did before the C peer took input derivatives. */
static __attribute__((noinline)) void taylor_substeps(const Plant *p, double t, double t1, long n, double substep,
                                                      double *x) {
    /* coefficient j = u^(j) / j!, the factorial built as input.rs builds it */
    double coefficient[MAX_ORDER + 1][3], factorial = 1.0;
    long i;
    int j, k;
    memcpy(coefficient[0], &p->v[U1], sizeof coefficient[0]);
    for (j = 1; j <= p->order; j++) {
        factorial *= j;
        for (k = 0; k < 3; k++) coefficient[j][k] = p->derivative[j][k] / factorial;
    }
    for (i = 0; i < n; i++) {
        double ti = t + (double)i * substep;
        rk4_taylor(p->v[ALPHA], (const double (*)[3])coefficient, p->order, t, ti, x, i + 1 == n ? t1 - ti : substep);
    }
}

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String resources,
                              const fmi2CallbackFunctions *functions, fmi2Boolean visible, fmi2Boolean logging) {
    (void)resources, (void)visible, (void)logging;
    if (!name || !*name || type != fmi2CoSimulation || !guid || strcmp(guid, GUID) != 0 || !functions) return NULL;
    Plant *p = calloc(1, sizeof *p);
    if (!p) return NULL;
    memcpy(p->v, START, sizeof START);
    p->state = INSTANTIATED;
    return p;
}

void fmi2FreeInstance(fmi2Component c) { free(c); }

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean td, fmi2Real tol, fmi2Real start, fmi2Boolean sd,
                               fmi2Real stop) {
    Plant *p = c;
    (void)td, (void)tol, (void)sd, (void)stop;
    if (!p || p->state != INSTANTIATED) return fmi2Error;
    p->time = start;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
    Plant *p = c;
    if (!p || p->state != INSTANTIATED) return fmi2Error;
    p->state = INIT;
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    Plant *p = c;
    if (!p || p->state != INIT) return fmi2Error;
    p->v[X] = p->v[X0], p->v[Y] = p->v[Y0], p->v[Z] = p->v[Z0];
    p->state = DONE;
    return fmi2OK;
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real value[]) {
    Plant *p = c;
    size_t i;
    if (!p || !(p->state & (INIT | DONE | FAILED | TERMINATED))) return fmi2Error;
    if (n && (!vr || !value)) return fmi2Error;
    for (i = 0; i < n; i++)
        if (vr[i] >= N_VARS || vr[i] == SOLVER) return fmi2Error;
    for (i = 0; i < n; i++) value[i] = p->v[vr[i]];
    return fmi2OK;
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real value[]) {
    Plant *p = c;
    size_t i;
    if (!p || !(p->state & (INSTANTIATED | INIT | DONE))) return fmi2Error;
    if (n && (!vr || !value)) return fmi2Error;
    for (i = 0; i < n; i++) {
        if (vr[i] >= N_VARS || vr[i] == SOLVER || (vr[i] >= X && vr[i] <= Z) || !isfinite(value[i])) return fmi2Error;
        if (p->state == DONE && vr[i] > U3) return fmi2Error;
        if (vr[i] == ALPHA && !(value[i] >= 0.0 && value[i] <= 1.0)) return fmi2Error;
    }
    for (i = 0; i < n; i++) p->v[vr[i]] = value[i];
    return fmi2OK;
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean no_prior) {
    Plant *p = c;
    double x[3], t1 = t + h, substep;
    long i, n;
    (void)no_prior;
    if (!p || p->state != DONE) return fmi2Error;
    if (!(h > 0.0 && isfinite(h)) || !isfinite(t) || fabs(t - p->time) > 1e-9 * MAX(fabs(p->time), h))
        return fmi2Error;
    substep = p->v[FIXED_STEP];
    n = substeps(t, t1, substep);
    memcpy(x, &p->v[X], sizeof x);
    if (p->order > 0) {
        taylor_substeps(p, t, t1, n, substep, x);
    } else {
        for (i = 0; i < n; i++) {
            double ti = t + (double)i * substep;
            rk4(p->v[ALPHA], &p->v[U1], x, i + 1 == n ? t1 - ti : substep);
        }
    }
    if (!(isfinite(x[0]) && isfinite(x[1]) && isfinite(x[2]))) {
        p->state = FAILED;
        return fmi2Discard;
    }
    memcpy(&p->v[X], x, sizeof x);
    p->time = t1;
    if (p->order) memset(p->derivative, 0, sizeof p->derivative), p->order = 0; /* for this step only */
    return fmi2OK;
}

fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                       const fmi2Integer order[], const fmi2Real value[]) {
    Plant *p = c;
    size_t i;
    if (!p || !(p->state & (INSTANTIATED | INIT | DONE))) return fmi2Error;
    if (n && (!vr || !order || !value)) return fmi2Error;
    for (i = 0; i < n; i++)
        if (!(vr[i] == ALPHA || (vr[i] >= U1 && vr[i] <= U3)) || order[i] < 1 || order[i] > MAX_ORDER
            || !isfinite(value[i]))
            return fmi2Error;
    for (i = 0; i < n; i++) {
        if (vr[i] == ALPHA) continue; /* held over the step */
        p->derivative[order[i]][vr[i] - U1] = value[i];
        p->order = order[i] > p->order ? order[i] : p->order;
    }
    return fmi2OK;
}
