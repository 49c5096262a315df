/* Loading an unpacked FMI 2.0 FMU the way a C importer does, on Linux (binaries/linux64/<id>.so, dlopen) and
 * on Windows (binaries/win64/<id>.dll, LoadLibrary): the GUID and the variables from modelDescription.xml,
 * and every function of the FMI 2.0 C API resolved by its standard name. Shared by the C master
 * (tools/c-master/master.c) and the benchmark's master (tools/bench/c/master.c). */
#ifndef SYNCFMU_FMU_H
#define SYNCFMU_FMU_H

#include <stddef.h>
#include "fmi2FunctionTypes.h"

#define FMU_MAX_VARS 64

/* The FMI 2.0 platform folder this program loads binaries from. */
#ifdef _WIN32
#define FMU_PLATFORM "win64"
#define FMU_SUFFIX ".dll"
#else
#define FMU_PLATFORM "linux64"
#define FMU_SUFFIX ".so"
#endif

typedef struct {
    char name[32];
    fmi2ValueReference vr;
    char type; /* 'R' Real, 'I' Integer, 'B' Boolean, 'S' String */
} FmuVariable;

/* Every function of the FMI 2.0 API, common, model exchange and co-simulation (fmi2FunctionTypes.h). */
#define FMU_FUNCTIONS(X)                                                                                          \
    X(GetTypesPlatform) X(GetVersion) X(SetDebugLogging) X(Instantiate) X(FreeInstance) X(SetupExperiment)        \
    X(EnterInitializationMode) X(ExitInitializationMode) X(Terminate) X(Reset) X(GetReal) X(GetInteger)          \
    X(GetBoolean) X(GetString) X(SetReal) X(SetInteger) X(SetBoolean) X(SetString) X(GetFMUstate) X(SetFMUstate) \
    X(FreeFMUstate) X(SerializedFMUstateSize) X(SerializeFMUstate) X(DeSerializeFMUstate)                        \
    X(GetDirectionalDerivative) X(EnterEventMode) X(NewDiscreteStates) X(EnterContinuousTimeMode)                \
    X(CompletedIntegratorStep) X(SetTime) X(SetContinuousStates) X(GetDerivatives) X(GetEventIndicators)         \
    X(GetContinuousStates) X(GetNominalsOfContinuousStates) X(SetRealInputDerivatives)                           \
    X(GetRealOutputDerivatives) X(DoStep) X(CancelStep) X(GetStatus) X(GetRealStatus) X(GetIntegerStatus)        \
    X(GetBooleanStatus) X(GetStringStatus)

typedef const char *FmuTextFunction(void);

typedef struct {
    char identifier[64], guid[128], resources[1200], library[1200];
    FmuVariable vars[FMU_MAX_VARS];
    int n_vars;
    void *handle;
#define FMU_FIELD(name) fmi2##name##TYPE *name;
    FMU_FUNCTIONS(FMU_FIELD)
#undef FMU_FIELD
    /* The project's own exports (fmu-runtime's export_fmi2!): the description and documentation the
     * binary was built with. NULL in an FMU that has none (the benchmark's C peer). */
    FmuTextFunction *ModelDescription, *Documentation;
    /* The standard names that did not resolve, space-separated (empty: all 44 did). */
    char missing[1024];
} Fmu;

/* Loads DIR/<identifier>/ (modelDescription.xml and the binary of FMU_PLATFORM). 0 on success; otherwise
 * -1 with the reason in `error`. */
int fmu_load(Fmu *f, const char *dir, const char *identifier, char *error, size_t size);

/* The variable of that name, NULL if none. */
const FmuVariable *fmu_variable(const Fmu *f, const char *name);

/* The attribute `attr="..."` of the XML element starting at `p` (before its '>'), copied into out; 0 if it
 * has none (or it does not fit). */
int fmu_attribute(const char *p, const char *attr, char *out, size_t size);

/* A whole file, NUL-terminated (NULL if unreadable); *size gets its length. */
char *fmu_read_file(const char *path, long *size);

#endif
