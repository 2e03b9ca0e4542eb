/* csv_writer.c - writes a recording as CSV that ingest_read_csv reads back to
 * the same doubles: header `time [s],name [unit],...`, values with the fewest
 * digits (15-17) that round-trip each double (shimmy_format_double), NaN as an
 * empty cell. */
#include "ingest/ingest.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* A name or unit is written bare unless it holds a character that would need
 * quoting; such names are refused rather than quoted, so that every tool that
 * reads the header splits it the same way. */
static int is_plain_field(const char *s)
{
    /* readers trim blanks around a field: a name with them would not read
     * back the same (found by tests/fuzz/fuzz_roundtrip) */
    size_t n = strlen(s);
    if (n > 0 && (s[0] == ' ' || s[n - 1] == ' '))
        return 0;
    return strpbrk(s, ",;\t\"\r\n[]") == NULL;
}

shimmy_status ingest_write_csv(const ingest_recording *rec, const char *path,
                               char *err, size_t errlen)
{
    if (rec->n_channels == 0)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "%s: the recording has no channels to write", path);
    size_t tb_index = rec->channels[0].timebase;
    for (size_t c = 0; c < rec->n_channels; c++) {
        const ingest_channel *ch = &rec->channels[c];
        if (ch->timebase != tb_index)
            return shimmy_errf(err, errlen, SHIMMY_ERR_UNSUPPORTED,
                               "%s: channel '%s' has its own time base; CSV holds one "
                               "time column (write MAT instead)",
                               path, ch->name);
        if (!is_plain_field(ch->name) || !is_plain_field(ch->unit))
            return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                               "%s: channel name or unit '%s [%s]' holds a delimiter, "
                               "quote or bracket, or starts or ends with a blank",
                               path, ch->name, ch->unit);
    }
    const ingest_timebase *tb = &rec->timebases[tb_index];

    shimmy_afile af;
    shimmy_status st = shimmy_afile_open(&af, path, err, errlen);
    if (st != SHIMMY_OK)
        return st;
    fputs("time [s]", af.fp);
    for (size_t c = 0; c < rec->n_channels; c++) {
        const ingest_channel *ch = &rec->channels[c];
        if (ch->unit[0] != '\0')
            fprintf(af.fp, ",%s [%s]", ch->name, ch->unit);
        else
            fprintf(af.fp, ",%s", ch->name);
    }
    fputc('\n', af.fp);
    for (size_t i = 0; i < tb->n; i++) {
        double t = tb->t_s != NULL ? tb->t_s[i]
                                   : tb->t0_s + (tb->rate_hz > 0 ? (double)i / tb->rate_hz
                                                                 : (double)i);
        char b[32];
        fputs(shimmy_format_double(b, sizeof b, t), af.fp);
        for (size_t c = 0; c < rec->n_channels; c++) {
            double v = rec->channels[c].samples[i];
            if (isnan(v))
                fputc(',', af.fp);
            else {
                fputc(',', af.fp);
                fputs(shimmy_format_double(b, sizeof b, v), af.fp);
            }
        }
        fputc('\n', af.fp);
    }
    return shimmy_afile_commit(&af, err, errlen);
}
