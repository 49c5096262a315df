/* A C master of the project's FMUs, built for Linux (linux64 binaries) and for Windows with MinGW (win64
 * binaries, run here under Wine): the same source drives both, so their transcripts and trajectories can
 * be compared (tests/test_windows.py). One process runs many cases, read from stdin, one command a line:
 *
 *   load DIR                 the three FMUs unpacked in DIR/<modelIdentifier>/
 *   exports                  the standard names each binary lacks, its fmi2GetTypesPlatform and Version
 *   describe ID FILE         writes what the binary of ID says its modelDescription.xml is
 *   cosim FILE H N           the four-instance loop of python/src/syncfmu/cosim.py, N steps of H (its bits, hex); the
 *                            settings follow ("set ...", "end"); FILE gets one row of 16 doubles a point
 *   probe                    the bad-input matrix (probe.c)
 *   me                       model exchange at a few points (me.c)
 *   events DURATION          the law's time events up to DURATION (bits), settings follow (me.c)
 *   cycles ID N              N instantiate / step / free cycles, and the process's memory around them
 *
 * Every answer goes to stdout; a failure of the master itself exits with status 1. */
#include "master.h"

#include <stdarg.h>
#ifndef _WIN32
#include <malloc.h>
#endif
#include <stdlib.h>
#include <string.h>

#ifdef _WIN32
#include <fcntl.h>
#include <io.h>
#include <windows.h>
#include <psapi.h>
#endif

Fmus FMUS;
const char *const STATUS_NAME[6] = {"OK", "Warning", "Discard", "Error", "Fatal", "Pending"};
FILE *log_out;
void (*log_hook)(void);

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status, fmi2String category,
                   fmi2String message, ...) {
    char text[2048];
    va_list args;
    (void)env;
    va_start(args, message);
    vsnprintf(text, sizeof text, message, args);
    va_end(args);
    fprintf(log_out, "  log [%s] %s %s: %s%s\n", name ? name : "(NULL)",
            (unsigned)status < 6 ? STATUS_NAME[status] : "(bad status)", category ? category : "(NULL)", text,
            strcmp(message, "%s") == 0 ? "" : "   <- format not \"%s\"");
    if (log_hook) log_hook();
}

const fmi2CallbackFunctions CALLBACKS = {logger, calloc, free, NULL, NULL};

void die(const char *what, const char *detail) {
    fflush(stdout);
    fprintf(stderr, "master: %s: %s\n", what, detail);
    exit(1);
}

fmi2ValueReference need(const Fmu *f, const char *name) {
    const FmuVariable *v = fmu_variable(f, name);
    if (!v) die("no variable", name);
    return v->vr;
}

unsigned long long bits(double x) {
    unsigned long long b;
    memcpy(&b, &x, sizeof b);
    return b;
}

static double from_bits(const char *hex) {
    unsigned long long b = strtoull(hex, NULL, 16);
    double x;
    memcpy(&x, &b, sizeof x);
    return x;
}

static void ok(fmi2Status s, const char *who, const char *call) {
    if (s != fmi2OK) {
        char what[128];
        snprintf(what, sizeof what, "%s: %s", who, call);
        die(what, STATUS_NAME[(unsigned)s < 6 ? s : 5]);
    }
}

int read_settings(FILE *in, Setting *settings, int max) {
    static const char *const WHO[N_WHO] = {"law", "master", "slave", "controller"};
    char line[512], who[32], type[16], name[32], value[64];
    int n = 0, w;
    while (fgets(line, sizeof line, in)) {
        if (strncmp(line, "end", 3) == 0) return n;
        if (sscanf(line, "set %31s %15s %31s %63s", who, type, name, value) != 4 || n == max)
            die("a setting must read: set WHO real|int|bool NAME VALUE", line);
        for (w = 0; w < N_WHO && strcmp(WHO[w], who) != 0; w++) continue;
        if (w == N_WHO) die("no such instance", who);
        settings[n].who = (enum Who)w;
        settings[n].type = type[0] == 'r' ? 'R' : type[0] == 'i' ? 'I' : 'B';
        snprintf(settings[n].name, sizeof settings[n].name, "%s", name);
        settings[n].real = settings[n].type == 'R' ? from_bits(value) : 0.0;
        settings[n].integer = atoi(value);
        n++;
    }
    die("settings", "no \"end\"");
    return n;
}

void apply_settings(const Fmu *f, fmi2Component c, const Setting *settings, int n, enum Who who) {
    int i;
    for (i = 0; i < n; i++) {
        const Setting *s = &settings[i];
        fmi2ValueReference vr;
        if (s->who != who) continue;
        vr = need(f, s->name);
        if (s->type == 'R') ok(f->SetReal(c, &vr, 1, &s->real), s->name, "fmi2SetReal");
        else if (s->type == 'I') ok(f->SetInteger(c, &vr, 1, &s->integer), s->name, "fmi2SetInteger");
        else ok(f->SetBoolean(c, &vr, 1, &s->integer), s->name, "fmi2SetBoolean");
    }
}

/* The loop of python/src/syncfmu/cosim.py (fixed step): read law, master and slave outputs at t -> set the controller's
 * inputs -> read u -> set the slave's u and both plants' alpha -> doStep every FMU from t to t + h. A step
 * that fails ends the run (the rows up to it are written). */
static void cosim(const char *file, double h, long n, const Setting *settings, int n_settings) {
    static const char *const NAMES[N_WHO] = {"law", "master", "slave", "controller"};
    const Fmu *fmus[N_WHO] = {&FMUS.law, &FMUS.plant, &FMUS.plant, &FMUS.controller};
    fmi2Component c[N_WHO];
    fmi2ValueReference alpha_vr = need(&FMUS.law, "alpha"), enable_vr = need(&FMUS.law, "enable"),
                       xyz[3] = {need(&FMUS.plant, "x"), need(&FMUS.plant, "y"), need(&FMUS.plant, "z")},
                       u_in[3] = {need(&FMUS.plant, "u1"), need(&FMUS.plant, "u2"), need(&FMUS.plant, "u3")},
                       plant_alpha = need(&FMUS.plant, "alpha"), c_enable = need(&FMUS.controller, "enable"),
                       c_in[6], c_out[7];
    static const char *const INPUT_NAMES[6] = {"xm", "ym", "zm", "xs", "ys", "zs"},
                             *const OUTPUT_NAMES[7] = {"u1", "u2", "u3", "e1", "e2", "e3", "e_norm"};
    double stop = n * h, row[16];
    long i, rows = 0;
    int w, j;
    const char *stopped = "no";
    FILE *out = fopen(file, "wb");
    if (!out) die("cannot write", file);
    for (j = 0; j < 6; j++) c_in[j] = need(&FMUS.controller, INPUT_NAMES[j]);
    for (j = 0; j < 7; j++) c_out[j] = need(&FMUS.controller, OUTPUT_NAMES[j]);
    for (w = 0; w < N_WHO; w++) {
        c[w] = fmus[w]->Instantiate(NAMES[w], fmi2CoSimulation, fmus[w]->guid, fmus[w]->resources, &CALLBACKS,
                                    fmi2False, fmi2False);
        if (!c[w]) die("fmi2Instantiate", NAMES[w]);
        ok(fmus[w]->SetupExperiment(c[w], fmi2False, 0.0, 0.0, fmi2True, stop), NAMES[w], "fmi2SetupExperiment");
        ok(fmus[w]->EnterInitializationMode(c[w]), NAMES[w], "fmi2EnterInitializationMode");
    }
    for (w = 0; w < N_WHO; w++) apply_settings(fmus[w], c[w], settings, n_settings, (enum Who)w);
    for (w = 0; w < N_WHO; w++) ok(fmus[w]->ExitInitializationMode(c[w]), NAMES[w], "fmi2ExitInitializationMode");
    for (i = 0;; i++) {
        double t = i * h, alpha, m[3], s[3], states[6], y[7];
        fmi2Boolean enable;
        ok(FMUS.law.GetReal(c[LAW], &alpha_vr, 1, &alpha), "law", "fmi2GetReal");
        ok(FMUS.law.GetBoolean(c[LAW], &enable_vr, 1, &enable), "law", "fmi2GetBoolean");
        ok(FMUS.plant.GetReal(c[MASTER], xyz, 3, m), "master", "fmi2GetReal");
        ok(FMUS.plant.GetReal(c[SLAVE], xyz, 3, s), "slave", "fmi2GetReal");
        memcpy(states, m, sizeof m);
        memcpy(states + 3, s, sizeof s);
        ok(FMUS.controller.SetReal(c[CONTROLLER], c_in, 6, states), "controller", "fmi2SetReal");
        ok(FMUS.controller.SetBoolean(c[CONTROLLER], &c_enable, 1, &enable), "controller", "fmi2SetBoolean");
        ok(FMUS.controller.GetReal(c[CONTROLLER], c_out, 7, y), "controller", "fmi2GetReal");
        row[0] = t, row[1] = alpha, row[2] = enable != 0;
        memcpy(row + 3, states, sizeof states);
        memcpy(row + 9, y, sizeof y);
        if (fwrite(row, sizeof row, 1, out) != 1) die("cannot write", file);
        rows++;
        if (i == n) break;
        ok(FMUS.plant.SetReal(c[SLAVE], u_in, 3, y), "slave", "fmi2SetReal");
        ok(FMUS.plant.SetReal(c[MASTER], &plant_alpha, 1, &alpha), "master", "fmi2SetReal");
        ok(FMUS.plant.SetReal(c[SLAVE], &plant_alpha, 1, &alpha), "slave", "fmi2SetReal");
        for (w = 0; w < N_WHO; w++)
            if (fmus[w]->DoStep(c[w], t, h, fmi2True) != fmi2OK) break;
        if (w < N_WHO) {
            stopped = NAMES[w];
            break;
        }
    }
    for (w = 0; w < N_WHO; w++) fmus[w]->FreeInstance(c[w]);
    fclose(out);
    printf("cosim %s: %ld rows, failed step: %s\n", file, rows, stopped);
}

/* The bytes the C heap holds for the program (the FMUs' Rust code allocates through it: HeapAlloc on the
 * process heap on Windows, malloc on Linux), counted by the allocator itself: busy blocks of HeapWalk,
 * mallinfo2's in-use bytes. And the pages the process has resident (working set, VmRSS). */
static void memory(double *heap, double *resident) {
#ifdef _WIN32
    PROCESS_HEAP_ENTRY entry;
    PROCESS_MEMORY_COUNTERS counters;
    HANDLE process_heap = GetProcessHeap();
    *heap = 0.0;
    entry.lpData = NULL;
    if (!HeapLock(process_heap)) die("HeapLock", "failed");
    while (HeapWalk(process_heap, &entry))
        if (entry.wFlags & PROCESS_HEAP_ENTRY_BUSY) *heap += (double)entry.cbData;
    HeapUnlock(process_heap);
    if (!GetProcessMemoryInfo(GetCurrentProcess(), &counters, sizeof counters)) die("GetProcessMemoryInfo", "failed");
    *resident = (double)counters.WorkingSetSize;
#else
    struct mallinfo2 info = mallinfo2();
    long pages, resident_pages;
    FILE *statm = fopen("/proc/self/statm", "r");
    *heap = (double)info.uordblks + (double)info.hblkhd;
    if (!statm || fscanf(statm, "%ld %ld", &pages, &resident_pages) != 2) die("/proc/self/statm", "unreadable");
    fclose(statm);
    *resident = resident_pages * 4096.0;
#endif
}

/* One life of an instance: instantiate, initialize, a step, an FMU state taken and freed, free. */
static void cycle(const Fmu *f) {
    fmi2Component c = f->Instantiate("cycle", fmi2CoSimulation, f->guid, f->resources, &CALLBACKS, fmi2False,
                                     fmi2False);
    fmi2FMUstate state = NULL;
    if (!c) die("fmi2Instantiate", f->identifier);
    ok(f->SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0), f->identifier, "fmi2SetupExperiment");
    ok(f->EnterInitializationMode(c), f->identifier, "fmi2EnterInitializationMode");
    ok(f->ExitInitializationMode(c), f->identifier, "fmi2ExitInitializationMode");
    ok(f->DoStep(c, 0.0, 1e-3, fmi2True), f->identifier, "fmi2DoStep");
    ok(f->GetFMUstate(c, &state), f->identifier, "fmi2GetFMUstate");
    ok(f->FreeFMUstate(c, &state), f->identifier, "fmi2FreeFMUstate");
    f->FreeInstance(c);
}

static void cycles(const Fmu *f, long n) {
    long i;
    double heap[2], resident[2];
    /* A tenth first, so that the allocator's pools and the runtime's lazily made tables exist. */
    for (i = 0; i < n / 10; i++) cycle(f);
    memory(&heap[0], &resident[0]);
    for (i = 0; i < n; i++) cycle(f);
    memory(&heap[1], &resident[1]);
    printf("cycles %s %ld: heap in use before %.0f after %.0f bytes, resident before %.0f after %.0f bytes\n",
           f->identifier, n, heap[0], heap[1], resident[0], resident[1]);
}

static const Fmu *by_identifier(const char *id) {
    if (strcmp(id, FMUS.plant.identifier) == 0) return &FMUS.plant;
    if (strcmp(id, FMUS.controller.identifier) == 0) return &FMUS.controller;
    if (strcmp(id, FMUS.law.identifier) == 0) return &FMUS.law;
    die("no FMU", id);
    return NULL;
}

static void exports(void) {
    const Fmu *all[3] = {&FMUS.plant, &FMUS.controller, &FMUS.law};
    int k;
    for (k = 0; k < 3; k++)
        printf("exports %s: missing [%s] syncfmu [%s %s] types platform %s version %s\n", all[k]->identifier,
               all[k]->missing, all[k]->ModelDescription ? "description" : "-",
               all[k]->Documentation ? "documentation" : "-", all[k]->GetTypesPlatform(), all[k]->GetVersion());
}

static void describe(const char *id, const char *file) {
    const Fmu *f = by_identifier(id);
    const char *xml = f->ModelDescription ? f->ModelDescription() : NULL;
    FILE *out;
    if (!xml) die("no syncfmuModelDescription in", id);
    if (!(out = fopen(file, "wb")) || fwrite(xml, 1, strlen(xml), out) != strlen(xml)) die("cannot write", file);
    fclose(out);
    printf("describe %s: %lu bytes\n", id, (unsigned long)strlen(xml));
}

int main(void) {
    static Setting settings[MAX_SETTINGS];
    char line[1400], a[1200], b[1200], c[64];
    char error[1400];
    log_out = stdout;
#ifdef _WIN32
    /* "\n" as on Linux, not "\r\n": the transcripts of both platforms compare byte for byte. */
    _setmode(_fileno(stdout), _O_BINARY);
#endif
    while (fgets(line, sizeof line, stdin)) {
        int n;
        line[strcspn(line, "\r\n")] = 0;
        if (sscanf(line, "load %1199s", a) == 1) {
            if (fmu_load(&FMUS.plant, a, "UnifiedChaoticSystem", error, sizeof error)
                || fmu_load(&FMUS.controller, a, "SyncController", error, sizeof error)
                || fmu_load(&FMUS.law, a, "SwitchingLaw", error, sizeof error))
                die("load", error);
            printf("loaded %s binaries from %s\n", FMU_PLATFORM, a);
        } else if (strcmp(line, "exports") == 0) {
            exports();
        } else if (sscanf(line, "describe %1199s %1199s", a, b) == 2) {
            describe(a, b);
        } else if (sscanf(line, "cosim %1199s %1199s %63s", a, b, c) == 3) {
            n = read_settings(stdin, settings, MAX_SETTINGS);
            cosim(a, from_bits(b), atol(c), settings, n);
        } else if (strcmp(line, "probe") == 0) {
            probe();
        } else if (strcmp(line, "me") == 0) {
            me_points();
        } else if (sscanf(line, "events %1199s", a) == 1) {
            n = read_settings(stdin, settings, MAX_SETTINGS);
            law_events(settings, n, from_bits(a));
        } else if (sscanf(line, "cycles %1199s %63s", a, c) == 2) {
            cycles(by_identifier(a), atol(c));
        } else if (line[0]) {
            die("unknown command", line);
        }
        fflush(stdout);
    }
    return 0;
}
