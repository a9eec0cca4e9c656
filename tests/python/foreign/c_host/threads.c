/* PythonFMU FMUs instantiated on several threads at once, as a test harness that runs its
 * tests in parallel (cargo test) would do.
 *
 *   threads MODE DIR ID [DIR ID ...]
 *
 * Each DIR ID pair is an unzipped FMU and its modelIdentifier; one thread per pair dlopens
 * binaries/linux64/ID.so, instantiates it, steps it 2000 times reading its first Real
 * (value reference 0) and frees it. MODE:
 *
 *   cold  the threads start at once, nothing before them. Each PythonFMU library has its
 *         own copy of PythonFMU's interpreter guard, which calls Py_Initialize when
 *         Py_IsInitialized() is false: two libraries starting together both initialize.
 *   warm  one instance of the first FMU is run to the end on the main thread first.
 *   host  the host owns the interpreter: it dlopens $LIBPYTHON with RTLD_GLOBAL, calls
 *         Py_InitializeEx(0) and PyEval_SaveThread() (releasing the GIL) before any FMU;
 *         every library then finds Python initialized and only takes the GIL per call.
 *
 * cold and warm need the Python C API in the global scope (LD_PRELOAD=libpython); host
 * provides it itself. Exit status 0 when every thread's FMU ran.
 */
#include <dlfcn.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"

static void logger(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status,
                   fmi2String category, fmi2String message, ...)
{
    (void)env;
    (void)category;
    printf("  [log %s status=%d] %s\n", instance, (int)status, message);
}

static const fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};

typedef struct {
    const char *dir;
    const char *id;
    int index;
    int ok;
} Job;

static void *run(void *arg)
{
    Job *job = arg;
    char path[4096], uri[4200], name[32];
    snprintf(path, sizeof path, "%s/binaries/linux64/%s.so", job->dir, job->id);
    void *lib = dlopen(path, RTLD_LAZY | RTLD_LOCAL);
    if (!lib) {
        printf("dlopen: %s\n", dlerror());
        return NULL;
    }
    fmi2InstantiateTYPE *instantiate = (fmi2InstantiateTYPE *)dlsym(lib, "fmi2Instantiate");
    fmi2SetupExperimentTYPE *setup = (fmi2SetupExperimentTYPE *)dlsym(lib, "fmi2SetupExperiment");
    fmi2EnterInitializationModeTYPE *enter =
        (fmi2EnterInitializationModeTYPE *)dlsym(lib, "fmi2EnterInitializationMode");
    fmi2ExitInitializationModeTYPE *exit_ =
        (fmi2ExitInitializationModeTYPE *)dlsym(lib, "fmi2ExitInitializationMode");
    fmi2DoStepTYPE *step = (fmi2DoStepTYPE *)dlsym(lib, "fmi2DoStep");
    fmi2GetRealTYPE *get = (fmi2GetRealTYPE *)dlsym(lib, "fmi2GetReal");
    fmi2TerminateTYPE *terminate = (fmi2TerminateTYPE *)dlsym(lib, "fmi2Terminate");
    fmi2FreeInstanceTYPE *release = (fmi2FreeInstanceTYPE *)dlsym(lib, "fmi2FreeInstance");
    snprintf(uri, sizeof uri, "file://%s/resources", job->dir);
    snprintf(name, sizeof name, "thread%d", job->index);
    fmi2Component c = instantiate(name, fmi2CoSimulation, "", uri, &callbacks, fmi2False, fmi2False);
    if (!c) {
        printf("%s: fmi2Instantiate failed\n", name);
        return NULL;
    }
    int ok = setup(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) == fmi2OK && enter(c) == fmi2OK &&
             exit_(c) == fmi2OK;
    fmi2ValueReference vr = 0;
    double x = 0.0;
    for (int k = 0; ok && k < 2000; k++) {
        ok = get(c, &vr, 1, &x) == fmi2OK && step(c, k * 1e-3, 1e-3, fmi2True) == fmi2OK;
    }
    ok = ok && terminate(c) == fmi2OK;
    release(c);
    job->ok = ok;
    return NULL;
}

int main(int argc, char **argv)
{
    setvbuf(stdout, NULL, _IOLBF, 0);
    int n = (argc - 2) / 2;
    if (argc < 4 || argc % 2 || n > 16) {
        fprintf(stderr, "usage: threads cold|warm|host DIR ID [DIR ID ...] (at most 16)\n");
        return 2;
    }
    const char *mode = argv[1];
    if (!strcmp(mode, "host")) {
        const char *libpython = getenv("LIBPYTHON");
        void *py = libpython ? dlopen(libpython, RTLD_NOW | RTLD_GLOBAL) : NULL;
        if (!py) {
            printf("host mode needs LIBPYTHON: %s\n", libpython ? dlerror() : "unset");
            return 2;
        }
        void (*initialize)(int) = (void (*)(int))dlsym(py, "Py_InitializeEx");
        void *(*release_gil)(void) = (void *(*)(void))dlsym(py, "PyEval_SaveThread");
        initialize(0); /* 0: leave the host's signal handlers alone */
        release_gil();
        printf("host: Python initialized by the host, GIL released\n");
    } else if (!strcmp(mode, "warm")) {
        Job first = {argv[2], argv[3], 99, 0};
        run(&first);
        printf("warm: one %s run on the main thread first: %s\n", argv[3], first.ok ? "ok" : "FAILED");
    } else if (strcmp(mode, "cold")) {
        fprintf(stderr, "MODE must be cold, warm or host\n");
        return 2;
    }
    pthread_t threads[16];
    Job jobs[16];
    for (int i = 0; i < n; i++) {
        jobs[i] = (Job){argv[2 + 2 * i], argv[3 + 2 * i], i, 0};
        pthread_create(&threads[i], NULL, run, &jobs[i]);
    }
    int ok = 0;
    for (int i = 0; i < n; i++) {
        pthread_join(threads[i], NULL);
        ok += jobs[i].ok;
    }
    printf("%s: %d of %d threads ran their FMU\n", mode, ok, n);
    return ok == n ? 0 : 1;
}
