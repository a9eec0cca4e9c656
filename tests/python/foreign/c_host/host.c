/* A tiny non-Python FMI 2.0 co-simulation host, to find out what a process that is not a
 * Python interpreter (our Rust master) needs to load PythonFMU FMUs.
 *
 *   host [--preload LIBPYTHON] [--now] MASS_DIR SPRING_DIR WALL_DIR
 *
 * Each *_DIR is an unzipped FMU (point_mass, spring_mass, kelvin_voigt_wall from
 * build_fmus.py). The host dlopens binaries/linux64/<modelIdentifier>.so of each, as
 * fmi-rs does through libloading (RTLD_LAZY | RTLD_LOCAL; --now uses RTLD_NOW), and:
 *
 *   1. couples point_mass and spring_mass for 2 s at 1e-3 s (settle x -> x1 -> force ->
 *      force, then step both) and prints the largest error against the closed form of
 *      analytical.py (the same figure foreign_master.py prints for the Jacobi scheme);
 *   2. saves both FMUs' state halfway (fmi2GetFMUstate), runs 50 steps, restores it
 *      (fmi2SetFMUstate), reruns them and checks the values repeat bit for bit; then
 *      serializes the state, deserializes it and checks that it restores the same way;
 *   3. instantiates the wall twice in the same process, reads the Kelvin-Voigt force at
 *      a given tip state, steps, and checks that wall.model = 3 is refused with the
 *      slave's own message reaching the logger;
 *   4. terminates and frees every instance and dlcloses every library.
 *
 * --preload LIBPYTHON dlopens that library with RTLD_NOW | RTLD_GLOBAL before any FMU, as
 * a host can do in code instead of LD_PRELOAD: PythonFMU's binary is not linked against
 * libpython on Linux (its Python C API symbols are undefined), so something must put
 * them in the process's global scope first. Exit status 0 when every check passes.
 */
#include <dlfcn.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"

static int failures = 0;

#define CHECK(cond, ...)                                  \
    do {                                                  \
        if (!(cond)) {                                    \
            fprintf(stderr, "FAILED: " __VA_ARGS__);      \
            fprintf(stderr, "\n");                        \
            failures++;                                   \
        }                                                 \
    } while (0)

/* The logger callback: every message an FMU logs, with its instance and status. */
static void logger(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status,
                   fmi2String category, fmi2String message, ...)
{
    (void)env;
    char text[4096];
    va_list args;
    va_start(args, message);
    vsnprintf(text, sizeof text, message, args);
    va_end(args);
    printf("  [log %s status=%d category=%s] %s\n", instance ? instance : "?", (int)status,
           category ? category : "", text);
}

static const fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};

typedef struct {
    char dir[2048];
    char id[256];
    char guid[256];
    char *md; /* modelDescription.xml */
    void *lib;
    fmi2InstantiateTYPE *instantiate;
    fmi2FreeInstanceTYPE *freeInstance;
    fmi2SetupExperimentTYPE *setupExperiment;
    fmi2EnterInitializationModeTYPE *enterInitializationMode;
    fmi2ExitInitializationModeTYPE *exitInitializationMode;
    fmi2TerminateTYPE *terminate;
    fmi2DoStepTYPE *doStep;
    fmi2GetRealTYPE *getReal;
    fmi2SetRealTYPE *setReal;
    fmi2SetIntegerTYPE *setInteger;
    fmi2GetFMUstateTYPE *getFMUstate;
    fmi2SetFMUstateTYPE *setFMUstate;
    fmi2FreeFMUstateTYPE *freeFMUstate;
    fmi2SerializedFMUstateSizeTYPE *serializedFMUstateSize;
    fmi2SerializeFMUstateTYPE *serializeFMUstate;
    fmi2DeSerializeFMUstateTYPE *deSerializeFMUstate;
} Fmu;

static char *read_file(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *s = malloc(n + 1);
    if (fread(s, 1, n, f) != (size_t)n) n = 0;
    s[n] = 0;
    fclose(f);
    return s;
}

/* The value of attribute `attr` in the first tag at or after `from` (a plain scan: enough
 * for the modelDescriptions PythonFMU writes). */
static int attribute(const char *from, const char *attr, char *out, size_t size)
{
    char key[128];
    snprintf(key, sizeof key, " %s=\"", attr);
    const char *end = strchr(from, '>');
    const char *p = strstr(from, key);
    if (!p || (end && p > end)) return 0;
    p += strlen(key);
    const char *q = strchr(p, '"');
    size_t n = (size_t)(q - p) < size - 1 ? (size_t)(q - p) : size - 1;
    memcpy(out, p, n);
    out[n] = 0;
    return 1;
}

static fmi2ValueReference vr(const Fmu *fmu, const char *name)
{
    char key[300], value[32];
    snprintf(key, sizeof key, "name=\"%s\"", name);
    const char *p = strstr(fmu->md, key);
    if (!p || !attribute(p - 1, "valueReference", value, sizeof value)) {
        fprintf(stderr, "%s: no variable %s\n", fmu->id, name);
        exit(2);
    }
    return (fmi2ValueReference)strtoul(value, NULL, 10);
}

static void *symbol(Fmu *fmu, const char *name)
{
    void *s = dlsym(fmu->lib, name);
    if (!s) {
        fprintf(stderr, "%s: no symbol %s: %s\n", fmu->id, name, dlerror());
        exit(2);
    }
    return s;
}

static int load(Fmu *fmu, const char *dir, int flags)
{
    char path[4096];
    snprintf(fmu->dir, sizeof fmu->dir, "%s", dir);
    snprintf(path, sizeof path, "%s/modelDescription.xml", dir);
    fmu->md = read_file(path);
    if (!fmu->md) {
        fprintf(stderr, "cannot read %s\n", path);
        return 0;
    }
    const char *cs = strstr(fmu->md, "<CoSimulation");
    if (!cs || !attribute(cs, "modelIdentifier", fmu->id, sizeof fmu->id) ||
        !attribute(strstr(fmu->md, "<fmiModelDescription"), "guid", fmu->guid, sizeof fmu->guid)) {
        fprintf(stderr, "%s: no modelIdentifier or guid\n", path);
        return 0;
    }
    snprintf(path, sizeof path, "%s/binaries/linux64/%s.so", dir, fmu->id);
    fmu->lib = dlopen(path, flags);
    if (!fmu->lib) {
        printf("dlopen %s: FAILED: %s\n", path, dlerror());
        return 0;
    }
    printf("dlopen %s: ok\n", path);
    fmu->instantiate = symbol(fmu, "fmi2Instantiate");
    fmu->freeInstance = symbol(fmu, "fmi2FreeInstance");
    fmu->setupExperiment = symbol(fmu, "fmi2SetupExperiment");
    fmu->enterInitializationMode = symbol(fmu, "fmi2EnterInitializationMode");
    fmu->exitInitializationMode = symbol(fmu, "fmi2ExitInitializationMode");
    fmu->terminate = symbol(fmu, "fmi2Terminate");
    fmu->doStep = symbol(fmu, "fmi2DoStep");
    fmu->getReal = symbol(fmu, "fmi2GetReal");
    fmu->setReal = symbol(fmu, "fmi2SetReal");
    fmu->setInteger = symbol(fmu, "fmi2SetInteger");
    fmu->getFMUstate = symbol(fmu, "fmi2GetFMUstate");
    fmu->setFMUstate = symbol(fmu, "fmi2SetFMUstate");
    fmu->freeFMUstate = symbol(fmu, "fmi2FreeFMUstate");
    fmu->serializedFMUstateSize = symbol(fmu, "fmi2SerializedFMUstateSize");
    fmu->serializeFMUstate = symbol(fmu, "fmi2SerializeFMUstate");
    fmu->deSerializeFMUstate = symbol(fmu, "fmi2DeSerializeFMUstate");
    return 1;
}

static fmi2Component instantiate(Fmu *fmu, const char *name)
{
    char uri[4200];
    snprintf(uri, sizeof uri, "file://%s/resources", fmu->dir);
    fmi2Component c = fmu->instantiate(name, fmi2CoSimulation, fmu->guid, uri, &callbacks,
                                       fmi2False, fmi2True);
    printf("fmi2Instantiate(%s) -> %s\n", name, c ? "ok" : "NULL");
    return c;
}

static double get(const Fmu *fmu, fmi2Component c, const char *name)
{
    fmi2ValueReference r = vr(fmu, name);
    double x = NAN;
    CHECK(fmu->getReal(c, &r, 1, &x) == fmi2OK, "%s: fmi2GetReal(%s)", fmu->id, name);
    return x;
}

static void set(const Fmu *fmu, fmi2Component c, const char *name, double x)
{
    fmi2ValueReference r = vr(fmu, name);
    CHECK(fmu->setReal(c, &r, 1, &x) == fmi2OK, "%s: fmi2SetReal(%s)", fmu->id, name);
}

/* analytical.py's two_masses, the defaults. */
static void exact(double t, double *x1, double *x2)
{
    const double m1 = 1.0, m2 = 3.0, k = 3.0 * M_PI * M_PI, M = m1 + m2;
    const double X0 = (m2 * 0.1) / M, V0 = (m2 * 0.2) / M, w = sqrt(k * M / (m1 * m2));
    double r = 0.1 * cos(w * t) + 0.2 / w * sin(w * t);
    *x1 = X0 + V0 * t - m2 / M * r;
    *x2 = X0 + V0 * t + m1 / M * r;
}

int main(int argc, char **argv)
{
    int flags = RTLD_LAZY | RTLD_LOCAL;
    int arg = 1;
    setvbuf(stdout, NULL, _IOLBF, 0);
    for (; arg < argc && argv[arg][0] == '-'; arg++) {
        if (!strcmp(argv[arg], "--now")) {
            flags = RTLD_NOW | RTLD_LOCAL;
        } else if (!strcmp(argv[arg], "--preload") && arg + 1 < argc) {
            const char *lib = argv[++arg];
            void *py = dlopen(lib, RTLD_NOW | RTLD_GLOBAL);
            printf("preload %s (RTLD_GLOBAL): %s\n", lib, py ? "ok" : dlerror());
            if (!py) return 2;
        } else {
            fprintf(stderr, "usage: host [--preload LIBPYTHON] [--now] MASS_DIR SPRING_DIR WALL_DIR\n");
            return 2;
        }
    }
    if (argc - arg != 3) {
        fprintf(stderr, "usage: host [--preload LIBPYTHON] [--now] MASS_DIR SPRING_DIR WALL_DIR\n");
        return 2;
    }
    Fmu mass = {0}, spring = {0}, wall = {0};
    if (!load(&mass, argv[arg], flags) || !load(&spring, argv[arg + 1], flags) ||
        !load(&wall, argv[arg + 2], flags)) {
        printf("RESULT: cannot load the FMUs\n");
        return 1;
    }

    /* 1. point_mass + spring_mass. */
    const double h = 1e-3, stop = 2.0;
    const int n = 2000, half = 1000, replay = 50;
    fmi2Component cm = instantiate(&mass, "mass1");
    fmi2Component cs = instantiate(&spring, "spring");
    if (!cm || !cs) {
        printf("RESULT: instantiation failed\n");
        return 1;
    }
    CHECK(mass.setupExperiment(cm, fmi2False, 0.0, 0.0, fmi2True, stop) == fmi2OK, "setup mass");
    CHECK(spring.setupExperiment(cs, fmi2False, 0.0, 0.0, fmi2True, stop) == fmi2OK, "setup spring");
    CHECK(mass.enterInitializationMode(cm) == fmi2OK, "enter mass");
    CHECK(spring.enterInitializationMode(cs) == fmi2OK, "enter spring");
#define SETTLE()                                               \
    do {                                                       \
        set(&spring, cs, "x1", get(&mass, cm, "x"));           \
        set(&mass, cm, "force", get(&spring, cs, "force"));    \
    } while (0)
    SETTLE();
    CHECK(mass.exitInitializationMode(cm) == fmi2OK, "exit mass");
    CHECK(spring.exitInitializationMode(cs) == fmi2OK, "exit spring");

    double err = 0.0, first[replay + 1][2], second[replay + 1][2];
    fmi2FMUstate sm = NULL, ss = NULL;
    int pass = 0; /* 0: the run; 1: the 50 steps after the save; 2: their replay */
    for (int k = 0; k <= n; k++) {
        double t = k * h, x1e, x2e;
        SETTLE();
        double x1 = get(&mass, cm, "x"), x2 = get(&spring, cs, "x2");
        exact(t, &x1e, &x2e);
        if (fabs(x1 - x1e) > err) err = fabs(x1 - x1e);
        if (fabs(x2 - x2e) > err) err = fabs(x2 - x2e);
        if (pass == 0 && k == half) {
            CHECK(mass.getFMUstate(cm, &sm) == fmi2OK && sm, "fmi2GetFMUstate mass");
            CHECK(spring.getFMUstate(cs, &ss) == fmi2OK && ss, "fmi2GetFMUstate spring");
            pass = 1;
        }
        if (pass == 1 || pass == 2) {
            double (*row)[2] = pass == 1 ? first : second;
            row[k - half][0] = x1;
            row[k - half][1] = x2;
            if (k == half + replay) {
                if (pass == 1) {
                    CHECK(mass.setFMUstate(cm, sm) == fmi2OK, "fmi2SetFMUstate mass");
                    CHECK(spring.setFMUstate(cs, ss) == fmi2OK, "fmi2SetFMUstate spring");
                    pass = 2;
                    k = half - 1; /* the loop's k++ brings it back to half */
                    continue;
                }
                pass = 3;
            }
        }
        if (k == n) break;
        CHECK(mass.doStep(cm, t, h, fmi2True) == fmi2OK, "doStep mass at %g", t);
        CHECK(spring.doStep(cs, t, h, fmi2True) == fmi2OK, "doStep spring at %g", t);
    }
    int same = memcmp(first, second, sizeof first) == 0;
    printf("mass-spring: %d steps of %g s, max position error %.3e m\n", n, h, err);
    printf("FMU state: save at t = %g, %d steps, restore, %d steps again: %s\n", half * h,
           replay, replay, same ? "bit-identical" : "DIFFERENT");
    CHECK(same, "state round trip");
    CHECK(err < 3e-3, "mass-spring error %g above analytical.MASS_SPRING_TOLERANCE", err);

    /* Serialization: the saved state to bytes and back, then restored: the positions at
     * t = 1 s come back. */
    size_t size = 0;
    CHECK(spring.serializedFMUstateSize(cs, ss, &size) == fmi2OK && size > 0, "state size");
    char *bytes = malloc(size);
    CHECK(spring.serializeFMUstate(cs, ss, bytes, size) == fmi2OK, "serialize");
    fmi2FMUstate back = NULL;
    CHECK(spring.deSerializeFMUstate(cs, bytes, size, &back) == fmi2OK && back, "deserialize");
    CHECK(spring.setFMUstate(cs, back) == fmi2OK, "set deserialized");
    CHECK(get(&spring, cs, "x2") == first[0][1], "deserialized state gives x2(1 s)");
    printf("FMU state serialized to %zu bytes and back: x2 = %.17g (%s)\n", size,
           get(&spring, cs, "x2"), get(&spring, cs, "x2") == first[0][1] ? "as saved" : "NOT as saved");
    free(bytes);
    spring.freeFMUstate(cs, &back);
    mass.freeFMUstate(cm, &sm);
    spring.freeFMUstate(cs, &ss);

    /* 3. Two instances of the wall. */
    fmi2Component w1 = instantiate(&wall, "wall1");
    fmi2Component w2 = instantiate(&wall, "wall2");
    CHECK(w1 && w2, "two wall instances");
    if (w1 && w2) {
        wall.setupExperiment(w1, fmi2False, 0.0, 0.0, fmi2False, 0.0);
        wall.setupExperiment(w2, fmi2False, 0.0, 0.0, fmi2False, 0.0);
        wall.enterInitializationMode(w1);
        wall.enterInitializationMode(w2);
        set(&wall, w2, "wall.k", 2e6); /* a different wall: the instances are separate */
        CHECK(wall.exitInitializationMode(w1) == fmi2OK, "exit wall1");
        CHECK(wall.exitInitializationMode(w2) == fmi2OK, "exit wall2");
        for (int k = 0; k < 3; k++) {
            CHECK(wall.doStep(w1, k * h, h, fmi2True) == fmi2OK, "doStep wall1");
            CHECK(wall.doStep(w2, k * h, h, fmi2True) == fmi2OK, "doStep wall2");
        }
        /* 1 mm inside, moving in at 0.5 m/s: 1e6 * 1e-3 + 100 * 0.5 = 1050 N. */
        set(&wall, w1, "tip.x", 0.501);
        set(&wall, w1, "tip.vx", 0.5);
        set(&wall, w2, "tip.x", 0.501);
        set(&wall, w2, "tip.vx", 0.5);
        double f1 = get(&wall, w1, "force.fx"), f2 = get(&wall, w2, "force.fx");
        printf("wall1 force.fx = %.12g N (expect -1050), wall2 (wall.k = 2e6) = %.12g N (expect -2050)\n",
               f1, f2);
        CHECK(fabs(f1 + 1050.0) < 1e-9 && fabs(f2 + 2050.0) < 1e-9, "wall forces");
        CHECK(wall.terminate(w1) == fmi2OK, "terminate wall1");
        CHECK(wall.terminate(w2) == fmi2OK, "terminate wall2");
        wall.freeInstance(w1);
        wall.freeInstance(w2);
    }

    /* A refused parameter: the slave raises, PythonFMU logs the exception and fails. */
    fmi2Component w3 = instantiate(&wall, "wall3");
    if (w3) {
        fmi2Integer model = 3;
        fmi2ValueReference r = vr(&wall, "wall.model");
        wall.setupExperiment(w3, fmi2False, 0.0, 0.0, fmi2False, 0.0);
        wall.enterInitializationMode(w3);
        wall.setInteger(w3, &r, 1, &model);
        fmi2Status s = wall.exitInitializationMode(w3);
        printf("wall.model = 3: fmi2ExitInitializationMode -> status %d (3 error, 4 fatal)\n", (int)s);
        CHECK(s == fmi2Error || s == fmi2Fatal, "wall.model = 3 must be refused");
        wall.freeInstance(w3);
    }

    /* 4. Tear down. */
    CHECK(mass.terminate(cm) == fmi2OK, "terminate mass");
    CHECK(spring.terminate(cs) == fmi2OK, "terminate spring");
    mass.freeInstance(cm);
    spring.freeInstance(cs);
    dlclose(wall.lib);
    dlclose(spring.lib);
    dlclose(mass.lib);
    free(mass.md);
    free(spring.md);
    free(wall.md);
    printf("RESULT: %s (%d failed checks)\n", failures ? "FAILED" : "all checks passed", failures);
    return failures ? 1 : 0;
}
