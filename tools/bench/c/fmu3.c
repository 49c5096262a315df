/* Loading an unpacked FMI 3.0 FMU (fmu3.h). */
#include "fmu3.h"

#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmu.h"

static int fail(char *error, size_t size, const char *what, const char *detail) {
    snprintf(error, size, "%s: %s", what, detail);
    return -1;
}

int fmu3_is_fmi3(const char *dir, const char *identifier) {
    char path[1200], version[16];
    long length;
    char *xml, *p;
    int three;
    snprintf(path, sizeof path, "%s/%s/modelDescription.xml", dir, identifier);
    if (!(xml = fmu_read_file(path, &length))) return 0;
    p = strstr(xml, "<fmiModelDescription");
    three = p && fmu_attribute(p, "fmiVersion", version, sizeof version) && strncmp(version, "3.", 2) == 0;
    free(xml);
    return three;
}

int fmu3_load(Fmu3 *f, const char *dir, const char *identifier, char *error, size_t size) {
    char path[1200];
    const char *p, *end;
    char *xml;
    long length;
    memset(f, 0, sizeof *f);
    snprintf(f->identifier, sizeof f->identifier, "%s", identifier);
    snprintf(path, sizeof path, "%s/%s/modelDescription.xml", dir, identifier);
    if (!(xml = fmu_read_file(path, &length))) return fail(error, size, "cannot read", path);
    if (!(p = strstr(xml, "<fmiModelDescription"))
        || !fmu_attribute(p, "instantiationToken", f->token, sizeof f->token)) {
        free(xml);
        return fail(error, size, "no instantiationToken in", path);
    }
    /* Every element of <ModelVariables> is one variable (<Float64 .../>, <Int32 .../>, <Boolean .../>). */
    p = strstr(xml, "<ModelVariables>");
    end = p ? strstr(p, "</ModelVariables>") : NULL;
    if (!p || !end) {
        free(xml);
        return fail(error, size, "no ModelVariables in", path);
    }
    for (p = strchr(p + 1, '<'); p && p < end && f->n_vars < FMU3_MAX_VARS; p = strchr(p + 1, '<')) {
        Fmu3Variable *v = &f->vars[f->n_vars];
        char number[32];
        if (p[1] == '/' || !fmu_attribute(p, "name", v->name, sizeof v->name)
            || !fmu_attribute(p, "valueReference", number, sizeof number))
            continue; /* a closing tag, or an element inside a variable (<Dimension>, <Alias>) */
        v->vr = (fmi3ValueReference)strtoul(number, NULL, 10);
        f->n_vars++;
    }
    free(xml);
    /* FMI 3.0 §2.3.1: the resources folder as a native path ending in a separator. */
    snprintf(f->resources, sizeof f->resources, "%s/%s/resources/", dir, identifier);
    snprintf(f->library, sizeof f->library, "%s/%s/binaries/x86_64-linux/%s.so", dir, identifier, identifier);
    if (!(f->handle = dlopen(f->library, RTLD_NOW | RTLD_LOCAL)))
        return fail(error, size, "dlopen", dlerror());
#define FMU3_RESOLVE(name)                                                                                      \
    if (!(*(void **)&f->name = dlsym(f->handle, "fmi3" #name))) return fail(error, size, "missing", "fmi3" #name);
    FMU3_FUNCTIONS(FMU3_RESOLVE)
#undef FMU3_RESOLVE
    return 0;
}

long fmu3_vr(const Fmu3 *f, const char *name) {
    int i;
    for (i = 0; i < f->n_vars; i++)
        if (strcmp(f->vars[i].name, name) == 0) return (long)f->vars[i].vr;
    return -1;
}
