/* Tests of ingest_gear_apply on recordings built in memory. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ingest/ingest.h"
#include "tests/support/test_support.h"

#define N 8

typedef struct fixture {
    char *dir;
    char path[512];
    char err[SHIMMY_ERRLEN];
    ingest_gear gear;
    ingest_recording rec;
} fixture;

static double raw_value(size_t c, size_t i)
{
    return (double)(c + 1) * 0.25 + (double)i * 0.5 - 1.0;
}

/* A recording with a time base "Time" (explicit, 100 Hz) and channels
 * named/united as given. */
static void make_recording(ingest_recording *rec, const char *const *names,
                           const char *const *units, size_t n)
{
    char err[SHIMMY_ERRLEN];
    double *t = malloc(N * sizeof *t);
    assert_non_null(t);
    for (size_t i = 0; i < N; i++)
        t[i] = 0.01 * (double)i;
    size_t tb;
    assert_int_equal(ingest_recording_add_timebase(rec, N, 100.0, 0.0, t, "Time", &tb, err,
                                                   sizeof err),
                     SHIMMY_OK);
    for (size_t c = 0; c < n; c++) {
        double *x = malloc(N * sizeof *x);
        assert_non_null(x);
        for (size_t i = 0; i < N; i++)
            x[i] = raw_value(c, i);
        assert_int_equal(
            ingest_recording_add_channel(rec, names[c], units[c], x, tb, err, sizeof err),
            SHIMMY_OK);
    }
    rec->source_path = shimmy_strdup("rec.csv");
}

static const char *const names[] = {"ACC_Y", "OMEGA", "VGND", "PSTRUT", "DEFL", "PSI", "AUX"};
static const char *const units[] = {"", "rpm", "kt", "bar", "mm", "deg", "V"};

static int setup(void **state)
{
    fixture *f = calloc(1, sizeof *f);
    if (f == NULL)
        return -1;
    f->dir = test_support_tmpdir();
    snprintf(f->path, sizeof f->path, "%s/g.gear", f->dir);
    ingest_gear_init(&f->gear);
    ingest_recording_init(&f->rec);
    make_recording(&f->rec, names, units, 7);
    *state = f;
    return 0;
}

static int teardown(void **state)
{
    fixture *f = *state;
    ingest_gear_release(&f->gear);
    ingest_recording_release(&f->rec);
    test_support_rmtree(f->dir);
    free(f);
    return 0;
}

static void read_gear(fixture *f, const char *text)
{
    FILE *fp = fopen(f->path, "w");
    assert_non_null(fp);
    fputs(text, fp);
    fclose(fp);
    if (ingest_gear_read(f->path, &f->gear, f->err, sizeof f->err) != SHIMMY_OK)
        fail_msg("%s", f->err);
}

static const char good_gear[] =
    "[recording]\n"
    "time = Time\n"
    "[channel ACC_Y]\n"            /* line 3 */
    "role = acceleration\n"
    "position = 0.2 0 0.3\n"
    "axis = -y\n"
    "unit = g\n"
    "scale = 2\n"
    "offset = 0.5\n"
    "[channel OMEGA]\nrole = wheel_speed\n"
    "[channel VGND]\nrole = ground_speed\n"
    "[channel PSTRUT]\nrole = strut_pressure\n"
    "[channel DEFL]\nrole = strut_deflection\n"
    "[channel PSI]\nrole = angle\naxis = z\n";

static void converts_every_gear_channel_to_si(void **state)
{
    fixture *f = *state;
    read_gear(f, good_gear);
    assert_int_equal(ingest_gear_apply(&f->gear, &f->rec, f->err, sizeof f->err), SHIMMY_OK);
    const double pi = 3.14159265358979323846;
    const struct {
        const char *name, *si;
        double gain, bias;
    } want[] = {
        {"ACC_Y", "m/s^2", 2 * 9.80665, 0.5 * 9.80665},
        {"OMEGA", "rad/s", 2 * pi / 60, 0},
        {"VGND", "m/s", 1852.0 / 3600.0, 0},
        {"PSTRUT", "Pa", 1e5, 0},
        {"DEFL", "m", 1e-3, 0},
        {"PSI", "rad", pi / 180, 0},
    };
    for (size_t c = 0; c < 6; c++) {
        const ingest_channel *ch = ingest_find_channel(&f->rec, want[c].name);
        assert_non_null(ch);
        assert_string_equal(ch->unit, want[c].si);
        assert_string_equal(ch->unit_file, units[c]);
        assert_int_equal(ch->converted, 1);
        for (size_t i = 0; i < N; i++)
            assert_close(ch->samples[i], want[c].gain * raw_value(c, i) + want[c].bias, 1e-14,
                         1e-12);
    }
    const ingest_channel *aux = ingest_find_channel(&f->rec, "AUX");
    assert_int_equal(aux->converted, 0);
    assert_string_equal(aux->unit, "V");
    assert_true(aux->samples[3] == raw_value(6, 3));

    /* A second application would convert twice: refused. */
    assert_int_equal(ingest_gear_apply(&f->gear, &f->rec, f->err, sizeof f->err),
                     SHIMMY_ERR_INVALID);
    assert_non_null(strstr(f->err, ":3: [channel ACC_Y] is already converted to m/s^2"));
}

static void assert_unchanged(const fixture *f)
{
    for (size_t c = 0; c < f->rec.n_channels; c++) {
        assert_int_equal(f->rec.channels[c].converted, 0);
        for (size_t i = 0; i < N; i++)
            assert_true(f->rec.channels[c].samples[i] == raw_value(c, i));
    }
}

static void missing_channel_lists_names_and_closest_match(void **state)
{
    fixture *f = *state;
    read_gear(f, "[channel VGND]\nrole = ground_speed\n[channel omega_]\nrole = wheel_speed\n");
    assert_int_equal(ingest_gear_apply(&f->gear, &f->rec, f->err, sizeof f->err),
                     SHIMMY_ERR_NOT_FOUND);
    char want[700];
    snprintf(want, sizeof want,
             "%s:3: channel 'omega_' is not in rec.csv (closest match: 'OMEGA'; available: "
             "Time (time), ACC_Y, OMEGA, VGND, PSTRUT, DEFL, PSI, AUX)",
             f->path);
    assert_string_equal(f->err, want);
    assert_unchanged(f);
}

static void missing_time_channel(void **state)
{
    fixture *f = *state;
    read_gear(f, "# c\n[recording]\ntime = TIME\n");
    assert_int_equal(ingest_gear_apply(&f->gear, &f->rec, f->err, sizeof f->err),
                     SHIMMY_ERR_NOT_FOUND);
    assert_non_null(strstr(f->err, ":3: [recording] time channel 'TIME' is not in rec.csv "
                                   "(closest match: 'Time';"));
}

static void channel_without_unit_says_how_to_fix(void **state)
{
    fixture *f = *state;
    read_gear(f, "[channel VGND]\nrole = ground_speed\n"
                 "[channel ACC_Y]\nrole = acceleration\nposition = 0 0 0\naxis = y\n");
    assert_int_equal(ingest_gear_apply(&f->gear, &f->rec, f->err, sizeof f->err),
                     SHIMMY_ERR_INVALID);
    assert_non_null(strstr(f->err, ":3: [channel ACC_Y] (acceleration) has no unit in rec.csv: "
                                   "add 'unit = ...' to its section (e.g. g or m/s^2)"));
    assert_unchanged(f); /* VGND, checked first, is not converted either */
}

static void unit_that_does_not_fit_names_line_and_units(void **state)
{
    fixture *f = *state;
    read_gear(f, "[channel PSTRUT]\nrole = strut_deflection\n");
    assert_int_equal(ingest_gear_apply(&f->gear, &f->rec, f->err, sizeof f->err),
                     SHIMMY_ERR_INVALID);
    char want[700];
    snprintf(want, sizeof want,
             "%s:1: [channel PSTRUT] (unit from the recording): unit 'bar' does not fit "
             "role strut_deflection: it cannot be converted to m",
             f->path);
    assert_string_equal(f->err, want);

    ingest_gear_release(&f->gear);
    read_gear(f, "[channel AUX]\nrole = wheel_speed\nunit = furlong\n");
    assert_int_equal(ingest_gear_apply(&f->gear, &f->rec, f->err, sizeof f->err),
                     SHIMMY_ERR_INVALID);
    assert_non_null(strstr(f->err, ":1: [channel AUX]: unit 'furlong' does not fit role "
                                   "wheel_speed: it cannot be converted to rad/s"));
    assert_unchanged(f);
}

static void empty_recording_has_no_closest_match(void **state)
{
    fixture *f = *state;
    read_gear(f, "[channel X]\nrole = ground_speed\n");
    ingest_recording empty;
    ingest_recording_init(&empty);
    assert_int_equal(ingest_gear_apply(&f->gear, &empty, f->err, sizeof f->err),
                     SHIMMY_ERR_NOT_FOUND);
    assert_non_null(strstr(f->err, "channel 'X' is not in the recording, which has no channels"));
    ingest_recording_release(&empty);
}

int test_ingest_gear_apply(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(converts_every_gear_channel_to_si, setup, teardown),
        cmocka_unit_test_setup_teardown(missing_channel_lists_names_and_closest_match, setup,
                                        teardown),
        cmocka_unit_test_setup_teardown(missing_time_channel, setup, teardown),
        cmocka_unit_test_setup_teardown(channel_without_unit_says_how_to_fix, setup, teardown),
        cmocka_unit_test_setup_teardown(unit_that_does_not_fit_names_line_and_units, setup,
                                        teardown),
        cmocka_unit_test_setup_teardown(empty_recording_has_no_closest_match, setup, teardown),
    };
    return cmocka_run_group_tests_name("ingest/gear_apply", tests, NULL, NULL);
}
