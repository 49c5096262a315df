/* The C master's shared parts (master.c): the three FMUs, the logger that writes every message into the
 * transcript, and the settings a case gives its instances. */
#ifndef SYNCFMU_MASTER_H
#define SYNCFMU_MASTER_H

#include <stdio.h>
#include "fmu.h"

typedef struct {
    Fmu plant, controller, law;
} Fmus;

extern Fmus FMUS;
extern const char *const STATUS_NAME[6];
/* The logger of every instance: each message goes to `log_out` as "  log [instance] status category:
 * message", marked when its format was not "%s" (the runtime passes every text through "%s", so that a
 * '%' in a variable's name cannot be read as a conversion). */
extern const fmi2CallbackFunctions CALLBACKS;
extern FILE *log_out;
/* Called by the logger after it wrote a message (the overlap test's re-entrant call); NULL for none. */
extern void (*log_hook)(void);

/* Where a setting goes. */
enum Who { LAW, MASTER, SLAVE, CONTROLLER, N_WHO };

typedef struct {
    enum Who who;
    char type; /* 'R', 'I', 'B' */
    char name[32];
    double real;
    int integer;
} Setting;

#define MAX_SETTINGS 64

void die(const char *what, const char *detail);
fmi2ValueReference need(const Fmu *f, const char *name);
/* Reads "set WHO TYPE NAME VALUE" lines up to "end" (VALUE of a real: its 64 bits in hexadecimal, exact
 * on every C library); returns how many. */
int read_settings(FILE *in, Setting *settings, int max);
/* Applies the settings of `who` to an instance of `f` (in initialization mode). */
void apply_settings(const Fmu *f, fmi2Component c, const Setting *settings, int n, enum Who who);
/* The bits of a double, for transcripts that must compare exactly. */
unsigned long long bits(double x);

/* probe.c: the bad-input matrix, printed as a transcript. */
void probe(void);
/* me.c: model exchange, the plant's derivatives and directional derivatives at a few points, the
 * controller's directional derivatives; and the law's time events for the settings given. */
void me_points(void);
void law_events(const Setting *settings, int n, double duration);

#endif
