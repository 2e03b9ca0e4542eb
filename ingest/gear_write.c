/* gear_write.c - writes a gear file that ingest_gear_read reads back
 * identically: numbers with the fewest digits that read back to the same doubles,
 * lengths in metres, basis axes by name and other axes as vectors (already
 * unit length, so the reader keeps them bit for bit). */
#include "ingest/ingest.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

/* The reader's limit on a `key = value` line (inih's buffer less "\r\n\0"). */
#define MAX_LINE 197

static int is_blank(char c)
{
    return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
}

/* Text that reads back unchanged as a value or section name: no control
 * characters, no surrounding blanks, no comment start. */
static int text_ok(const char *s)
{
    size_t n = strlen(s);
    if (n == 0 || is_blank(s[0]) || is_blank(s[n - 1]) || s[0] == '#' || s[0] == ';')
        return 0;
    for (size_t i = 0; i < n; i++) {
        if ((unsigned char)s[i] < 0x20 || s[i] == 0x7f)
            return 0;
        if ((s[i] == '#' || s[i] == ';') && is_blank(s[i - 1]))
            return 0;
    }
    return 1;
}

static const char *axis_name(const double a[3])
{
    static const char *const names[3][2] = {{"x", "-x"}, {"y", "-y"}, {"z", "-z"}};
    for (int i = 0; i < 3; i++) {
        int j = (i + 1) % 3, k = (i + 2) % 3;
        if (a[j] == 0.0 && a[k] == 0.0 && fabs(a[i]) == 1.0)
            return names[i][a[i] < 0.0];
    }
    return NULL;
}

static void put_number(FILE *fp, const char *key, double v)
{
    char b[32];
    fprintf(fp, "%s = %s\n", key, shimmy_format_double(b, sizeof b, v));
}

/* A length given as a multiple k of a ("3a") when k is known, else metres. */
static void put_length(FILE *fp, const char *key, double m, double per_a)
{
    char b[32];
    if (isfinite(per_a))
        fprintf(fp, "%s = %sa\n", key, shimmy_format_double(b, sizeof b, per_a));
    else
        put_number(fp, key, m);
}

static void put_vector(FILE *fp, const char *key, const double v[3])
{
    char b0[32], b1[32], b2[32];
    fprintf(fp, "%s = %s %s %s\n", key, shimmy_format_double(b0, sizeof b0, v[0]),
            shimmy_format_double(b1, sizeof b1, v[1]),
            shimmy_format_double(b2, sizeof b2, v[2]));
}

shimmy_status ingest_gear_write(const ingest_gear *gear, const char *path,
                                char *err, size_t errlen)
{
    if (gear->time_channel != NULL &&
        (!text_ok(gear->time_channel) || strlen(gear->time_channel) + 7 > MAX_LINE))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "%s: time channel name '%s' cannot be written to a gear file",
                           path, gear->time_channel);
    if (gear->time_channel != NULL && gear->rate_hz > 0.0)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "%s: the gear has both a time channel and a rate", path);
    if (gear->wheels_per_strut < 1 || gear->wheels_per_strut > 64)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "%s: wheels_per_strut %u is not 1 to 64", path,
                           gear->wheels_per_strut);
    size_t files_len = 8;
    for (size_t i = 0; i < gear->n_files; i++) {
        const char *f = gear->files[i];
        files_len += strlen(f) + 3;
        if (!text_ok(f) || strchr(f, '"') != NULL || files_len > MAX_LINE)
            return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                               "%s: [recording] files: '%s' cannot be written to a gear "
                               "file (a quote, a comment character after a blank, control "
                               "characters, or the list too long)",
                               path, f);
    }
    for (size_t i = 0; i < gear->n_channels; i++) {
        const ingest_gear_channel *gc = &gear->channels[i];
        if (!text_ok(gc->name) || strlen(gc->name) + 10 > MAX_LINE)
            return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                               "%s: channel name '%s' cannot be written to a gear file "
                               "(blanks around it, a comment character after a blank, "
                               "control characters or too long)",
                               path, gc->name);
        if (gc->unit != NULL && (!text_ok(gc->unit) || strlen(gc->unit) + 7 > MAX_LINE))
            return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                               "%s: channel '%s': unit '%s' cannot be written to a gear "
                               "file",
                               path, gc->name, gc->unit);
        if (gc->role == INGEST_ROLE_NONE)
            return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                               "%s: channel '%s' has no role", path, gc->name);
        if (gc->file != NULL && (!text_ok(gc->file) || strlen(gc->file) + 7 > MAX_LINE))
            return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                               "%s: channel '%s': file '%s' cannot be written to a gear "
                               "file",
                               path, gc->name, gc->file);
        if (!(gc->scale > 0.0) || !isfinite(gc->scale) || !isfinite(gc->offset))
            return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                               "%s: channel '%s': scale %g must be finite and > 0, offset "
                               "%g finite",
                               path, gc->name, gc->scale, gc->offset);
        for (int k = 0; k < 3; k++)
            if ((gc->has_position && !isfinite(gc->position_m[k])) ||
                (gc->has_axis && !isfinite(gc->axis[k])))
                return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                                   "%s: channel '%s': position or axis is not finite", path,
                                   gc->name);
        if (gc->has_axis) {
            /* The same tolerance as the reader's: it keeps such vectors as
             * they are, so they read back bit for bit. */
            double n2 = gc->axis[0] * gc->axis[0] + gc->axis[1] * gc->axis[1] +
                        gc->axis[2] * gc->axis[2];
            if (!(fabs(n2 - 1.0) <= 8.0 * DBL_EPSILON))
                return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                                   "%s: channel '%s': axis (%g, %g, %g) is not a unit "
                                   "vector",
                                   path, gc->name, gc->axis[0], gc->axis[1], gc->axis[2]);
        }
    }

    shimmy_afile af;
    shimmy_status st = shimmy_afile_open(&af, path, err, errlen);
    if (st != SHIMMY_OK)
        return st;
    FILE *fp = af.fp;
    fprintf(fp, "# Gear file for shimmy (format: README.md, section \"The gear file\"). "
                "Lengths in m.\n");
    int reader = gear->skip_lines > 0 || gear->delimiter != 0 || gear->decimal != 0 ||
                 gear->encoding != NULL || gear->time_format != NULL || gear->n_files > 0;
    if (gear->time_channel != NULL || gear->rate_hz > 0.0 || reader) {
        fprintf(fp, "[recording]\n");
        if (gear->time_channel != NULL)
            fprintf(fp, "time = %s\n", gear->time_channel);
        else if (gear->rate_hz > 0.0) {
            put_number(fp, "rate", gear->rate_hz);
            put_number(fp, "start", gear->start_s);
        }
        if (gear->skip_lines > 0)
            fprintf(fp, "skip_lines = %zu\n", gear->skip_lines);
        if (gear->delimiter != 0)
            fprintf(fp, "delimiter = %s\n",
                    gear->delimiter == '\t'  ? "tab"
                    : gear->delimiter == ' ' ? "space"
                    : gear->delimiter == ',' ? ","
                    : gear->delimiter == ';' ? ";"
                                             : "|");
        if (gear->decimal != 0)
            fprintf(fp, "decimal = %s\n", gear->decimal == ',' ? "comma" : "point");
        if (gear->encoding != NULL && text_ok(gear->encoding))
            fprintf(fp, "encoding = %s\n", gear->encoding);
        if (gear->time_format != NULL && text_ok(gear->time_format))
            fprintf(fp, "time_format = %s\n", gear->time_format);
        if (gear->n_files > 0) {
            fprintf(fp, "files =");
            for (size_t i = 0; i < gear->n_files; i++)
                fprintf(fp, strpbrk(gear->files[i], " \t") != NULL ? " \"%s\"" : " %s",
                        gear->files[i]);
            fprintf(fp, "\n");
        }
    }
    /* [gear] and [tyre]: each number that is given (finite), in SI */
    const struct {
        const char *key;
        double v;
    } gkeys[] = {{"loaded_radius", gear->loaded_radius_m},
                 {"rolling_radius", gear->rolling_radius_m},
                 {"piston_area", gear->piston_area_m2},
                 {"wheels_per_strut", gear->wheels_per_strut != 1
                                          ? (double)gear->wheels_per_strut
                                          : NAN},
                 {"precharge_pressure", gear->precharge_pressure_pa},
                 {"initial_gas_volume", gear->initial_gas_volume_m3},
                 {"polytropic_exponent", gear->polytropic_exponent},
                 {"ambient_pressure", gear->ambient_pressure_pa}};
    int any = 0;
    for (size_t k = 0; k < sizeof gkeys / sizeof gkeys[0]; k++)
        if (isfinite(gkeys[k].v)) {
            if (!any++)
                fprintf(fp, "\n[gear]\n");
            put_number(fp, gkeys[k].key, gkeys[k].v);
        }
    if (isfinite(gear->half_contact_length_m) || isfinite(gear->relaxation_length_m) ||
        isfinite(gear->pneumatic_trail_m) || isfinite(gear->relaxation_length_per_a) ||
        isfinite(gear->pneumatic_trail_per_a) || isfinite(gear->unloaded_radius_m) ||
        isfinite(gear->vertical_stiffness_npm)) {
        fprintf(fp, "\n[tyre]\n");
        if (isfinite(gear->half_contact_length_m))
            put_number(fp, "half_contact_length", gear->half_contact_length_m);
        if (isfinite(gear->relaxation_length_m) || isfinite(gear->relaxation_length_per_a))
            put_length(fp, "relaxation_length", gear->relaxation_length_m,
                       gear->relaxation_length_per_a);
        if (isfinite(gear->pneumatic_trail_m) || isfinite(gear->pneumatic_trail_per_a))
            put_length(fp, "pneumatic_trail", gear->pneumatic_trail_m,
                       gear->pneumatic_trail_per_a);
        if (isfinite(gear->unloaded_radius_m))
            put_number(fp, "unloaded_radius", gear->unloaded_radius_m);
        if (isfinite(gear->vertical_stiffness_npm))
            put_number(fp, "vertical_stiffness", gear->vertical_stiffness_npm);
    }
    for (size_t i = 0; i < gear->n_channels; i++) {
        const ingest_gear_channel *gc = &gear->channels[i];
        fprintf(fp, "\n[channel %s]\nrole = %s\n", gc->name, ingest_role_name(gc->role));
        if (gc->has_position)
            put_vector(fp, "position", gc->position_m);
        if (gc->has_axis) {
            const char *name = axis_name(gc->axis);
            if (name != NULL)
                fprintf(fp, "axis = %s\n", name);
            else
                put_vector(fp, "axis", gc->axis);
        }
        if (gc->unit != NULL)
            fprintf(fp, "unit = %s\n", gc->unit);
        if (gc->scale != 1.0)
            put_number(fp, "scale", gc->scale);
        if (gc->offset != 0.0)
            put_number(fp, "offset", gc->offset);
        if (gc->file != NULL)
            fprintf(fp, "file = %s\n", gc->file);
    }
    if (ferror(fp)) {
        shimmy_afile_abort(&af);
        return shimmy_errf(err, errlen, SHIMMY_ERR_IO, "%s: write error", path);
    }
    return shimmy_afile_commit(&af, err, errlen);
}
