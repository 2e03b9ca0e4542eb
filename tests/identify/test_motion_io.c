/* Motion files: CSV and MAT v5 round trips (values, flags, settings,
 * notes), and the messages for files that are not motion files. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tests/identify/motion_fixture.h"
#include "tests/support/test_support.h"

static void same_array(const double *a, const double *b, size_t n, double rel)
{
    for (size_t i = 0; i < n; i++) {
        if (isnan(a[i])) {
            assert_true(isnan(b[i]));
            continue;
        }
        assert_true(fabs(a[i] - b[i]) <= rel * fabs(a[i]));
    }
}

static void same_motion(const ident_motion *a, const ident_motion *b)
{
    assert_int_equal(a->n, b->n);
    assert_true(a->rate_hz == b->rate_hz);
    same_array(a->t_s, b->t_s, a->n, 0);
    same_array(a->y_axle_m, b->y_axle_m, a->n, 0);
    same_array(a->y_c_m, b->y_c_m, a->n, 0);
    same_array(a->v_mps, b->v_mps, a->n, 0);
    same_array(a->psi_rad, b->psi_rad, a->n, 4e-16); /* through degrees */
    same_array(a->phi_rad, b->phi_rad, a->n, 4e-16);
    assert_true((a->strut_m == NULL) == (b->strut_m == NULL));
    if (a->strut_m)
        same_array(a->strut_m, b->strut_m, a->n, 0);
    assert_memory_equal(a->valid, b->valid, a->n);
    assert_int_equal(a->n_wheels, b->n_wheels);
    for (size_t k = 0; k < a->n_wheels; k++)
        same_array(a->wheel_hz[k], b->wheel_hz[k], a->n, 0);
    assert_string_equal(a->settings.wheels, b->settings.wheels);
    const ident_motion_settings *s = &a->settings, *t = &b->settings;
    assert_string_equal(s->source, t->source);
    assert_string_equal(s->layout_kind, t->layout_kind);
    assert_string_equal(s->layout, t->layout);
    assert_string_equal(s->sensors, t->sensors);
    assert_string_equal(s->padding, t->padding);
    assert_string_equal(s->resampling, t->resampling);
    assert_string_equal(s->speed, t->speed);
    assert_string_equal(s->strut, t->strut);
    assert_true(s->condition == t->condition && s->condition_worst == t->condition_worst);
    assert_true(s->highpass_hz == t->highpass_hz || (isnan(s->highpass_hz) && isnan(t->highpass_hz)));
    assert_true(s->loaded_radius_m == t->loaded_radius_m ||
                (isnan(s->loaded_radius_m) && isnan(t->loaded_radius_m)));
    assert_int_equal(s->highpass_order, t->highpass_order);
    assert_true(s->unreliable_s == t->unreliable_s && s->max_bridge_s == t->max_bridge_s &&
                s->min_segment_s == t->min_segment_s);
    assert_int_equal(s->roll_observable, t->roll_observable);
    assert_int_equal(s->integrated, t->integrated);
    assert_int_equal(s->n_patterns, t->n_patterns);
    for (int c = 0; c < 3; c++)
        assert_int_equal(s->n_segments[c], t->n_segments[c]);
    assert_int_equal(s->n_bridged_runs, t->n_bridged_runs);
    assert_int_equal(s->n_bridged_samples, t->n_bridged_samples);
    assert_int_equal(a->n_notes, b->n_notes);
    for (size_t i = 0; i < a->n_notes; i++)
        assert_string_equal(a->notes[i], b->notes[i]);
}

static void round_trip(const char *scenario, const char *file)
{
    mfx f;
    assert_int_equal(mfx_make(&f, scenario, 1, 1), 0);
    mfx_nan(&f, "ACC_WI_X", f.scn.t_start_s + 2.0, f.scn.t_start_s + 2.0015); /* bridged */
    ident_motion m, r;
    ident_motion_init(&m);
    ident_motion_init(&r);
    char err[SHIMMY_ERRLEN];
    assert_int_equal(ident_motion_compute(&f.rec, &f.gear, NULL, &m, err, sizeof err),
                     SHIMMY_OK);
    assert_true(m.settings.n_bridged_runs > 0 && m.n_notes > 0 && m.n_wheels == 2);
    char *dir = test_support_tmpdir();
    char path[512];
    snprintf(path, sizeof path, "%s/%s", dir, file);
    assert_int_equal(ident_motion_write(&m, path, err, sizeof err), SHIMMY_OK);
    assert_int_equal(ident_motion_read(path, &r, err, sizeof err), SHIMMY_OK);
    same_motion(&m, &r);
    /* Written again from what was read: the same file. */
    char path2[520];
    snprintf(path2, sizeof path2, "%s/again_%s", dir, file);
    assert_int_equal(ident_motion_write(&r, path2, err, sizeof err), SHIMMY_OK);
    ident_motion r2;
    ident_motion_init(&r2);
    assert_int_equal(ident_motion_read(path2, &r2, err, sizeof err), SHIMMY_OK);
    same_motion(&r, &r2);
    ident_motion_release(&r2);
    ident_motion_release(&m);
    ident_motion_release(&r);
    test_support_rmtree(dir);
    mfx_release(&f);
}

static void csv_round_trip(void **state)
{
    (void)state;
    round_trip("roll", "motion.csv");      /* roll observable, strut present */
    round_trip("flight228", "motion.csv"); /* phi NaN, a clipped stretch */
}

static void mat_round_trip(void **state)
{
    (void)state;
    round_trip("roll", "motion.mat");
    round_trip("flight228", "motion.MAT");
}

/* The CSV's first lines: settings as comments, then the header. */
static void csv_layout(void **state)
{
    (void)state;
    mfx f;
    assert_int_equal(mfx_make(&f, "flight228", 0, 1), 0);
    for (size_t i = 0; i < f.gear.n_channels; i++) /* no strut column */
        if (f.gear.channels[i].role == INGEST_ROLE_STRUT_DEFLECTION)
            f.gear.channels[i].role = INGEST_ROLE_NONE;
    ident_motion m;
    ident_motion_init(&m);
    char err[SHIMMY_ERRLEN];
    assert_int_equal(ident_motion_compute(&f.rec, &f.gear, NULL, &m, err, sizeof err),
                     SHIMMY_OK);
    assert_null(m.strut_m);
    char *dir = test_support_tmpdir();
    char path[512];
    snprintf(path, sizeof path, "%s/m.csv", dir);
    assert_int_equal(ident_motion_write(&m, path, err, sizeof err), SHIMMY_OK);
    FILE *fp = fopen(path, "r");
    char line[2048];
    int comments = 0, found_hp = 0;
    while (fgets(line, sizeof line, fp) && line[0] == '#') {
        comments++;
        found_hp |= strcmp(line, "# highpass_hz: 2.5\n") == 0;
    }
    assert_string_equal(line, "time_s,y_axle_m,y_c_m,psi_deg,phi_deg,v_mps,wheel_1_hz,"
                              "wheel_2_hz,valid\n");
    assert_true(comments > 20 && found_hp);
    assert_non_null(fgets(line, sizeof line, fp));
    assert_non_null(strstr(line, ",NaN,")); /* phi_deg */
    fclose(fp);
    ident_motion_release(&m);
    test_support_rmtree(dir);
    mfx_release(&f);
}

static void write_file(const char *path, const char *text)
{
    FILE *fp = fopen(path, "w");
    fputs(text, fp);
    fclose(fp);
}

static void not_motion_files(void **state)
{
    (void)state;
    char *dir = test_support_tmpdir();
    char path[512], err[SHIMMY_ERRLEN];
    ident_motion m;
    ident_motion_init(&m);
    snprintf(path, sizeof path, "%s/x.csv", dir);
    const struct {
        const char *text, *msg;
    } cases[] = {
        {"# rate_hz: 10\ntime [s],a\n0,1\n", ":2: column 'time [s]' is unknown"},
        {"time_s,y_axle_m,y_c_m,psi_deg,phi_deg,valid\n0,0,0,0,0,1\n",
         ":1: no column 'v_mps': not a motion file"},
        {"time_s,y_axle_m,y_c_m,psi_deg,phi_deg,v_mps,valid\n0,0,0,0,0,1,3\n1,0,x,0,0,1,3\n",
         ":3: column y_c_m: 'x' is not a number"},
        {"time_s,y_axle_m,y_c_m,psi_deg,phi_deg,v_mps,valid\n0,0,0,0,0,1,3\n1,0,0,0,1,3\n",
         ":3: 6 cells, expected 7"},
        {"time_s,y_axle_m,y_c_m,psi_deg,phi_deg,v_mps,valid\n0,0,0,0,0,1,300\n",
         ":2: time_s must be finite and valid an integer in 0..255"},
        {"# highpass_order: four\n", ":1: setting highpass_order: 'four' is not a valid"},
        {"# only comments\n", "no header line: not a motion file"},
        {"time_s,y_axle_m,y_c_m,psi_deg,phi_deg,v_mps,wheel_2_hz,valid\n",
         ":1: column 'wheel_2_hz' without wheel_1_hz"},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        write_file(path, cases[k].text);
        assert_int_equal(ident_motion_read(path, &m, err, sizeof err), SHIMMY_ERR_FORMAT);
        printf("message: %s\n", err);
        assert_non_null(strstr(err, cases[k].msg));
        assert_int_equal(m.n, 0);
    }
    snprintf(path, sizeof path, "%s/missing.csv", dir);
    assert_int_equal(ident_motion_read(path, &m, err, sizeof err), SHIMMY_ERR_IO);
    assert_non_null(strstr(err, "cannot open"));
    /* A MAT file that is not a motion file. */
    snprintf(path, sizeof path, "%s/bad.mat", dir);
    write_file(path, "not a mat file at all, just text");
    assert_int_equal(ident_motion_read(path, &m, err, sizeof err), SHIMMY_ERR_FORMAT);
    printf("message: %s\n", err);
    /* Writing into a directory that does not exist leaves nothing. */
    ident_motion one;
    ident_motion_init(&one);
    assert_int_equal(ident_motion_write(&one, path, err, sizeof err), SHIMMY_ERR_INVALID);
    test_support_rmtree(dir);
}

int test_identify_motion_io(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(csv_round_trip),
        cmocka_unit_test(mat_round_trip),
        cmocka_unit_test(csv_layout),
        cmocka_unit_test(not_motion_files),
    };
    return cmocka_run_group_tests_name("identify/motion_io", tests, NULL, NULL);
}
