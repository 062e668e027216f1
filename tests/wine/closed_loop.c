/*
 * The closed loop of a plant FMU and a controller FMU (FMI 2.0 co-simulation) in the
 * Gauss-Seidel order of the project's master, loading the binaries directly: LoadLibrary on
 * Windows (the win64 DLLs, run under Wine by tests/test_wine.py), dlopen elsewhere (the linux64
 * .so, the run it is compared with). Every model parameter keeps its start value. Prints one
 * line per communication point: t, the four plant outputs, the two controller outputs.
 *
 *   closed_loop PLANT_LIB PLANT_GUID CONTROLLER_LIB CONTROLLER_GUID STOP STEP
 *               PLANT_Y_VRS PLANT_U_VRS CONTROLLER_Y_VRS CONTROLLER_U_VRS
 *
 * The *_VRS are comma-separated value references: the plant's four outputs and two inputs, the
 * controller's four measurement inputs and two outputs, each list in connection order.
 */
#define __USE_MINGW_ANSI_STDIO 1 /* printf("%.17g") correctly rounded, as glibc's */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef _WIN32
#include <windows.h>
#else
#include <dlfcn.h>
#endif

/* The FMI 2.0 types and signatures the loop uses. */
typedef void *fmi2Component;
typedef void *fmi2ComponentEnvironment;
typedef const char *fmi2String;
typedef int fmi2Boolean;
typedef double fmi2Real;
typedef unsigned int fmi2ValueReference;
typedef int fmi2Status; /* fmi2OK 0, fmi2Warning 1, fmi2Discard 2, fmi2Error 3, ... */
enum { fmi2CoSimulation = 1 };

typedef struct {
    void (*logger)(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...);
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(fmi2ComponentEnvironment, fmi2Status);
    fmi2ComponentEnvironment componentEnvironment;
} fmi2CallbackFunctions;

typedef fmi2Component (*Instantiate)(fmi2String, int, fmi2String, fmi2String,
                                     const fmi2CallbackFunctions *, fmi2Boolean, fmi2Boolean);
typedef fmi2Status (*SetupExperiment)(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean,
                                      fmi2Real);
typedef fmi2Status (*ComponentCall)(fmi2Component);
typedef fmi2Status (*GetReal)(fmi2Component, const fmi2ValueReference *, size_t, fmi2Real *);
typedef fmi2Status (*SetReal)(fmi2Component, const fmi2ValueReference *, size_t, const fmi2Real *);
typedef fmi2Status (*DoStep)(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean);
typedef void (*FreeInstance)(fmi2Component);

typedef struct {
    const char *name;
    Instantiate instantiate;
    SetupExperiment setup_experiment;
    ComponentCall enter_initialization_mode, exit_initialization_mode, terminate;
    GetReal get_real;
    SetReal set_real;
    DoStep do_step;
    FreeInstance free_instance;
    fmi2Component c;
} Fmu;

static void logger(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status,
                   fmi2String category, fmi2String message, ...)
{
    va_list ap;
    (void)env;
    fprintf(stderr, "[%s %s %d] ", instance ? instance : "?", category ? category : "?", status);
    va_start(ap, message);
    vfprintf(stderr, message, ap);
    va_end(ap);
    fputc('\n', stderr);
}

static void die(const char *what, const char *detail)
{
    fprintf(stderr, "closed_loop: %s: %s\n", what, detail);
    exit(1);
}

static void *symbol(void *lib, const char *name)
{
#ifdef _WIN32
    void *p = (void *)GetProcAddress((HMODULE)lib, name);
#else
    void *p = dlsym(lib, name);
#endif
    if (!p)
        die("missing export", name);
    return p;
}

static void load(Fmu *f, const char *name, const char *path)
{
#ifdef _WIN32
    void *lib = (void *)LoadLibraryA(path);
    if (!lib) {
        char code[32];
        snprintf(code, sizeof code, "error %lu", (unsigned long)GetLastError());
        die(path, code);
    }
#else
    void *lib = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!lib)
        die(path, dlerror());
#endif
    f->name = name;
    f->instantiate = (Instantiate)symbol(lib, "fmi2Instantiate");
    f->setup_experiment = (SetupExperiment)symbol(lib, "fmi2SetupExperiment");
    f->enter_initialization_mode = (ComponentCall)symbol(lib, "fmi2EnterInitializationMode");
    f->exit_initialization_mode = (ComponentCall)symbol(lib, "fmi2ExitInitializationMode");
    f->terminate = (ComponentCall)symbol(lib, "fmi2Terminate");
    f->get_real = (GetReal)symbol(lib, "fmi2GetReal");
    f->set_real = (SetReal)symbol(lib, "fmi2SetReal");
    f->do_step = (DoStep)symbol(lib, "fmi2DoStep");
    f->free_instance = (FreeInstance)symbol(lib, "fmi2FreeInstance");
}

/* A status above fmi2Warning ends the run: the trajectory would not be comparable. */
static void check(const Fmu *f, const char *call, fmi2Status s)
{
    if (s > 1) {
        char detail[96];
        snprintf(detail, sizeof detail, "%s returned status %d", call, s);
        die(f->name, detail);
    }
}

static void parse_vrs(const char *text, fmi2ValueReference *vr, size_t n)
{
    const char *p = text;
    for (size_t i = 0; i < n; i++) {
        char *end;
        unsigned long v = strtoul(p, &end, 10);
        if (end == p || (i + 1 < n ? *end != ',' : *end != '\0'))
            die("bad value reference list", text);
        vr[i] = (fmi2ValueReference)v;
        p = end + 1;
    }
}

static void print_row(double t, const double y[4], const double u[2])
{
    printf("%.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", t, y[0], y[1], y[2], y[3], u[0], u[1]);
}

int main(int argc, char **argv)
{
    if (argc != 11) {
        fprintf(stderr, "usage: closed_loop PLANT_LIB PLANT_GUID CONTROLLER_LIB CONTROLLER_GUID "
                        "STOP STEP PLANT_Y_VRS PLANT_U_VRS CONTROLLER_Y_VRS CONTROLLER_U_VRS\n");
        return 2;
    }
    Fmu plant, ctrl;
    load(&plant, "plant", argv[1]);
    load(&ctrl, "controller", argv[3]);
    const double stop = strtod(argv[5], NULL), h = strtod(argv[6], NULL);
    const long n_steps = lround(stop / h);
    fmi2ValueReference p_y[4], p_u[2], c_y[4], c_u[2];
    parse_vrs(argv[7], p_y, 4);
    parse_vrs(argv[8], p_u, 2);
    parse_vrs(argv[9], c_y, 4);
    parse_vrs(argv[10], c_u, 2);

    const fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};
    /* The models need no resources: no resource location. */
    plant.c = plant.instantiate("plant", fmi2CoSimulation, argv[2], NULL, &callbacks, 0, 0);
    if (!plant.c)
        die("plant", "fmi2Instantiate failed");
    ctrl.c = ctrl.instantiate("controller", fmi2CoSimulation, argv[4], NULL, &callbacks, 0, 0);
    if (!ctrl.c)
        die("controller", "fmi2Instantiate failed");

    const double t0 = 0.0;
    double y[4], u[2];
    check(&plant, "fmi2SetupExperiment", plant.setup_experiment(plant.c, 0, 0.0, t0, 1, stop));
    check(&ctrl, "fmi2SetupExperiment", ctrl.setup_experiment(ctrl.c, 0, 0.0, t0, 1, stop));
    check(&plant, "fmi2EnterInitializationMode", plant.enter_initialization_mode(plant.c));
    check(&ctrl, "fmi2EnterInitializationMode", ctrl.enter_initialization_mode(ctrl.c));
    /* U(t0) from y(t0): an initial unknown of the controller, read in Initialization Mode */
    check(&plant, "fmi2GetReal", plant.get_real(plant.c, p_y, 4, y));
    check(&ctrl, "fmi2SetReal", ctrl.set_real(ctrl.c, c_y, 4, y));
    check(&ctrl, "fmi2GetReal", ctrl.get_real(ctrl.c, c_u, 2, u));
    check(&plant, "fmi2SetReal", plant.set_real(plant.c, p_u, 2, u));
    check(&plant, "fmi2ExitInitializationMode", plant.exit_initialization_mode(plant.c));
    check(&ctrl, "fmi2ExitInitializationMode", ctrl.exit_initialization_mode(ctrl.c));
    print_row(t0, y, u);

    for (long n = 0; n < n_steps; n++) {
        const double t = t0 + (double)n * h; /* a product, never a running sum */
        check(&plant, "fmi2DoStep", plant.do_step(plant.c, t, h, 1));
        check(&plant, "fmi2GetReal", plant.get_real(plant.c, p_y, 4, y));
        check(&ctrl, "fmi2SetReal", ctrl.set_real(ctrl.c, c_y, 4, y));
        check(&ctrl, "fmi2DoStep", ctrl.do_step(ctrl.c, t, h, 1));
        check(&ctrl, "fmi2GetReal", ctrl.get_real(ctrl.c, c_u, 2, u));
        check(&plant, "fmi2SetReal", plant.set_real(plant.c, p_u, 2, u));
        print_row(t0 + (double)(n + 1) * h, y, u);
    }

    check(&plant, "fmi2Terminate", plant.terminate(plant.c));
    check(&ctrl, "fmi2Terminate", ctrl.terminate(ctrl.c));
    plant.free_instance(plant.c);
    ctrl.free_instance(ctrl.c);
    return fflush(stdout) == 0 ? 0 : 1;
}
