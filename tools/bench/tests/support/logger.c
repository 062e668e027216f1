/* The host logger of tests/allocations.rs: fmi2CallbackLogger is variadic, which stable Rust
 * cannot define. It only counts its calls (a message with logging off would be a finding). */
#include <stdatomic.h>

static atomic_ulong bench_log_calls;

void bench_logger(void *env, const char *instance, unsigned int status, const char *category,
                  const char *message, ...) {
    (void)env;
    (void)instance;
    (void)status;
    (void)category;
    (void)message;
    atomic_fetch_add(&bench_log_calls, 1);
}

unsigned long bench_logger_calls(void) { return atomic_load(&bench_log_calls); }
