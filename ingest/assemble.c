/*
 * assemble.c - a recording from several files, as the gear file lists them
 * (README.md, "Several files for one recording"):
 *
 *  - `[recording] files = part1.csv part2.csv`: the parts are concatenated
 *    in time. Every part has the same channels (by name, with the same unit
 *    where both files give one and on the same time bases), the same rate
 *    (within half a sample over the longer of the two parts), comes after
 *    the previous one without overlap; the time between them becomes NaN rows
 *    as a gap inside a file does (the analysis never works across it). Times
 *    are compared on the common axis: absolute times (Unix, time of day, day
 *    of year) by their origin, relative times as they are written. Parts
 *    without a time column (a given rate) are appended back to back.
 *  - `[channel X] file = slow.csv`: X is read from another file with its own
 *    time column and put on the recording's fastest time base by linear
 *    interpolation between its samples (a channel at a lower rate, such as
 *    ground speed or strut pressure: linear interpolation adds no overshoot
 *    and keeps its slow trend; a NaN neighbour gives NaN). A channel faster
 *    than the grid is refused (it would need an anti-aliasing filter: the
 *    message says to resample it or put it with the main files). The time
 *    ranges must overlap; grid samples outside the channel's range are NaN.
 *
 * Every file name is relative to the gear file's folder (absolute names as
 * they are). Each file is read with ingest_read and the gear file's reader
 * settings; a `file =` file's time column is detected.
 */
#include "ingest/ingest.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* Rows a gap between parts may add, as for a gap inside a file
 * (timebase.c): 4x the rows read + 4 Mi. */
#define GAP_ROWS_MAX(n) (4u * (n) + ((size_t)4 << 20))

/* The file `name` relative to the folder of gear_path (malloc'ed). */
static char *resolve(const char *gear_path, const char *name)
{
    const char *slash = gear_path != NULL ? strrchr(gear_path, '/') : NULL;
    if (name[0] == '/' || slash == NULL)
        return shimmy_strdup(name);
    size_t d = (size_t)(slash - gear_path) + 1, n = strlen(name);
    char *p = malloc(d + n + 1);
    if (p != NULL) {
        memcpy(p, gear_path, d);
        memcpy(p + d, name, n + 1);
    }
    return p;
}

static int same_file(const char *a, const char *b)
{
    struct stat sa, sb;
    if (strcmp(a, b) == 0)
        return 1;
    return stat(a, &sa) == 0 && stat(b, &sb) == 0 && sa.st_dev == sb.st_dev &&
           sa.st_ino == sb.st_ino;
}

char *ingest_gear_part_path(const ingest_gear *gear, size_t i)
{
    return i < gear->n_files ? resolve(gear->path, gear->files[i]) : NULL;
}

long ingest_gear_part_find(const ingest_gear *gear, const char *path)
{
    for (size_t i = 0; i < gear->n_files; i++) {
        char *p = ingest_gear_part_path(gear, i);
        if (p == NULL)
            return -2;
        int same = same_file(path, p);
        free(p);
        if (same)
            return (long)i;
    }
    return -1;
}

/* The recording's channel names, ", "-separated, into buf. */
static void name_list(const ingest_recording *rec, char *buf, size_t len)
{
    size_t used = 0;
    buf[0] = '\0';
    for (size_t i = 0; i < rec->n_channels && used + 1 < len; i++) {
        int k = snprintf(buf + used, len - used, "%s%s", i ? ", " : "", rec->channels[i].name);
        if (k < 0)
            break;
        used += (size_t)k;
    }
    if (used >= len && len > 4)
        memcpy(buf + len - 4, "...", 4);
}

static const char *origin_name(int origin)
{
    switch (origin) {
    case INGEST_ORIGIN_UNIX: return "Unix (date and time)";
    case INGEST_ORIGIN_TIME_OF_DAY: return "time-of-day";
    case INGEST_ORIGIN_DAY_OF_YEAR: return "day-of-year (IRIG)";
    default: return "relative";
    }
}

/* Time of the last sample of a uniform base. */
static double base_end(const ingest_timebase *tb)
{
    return tb->rate_hz > 0.0 ? tb->t0_s + (double)(tb->n ? tb->n - 1 : 0) / tb->rate_hz
                             : (double)(tb->n ? tb->n - 1 : 0);
}

static int base_is_timed(const ingest_timebase *tb)
{
    return tb->rate_hz > 0.0 && strcmp(tb->source, "rate") != 0 &&
           strcmp(tb->source, "index") != 0;
}

static shimmy_status add_part(ingest_recording *rec, const char *path, ingest_format format,
                              const char *channels, size_t n, double rate, double t0,
                              double t1, size_t rows_before, char *err, size_t errlen)
{
    ingest_part *p = realloc(rec->parts, (rec->n_parts + 1) * sizeof *p);
    if (p == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    rec->parts = p;
    ingest_part part = {.format = format, .n = n, .rate_hz = rate, .t_first_s = t0,
                        .t_last_s = t1, .rows_before = rows_before};
    part.path = shimmy_strdup(path);
    part.channels = channels != NULL ? shimmy_strdup(channels) : NULL;
    if (part.path == NULL || (channels != NULL && part.channels == NULL)) {
        free(part.path);
        free(part.channels);
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    }
    p[rec->n_parts++] = part;
    return SHIMMY_OK;
}

/* The fastest time base that has channels (the grid `file =` channels go
 * on); SIZE_MAX when there is none. */
static size_t main_base(const ingest_recording *rec)
{
    size_t best = (size_t)-1;
    for (size_t c = 0; c < rec->n_channels; c++) {
        size_t b = rec->channels[c].timebase;
        if (best == (size_t)-1 || rec->timebases[b].rate_hz > rec->timebases[best].rate_hz)
            best = b;
    }
    return best;
}

static shimmy_status add_event_copy(ingest_recording *rec, const ingest_event *ev, size_t b,
                                    double t, char *err, size_t errlen)
{
    return ingest_recording_add_event(rec, ev->label, strlen(ev->label), ev->source, b, t,
                                      ev->line, err, errlen);
}

/* ------------------------------------------------------ concatenation -- */

/* Rows to insert between base ta (part a) and tb (part b, file bname),
 * after the checks of the file comment. *note_frac: the start of b is off
 * the grid by this fraction of an interval. */
static shimmy_status part_offset(const ingest_timebase *ta, const char *aname,
                                 const ingest_timebase *tb, const char *bname, size_t *rows,
                                 double *frac, char *err, size_t errlen)
{
    *rows = 0;
    *frac = 0.0;
    if (ta->t_s != NULL || tb->t_s != NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT,
                           "%s: its times are not uniform (jitter beyond the tolerance): "
                           "parts are joined only on uniform time bases",
                           ta->t_s != NULL ? aname : bname);
    int timed_a = base_is_timed(ta), timed_b = base_is_timed(tb);
    if (timed_a != timed_b)
        return shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT,
                           "%s: %s a time column but %s %s: the parts of a recording need "
                           "the same kind of time", bname, timed_b ? "has" : "has no",
                           aname, timed_a ? "has one" : "has none");
    if (ta->rate_hz > 0.0 || tb->rate_hz > 0.0) {
        double ra = ta->rate_hz, rb = tb->rate_hz;
        size_t nmax = ta->n > tb->n ? ta->n : tb->n;
        if (!(ra > 0.0) || !(rb > 0.0) || fabs(ra / rb - 1.0) * (double)nmax > 0.5)
            return shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT,
                               "%s: sample rate %.9g Hz differs from %s's %.9g Hz (the parts "
                               "of a recording need one rate, within half a sample over a "
                               "part: %.3g samples here)",
                               bname, rb, aname, ra,
                               ra > 0.0 && rb > 0.0 ? fabs(ra / rb - 1.0) * (double)nmax : 0.0);
    }
    if (!timed_a)
        return SHIMMY_OK; /* back to back */
    if (ta->origin != tb->origin)
        return shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT,
                           "%s: its times are %s, those of %s %s: the parts cannot be put on "
                           "one time axis",
                           bname, origin_name(tb->origin), aname, origin_name(ta->origin));
    double r = ta->rate_hz;
    double start_b = tb->t0_s + (tb->origin_s - ta->origin_s); /* on a's axis */
    double end_a = base_end(ta);
    double k = (start_b - ta->t0_s) * r - (double)ta->n;
    double kr = nearbyint(k);
    if (start_b <= ta->t0_s)
        return shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT,
                           "%s starts at %.9g s, not after the start of %s (%.9g s): list the "
                           "parts in time order",
                           bname, start_b, aname, ta->t0_s);
    if (kr < 0.0)
        return shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT,
                           "%s starts at %.9g s, before %s ends (%.9g s): the parts overlap by "
                           "%.0f samples (%.6g s); give parts without repeated rows",
                           bname, start_b, aname, end_a, -kr, -kr / r);
    size_t total = ta->n + tb->n;
    if (kr > (double)GAP_ROWS_MAX(total))
        return shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT,
                           "%s starts %.6g s after %s ends: filling that gap would need %.0f "
                           "rows; analyse the parts as separate recordings",
                           bname, start_b - end_a, aname, kr);
    *rows = (size_t)kr;
    *frac = k - kr;
    return SHIMMY_OK;
}

/* Joins part p (file pname) onto acc (whose last part is aname); p's
 * contents are moved or freed, p is released. */
static shimmy_status join(ingest_recording *acc, const char *aname, ingest_recording *p,
                          const char *pname, char *err, size_t errlen)
{
    char list[512];
    /* the same channels, units and grouping on time bases */
    for (size_t c = 0; c < acc->n_channels; c++) {
        const ingest_channel *ca = &acc->channels[c];
        const ingest_channel *cp = ingest_find_channel(p, ca->name);
        if (cp == NULL) {
            name_list(p, list, sizeof list);
            return shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT,
                               "%s: no channel '%s' (%s has it; the parts of a recording need "
                               "the same channels; %s has: %s)",
                               pname, ca->name, aname, pname, list);
        }
        if (ca->unit_file[0] != '\0' && cp->unit_file[0] != '\0' &&
            strcmp(ca->unit_file, cp->unit_file) != 0)
            return shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT,
                               "%s: channel '%s' is in '%s', but in '%s' in %s", pname,
                               ca->name, cp->unit_file, ca->unit_file, aname);
    }
    for (size_t c = 0; c < p->n_channels; c++)
        if (ingest_find_channel(acc, p->channels[c].name) == NULL) {
            name_list(acc, list, sizeof list);
            return shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT,
                               "%s: channel '%s' is not in %s (the parts of a recording need "
                               "the same channels; %s has: %s)",
                               pname, p->channels[c].name, aname, aname, list);
        }
    size_t nb = acc->n_timebases;
    size_t *map = malloc((nb ? nb : 1) * sizeof *map);
    size_t *rows = calloc(nb ? nb : 1, sizeof *rows);
    if (map == NULL || rows == NULL) {
        free(map);
        free(rows);
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    }
    for (size_t b = 0; b < nb; b++)
        map[b] = (size_t)-1;
    shimmy_status st = SHIMMY_OK;
    for (size_t c = 0; c < acc->n_channels && st == SHIMMY_OK; c++) {
        const ingest_channel *ca = &acc->channels[c];
        const ingest_channel *cp = ingest_find_channel(p, ca->name);
        if (map[ca->timebase] == (size_t)-1) {
            for (size_t b = 0; b < nb; b++)
                if (map[b] == cp->timebase)
                    st = shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT,
                                     "%s: channel '%s' shares a time base with other "
                                     "channels there that it does not share in %s",
                                     pname, ca->name, aname);
            map[ca->timebase] = cp->timebase;
        } else if (map[ca->timebase] != cp->timebase)
            st = shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT,
                             "%s: channel '%s' is on another time base than in %s", pname,
                             ca->name, aname);
    }
    /* rows between the parts, per time base */
    double frac_max = 0.0;
    for (size_t b = 0; b < nb && st == SHIMMY_OK; b++) {
        if (map[b] == (size_t)-1)
            continue;
        double frac;
        st = part_offset(&acc->timebases[b], aname, &p->timebases[map[b]], pname, &rows[b],
                         &frac, err, errlen);
        if (fabs(frac) > fabs(frac_max))
            frac_max = frac;
    }
    /* the samples: a, the NaN rows, b */
    for (size_t c = 0; c < acc->n_channels && st == SHIMMY_OK; c++) {
        ingest_channel *ca = &acc->channels[c];
        ingest_channel *cp = ingest_find_channel(p, ca->name);
        size_t na = acc->timebases[ca->timebase].n, k = rows[ca->timebase];
        size_t np = p->timebases[cp->timebase].n;
        double *x = realloc(ca->samples, (na + k + np) * sizeof *x);
        if (x == NULL) {
            st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
            break;
        }
        for (size_t i = 0; i < k; i++)
            x[na + i] = NAN;
        memcpy(x + na + k, cp->samples, np * sizeof *x);
        ca->samples = x;
        ca->nan_count += k + cp->nan_count;
        free(ca->flags); /* recomputed by the survey */
        ca->flags = NULL;
        if (ca->unit_file[0] == '\0' && cp->unit_file[0] != '\0') {
            char *u1 = shimmy_strdup(cp->unit_file), *u2 = shimmy_strdup(cp->unit);
            if (u1 == NULL || u2 == NULL) {
                free(u1);
                free(u2);
                st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
                break;
            }
            free(ca->unit_file);
            free(ca->unit);
            ca->unit_file = u1;
            ca->unit = u2;
            ingest_recording_note(acc, "channel '%s': unit '%s' from %s (%s gives none)",
                                  ca->name, u1, pname, aname);
        }
    }
    /* the time bases: one base over the parts */
    for (size_t b = 0; b < nb && st == SHIMMY_OK; b++) {
        if (map[b] == (size_t)-1)
            continue;
        ingest_timebase *ta = &acc->timebases[b];
        const ingest_timebase *tb = &p->timebases[map[b]];
        double gap_at = base_end(ta);
        size_t before = ta->n;
        ta->n += rows[b] + tb->n;
        ta->n_inserted += rows[b] + tb->n_inserted;
        if (ta->n_gaps == 0 && rows[b] > 0)
            ta->first_gap_s = gap_at;
        else if (ta->n_gaps == 0 && tb->n_gaps > 0)
            ta->first_gap_s = tb->first_gap_s + (tb->origin_s - ta->origin_s);
        double gap_len = ta->rate_hz > 0.0 ? (double)(rows[b] + 1) / ta->rate_hz : 0.0;
        if (rows[b] > 0 && gap_len > ta->largest_gap_s)
            ta->largest_gap_s = gap_len;
        if (tb->largest_gap_s > ta->largest_gap_s)
            ta->largest_gap_s = tb->largest_gap_s;
        if (tb->resolution_s > ta->resolution_s)
            ta->resolution_s = tb->resolution_s;
        if (tb->residual_s > ta->residual_s)
            ta->residual_s = tb->residual_s;
        if (tb->residual_rms_s > ta->residual_rms_s)
            ta->residual_rms_s = tb->residual_rms_s;
        ta->unit_assumed |= tb->unit_assumed;
        ta->n_gaps += tb->n_gaps + (rows[b] > 0 ? 1u : 0u);
        if (rows[b] > 0)
            ingest_recording_note(acc,
                                  "%s follows %s after a gap of %.6g s: %zu missing rows "
                                  "inserted as NaN at %.9g s",
                                  pname, aname, gap_len, rows[b], gap_at);
        if (!base_is_timed(ta) && before > 0)
            ingest_recording_note(acc,
                                  "%s has no time column: appended to %s back to back", pname,
                                  aname);
    }
    if (st == SHIMMY_OK && fabs(frac_max) > 0.01)
        ingest_recording_note(acc,
                              "%s starts %.2f of a sample interval off the grid of %s: placed "
                              "at the nearest sample",
                              pname, frac_max, aname);
    for (size_t i = 0; i < p->n_notes && st == SHIMMY_OK; i++)
        ingest_recording_note(acc, "%s: %s", pname, p->notes[i]);
    /* the part's events, on the joined base's axis */
    for (size_t i = 0; i < p->n_events && st == SHIMMY_OK; i++) {
        const ingest_event *ev = &p->events[i];
        size_t b = 0;
        while (b < nb && map[b] != ev->timebase)
            b++;
        if (b == nb)
            b = 0;
        double d = p->timebases[ev->timebase].origin_s - acc->timebases[b].origin_s;
        st = add_event_copy(acc, ev, b, ev->t_s + d, err, errlen);
    }
    free(map);
    free(rows);
    return st;
}

/* ------------------------------------------------ channels from a file -- */

/* Puts channel `name` of side (file sname) on base mb of rec. */
static shimmy_status merge_channel(ingest_recording *rec, size_t mb, const ingest_recording *side,
                                   const char *sname, const ingest_gear *gear,
                                   const ingest_gear_channel *gc, char *err, size_t errlen)
{
    char list[512];
    const ingest_channel *ch = ingest_find_channel(side, gc->name);
    if (ch == NULL) {
        name_list(side, list, sizeof list);
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOT_FOUND,
                           "%s:%u: [channel %s] file = %s: it has no channel '%s' (%s has: %s)",
                           gear->path ? gear->path : "gear", gc->file_line, gc->name, gc->file,
                           gc->name, sname, list);
    }
    const ingest_timebase *sb = &side->timebases[ch->timebase];
    const ingest_timebase *tb = &rec->timebases[mb];
    if (!base_is_timed(sb) || sb->t_s != NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT,
                           "%s: channel '%s' has %s: its samples cannot be placed on the "
                           "recording's time axis (a channel's file needs a uniform time "
                           "column)",
                           sname, gc->name, sb->t_s != NULL ? "jittered times" : "no time column");
    if (!(tb->rate_hz > 0.0) || tb->t_s != NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT,
                           "%s: the recording has no uniform time base to put channel '%s' "
                           "from %s on",
                           rec->source_path ? rec->source_path : "recording", gc->name, sname);
    if (tb->origin != sb->origin && base_is_timed(tb))
        return shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT,
                           "%s: its times are %s, those of the recording %s: channel '%s' "
                           "cannot be put on the recording's time axis",
                           sname, origin_name(sb->origin), origin_name(tb->origin), gc->name);
    double rm = tb->rate_hz, rs = sb->rate_hz;
    if (rs > rm * (1.0 + 1e-6))
        return shimmy_errf(err, errlen, SHIMMY_ERR_UNSUPPORTED,
                           "%s: channel '%s' is sampled at %.9g Hz, faster than the "
                           "recording's %.9g Hz: decimating it needs an anti-aliasing filter; "
                           "resample it to %.9g Hz or put it in the recording's own files",
                           sname, gc->name, rs, rm, rm);
    double d = sb->origin_s - tb->origin_s;
    double s0 = sb->t0_s + d, s1 = base_end(sb) + d;
    double m0 = tb->t0_s, m1 = base_end(tb);
    if (s1 < m0 || s0 > m1) {
        char c0[64], c1[64], c2[64], c3[64];
        ingest_timebase_clock(tb, s0, c0, sizeof c0);
        ingest_timebase_clock(tb, s1, c1, sizeof c1);
        ingest_timebase_clock(tb, m0, c2, sizeof c2);
        ingest_timebase_clock(tb, m1, c3, sizeof c3);
        return shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT,
                           "%s: channel '%s' covers %.9g to %.9g s%s%s%s%s, the recording %.9g "
                           "to %.9g s%s%s%s%s: the time ranges do not overlap",
                           sname, gc->name, s0, s1, c0[0] ? " (" : "", c0,
                           c0[0] ? " to " : "", c0[0] ? c1 : "", m0, m1, c2[0] ? " (" : "", c2,
                           c2[0] ? " to " : "", c2[0] ? c3 : "");
    }
    size_t n = tb->n, ns = sb->n;
    double *y = malloc((n ? n : 1) * sizeof *y);
    if (y == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    const double *x = ch->samples;
    size_t outside = 0;
    for (size_t i = 0; i < n; i++) {
        double u = (m0 + (double)i / rm - s0) * rs; /* fractional index in the file */
        if (u < -1e-6 || u > (double)(ns - 1) + 1e-6) {
            y[i] = NAN;
            outside++;
            continue;
        }
        if (u < 0.0)
            u = 0.0;
        size_t j = (size_t)floor(u);
        if (j >= ns - 1)
            j = ns >= 2 ? ns - 2 : 0;
        double w = u - (double)j;
        if (ns < 2 || w <= 1e-9)
            y[i] = x[j];
        else if (w >= 1.0 - 1e-9)
            y[i] = x[j + 1];
        else
            y[i] = (1.0 - w) * x[j] + w * x[j + 1]; /* NaN at either end gives NaN */
    }
    shimmy_status st =
        ingest_recording_add_channel(rec, gc->name, ch->unit_file, y, mb, err, errlen);
    if (st != SHIMMY_OK)
        return st;
    ingest_recording_note(rec,
                          "channel '%s' from %s (%.9g Hz, %.9g to %.9g s): linear "
                          "interpolation onto the recording's %.9g Hz grid%s",
                          gc->name, sname, rs, s0, s1, rm,
                          outside > 0 ? "; samples outside its time range are NaN" : "");
    if (outside > 0)
        ingest_recording_note(rec, "channel '%s': %zu samples outside %s's time range are NaN",
                              gc->name, outside, sname);
    if (tb->origin == INGEST_ORIGIN_RELATIVE)
        ingest_recording_note(rec,
                              "channel '%s': the times of %s and of the recording are "
                              "relative: taken as one clock",
                              gc->name, sname);
    return SHIMMY_OK;
}

/* Reads file `path` (shown as `name`) with opt; a failure names the file. */
static shimmy_status read_one(const char *path, const ingest_read_options *opt,
                              ingest_recording *rec, char *err, size_t errlen)
{
    ingest_recording_init(rec);
    return ingest_read(path, opt, rec, err, errlen);
}

/* Reads the channels with `file =` naming path (resolved) and merges them. */
static shimmy_status side_file(ingest_recording *rec, const ingest_gear *gear,
                               const ingest_read_options *base, const char *path,
                               const char *written, char *err, size_t errlen)
{
    size_t n = 0;
    const char **names = malloc((gear->n_channels ? gear->n_channels : 1) * sizeof *names);
    char *list = malloc(gear->n_channels * 256 + 1);
    if (names == NULL || list == NULL) {
        free(names);
        free(list);
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    }
    list[0] = '\0';
    size_t used = 0;
    for (size_t i = 0; i < gear->n_channels; i++)
        if (gear->channels[i].file != NULL && strcmp(gear->channels[i].file, written) == 0) {
            names[n++] = gear->channels[i].name;
            int k = snprintf(list + used, 256, "%s%.250s", used ? ", " : "",
                             gear->channels[i].name);
            used += k > 0 ? (size_t)k : 0;
        }
    ingest_read_options o = *base;
    o.time_name = NULL; /* detected */
    o.rate_hz = 0.0;
    o.start_s = 0.0;
    o.skip_lines = 0;
    o.used_names = names;
    o.n_used_names = n;
    ingest_recording side;
    shimmy_status st = read_one(path, &o, &side, err, errlen);
    size_t mb = main_base(rec);
    if (st == SHIMMY_OK && mb == (size_t)-1)
        st = shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT,
                         "%s: the recording has no channels to put those of %s beside",
                         rec->source_path ? rec->source_path : "recording", path);
    for (size_t i = 0; i < gear->n_channels && st == SHIMMY_OK; i++) {
        const ingest_gear_channel *gc = &gear->channels[i];
        if (gc->file != NULL && strcmp(gc->file, written) == 0) {
            if (ingest_find_channel(rec, gc->name) != NULL)
                st = shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT,
                                 "%s:%u: [channel %s] file = %s, but the recording has a "
                                 "channel '%s' as well: rename one or remove file =",
                                 gear->path ? gear->path : "gear", gc->file_line, gc->name,
                                 written, gc->name);
            else
                st = merge_channel(rec, mb, &side, path, gear, gc, err, errlen);
        }
    }
    if (st == SHIMMY_OK) {
        const ingest_timebase *sb = side.n_channels > 0
                                        ? &side.timebases[side.channels[0].timebase]
                                        : NULL;
        double d = sb != NULL ? sb->origin_s - rec->timebases[mb].origin_s : 0.0;
        st = add_part(rec, path, side.format, list, sb ? sb->n : 0, sb ? sb->rate_hz : 0.0,
                      sb ? sb->t0_s + d : NAN, sb ? base_end(sb) + d : NAN, 0, err, errlen);
    }
    for (size_t i = 0; i < side.n_notes && st == SHIMMY_OK; i++)
        ingest_recording_note(rec, "%s: %s", path, side.notes[i]);
    for (size_t i = 0; i < side.n_events && st == SHIMMY_OK; i++) {
        const ingest_event *ev = &side.events[i];
        double d = side.timebases[ev->timebase].origin_s - rec->timebases[mb].origin_s;
        st = add_event_copy(rec, ev, mb, ev->t_s + d, err, errlen);
    }
    ingest_recording_release(&side);
    free(names);
    free(list);
    return st;
}

/* Adds the part entry for a whole-recording part read into r. */
static shimmy_status part_entry(ingest_recording *acc, const ingest_recording *r,
                                const char *path, size_t rows_before, double origin_acc,
                                char *err, size_t errlen)
{
    size_t b = main_base(r);
    const ingest_timebase *tb = b != (size_t)-1 ? &r->timebases[b] : NULL;
    double d = tb != NULL ? tb->origin_s - origin_acc : 0.0;
    return add_part(acc, path, r->format, NULL, tb ? tb->n : 0, tb ? tb->rate_hz : 0.0,
                    tb ? tb->t0_s + d : NAN, tb ? base_end(tb) + d : NAN, rows_before, err,
                    errlen);
}

shimmy_status ingest_read_recording(const char *rec_path, const ingest_gear *gear,
                                    ingest_recording *rec, char *err, size_t errlen)
{
    ingest_read_options opt;
    ingest_read_options_init(&opt);
    if (gear == NULL)
        return ingest_read(rec_path, &opt, rec, err, errlen);
    ingest_gear_read_options(gear, &opt);
    size_t n_side = 0;
    for (size_t i = 0; i < gear->n_channels; i++)
        n_side += gear->channels[i].file != NULL;
    if (gear->n_files == 0 && n_side == 0)
        return ingest_read(rec_path, &opt, rec, err, errlen);

    shimmy_status st = SHIMMY_OK;
    const char *gpath = gear->path ? gear->path : "gear";
    size_t nparts = gear->n_files > 0 ? gear->n_files : 1;
    char **paths = calloc(nparts, sizeof *paths);
    const char **main_names = malloc((gear->n_channels ? gear->n_channels : 1) * sizeof *main_names);
    if (paths == NULL || main_names == NULL)
        st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    for (size_t i = 0; i < nparts && st == SHIMMY_OK; i++) {
        paths[i] = gear->n_files > 0 ? resolve(gear->path, gear->files[i]) : shimmy_strdup(rec_path);
        if (paths[i] == NULL)
            st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    }
    if (st == SHIMMY_OK && gear->n_files > 0 && strcmp(rec_path, "-") != 0) {
        int found = 0;
        for (size_t i = 0; i < nparts && !found; i++)
            found = same_file(rec_path, paths[i]);
        if (!found)
            st = shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                             "%s:%u: [recording] files lists the parts of the recording, but "
                             "%s (the recording given) is not one of them: give one of its "
                             "parts (e.g. %s) or a gear file without files =",
                             gpath, gear->files_line, rec_path, paths[0]);
    }
    if (st == SHIMMY_OK && gear->n_files > 0 && strcmp(rec_path, "-") == 0)
        st = shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                         "%s:%u: [recording] files lists the parts of the recording: they "
                         "cannot come from standard input (give one of the parts)",
                         gpath, gear->files_line);
    /* the main files' read options name only their own channels */
    size_t nm = 0;
    for (size_t i = 0; i < gear->n_channels && st == SHIMMY_OK; i++)
        if (gear->channels[i].file == NULL)
            main_names[nm++] = gear->channels[i].name;
    opt.used_names = main_names;
    opt.n_used_names = nm;

    ingest_recording_init(rec);
    double origin_acc = 0.0;
    for (size_t i = 0; i < nparts && st == SHIMMY_OK; i++) {
        if (i == 0) {
            st = read_one(paths[0], &opt, rec, err, errlen);
            if (st == SHIMMY_OK) {
                size_t b = main_base(rec);
                origin_acc = b != (size_t)-1 ? rec->timebases[b].origin_s : 0.0;
                /* notes of a one-file reading are the first part's: named
                 * when there are several */
                if (nparts > 1)
                    for (size_t k = 0; k < rec->n_notes; k++) {
                        char buf[600];
                        snprintf(buf, sizeof buf, "%s: %s", paths[0], rec->notes[k]);
                        char *c = shimmy_strdup(buf);
                        if (c != NULL) {
                            free(rec->notes[k]);
                            rec->notes[k] = c;
                        }
                    }
                st = part_entry(rec, rec, paths[0], 0, origin_acc, err, errlen);
            }
            continue;
        }
        ingest_recording part;
        st = read_one(paths[i], &opt, &part, err, errlen);
        if (st == SHIMMY_OK) {
            size_t b = main_base(rec);
            size_t n_before = b != (size_t)-1 ? rec->timebases[b].n : 0;
            st = join(rec, paths[i - 1], &part, paths[i], err, errlen);
            if (st == SHIMMY_OK) {
                size_t bp = main_base(&part);
                size_t rows = b != (size_t)-1 && bp != (size_t)-1
                                  ? rec->timebases[b].n - n_before - part.timebases[bp].n
                                  : 0;
                st = part_entry(rec, &part, paths[i], rows, origin_acc, err, errlen);
            }
        }
        ingest_recording_release(&part);
    }
    if (st == SHIMMY_OK && nparts > 1) {
        size_t len = strlen(rec->format_detail ? rec->format_detail : "") + 64;
        char *fd = malloc(len);
        if (fd != NULL) {
            snprintf(fd, len, "%s; %zu parts (gear file: files =)",
                     rec->format_detail ? rec->format_detail : "", nparts);
            free(rec->format_detail);
            rec->format_detail = fd;
        }
        ingest_recording_note(rec, "recording in %zu parts ([recording] files, %s:%u), joined "
                                   "in time",
                              nparts, gpath, gear->files_line);
    }
    /* channels from other files, one file at a time (in gear order) */
    for (size_t i = 0; i < gear->n_channels && st == SHIMMY_OK; i++) {
        const ingest_gear_channel *gc = &gear->channels[i];
        if (gc->file == NULL)
            continue;
        int first = 1;
        for (size_t j = 0; j < i && first; j++)
            first = gear->channels[j].file == NULL || strcmp(gear->channels[j].file, gc->file) != 0;
        if (!first)
            continue;
        char *path = resolve(gear->path, gc->file);
        if (path == NULL) {
            st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
            break;
        }
        for (size_t k = 0; k < nparts && st == SHIMMY_OK; k++)
            if (same_file(path, paths[k]))
                st = shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                                 "%s:%u: [channel %s] file = %s is the recording itself: remove "
                                 "file = (it is for channels in another file)",
                                 gpath, gc->file_line, gc->name, gc->file);
        if (st == SHIMMY_OK)
            st = side_file(rec, gear, &opt, path, gc->file, err, errlen);
        free(path);
    }
    if (st == SHIMMY_OK && rec->notes_lost)
        st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    if (st != SHIMMY_OK)
        ingest_recording_release(rec);
    if (paths != NULL)
        for (size_t i = 0; i < nparts; i++)
            free(paths[i]);
    free(paths);
    free(main_names);
    return st;
}

void ingest_part_describe(const ingest_part *part, char *buf, size_t len)
{
    if (len == 0)
        return;
    int k = snprintf(buf, len, "%s (%s, %zu samples", part->path,
                     ingest_format_name(part->format), part->n);
    size_t used = k > 0 ? (size_t)k : 0;
    if (used < len && part->rate_hz > 0.0)
        k = snprintf(buf + used, len - used, ", %.9g Hz, %.9g to %.9g s)", part->rate_hz,
                     part->t_first_s, part->t_last_s);
    else if (used < len)
        k = snprintf(buf + used, len - used, ")");
    used += k > 0 ? (size_t)k : 0;
    if (used < len && part->channels != NULL)
        k = snprintf(buf + used, len - used,
                     ": channel%s %s, linearly interpolated onto the recording's grid",
                     strchr(part->channels, ',') != NULL ? "s" : "", part->channels);
    else if (used < len && part->rows_before > 0)
        k = snprintf(buf + used, len - used, ", after a gap of %zu missing rows (NaN)",
                     part->rows_before);
    else
        k = 0;
}
