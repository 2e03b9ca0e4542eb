/* results.c - what the report layer gives every command, figures or not:
 * the JSON file writer and the main event (report.h). It is linked into the
 * shimmy binary itself, not into the plotting module (cli/plot_module.c), so
 * that `identify`, `compare` and the screen worker write their summaries
 * without loading PLplot, cairo and pango. */
#include <errno.h>
#include <jansson.h>
#include <stdio.h>

#include "report/report.h"

shimmy_status report_write_json(const struct json_t *root, const char *path, char *err,
                                size_t errlen)
{
    shimmy_afile af;
    shimmy_status st = shimmy_afile_open(&af, path, err, errlen);
    if (st != SHIMMY_OK)
        return st;
    /* 15 significant digits: every measured quantity is far less precise,
     * and 0.05 stays 0.05 for the reader. */
    errno = 0;
    if (json_dumpf(root, af.fp,
                   JSON_INDENT(2) | JSON_PRESERVE_ORDER | JSON_REAL_PRECISION(15)) != 0 ||
        fputc('\n', af.fp) == EOF) {
        if (errno == ENOMEM) { /* the dump's own allocation, not the file */
            shimmy_afile_abort(&af);
            return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
        }
        return shimmy_afile_fail(&af, err, errlen);
    }
    return shimmy_afile_commit(&af, err, errlen);
}

long report_analysis_main_event(const ident_char_result *r)
{
    for (size_t e = 0; e < r->n_events; e++)
        if (r->events[e].verdict == r->verdict)
            return (long)e;
    return -1;
}
