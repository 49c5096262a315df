/* The test importer's logger callback. fmi2CallbackLogger is C-variadic, and stable Rust cannot define a
 * variadic function, so this shim formats the message the way a C importer would (vsnprintf of the FMU's
 * format and arguments) and hands the format and the text to the Rust side. A message passed as the format
 * instead of through "%s" is then mangled here exactly as it would be in a real importer. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

/* The componentEnvironment the harness installs starts with the function that records a line. */
typedef void (*record_fn)(void *env, int status, const char *category, const char *format, const char *text);
struct sink {
    record_fn record;
};

void syncfmu_test_logger(void *env, const char *instance, int status, const char *category, const char *format,
                         ...) {
    (void)instance;
    va_list args, copy;
    va_start(args, format);
    va_copy(copy, args);
    int n = vsnprintf(NULL, 0, format, copy);
    va_end(copy);
    char *text = malloc(n > 0 ? (size_t)n + 1 : 1);
    if (text != NULL) {
        if (n > 0) {
            vsnprintf(text, (size_t)n + 1, format, args);
        } else {
            text[0] = '\0';
        }
        ((struct sink *)env)->record(env, status, category, format, text);
        free(text);
    }
    va_end(args);
}
