/* Loading an unpacked FMI 3.0 FMU for the benchmark's master (master.c), as a C importer does on Linux: the
 * instantiation token and the variables from modelDescription.xml, the binary of binaries/x86_64-linux/,
 * and the FMI 3.0 functions the benchmark calls resolved by their standard names (fmi3FunctionTypes.h). */
#ifndef SYNCFMU_BENCH_FMU3_H
#define SYNCFMU_BENCH_FMU3_H

#include <stddef.h>
#include "fmi3FunctionTypes.h"

#define FMU3_MAX_VARS 64

typedef struct {
    char name[32];
    fmi3ValueReference vr;
} Fmu3Variable;

#define FMU3_FUNCTIONS(X)                                                                                       \
    X(InstantiateCoSimulation) X(FreeInstance) X(EnterInitializationMode) X(ExitInitializationMode)            \
    X(GetFloat64) X(SetFloat64) X(SetInt32) X(DoStep)

typedef struct {
    char identifier[64], token[128], resources[1200], library[1200];
    Fmu3Variable vars[FMU3_MAX_VARS];
    int n_vars;
    void *handle;
#define FMU3_FIELD(name) fmi3##name##TYPE *name;
    FMU3_FUNCTIONS(FMU3_FIELD)
#undef FMU3_FIELD
} Fmu3;

/* 1 if DIR/<identifier>/modelDescription.xml says fmiVersion="3.0". */
int fmu3_is_fmi3(const char *dir, const char *identifier);

/* Loads DIR/<identifier>/. 0 on success; otherwise -1 with the reason in `error`. */
int fmu3_load(Fmu3 *f, const char *dir, const char *identifier, char *error, size_t size);

/* The value reference of a variable, -1 if the FMU has none of that name. */
long fmu3_vr(const Fmu3 *f, const char *name);

/* The benchmark's timed calls (calls3.c), as master.c's FMI 2.0 ones: ns per call by fmu3_clock. */
extern double (*fmu3_clock)(void);
void load3(Fmu3 *f, const char *dir, const char *model);
double plant_steps3(const Fmu3 *f, int solver, long steps, double *state);
double controller_calls3(const Fmu3 *f, long calls);
double instantiations3(const Fmu3 *f, long n);

#endif
