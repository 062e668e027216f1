/* The host's fmi2CallbackLogger. It is variadic: this formats the message with vsnprintf, as a
 * host would, and hands it to `fmu_host_record` (Rust, src/logger.rs). */
#include <stdarg.h>
#include <stdio.h>

extern void fmu_host_record(void *env, const char *instance, unsigned int status,
                            const char *category, const char *message);

void fmu_host_logger(void *env, const char *instance, unsigned int status,
                     const char *category, const char *message, ...) {
    char buffer[8192];
    va_list args;
    va_start(args, message);
    vsnprintf(buffer, sizeof buffer, message ? message : "(null)", args);
    va_end(args);
    fmu_host_record(env, instance, status, category, buffer);
}
