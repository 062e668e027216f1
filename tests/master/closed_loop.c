/*
 * The paper's closed loop of a plant FMU and a controller FMU (co-simulation, FMI 2.0 or FMI
 * 3.0) in the Gauss-Seidel order of the project's master, loading the binaries directly:
 * LoadLibrary on Windows (the win64 and win32 DLLs, under Wine), dlopen elsewhere (the Linux
 * libraries, x86_64 natively and aarch64 under qemu-user). tests/test_platforms.py builds it
 * for each platform and compares the runs. Every model parameter keeps its start value.
 *
 *   closed_loop FMI PLANT_LIB PLANT_TOKEN CONTROLLER_LIB CONTROLLER_TOKEN STOP STEP
 *               PLANT_Y_VRS PLANT_U_VRS CONTROLLER_Y_VRS CONTROLLER_U_VRS
 *
 * FMI is 2 or 3; a TOKEN is the GUID (FMI 2.0) or the instantiation token (FMI 3.0); the *_VRS
 * are comma-separated value references: the plant's four outputs and two inputs, the
 * controller's four measurement inputs and two outputs, each list in connection order.
 *
 * Prints one line per communication point: t, the four plant outputs, the two controller
 * outputs (%.17g). Then one misuse: fmiXDoStep on the plant after fmiXTerminate, a call the
 * standard forbids in the Terminated state; it prints "# misuse status S: MESSAGE", the status
 * and the last message the FMU logged.
 */
#define __USE_MINGW_ANSI_STDIO 1 /* printf("%.17g") correctly rounded, as glibc's */
#include <math.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef _WIN32
#include <windows.h>
#else
#include <dlfcn.h>
#endif

/* The types and signatures of the calls the loop makes (fmi2Functions.h, fmi3Functions.h). */
typedef int Status; /* OK 0, Warning 1, Discard 2, Error 3, Fatal 4 (fmi3: Fatal 4 too) */
typedef void *Instance;

typedef struct {
    void (*logger)(void *, const char *, Status, const char *, const char *, ...);
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(void *, Status);
    void *componentEnvironment;
} fmi2CallbackFunctions;

typedef Instance (*fmi2Instantiate)(const char *, int, const char *, const char *,
                                    const fmi2CallbackFunctions *, int, int);
typedef Status (*fmi2SetupExperiment)(Instance, int, double, double, int, double);
typedef Status (*fmi2EnterInitializationMode)(Instance);
typedef Status (*fmi2GetReal)(Instance, const unsigned int *, size_t, double *);
typedef Status (*fmi2SetReal)(Instance, const unsigned int *, size_t, const double *);
typedef Status (*fmi2DoStep)(Instance, double, double, int);

typedef void (*fmi3LogMessageCallback)(void *, Status, const char *, const char *);
typedef Instance (*fmi3InstantiateCoSimulation)(const char *, const char *, const char *, bool,
                                                bool, bool, bool, const uint32_t *, size_t,
                                                void *, fmi3LogMessageCallback, void *);
typedef Status (*fmi3EnterInitializationMode)(Instance, bool, double, double, bool, double);
typedef Status (*fmi3GetFloat64)(Instance, const uint32_t *, size_t, double *, size_t);
typedef Status (*fmi3SetFloat64)(Instance, const uint32_t *, size_t, const double *, size_t);
typedef Status (*fmi3DoStep)(Instance, double, double, bool, bool *, bool *, bool *, double *);

typedef Status (*InstanceCall)(Instance);
typedef void (*FreeInstance)(Instance);

typedef struct {
    int fmi;
    const char *name;
    void *lib;
    Instance c;
    uint32_t y[4], u[2]; /* the value references of the model's outputs and inputs */
} Fmu;

/* The last message an FMU logged, for the misuse line. */
static char last_message[1024];

static void remember(const char *instance, Status status, const char *category,
                     const char *message)
{
    fprintf(stderr, "[%s %s %d] %s\n", instance ? instance : "?", category ? category : "?",
            status, message);
    snprintf(last_message, sizeof last_message, "%s", message);
}

static void logger2(void *env, const char *instance, Status status, const char *category,
                    const char *message, ...)
{
    char text[1024];
    va_list ap;
    (void)env;
    va_start(ap, message);
    vsnprintf(text, sizeof text, message, ap);
    va_end(ap);
    remember(instance, status, category, text);
}

static void logger3(void *env, Status status, const char *category, const char *message)
{
    remember((const char *)env, status, category, message);
}

static void die(const char *what, const char *detail)
{
    fprintf(stderr, "closed_loop: %s: %s\n", what, detail);
    exit(1);
}

static void *symbol(const Fmu *f, const char *suffix)
{
    char name[64];
    snprintf(name, sizeof name, "fmi%d%s", f->fmi, suffix);
#ifdef _WIN32
    void *p = (void *)GetProcAddress((HMODULE)f->lib, name);
#else
    void *p = dlsym(f->lib, name);
#endif
    if (!p)
        die("missing export", name);
    return p;
}

static void load(Fmu *f, int fmi, const char *name, const char *path)
{
#ifdef _WIN32
    f->lib = (void *)LoadLibraryA(path);
    if (!f->lib) {
        char code[32];
        snprintf(code, sizeof code, "error %lu", (unsigned long)GetLastError());
        die(path, code);
    }
#else
    f->lib = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!f->lib)
        die(path, dlerror());
#endif
    f->fmi = fmi;
    f->name = name;
}

/* A status above Warning ends the run: the trajectory would not be comparable. */
static void check(const Fmu *f, const char *call, Status s)
{
    if (s > 1) {
        char detail[96];
        snprintf(detail, sizeof detail, "fmi%d%s returned status %d", f->fmi, call, s);
        die(f->name, detail);
    }
}

static void parse_vrs(const char *text, uint32_t *vr, size_t n)
{
    const char *p = text;
    for (size_t i = 0; i < n; i++) {
        char *end;
        unsigned long v = strtoul(p, &end, 10);
        if (end == p || (i + 1 < n ? *end != ',' : *end != '\0'))
            die("bad value reference list", text);
        vr[i] = (uint32_t)v;
        p = end + 1;
    }
}

static const fmi2CallbackFunctions callbacks2 = {logger2, calloc, free, NULL, NULL};

/* The models need no resources: no resource location. */
static void instantiate(Fmu *f, const char *token)
{
    if (f->fmi == 2)
        f->c = ((fmi2Instantiate)symbol(f, "Instantiate"))(f->name, 1 /* fmi2CoSimulation */,
                                                          token, NULL, &callbacks2, 0, 0);
    else
        f->c = ((fmi3InstantiateCoSimulation)symbol(f, "InstantiateCoSimulation"))(
            f->name, token, NULL, false, false, false, false, NULL, 0, (void *)f->name, logger3,
            NULL);
    if (!f->c)
        die(f->name, "instantiation failed");
}

static void enter_initialization_mode(const Fmu *f, double t0, double stop)
{
    if (f->fmi == 2) {
        check(f, "SetupExperiment",
              ((fmi2SetupExperiment)symbol(f, "SetupExperiment"))(f->c, 0, 0.0, t0, 1, stop));
        check(f, "EnterInitializationMode",
              ((fmi2EnterInitializationMode)symbol(f, "EnterInitializationMode"))(f->c));
    } else {
        check(f, "EnterInitializationMode",
              ((fmi3EnterInitializationMode)symbol(f, "EnterInitializationMode"))(
                  f->c, false, 0.0, t0, true, stop));
    }
}

static void get(const Fmu *f, const uint32_t *vr, size_t n, double *v)
{
    if (f->fmi == 2)
        check(f, "GetReal", ((fmi2GetReal)symbol(f, "GetReal"))(f->c, vr, n, v));
    else
        check(f, "GetFloat64", ((fmi3GetFloat64)symbol(f, "GetFloat64"))(f->c, vr, n, v, n));
}

static void set(const Fmu *f, const uint32_t *vr, size_t n, const double *v)
{
    if (f->fmi == 2)
        check(f, "SetReal", ((fmi2SetReal)symbol(f, "SetReal"))(f->c, vr, n, v));
    else
        check(f, "SetFloat64", ((fmi3SetFloat64)symbol(f, "SetFloat64"))(f->c, vr, n, v, n));
}

static Status do_step(const Fmu *f, double t, double h)
{
    if (f->fmi == 2)
        return ((fmi2DoStep)symbol(f, "DoStep"))(f->c, t, h, 1);
    bool event = false, terminate = false, early = false;
    double last = t;
    return ((fmi3DoStep)symbol(f, "DoStep"))(f->c, t, h, true, &event, &terminate, &early,
                                             &last);
}

static void call(const Fmu *f, const char *suffix)
{
    check(f, suffix, ((InstanceCall)symbol(f, suffix))(f->c));
}

static void print_row(double t, const double y[4], const double u[2])
{
    printf("%.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", t, y[0], y[1], y[2], y[3], u[0], u[1]);
}

int main(int argc, char **argv)
{
    if (argc != 12 || (strcmp(argv[1], "2") != 0 && strcmp(argv[1], "3") != 0)) {
        fprintf(stderr, "usage: closed_loop 2|3 PLANT_LIB PLANT_TOKEN CONTROLLER_LIB "
                        "CONTROLLER_TOKEN STOP STEP PLANT_Y_VRS PLANT_U_VRS CONTROLLER_Y_VRS "
                        "CONTROLLER_U_VRS\n");
        return 2;
    }
    const int fmi = atoi(argv[1]);
    Fmu plant, ctrl;
    load(&plant, fmi, "plant", argv[2]);
    load(&ctrl, fmi, "controller", argv[4]);
    const double stop = strtod(argv[6], NULL), h = strtod(argv[7], NULL);
    const long n_steps = lround(stop / h);
    parse_vrs(argv[8], plant.y, 4);
    parse_vrs(argv[9], plant.u, 2);
    parse_vrs(argv[10], ctrl.u, 4); /* the controller's inputs are the measurements */
    parse_vrs(argv[11], ctrl.y, 2);

    instantiate(&plant, argv[3]);
    instantiate(&ctrl, argv[5]);
    const double t0 = 0.0;
    double y[4], u[2];
    enter_initialization_mode(&plant, t0, stop);
    enter_initialization_mode(&ctrl, t0, stop);
    /* U(t0) from y(t0): an initial unknown of the controller, read in Initialization Mode */
    get(&plant, plant.y, 4, y);
    set(&ctrl, ctrl.u, 4, y);
    get(&ctrl, ctrl.y, 2, u);
    set(&plant, plant.u, 2, u);
    call(&plant, "ExitInitializationMode");
    call(&ctrl, "ExitInitializationMode");
    print_row(t0, y, u);

    for (long n = 0; n < n_steps; n++) {
        const double t = t0 + (double)n * h; /* a product, never a running sum */
        check(&plant, "DoStep", do_step(&plant, t, h));
        get(&plant, plant.y, 4, y);
        set(&ctrl, ctrl.u, 4, y);
        check(&ctrl, "DoStep", do_step(&ctrl, t, h));
        get(&ctrl, ctrl.y, 2, u);
        set(&plant, plant.u, 2, u);
        print_row(t0 + (double)(n + 1) * h, y, u);
    }

    call(&plant, "Terminate");
    call(&ctrl, "Terminate");
    last_message[0] = '\0';
    const Status misuse = do_step(&plant, stop, h);
    printf("# misuse status %d: %s\n", misuse, last_message);
    ((FreeInstance)symbol(&plant, "FreeInstance"))(plant.c);
    ((FreeInstance)symbol(&ctrl, "FreeInstance"))(ctrl.c);
    return fflush(stdout) == 0 ? 0 : 1;
}
