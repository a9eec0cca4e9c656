/* One FMU's library through the whole FMI 2.0 Co-Simulation life cycle, the same source
 * built for Linux (gcc, against the .so) and for Windows (MinGW-w64, against the .dll, run
 * under Wine), so that tests/win64/test_wine.py can compare the two builds' outputs.
 *
 *   harness LIBRARY PLAN OUT
 *
 * PLAN is a text file test_wine.py writes from the .fmu's modelDescription.xml, the
 * scenario's parameter set and a coupled run's outputs (one directive a line):
 *
 *   guid GUID                      the modelDescription's guid
 *   resources URI                  the fmuResourceLocation (a file: URI)
 *   step H / stop T / save K       communication step, stop time, step after which the
 *                                  FMU state is taken (all numbers as 16 hex digits of
 *                                  the IEEE 754 bits, K decimal)
 *   set real|integer|boolean|string VR VALUE     a parameter, set before initialization
 *   get real|integer|boolean|string VR...        the variables written out at every step
 *   input real|integer|boolean VR...             the inputs, set before every step from:
 *   row VALUE...                                 the input values of step 0, 1, ... (the
 *                                                last row holds); reals as hex bits
 *
 * The life cycle: fmi2GetVersion and fmi2GetTypesPlatform; an instantiation with a wrong
 * GUID, which must be refused (NULL); fmi2Instantiate with the GUID, fmi2SetupExperiment,
 * the parameters, fmi2EnterInitializationMode, the first inputs,
 * fmi2ExitInitializationMode, then the steps (inputs, fmi2DoStep, every variable read back
 * with fmi2GetReal/Integer/Boolean/String). After step K: fmi2GetFMUstate,
 * fmi2SerializedFMUstateSize, fmi2SerializeFMUstate. At the end the state is restored
 * twice, once with fmi2SetFMUstate and once from the bytes (fmi2DeSerializeFMUstate,
 * fmi2SetFMUstate), and the steps after K are run again: their values must repeat bit for
 * bit. Then fmi2Terminate, fmi2Reset, the same initialization and the first steps again
 * (bit for bit as the first time), fmi2Terminate, fmi2FreeFMUstate, fmi2FreeInstance.
 *
 * OUT gets a header line (time, then rVR, iVR, bVR, sVR for each variable read) and one
 * line per communication point: reals as 16 hex digits of their bits (so the comparison is
 * exact), integers and booleans in decimal, strings quoted. OUT.state gets the serialized
 * FMU state. Exit status 0 when every call succeeded and every repeat matched; each failure
 * is printed with the call that failed.
 */
#define __USE_MINGW_ANSI_STDIO 1
#include <inttypes.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef _WIN32
#define WIN32_LEAN_AND_MEAN
#include <windows.h>
typedef HMODULE Library;
static Library open_library(const char *path) { return LoadLibraryA(path); }
static void *symbol(Library lib, const char *name) { return (void *)GetProcAddress(lib, name); }
static void close_library(Library lib) { FreeLibrary(lib); }
static const char *library_error(void)
{
    static char text[64];
    snprintf(text, sizeof text, "Windows error %lu", (unsigned long)GetLastError());
    return text;
}
#else
#include <dlfcn.h>
typedef void *Library;
static Library open_library(const char *path) { return dlopen(path, RTLD_NOW | RTLD_LOCAL); }
static void *symbol(Library lib, const char *name) { return dlsym(lib, name); }
static void close_library(Library lib) { dlclose(lib); }
static const char *library_error(void) { return dlerror(); }
#endif

#include "fmi2Functions.h"

static int failures = 0;

static void fail(const char *format, ...)
{
    va_list args;
    va_start(args, format);
    fprintf(stderr, "FAILED: ");
    vfprintf(stderr, format, args);
    fprintf(stderr, "\n");
    va_end(args);
    failures++;
}

/* Errors the FMU logs are printed; the statuses returned decide the outcome. */
static void logger(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status,
                   fmi2String category, fmi2String message, ...)
{
    (void)env;
    char text[4096];
    va_list args;
    va_start(args, message);
    vsnprintf(text, sizeof text, message, args);
    va_end(args);
    fprintf(stderr, "  [%s status=%d %s] %s\n", instance ? instance : "?", (int)status,
            category ? category : "", text);
}

static const fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};

/* Every fmi2* function this harness calls, resolved by name. */
static struct {
    fmi2GetVersionTYPE *getVersion;
    fmi2GetTypesPlatformTYPE *getTypesPlatform;
    fmi2InstantiateTYPE *instantiate;
    fmi2FreeInstanceTYPE *freeInstance;
    fmi2SetupExperimentTYPE *setupExperiment;
    fmi2EnterInitializationModeTYPE *enterInitializationMode;
    fmi2ExitInitializationModeTYPE *exitInitializationMode;
    fmi2TerminateTYPE *terminate;
    fmi2ResetTYPE *reset;
    fmi2DoStepTYPE *doStep;
    fmi2GetRealTYPE *getReal;
    fmi2GetIntegerTYPE *getInteger;
    fmi2GetBooleanTYPE *getBoolean;
    fmi2GetStringTYPE *getString;
    fmi2SetRealTYPE *setReal;
    fmi2SetIntegerTYPE *setInteger;
    fmi2SetBooleanTYPE *setBoolean;
    fmi2SetStringTYPE *setString;
    fmi2GetFMUstateTYPE *getFMUstate;
    fmi2SetFMUstateTYPE *setFMUstate;
    fmi2FreeFMUstateTYPE *freeFMUstate;
    fmi2SerializedFMUstateSizeTYPE *serializedFMUstateSize;
    fmi2SerializeFMUstateTYPE *serializeFMUstate;
    fmi2DeSerializeFMUstateTYPE *deSerializeFMUstate;
} fmi;

static int resolve(Library lib)
{
    int missing = 0;
#define RESOLVE(field, name)                                      \
    do {                                                          \
        *(void **)&fmi.field = symbol(lib, name);                 \
        if (!fmi.field) {                                         \
            fail("the library exports no %s", name);              \
            missing++;                                            \
        }                                                         \
    } while (0)
    RESOLVE(getVersion, "fmi2GetVersion");
    RESOLVE(getTypesPlatform, "fmi2GetTypesPlatform");
    RESOLVE(instantiate, "fmi2Instantiate");
    RESOLVE(freeInstance, "fmi2FreeInstance");
    RESOLVE(setupExperiment, "fmi2SetupExperiment");
    RESOLVE(enterInitializationMode, "fmi2EnterInitializationMode");
    RESOLVE(exitInitializationMode, "fmi2ExitInitializationMode");
    RESOLVE(terminate, "fmi2Terminate");
    RESOLVE(reset, "fmi2Reset");
    RESOLVE(doStep, "fmi2DoStep");
    RESOLVE(getReal, "fmi2GetReal");
    RESOLVE(getInteger, "fmi2GetInteger");
    RESOLVE(getBoolean, "fmi2GetBoolean");
    RESOLVE(getString, "fmi2GetString");
    RESOLVE(setReal, "fmi2SetReal");
    RESOLVE(setInteger, "fmi2SetInteger");
    RESOLVE(setBoolean, "fmi2SetBoolean");
    RESOLVE(setString, "fmi2SetString");
    RESOLVE(getFMUstate, "fmi2GetFMUstate");
    RESOLVE(setFMUstate, "fmi2SetFMUstate");
    RESOLVE(freeFMUstate, "fmi2FreeFMUstate");
    RESOLVE(serializedFMUstateSize, "fmi2SerializedFMUstateSize");
    RESOLVE(serializeFMUstate, "fmi2SerializeFMUstate");
    RESOLVE(deSerializeFMUstate, "fmi2DeSerializeFMUstate");
#undef RESOLVE
    return missing == 0;
}

/* A call that must return fmi2OK (fmi2Warning is accepted and said). */
static int ok(fmi2Status status, const char *call, double t)
{
    if (status == fmi2OK) return 1;
    if (status == fmi2Warning) {
        fprintf(stderr, "warning: %s at t = %.17g returned fmi2Warning\n", call, t);
        return 1;
    }
    fail("%s at t = %.17g returned status %d", call, t, (int)status);
    return 0;
}

static double from_bits(const char *hex)
{
    uint64_t bits = strtoull(hex, NULL, 16);
    double value;
    memcpy(&value, &bits, sizeof value);
    return value;
}

static uint64_t bits_of(double value)
{
    uint64_t bits;
    memcpy(&bits, &value, sizeof bits);
    return bits;
}

enum { K_REAL, K_INTEGER, K_BOOLEAN, K_STRING, K_COUNT };
static const char *const kind_names[K_COUNT] = {"real", "integer", "boolean", "string"};
static const char kind_letters[K_COUNT] = {'r', 'i', 'b', 's'};

static int kind_of(const char *name)
{
    for (int k = 0; k < K_COUNT; k++)
        if (strcmp(name, kind_names[k]) == 0) return k;
    return -1;
}

/* A growable list of value references. */
typedef struct {
    fmi2ValueReference *vr;
    size_t n, cap;
} Refs;

static void push_ref(Refs *refs, fmi2ValueReference vr)
{
    if (refs->n == refs->cap) {
        refs->cap = refs->cap ? 2 * refs->cap : 16;
        refs->vr = realloc(refs->vr, refs->cap * sizeof *refs->vr);
        if (!refs->vr) {
            fprintf(stderr, "out of memory\n");
            exit(2);
        }
    }
    refs->vr[refs->n++] = vr;
}

typedef struct {
    int kind;
    fmi2ValueReference vr;
    char value[256];
} Setting;

/* What the plan says. */
static struct {
    char guid[128];
    char resources[4096];
    double step, stop;
    long save;
    Setting *settings;
    size_t n_settings;
    Refs get[K_COUNT];
    Refs input[K_COUNT];
    size_t n_inputs; /* values per row: the inputs of every kind, in kind order */
    char **rows;     /* each row's values, n_inputs strings per row */
    size_t n_rows;
} plan;

static char *copy(const char *s)
{
    char *c = malloc(strlen(s) + 1);
    if (!c) {
        fprintf(stderr, "out of memory\n");
        exit(2);
    }
    return strcpy(c, s);
}

static int read_plan(const char *path)
{
    FILE *f = fopen(path, "r");
    if (!f) {
        fprintf(stderr, "cannot open the plan %s\n", path);
        return 0;
    }
    static char line[1 << 16];
    size_t rows_cap = 0, settings_cap = 0;
    int line_number = 0;
    while (fgets(line, sizeof line, f)) {
        line_number++;
        line[strcspn(line, "\r\n")] = 0;
        char *word = strtok(line, " ");
        if (!word) continue;
        char *rest;
        int k;
        if (strcmp(word, "guid") == 0 && (rest = strtok(NULL, " "))) {
            snprintf(plan.guid, sizeof plan.guid, "%s", rest);
        } else if (strcmp(word, "resources") == 0 && (rest = strtok(NULL, " "))) {
            snprintf(plan.resources, sizeof plan.resources, "%s", rest);
        } else if (strcmp(word, "step") == 0 && (rest = strtok(NULL, " "))) {
            plan.step = from_bits(rest);
        } else if (strcmp(word, "stop") == 0 && (rest = strtok(NULL, " "))) {
            plan.stop = from_bits(rest);
        } else if (strcmp(word, "save") == 0 && (rest = strtok(NULL, " "))) {
            plan.save = strtol(rest, NULL, 10);
        } else if (strcmp(word, "set") == 0 && (rest = strtok(NULL, " ")) &&
                   (k = kind_of(rest)) >= 0) {
            char *vr = strtok(NULL, " "), *value = strtok(NULL, "");
            if (!vr || !value) break;
            if (plan.n_settings == settings_cap) {
                settings_cap = settings_cap ? 2 * settings_cap : 32;
                plan.settings = realloc(plan.settings, settings_cap * sizeof *plan.settings);
            }
            Setting *s = &plan.settings[plan.n_settings++];
            s->kind = k;
            s->vr = (fmi2ValueReference)strtoul(vr, NULL, 10);
            snprintf(s->value, sizeof s->value, "%s", value);
        } else if ((strcmp(word, "get") == 0 || strcmp(word, "input") == 0) &&
                   (rest = strtok(NULL, " ")) && (k = kind_of(rest)) >= 0) {
            Refs *refs = word[0] == 'g' ? &plan.get[k] : &plan.input[k];
            char *vr;
            while ((vr = strtok(NULL, " "))) push_ref(refs, (fmi2ValueReference)strtoul(vr, NULL, 10));
            if (word[0] == 'i') plan.n_inputs = plan.input[K_REAL].n + plan.input[K_INTEGER].n + plan.input[K_BOOLEAN].n;
        } else if (strcmp(word, "row") == 0) {
            if (plan.n_rows == rows_cap) {
                rows_cap = rows_cap ? 2 * rows_cap : 256;
                plan.rows = realloc(plan.rows, rows_cap * plan.n_inputs * sizeof *plan.rows);
            }
            for (size_t i = 0; i < plan.n_inputs; i++) {
                char *value = strtok(NULL, " ");
                if (!value) {
                    fprintf(stderr, "%s:%d: a row with fewer than %zu values\n", path, line_number, plan.n_inputs);
                    fclose(f);
                    return 0;
                }
                plan.rows[plan.n_rows * plan.n_inputs + i] = copy(value);
            }
            plan.n_rows++;
        } else {
            fprintf(stderr, "%s:%d: cannot read '%s'\n", path, line_number, word);
            fclose(f);
            return 0;
        }
    }
    fclose(f);
    if (!plan.guid[0] || !(plan.step > 0) || !(plan.stop > 0) || plan.n_rows == 0) {
        fprintf(stderr, "%s: the plan needs guid, step, stop and at least one row\n", path);
        return 0;
    }
    return 1;
}

/* The values read at one communication point. */
typedef struct {
    double t;
    fmi2Real *r;
    fmi2Integer *i;
    fmi2Boolean *b;
    char **s;
} Sample;

static void sample(fmi2Component c, double t, Sample *out)
{
    out->t = t;
    out->r = calloc(plan.get[K_REAL].n + 1, sizeof *out->r);
    out->i = calloc(plan.get[K_INTEGER].n + 1, sizeof *out->i);
    out->b = calloc(plan.get[K_BOOLEAN].n + 1, sizeof *out->b);
    out->s = calloc(plan.get[K_STRING].n + 1, sizeof *out->s);
    fmi2String *strings = calloc(plan.get[K_STRING].n + 1, sizeof *strings);
    ok(fmi.getReal(c, plan.get[K_REAL].vr, plan.get[K_REAL].n, out->r), "fmi2GetReal", t);
    ok(fmi.getInteger(c, plan.get[K_INTEGER].vr, plan.get[K_INTEGER].n, out->i), "fmi2GetInteger", t);
    ok(fmi.getBoolean(c, plan.get[K_BOOLEAN].vr, plan.get[K_BOOLEAN].n, out->b), "fmi2GetBoolean", t);
    ok(fmi.getString(c, plan.get[K_STRING].vr, plan.get[K_STRING].n, strings), "fmi2GetString", t);
    for (size_t k = 0; k < plan.get[K_STRING].n; k++) out->s[k] = copy(strings[k] ? strings[k] : "");
    free(strings);
}

static int same(const Sample *a, const Sample *b)
{
    if (bits_of(a->t) != bits_of(b->t)) return 0;
    for (size_t k = 0; k < plan.get[K_REAL].n; k++)
        if (bits_of(a->r[k]) != bits_of(b->r[k])) return 0;
    for (size_t k = 0; k < plan.get[K_INTEGER].n; k++)
        if (a->i[k] != b->i[k]) return 0;
    for (size_t k = 0; k < plan.get[K_BOOLEAN].n; k++)
        if ((a->b[k] != 0) != (b->b[k] != 0)) return 0;
    for (size_t k = 0; k < plan.get[K_STRING].n; k++)
        if (strcmp(a->s[k], b->s[k]) != 0) return 0;
    return 1;
}

static void free_sample(Sample *s)
{
    for (size_t k = 0; k < plan.get[K_STRING].n; k++) free(s->s[k]);
    free(s->r);
    free(s->i);
    free(s->b);
    free(s->s);
}

/* Sets the inputs of row `n` (the last row holds after the table's end). */
static void set_inputs(fmi2Component c, size_t n, double t)
{
    char **row = plan.rows + (n < plan.n_rows ? n : plan.n_rows - 1) * plan.n_inputs;
    size_t at = 0;
    fmi2Real r[plan.input[K_REAL].n + 1];
    fmi2Integer i[plan.input[K_INTEGER].n + 1];
    fmi2Boolean b[plan.input[K_BOOLEAN].n + 1];
    for (size_t k = 0; k < plan.input[K_REAL].n; k++) r[k] = from_bits(row[at++]);
    for (size_t k = 0; k < plan.input[K_INTEGER].n; k++) i[k] = (fmi2Integer)strtol(row[at++], NULL, 10);
    for (size_t k = 0; k < plan.input[K_BOOLEAN].n; k++) b[k] = strtol(row[at++], NULL, 10) ? fmi2True : fmi2False;
    ok(fmi.setReal(c, plan.input[K_REAL].vr, plan.input[K_REAL].n, r), "fmi2SetReal (inputs)", t);
    ok(fmi.setInteger(c, plan.input[K_INTEGER].vr, plan.input[K_INTEGER].n, i), "fmi2SetInteger (inputs)", t);
    ok(fmi.setBoolean(c, plan.input[K_BOOLEAN].vr, plan.input[K_BOOLEAN].n, b), "fmi2SetBoolean (inputs)", t);
}

/* Every parameter of the plan, each with the setter of its type. */
static void set_parameters(fmi2Component c)
{
    for (size_t n = 0; n < plan.n_settings; n++) {
        const Setting *s = &plan.settings[n];
        fmi2Status status = fmi2Error;
        if (s->kind == K_REAL) {
            fmi2Real v = from_bits(s->value);
            status = fmi.setReal(c, &s->vr, 1, &v);
        } else if (s->kind == K_INTEGER) {
            fmi2Integer v = (fmi2Integer)strtol(s->value, NULL, 10);
            status = fmi.setInteger(c, &s->vr, 1, &v);
        } else if (s->kind == K_BOOLEAN) {
            fmi2Boolean v = strtol(s->value, NULL, 10) ? fmi2True : fmi2False;
            status = fmi.setBoolean(c, &s->vr, 1, &v);
        } else {
            fmi2String v = s->value;
            status = fmi.setString(c, &s->vr, 1, &v);
        }
        char call[64];
        snprintf(call, sizeof call, "fmi2Set%s of vr %u", kind_names[s->kind], (unsigned)s->vr);
        ok(status, call, 0.0);
    }
    /* fmi2SetString with no reference: valid for an FMU without string variables. */
    ok(fmi.setString(c, NULL, 0, NULL), "fmi2SetString (no variable)", 0.0);
}

/* Setup, parameters, initialization with the first inputs: the communication point 0. */
static int initialize(fmi2Component c)
{
    int good = ok(fmi.setupExperiment(c, fmi2False, 0.0, 0.0, fmi2True, plan.stop), "fmi2SetupExperiment", 0.0);
    set_parameters(c);
    good &= ok(fmi.enterInitializationMode(c), "fmi2EnterInitializationMode", 0.0);
    set_inputs(c, 0, 0.0);
    good &= ok(fmi.exitInitializationMode(c), "fmi2ExitInitializationMode", 0.0);
    return good;
}

/* Steps from point `from` to `to` (exclusive), sampling into samples[from + 1 ..]. */
static int run(fmi2Component c, long from, long to, Sample *samples)
{
    for (long n = from; n < to; n++) {
        double t = (double)n * plan.step;
        set_inputs(c, (size_t)n, t);
        if (!ok(fmi.doStep(c, t, plan.step, fmi2True), "fmi2DoStep", t)) return 0;
        sample(c, (double)(n + 1) * plan.step, &samples[n + 1]);
    }
    return 1;
}

/* Runs the steps after `from` again and counts the points that differ from `expected`. */
static long repeat(fmi2Component c, long from, long to, const Sample *expected, const char *how)
{
    Sample *again = calloc((size_t)to + 1, sizeof *again);
    long differing = 0;
    if (run(c, from, to, again)) {
        for (long n = from + 1; n <= to; n++) {
            if (!same(&again[n], &expected[n])) differing++;
            free_sample(&again[n]);
        }
    } else {
        differing = to - from;
    }
    free(again);
    printf("%s: %ld of %ld points differ\n", how, differing, to - from);
    if (differing) fail("%s: the run does not repeat bit for bit", how);
    return differing;
}

static void write_samples(const char *path, const Sample *samples, long points)
{
    FILE *f = fopen(path, "w");
    if (!f) {
        fail("cannot write %s", path);
        return;
    }
    fprintf(f, "time");
    for (int k = 0; k < K_COUNT; k++)
        for (size_t n = 0; n < plan.get[k].n; n++) fprintf(f, ",%c%u", kind_letters[k], (unsigned)plan.get[k].vr[n]);
    fprintf(f, "\n");
    for (long p = 0; p < points; p++) {
        const Sample *s = &samples[p];
        fprintf(f, "%016" PRIx64, bits_of(s->t));
        for (size_t n = 0; n < plan.get[K_REAL].n; n++) fprintf(f, ",%016" PRIx64, bits_of(s->r[n]));
        for (size_t n = 0; n < plan.get[K_INTEGER].n; n++) fprintf(f, ",%d", (int)s->i[n]);
        for (size_t n = 0; n < plan.get[K_BOOLEAN].n; n++) fprintf(f, ",%d", s->b[n] ? 1 : 0);
        for (size_t n = 0; n < plan.get[K_STRING].n; n++) fprintf(f, ",\"%s\"", s->s[n]);
        fprintf(f, "\n");
    }
    fclose(f);
}

int main(int argc, char **argv)
{
    if (argc != 4) {
        fprintf(stderr, "usage: %s LIBRARY PLAN OUT\n", argv[0]);
        return 2;
    }
    if (!read_plan(argv[2])) return 2;
    Library lib = open_library(argv[1]);
    if (!lib) {
        fprintf(stderr, "cannot load %s: %s\n", argv[1], library_error());
        return 1;
    }
    if (!resolve(lib)) return 1;
    if (strcmp(fmi.getVersion(), "2.0") != 0) fail("fmi2GetVersion is '%s', not 2.0", fmi.getVersion());
    if (strcmp(fmi.getTypesPlatform(), "default") != 0)
        fail("fmi2GetTypesPlatform is '%s', not default", fmi.getTypesPlatform());

    fmi2Component wrong = fmi.instantiate("wrong-guid", fmi2CoSimulation, "{00000000-0000-0000-0000-000000000000}",
                                          plan.resources, &callbacks, fmi2False, fmi2False);
    if (wrong) {
        fail("fmi2Instantiate accepted a wrong GUID");
        fmi.freeInstance(wrong);
    }
    fmi2Component c = fmi.instantiate("harness", fmi2CoSimulation, plan.guid, plan.resources, &callbacks,
                                      fmi2False, fmi2False);
    if (!c) {
        fail("fmi2Instantiate with the GUID %s returned NULL", plan.guid);
        close_library(lib);
        return 1;
    }
    long steps = (long)(plan.stop / plan.step + 0.5);
    if (plan.save < 1 || plan.save >= steps) plan.save = steps / 2;
    Sample *samples = calloc((size_t)steps + 1, sizeof *samples);
    fmi2FMUstate saved = NULL, restored = NULL;
    size_t size = 0;
    char *bytes = NULL;
    if (initialize(c)) {
        sample(c, 0.0, &samples[0]);
        if (run(c, 0, plan.save, samples) &&
            ok(fmi.getFMUstate(c, &saved), "fmi2GetFMUstate", plan.save * plan.step) &&
            ok(fmi.serializedFMUstateSize(c, saved, &size), "fmi2SerializedFMUstateSize", plan.save * plan.step)) {
            bytes = malloc(size ? size : 1);
            ok(fmi.serializeFMUstate(c, saved, bytes, size), "fmi2SerializeFMUstate", plan.save * plan.step);
            if (run(c, plan.save, steps, samples)) {
                write_samples(argv[3], samples, steps + 1);
                printf("%ld steps of %.17g s; state after step %ld: %zu bytes serialized\n", steps, plan.step,
                       plan.save, size);
                if (ok(fmi.setFMUstate(c, saved), "fmi2SetFMUstate", plan.save * plan.step))
                    repeat(c, plan.save, steps, samples, "restored with fmi2SetFMUstate");
                if (ok(fmi.deSerializeFMUstate(c, bytes, size, &restored), "fmi2DeSerializeFMUstate", 0.0) &&
                    ok(fmi.setFMUstate(c, restored), "fmi2SetFMUstate (deserialized)", plan.save * plan.step))
                    repeat(c, plan.save, steps, samples, "restored from the serialized bytes");
            }
        }
    }
    ok(fmi.terminate(c), "fmi2Terminate", plan.stop);
    if (ok(fmi.reset(c), "fmi2Reset", plan.stop) && initialize(c)) {
        Sample first;
        sample(c, 0.0, &first);
        if (!same(&first, &samples[0])) fail("after fmi2Reset the initial values differ");
        free_sample(&first);
        long again = plan.save < 50 ? plan.save : 50;
        repeat(c, 0, again, samples, "after fmi2Reset, the first steps");
        ok(fmi.terminate(c), "fmi2Terminate (after reset)", again * plan.step);
    }
    if (saved) ok(fmi.freeFMUstate(c, &saved), "fmi2FreeFMUstate", 0.0);
    if (restored) ok(fmi.freeFMUstate(c, &restored), "fmi2FreeFMUstate (deserialized)", 0.0);
    fmi.freeInstance(c);
    close_library(lib);

    if (bytes) {
        char path[4096];
        snprintf(path, sizeof path, "%s.state", argv[3]);
        FILE *f = fopen(path, "wb");
        if (!f || fwrite(bytes, 1, size, f) != size) fail("cannot write %s", path);
        if (f) fclose(f);
        free(bytes);
    }
    for (long p = 0; p <= steps; p++)
        if (samples[p].r) free_sample(&samples[p]);
    free(samples);
    if (failures) {
        fprintf(stderr, "%d failure(s)\n", failures);
        return 1;
    }
    printf("life cycle complete\n");
    return 0;
}
