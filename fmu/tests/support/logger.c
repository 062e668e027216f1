/* A C logger for the Rust tests of the layer: fmi2CallbackLogger is variadic, which stable Rust
 * cannot define. It formats the message with vsnprintf, as a host would, and hands the result
 * to the test's `fmu_test_record` (weak, so that test binaries that do not log still link). */
#include <stdarg.h>
#include <stdio.h>

extern void fmu_test_record(void *env, const char *instance, unsigned int status,
                            const char *category, const char *message) __attribute__((weak));

void fmu_test_logger(void *env, const char *instance, unsigned int status,
                     const char *category, const char *message, ...) {
    char buffer[8192];
    va_list args;
    va_start(args, message);
    vsnprintf(buffer, sizeof buffer, message, args);
    va_end(args);
    if (fmu_test_record) {
        fmu_test_record(env, instance, status, category, buffer);
    }
}
