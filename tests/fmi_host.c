/* A minimal FMI 2.0 co-simulation master in C, for the FMU test: a host without Python.
   usage: fmi_host BINARY RESOURCES_URI GUID VR_OUT VR_IN VALUE T_SET STEPS DT
   Takes STEPS steps of DT seconds, setting input VR_IN to VALUE from time T_SET on;
   prints "t value" of VR_OUT after each step. */
#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include "fmi2Functions.h"

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    va_list args;
    va_start(args, message);
    fprintf(stderr, "[%s] ", category);
    vfprintf(stderr, message, args);
    fprintf(stderr, "\n");
    va_end(args);
}

int main(int argc, char **argv) {
    if (argc != 10) { fprintf(stderr, "usage: see the source\n"); return 64; }
    void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) { printf("dlopen failed: %s\n", dlerror()); return 1; }
    fmi2InstantiateTYPE *instantiate = dlsym(lib, "fmi2Instantiate");
    fmi2SetupExperimentTYPE *setup = dlsym(lib, "fmi2SetupExperiment");
    fmi2EnterInitializationModeTYPE *enter = dlsym(lib, "fmi2EnterInitializationMode");
    fmi2ExitInitializationModeTYPE *leave = dlsym(lib, "fmi2ExitInitializationMode");
    fmi2DoStepTYPE *do_step = dlsym(lib, "fmi2DoStep");
    fmi2GetRealTYPE *get_real = dlsym(lib, "fmi2GetReal");
    fmi2SetRealTYPE *set_real = dlsym(lib, "fmi2SetReal");
    fmi2TerminateTYPE *terminate = dlsym(lib, "fmi2Terminate");
    fmi2FreeInstanceTYPE *free_instance = dlsym(lib, "fmi2FreeInstance");
    fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};
    fmi2Component c = instantiate("plant", fmi2CoSimulation, argv[3], argv[2], &cb, fmi2False, fmi2False);
    if (!c) { printf("instantiate failed\n"); return 2; }
    fmi2ValueReference out = (fmi2ValueReference)atoi(argv[4]), in = (fmi2ValueReference)atoi(argv[5]);
    fmi2Real value = atof(argv[6]), t_set = atof(argv[7]), dt = atof(argv[9]), y;
    int steps = atoi(argv[8]);
    setup(c, fmi2False, 0.0, 0.0, fmi2False, 0.0);
    enter(c);
    leave(c);
    for (int k = 0; k < steps; k++) {
        if (dt * k >= t_set - 1e-9 * dt) set_real(c, &in, 1, &value);
        if (do_step(c, dt * k, dt, fmi2True) != fmi2OK) { printf("doStep failed\n"); return 3; }
        get_real(c, &out, 1, &y);
        printf("%.17g %.17g\n", dt * (k + 1), y);
    }
    fflush(stdout);
    if (terminate(c) != fmi2OK) { printf("terminate failed\n"); return 4; }
    free_instance(c);
    printf("freed\n");
    fflush(stdout);
    return 0;
}
