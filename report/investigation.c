/* investigation.c - the output directory of an investigation
 * (report.h, report_investigation_write). */
#include <dirent.h>
#include <errno.h>
#include <jansson.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "report/report.h"

static int is_figure_name(const char *s)
{
    size_t n = strlen(s);
    return n > 7 && s[0] >= '0' && s[0] <= '9' && s[1] >= '0' && s[1] <= '9' && s[2] == '_' &&
           (strcmp(s + n - 4, ".png") == 0 || strcmp(s + n - 4, ".svg") == 0);
}

static int cmp_str(const void *a, const void *b)
{
    return strcmp(*(const char *const *)a, *(const char *const *)b);
}

#define MAX_FIGURE_FILES 256

/* The report's files, for summary.json: report.html, report.pdf, the
 * figures in order, the characteristics and the motion. */
static json_t *files_json(const char *figdir)
{
    json_t *o = json_pack("{s:s, s:s}", "html", "report.html", "pdf", "report.pdf");
    json_t *figs = json_array();
    char *names[MAX_FIGURE_FILES];
    size_t n = 0;
    int bad = o == NULL || figs == NULL;
    DIR *h = figdir ? opendir(figdir) : NULL;
    if (h != NULL) {
        struct dirent *e;
        while ((e = readdir(h)) != NULL && n < MAX_FIGURE_FILES)
            if (is_figure_name(e->d_name)) {
                if ((names[n] = shimmy_strdup(e->d_name)) == NULL)
                    bad = 1;
                else
                    n++;
            }
        closedir(h);
    }
    qsort(names, n, sizeof names[0], cmp_str);
    for (size_t i = 0; i < n; i++) {
        char p[300];
        snprintf(p, sizeof p, "figures/%s", names[i]);
        if (!bad)
            bad |= json_array_append_new(figs, json_string(p)) != 0;
        free(names[i]);
    }
    if (!bad)
        bad |= json_object_set_new(o, "figures", figs) != 0;
    else
        json_decref(figs);
    if (!bad)
        bad |= json_object_set_new(o, "characteristics", json_string("characteristics.csv")) ||
               json_object_set_new(o, "motion", json_string("motion.mat"));
    if (bad) {
        json_decref(o);
        return NULL;
    }
    return o;
}

shimmy_status report_investigation_write(const ident_investigation *inv,
                                         const report_prediction *pred,
                                         const report_analysis_params *p,
                                         const shimmy_adir *dir,
                                         void (*progress)(const char *what, double fraction),
                                         char *err, size_t errlen)
{
    char *path = shimmy_adir_file(dir, "characteristics.csv", err, errlen);
    shimmy_status st =
        path ? ident_char_write_csv(&inv->an.result, path, err, errlen) : SHIMMY_ERR_NOMEM;
    free(path);
    if (st != SHIMMY_OK)
        return st;
    path = shimmy_adir_file(dir, "motion.mat", err, errlen);
    st = path ? ident_motion_write(&inv->an.motion, path, err, errlen) : SHIMMY_ERR_NOMEM;
    free(path);
    if (st != SHIMMY_OK)
        return st;

    static const char *const files[] = {"characteristics.csv", "motion.mat", "summary.json"};
    report_analysis in = {
        .recording_path = inv->recording_path,
        .gear_path = inv->gear_path,
        .date = inv->date,
        .rec = &inv->rec,
        .gear = &inv->gear,
        .stats = inv->survey.stats,
        .time = inv->survey.time,
        .time_params = &inv->survey.time_params,
        .an = &inv->an,
        .landing = &inv->landing,
        .landing_params = &inv->landing_params,
        .files = files,
        .nfiles = sizeof files / sizeof files[0],
        .progress = progress,
        .prediction = pred,
        .command_line = inv->provenance.command_line,
        .recording_sha256 = inv->provenance.recording_sha256,
        .gear_sha256 = inv->provenance.gear_sha256,
    };
    st = report_analysis_write(&in, p, shimmy_adir_path(dir), err, errlen);
    if (st != SHIMMY_OK)
        return st;

    json_t *root = ident_investigation_summary_json(inv);
    char *figdir = shimmy_adir_file(dir, "figures", err, errlen);
    json_t *rep = figdir ? files_json(figdir) : NULL;
    free(figdir);
    if (root == NULL || rep == NULL || json_object_set_new(root, "report", rep) != 0) {
        if (root == NULL)
            json_decref(rep);
        json_decref(root);
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "%s: out of memory",
                           inv->recording_path ? inv->recording_path : "summary.json");
    }
    path = shimmy_adir_file(dir, "summary.json", err, errlen);
    st = path ? report_write_json(root, path, err, errlen) : SHIMMY_ERR_NOMEM;
    free(path);
    json_decref(root);
    return st;
}
