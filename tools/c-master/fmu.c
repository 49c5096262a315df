/* Loading an unpacked FMU (fmu.h). */
#include "fmu.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef _WIN32
#include <windows.h>
#else
#include <dlfcn.h>
#endif

char *fmu_read_file(const char *path, long *size) {
    FILE *file = fopen(path, "rb");
    char *text;
    if (!file) return NULL;
    fseek(file, 0, SEEK_END);
    *size = ftell(file);
    rewind(file);
    text = calloc(*size + 1, 1);
    if (text && fread(text, 1, *size, file) != (size_t)*size) {
        free(text);
        text = NULL;
    }
    fclose(file);
    return text;
}

int fmu_attribute(const char *p, const char *attr, char *out, size_t size) {
    char key[64];
    const char *end = strchr(p, '>'), *at, *close;
    snprintf(key, sizeof key, " %s=\"", attr);
    at = strstr(p, key);
    if (!at || (end && at > end)) return 0;
    at += strlen(key);
    close = strchr(at, '"');
    if (!close || (size_t)(close - at) >= size) return 0;
    memcpy(out, at, close - at);
    out[close - at] = 0;
    return 1;
}

static int fail(char *error, size_t size, const char *what, const char *detail) {
    snprintf(error, size, "%s: %s", what, detail);
    return -1;
}

static void *open_library(const char *path, char *error, size_t size) {
#ifdef _WIN32
    char native[1200];
    size_t i;
    void *handle;
    /* LoadLibrary wants backslashes. */
    for (i = 0; path[i] && i + 1 < sizeof native; i++) native[i] = path[i] == '/' ? '\\' : path[i];
    native[i] = 0;
    handle = (void *)LoadLibraryA(native);
    if (!handle) snprintf(error, size, "LoadLibrary %s: error %lu", native, (unsigned long)GetLastError());
    return handle;
#else
    void *handle = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!handle) snprintf(error, size, "dlopen: %s", dlerror());
    return handle;
#endif
}

static void *symbol(void *handle, const char *name) {
#ifdef _WIN32
    return (void *)GetProcAddress((HMODULE)handle, name);
#else
    return dlsym(handle, name);
#endif
}

int fmu_load(Fmu *f, const char *dir, const char *identifier, char *error, size_t size) {
    char path[1200];
    const char *p;
    char *xml;
    long length;
    memset(f, 0, sizeof *f);
    snprintf(f->identifier, sizeof f->identifier, "%s", identifier);
    snprintf(path, sizeof path, "%s/%s/modelDescription.xml", dir, identifier);
    if (!(xml = fmu_read_file(path, &length))) return fail(error, size, "cannot read", path);
    if (!(p = strstr(xml, "<fmiModelDescription")) || !fmu_attribute(p, "guid", f->guid, sizeof f->guid)) {
        free(xml);
        return fail(error, size, "no guid in", path);
    }
    for (p = strstr(xml, "<ScalarVariable"); p && f->n_vars < FMU_MAX_VARS; p = strstr(p + 1, "<ScalarVariable")) {
        FmuVariable *v = &f->vars[f->n_vars++];
        char number[32];
        const char *kind = strchr(p + 1, '<');
        if (!fmu_attribute(p, "name", v->name, sizeof v->name)
            || !fmu_attribute(p, "valueReference", number, sizeof number) || !kind) {
            free(xml);
            return fail(error, size, "a ScalarVariable without name, valueReference or type in", path);
        }
        v->vr = (fmi2ValueReference)strtoul(number, NULL, 10);
        v->type = kind[1]; /* <Real, <Integer, <Boolean, <String */
    }
    free(xml);
    /* A file URI of the resources folder, as FMI 2.0 §2.1.5 asks (file:///C:/... on Windows). */
    snprintf(f->resources, sizeof f->resources, "file://%s%s/%s/resources", dir[0] == '/' ? "" : "/", dir,
             identifier);
    for (length = 0; f->resources[length]; length++)
        if (f->resources[length] == '\\') f->resources[length] = '/';
    snprintf(f->library, sizeof f->library, "%s/%s/binaries/%s/%s%s", dir, identifier, FMU_PLATFORM, identifier,
             FMU_SUFFIX);
    if (!(f->handle = open_library(f->library, error, size))) return -1;
#define FMU_RESOLVE(name)                                                                                        \
    if (!(*(void **)&f->name = symbol(f->handle, "fmi2" #name)))                                                 \
        snprintf(f->missing + strlen(f->missing), sizeof f->missing - strlen(f->missing), " fmi2%s", #name);
    FMU_FUNCTIONS(FMU_RESOLVE)
#undef FMU_RESOLVE
    *(void **)&f->ModelDescription = symbol(f->handle, "syncfmuModelDescription");
    *(void **)&f->Documentation = symbol(f->handle, "syncfmuDocumentation");
    return 0;
}

const FmuVariable *fmu_variable(const Fmu *f, const char *name) {
    int i;
    for (i = 0; i < f->n_vars; i++)
        if (strcmp(f->vars[i].name, name) == 0) return &f->vars[i];
    return NULL;
}
