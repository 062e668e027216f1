/* The host-side logger of the reliability harness. fmi2CallbackLogger is variadic: this formats
 * the message with vsnprintf, as a host would, and hands it to `reliability_record` (Rust). */
#include <stdarg.h>
#include <stdio.h>

extern void reliability_record(void *env, const char *instance, unsigned int status,
                               const char *category, const char *message);

void reliability_logger(void *env, const char *instance, unsigned int status,
                        const char *category, const char *message, ...) {
    char buffer[4096];
    va_list args;
    va_start(args, message);
    vsnprintf(buffer, sizeof buffer, message ? message : "(null)", args);
    va_end(args);
    reliability_record(env, instance, status, category, buffer);
}
