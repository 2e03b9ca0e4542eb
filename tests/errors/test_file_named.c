/*
 * Who names the file (EXAMPLES.md section 6): one bad input per reader and
 * fault, each message must start with the file's name (and there the line
 * or variable), put there by the function that found the fault. A caller
 * that guessed (matched strings in the buffer) or added a second prefix
 * fails: the message would start with something else, or name the file
 * twice.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "identify/identify.h"
#include "identify/investigation.h"
#include "ingest/ingest.h"
#include "ingest/survey.h"
#include "model/gear.h"
#include "model/nonlinear.h"
#include "testdata/testdata.h"
#include "tests/support/test_support.h"

static char *dir;

static void put(const char *path, const char *text)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fputs(text, f) >= 0, 1);
    assert_int_equal(fclose(f), 0);
}

static char *path_of(const char *name)
{
    size_t n = strlen(dir) + strlen(name) + 2;
    char *p = malloc(n);
    assert_non_null(p);
    snprintf(p, n, "%s/%s", dir, name);
    return p;
}

/* The message starts with path followed by ':' and names it once. */
static void assert_named(const char *what, const char *path, shimmy_status st,
                         const char *err)
{
    size_t n = strlen(path);
    int first = strncmp(err, path, n) == 0 && err[n] == ':';
    int once = first && strstr(err + n, path) == NULL;
    if (getenv("SHIMMY_TEST_VERBOSE") != NULL)
        printf("%s: %s\n", what, err);
    if (st == SHIMMY_OK || !first || !once)
        print_error("%s: status %s, message \"%s\" does not start with \"%s:\"%s\n", what,
                    shimmy_status_str(st), err, path, first && !once ? " (named twice)" : "");
    assert_int_not_equal(st, SHIMMY_OK);
    assert_true(first);
    assert_true(once);
}

/* A gear file for the recording "r.csv" written below. */
static const char *gear_text = "[recording]\ntime = t\n\n[gear]\nloaded_radius = 0.5\n"
                               "rolling_radius = 0.55\n\n[channel V]\nrole = ground_speed\n"
                               "unit = m/s\n";

static void csv_reader(void **state)
{
    (void)state;
    char err[SHIMMY_ERRLEN];
    ingest_recording rec;
    ingest_recording_init(&rec);
    struct {
        const char *name, *text;
    } cases[] = {
        {"missing_time.csv", "t,a\n0,1\n,2\n0.2,3\n"},         /* empty time cell */
        {"ragged.csv", "t,a\n0,1\n0.1,2,9,9\n0.2,3\n"},          /* a row too long */
        {"no_rows.csv", "t,a\n"},                              /* header only */
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char *p = path_of(cases[i].name);
        put(p, cases[i].text);
        err[0] = '\0';
        shimmy_status st = ingest_read(p, NULL, &rec, err, sizeof err);
        assert_named(cases[i].name, p, st, err);
        ingest_recording_release(&rec);
        free(p);
    }
    char *p = path_of("absent.csv");
    assert_named("absent.csv", p, ingest_read(p, NULL, &rec, err, sizeof err), err);
    free(p);
}

static void mat_reader(void **state)
{
    (void)state;
    char err[SHIMMY_ERRLEN];
    ingest_recording rec;
    ingest_recording_init(&rec);
    /* a MAT v5 header (116 bytes of text, version 0x0100, "IM") and garbage */
    char text[200];
    memset(text, ' ', sizeof text);
    memcpy(text, "MATLAB 5.0 MAT-file", 19);
    text[124] = 0x00;
    text[125] = 0x01;
    text[126] = 'I';
    text[127] = 'M';
    memcpy(text + 128, "garbage garbage garbage", 23);
    char *p = path_of("bad.mat");
    FILE *f = fopen(p, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(text, 1, 160, f), 160);
    assert_int_equal(fclose(f), 0);
    assert_named("bad.mat", p, ingest_read_mat(p, NULL, &rec, err, sizeof err), err);
    ingest_recording_release(&rec);
    free(p);
}

static void gear_reader(void **state)
{
    (void)state;
    char err[SHIMMY_ERRLEN];
    struct {
        const char *name, *text;
    } cases[] = {
        {"syntax.gear", "[gear\nloaded_radius = 0.5\n"},
        {"unknown_key.gear", "[gear]\nloaded_radius = 0.5\ncolour = red\n"},
        {"bad_number.gear", "[gear]\nloaded_radius = half a metre\n"},
        {"bad_axis.gear", "[channel A]\nrole = acceleration\nposition = 0 0 0\naxis = w\n"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        ingest_gear g;
        ingest_gear_init(&g);
        char *p = path_of(cases[i].name);
        put(p, cases[i].text);
        assert_named(cases[i].name, p, ingest_gear_read(p, &g, err, sizeof err), err);
        ingest_gear_release(&g);
        free(p);
    }
}

/* The gear file applied to a recording: a channel it names that the
 * recording lacks, a unit that does not fit the role. */
static void gear_apply(void **state)
{
    (void)state;
    char err[SHIMMY_ERRLEN];
    char *rp = path_of("r.csv");
    put(rp, "t,V,A\n0,50,1\n0.1,50,1\n0.2,50,1\n0.3,50,1\n");
    const char *texts[] = {
        "[recording]\ntime = t\n\n[channel W]\nrole = ground_speed\nunit = m/s\n",
        "[recording]\ntime = t\n\n[channel V]\nrole = ground_speed\nunit = kg\n",
    };
    for (size_t i = 0; i < 2; i++) {
        char name[32];
        snprintf(name, sizeof name, "apply%zu.gear", i);
        char *gp = path_of(name);
        put(gp, texts[i]);
        ingest_gear g;
        ingest_recording rec;
        ingest_gear_init(&g);
        ingest_recording_init(&rec);
        shimmy_status st = ingest_load(rp, gp, &g, &rec, err, sizeof err);
        assert_named(name, gp, st, err);
        ingest_recording_release(&rec);
        ingest_gear_release(&g);
        free(gp);
    }
    free(rp);
}

/* The analysis of a recording whose gear file gives no speed channel, and
 * of a recording too short for the motion (the recording is at fault). */
static void analysis(void **state)
{
    (void)state;
    char err[SHIMMY_ERRLEN];
    char *rp = path_of("r.csv"), *gp = path_of("nospeed.gear");
    put(rp, "t,V,A\n0,50,1\n0.1,50,1\n0.2,50,1\n0.3,50,1\n");
    put(gp, "[recording]\ntime = t\n\n[gear]\nloaded_radius = 0.5\n\n[channel A]\n"
            "role = acceleration\nposition = 0 0 0\naxis = y\nunit = m/s^2\n");
    ident_investigation inv;
    ident_investigation_init(&inv);
    shimmy_status st = ident_investigate(rp, gp, NULL, &inv, err, sizeof err);
    assert_named("no speed channel", gp, st, err);
    ident_investigation_release(&inv);
    free(gp);
    gp = path_of("short.gear");
    put(gp, gear_text);
    ident_investigation_init(&inv);
    st = ident_investigate(rp, gp, NULL, &inv, err, sizeof err);
    /* the layout has no sensors: the gear file is at fault */
    assert_named("no sensors", gp, st, err);
    ident_investigation_release(&inv);
    free(gp);
    free(rp);
}

static void motion_file(void **state)
{
    (void)state;
    char err[SHIMMY_ERRLEN];
    char *p = path_of("m.motion.csv");
    put(p, "# shimmy motion\nt_s,y_c_m\n0,0\n");
    ident_motion m;
    ident_motion_init(&m);
    assert_named("motion file", p, ident_motion_read(p, &m, err, sizeof err), err);
    ident_motion_release(&m);
    free(p);
}

static void model_file(void **state)
{
    (void)state;
    char err[SHIMMY_ERRLEN];
    struct {
        const char *name, *text;
    } cases[] = {
        {"syntax.ini", "[gear\n"},
        {"unknown.ini", "[nonsense]\nx = 1\n"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char *p = path_of(cases[i].name);
        put(p, cases[i].text);
        model_gear g;
        model_gear_init(&g);
        assert_named(cases[i].name, p, model_gear_read(p, NULL, 0, &g, err, sizeof err), err);
        model_gear_release(&g);
        free(p);
    }
    /* a bad value in an element section (model/nonlinear.h reads those) */
    char *src = path_of("table.ini");
    FILE *in = fopen("models/table_3_1.ini", "rb");
    assert_non_null(in);
    char buf[16384];
    size_t n = fread(buf, 1, sizeof buf - 1, in);
    fclose(in);
    buf[n] = '\0';
    char text[17000];
    snprintf(text, sizeof text, "%s\n[freeplay]\nhalf_gap = minus one\n", buf);
    put(src, text);
    model_nonlinear nl;
    assert_named("element section", src, model_nonlinear_read(src, NULL, 0, &nl, err, sizeof err),
                 err);
    free(src);
    /* a --set override names itself, without a line */
    const char *set[] = {"freeplay.half_gap=-1"};
    assert_named("--set", "--set freeplay.half_gap",
                 model_nonlinear_read("models/table_3_1_freeplay.ini", set, 1, &nl, err,
                                      sizeof err),
                 err);
}

static int setup(void **state)
{
    (void)state;
    dir = test_support_tmpdir();
    return dir == NULL;
}

static int teardown(void **state)
{
    (void)state;
    test_support_rmtree(dir);
    return 0;
}

int test_errors_file_named(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(csv_reader), cmocka_unit_test(mat_reader),
        cmocka_unit_test(gear_reader), cmocka_unit_test(gear_apply),
        cmocka_unit_test(analysis),   cmocka_unit_test(motion_file),
        cmocka_unit_test(model_file),
    };
    return cmocka_run_group_tests_name("errors_file_named", tests, setup, teardown);
}
