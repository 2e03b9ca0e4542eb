/* plot_module.c - the figures and reports of the shimmy binary, loaded when
 * first drawn. report/ (but report/results.c) is built into the plotting
 * module shimmy-plot.so beside the binary, linked with PLplot, cairo and
 * pango; the binary itself does not link them. Those libraries and theirs
 * are about 40 shared libraries, whose loading was most of the start-up of
 * every command (perf stat of `shimmy --version`: about 19 ms of CPU with
 * them, 8 ms without), and most commands (`info`, `identify`, `motion`, a
 * screen without --report) draw nothing.
 *
 * Each report entry point the commands call is defined here with the same
 * name and signature: on its first call the module is opened (dlopen) and
 * the call goes on to the module's function of that name. The module is
 * linked -Bsymbolic, so its own calls among these names stay inside it;
 * what it needs of the library (common/, identify/, model/, report/results.c)
 * it finds in the binary, which exports its symbols (-rdynamic).
 *
 * Where the module is: $SHIMMY_PLOT_MODULE when set, else shimmy-plot.so in
 * the folder of the running binary (/proc/self/exe). When it cannot be
 * opened, every entry point that returns a status fails with
 * SHIMMY_ERR_UNSUPPORTED and a message naming the path and why; the figure
 * constructors return an empty figure (whose rendering fails so).
 *
 * The test programs link report/ directly (libshimmy.a holds all of it);
 * only the shimmy binary goes through here (the e2e tests run it). */
#include <dlfcn.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "report/report.h"
#include "report/report_stability.h"

#define MODULE_NAME "shimmy-plot.so"

static pthread_once_t module_once = PTHREAD_ONCE_INIT;
static void *module;
static char module_error[SHIMMY_ERRLEN];

static void module_open(void)
{
    char path[4096];
    const char *env = getenv("SHIMMY_PLOT_MODULE");
    if (env != NULL && env[0] != '\0') {
        snprintf(path, sizeof path, "%s", env);
    } else {
        ssize_t n = readlink("/proc/self/exe", path, sizeof path - sizeof MODULE_NAME - 1);
        char *slash = n > 0 ? memchr(path, '/', (size_t)n) : NULL;
        if (slash == NULL) {
            snprintf(module_error, sizeof module_error,
                     "cannot find the plotting module " MODULE_NAME
                     ": the folder of the shimmy binary is not known (set SHIMMY_PLOT_MODULE)");
            return;
        }
        path[n] = '\0';
        slash = strrchr(path, '/');
        memcpy(slash + 1, MODULE_NAME, sizeof MODULE_NAME);
    }
    module = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (module == NULL) {
        const char *why = dlerror();
        snprintf(module_error, sizeof module_error,
                 "cannot load the plotting module %.600s (%.300s): the figures and reports "
                 "need it beside the shimmy binary, or at SHIMMY_PLOT_MODULE",
                 path, why ? why : "unknown reason");
    }
}

/* The module's function name, or NULL (module_error says why). */
static void *module_symbol(const char *name)
{
    pthread_once(&module_once, module_open);
    if (module == NULL)
        return NULL;
    void *f = dlsym(module, name);
    if (f == NULL)
        snprintf(module_error, sizeof module_error,
                 "the plotting module has no %s (built from another version of shimmy?)", name);
    return f;
}

static shimmy_status module_failed(char *err, size_t errlen)
{
    return shimmy_errf(err, errlen, SHIMMY_ERR_UNSUPPORTED, "%s", module_error);
}

typedef shimmy_status (*render_fn)(const report_figure *, const char *, char *, size_t);
typedef report_figure (*timeseries_fn)(const report_timeseries *);
typedef report_figure (*polar_fn)(const report_polar *);
typedef report_figure (*layout_fn)(const report_layout *);
typedef void (*layout_from_gear_fn)(const ingest_gear *, report_layout_sensor *,
                                    report_layout *);
typedef shimmy_status (*investigation_fn)(const ident_investigation *,
                                          const report_prediction *,
                                          const report_analysis_params *, const shimmy_adir *,
                                          void (*)(const char *, double), char *, size_t);
typedef shimmy_status (*comparison_fn)(const report_comparison *, const char *, char *, size_t);
typedef shimmy_status (*stab_speed_fn)(const model_gear_sweep *, double, const char *,
                                       const char *, const char *, char *, size_t);
typedef shimmy_status (*stab_modes_fn)(const model_gear *, const model_gear_sweep *, double,
                                       const char *, const char *, char *, size_t);
typedef shimmy_status (*stab_nyquist_fn)(const double *, const double complex *, size_t,
                                         const model_margins *, const char *, const char *,
                                         char *, size_t);
typedef shimmy_status (*stab_map_fn)(const double *, size_t, const char *, const double *,
                                     size_t, const char *, const double *, const char *,
                                     const char *, char *, size_t);

/* One pointer per entry point, fetched at its first call (calls may come
 * from several threads: the fetch is idempotent, the module opened once). */
static struct {
    render_fn render;
    timeseries_fn timeseries;
    polar_fn polar;
    layout_fn layout;
    layout_from_gear_fn layout_from_gear;
    investigation_fn investigation;
    comparison_fn comparison;
    stab_speed_fn stab_speed;
    stab_modes_fn stab_modes;
    stab_nyquist_fn stab_nyquist;
    stab_map_fn stab_map;
} fn;
static pthread_mutex_t fn_lock = PTHREAD_MUTEX_INITIALIZER;

#define GET(slot, NAME)                                                         \
    do {                                                                        \
        pthread_mutex_lock(&fn_lock);                                           \
        if (fn.slot == NULL) {                                                  \
            void *p_ = module_symbol(NAME);                                     \
            memcpy(&fn.slot, &p_, sizeof fn.slot);                              \
        }                                                                       \
        pthread_mutex_unlock(&fn_lock);                                         \
    } while (0)

shimmy_status report_figure_render(const report_figure *fig, const char *path, char *err,
                                   size_t errlen)
{
    GET(render, "report_figure_render");
    return fn.render ? fn.render(fig, path, err, errlen) : module_failed(err, errlen);
}

report_figure report_figure_timeseries(const report_timeseries *ts)
{
    GET(timeseries, "report_figure_timeseries");
    report_figure empty;
    memset(&empty, 0, sizeof empty);
    return fn.timeseries ? fn.timeseries(ts) : empty;
}

report_figure report_figure_polar(const report_polar *polar)
{
    GET(polar, "report_figure_polar");
    report_figure empty;
    memset(&empty, 0, sizeof empty);
    return fn.polar ? fn.polar(polar) : empty;
}

report_figure report_figure_layout(const report_layout *layout)
{
    GET(layout, "report_figure_layout");
    report_figure empty;
    memset(&empty, 0, sizeof empty);
    return fn.layout ? fn.layout(layout) : empty;
}

void report_layout_from_gear(const ingest_gear *gear, report_layout_sensor *sensors,
                             report_layout *out)
{
    GET(layout_from_gear, "report_layout_from_gear");
    if (fn.layout_from_gear != NULL)
        fn.layout_from_gear(gear, sensors, out);
    else
        memset(out, 0, sizeof *out);
}

shimmy_status report_investigation_write(const ident_investigation *inv,
                                         const report_prediction *pred,
                                         const report_analysis_params *p,
                                         const shimmy_adir *dir,
                                         void (*progress)(const char *what, double fraction),
                                         char *err, size_t errlen)
{
    GET(investigation, "report_investigation_write");
    return fn.investigation ? fn.investigation(inv, pred, p, dir, progress, err, errlen)
                            : module_failed(err, errlen);
}

shimmy_status report_comparison_write(const report_comparison *in, const char *dir, char *err,
                                      size_t errlen)
{
    GET(comparison, "report_comparison_write");
    return fn.comparison ? fn.comparison(in, dir, err, errlen) : module_failed(err, errlen);
}

shimmy_status report_stability_speed(const model_gear_sweep *s, double speed_scale,
                                     const char *speed_label, const char *title,
                                     const char *path, char *err, size_t errlen)
{
    GET(stab_speed, "report_stability_speed");
    return fn.stab_speed ? fn.stab_speed(s, speed_scale, speed_label, title, path, err, errlen)
                         : module_failed(err, errlen);
}

shimmy_status report_stability_modes(const model_gear *g, const model_gear_sweep *s,
                                     double speed_scale, const char *title, const char *path,
                                     char *err, size_t errlen)
{
    GET(stab_modes, "report_stability_modes");
    return fn.stab_modes ? fn.stab_modes(g, s, speed_scale, title, path, err, errlen)
                         : module_failed(err, errlen);
}

shimmy_status report_stability_nyquist(const double *f_hz, const double complex *h, size_t n,
                                       const model_margins *m, const char *title,
                                       const char *path, char *err, size_t errlen)
{
    GET(stab_nyquist, "report_stability_nyquist");
    return fn.stab_nyquist ? fn.stab_nyquist(f_hz, h, n, m, title, path, err, errlen)
                           : module_failed(err, errlen);
}

shimmy_status report_stability_map(const double *p1, size_t n1, const char *label1,
                                   const double *p2, size_t n2, const char *label2,
                                   const double *z, const char *title, const char *path,
                                   char *err, size_t errlen)
{
    GET(stab_map, "report_stability_map");
    return fn.stab_map ? fn.stab_map(p1, n1, label1, p2, n2, label2, z, title, path, err, errlen)
                       : module_failed(err, errlen);
}
