/* Tests of campaign/: SHA-256 against the FIPS 180-2 vectors, entry keys,
 * manifest parsing and its errors, settings checks, and a screen of failing
 * entries (missing file, crashing worker by the test hook) with resume and
 * merge. */
#include <dirent.h>
#include <jansson.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "campaign/campaign.h"
#include "tests/support/test_support.h"

static void write_text(const char *dir, const char *name, const char *text)
{
    char p[512];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    FILE *fp = fopen(p, "wb");
    assert_non_null(fp);
    fputs(text, fp);
    fclose(fp);
}

static char *slurp(const char *dir, const char *name)
{
    char p[512];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    FILE *fp = fopen(p, "rb");
    if (fp == NULL)
        return NULL;
    char *buf = calloc(1, 65536);
    size_t n = fread(buf, 1, 65535, fp);
    buf[n] = '\0';
    fclose(fp);
    return buf;
}

static void sha256_fips_vectors(void **state)
{
    (void)state;
    char hex[CAMPAIGN_HEX];
    campaign_hash_bytes("abc", 3, hex);
    assert_string_equal(hex, "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    campaign_hash_bytes("", 0, hex);
    assert_string_equal(hex, "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
    const char *two = "abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq";
    campaign_hash_bytes(two, strlen(two), hex);
    assert_string_equal(hex, "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");

    char *dir = test_support_tmpdir();
    write_text(dir, "f", two);
    char p[512], fh[CAMPAIGN_HEX];
    snprintf(p, sizeof p, "%s/f", dir);
    assert_int_equal(campaign_hash_file(p, fh), SHIMMY_OK);
    assert_string_equal(fh, hex); /* the file's content, in 64 KiB reads */
    snprintf(p, sizeof p, "%s/absent", dir);
    assert_int_equal(campaign_hash_file(p, fh), SHIMMY_ERR_IO);
    assert_non_null(strstr(fh, "unreadable: No such file"));
    test_support_rmtree(dir);
}

static void key_follows_content_and_settings(void **state)
{
    (void)state;
    char *dir = test_support_tmpdir();
    write_text(dir, "r.csv", "time,x\n0,1\n");
    write_text(dir, "g.gear", "[recording]\ntime = time\n");
    char rp[512], gp[512], mp[512];
    snprintf(rp, sizeof rp, "%s/r.csv", dir);
    snprintf(gp, sizeof gp, "%s/g.gear", dir);
    snprintf(mp, sizeof mp, "%s/m.ini", dir);
    campaign_entry e = {.id = "a", .recording_path = rp, .gear_path = gp};
    campaign_key k1, k2, k3, k4;
    campaign_entry_key(&e, "settings A", &k1);
    campaign_entry_key(&e, "settings A", &k2);
    assert_string_equal(k1.key, k2.key);
    assert_int_equal(strlen(k1.key), 64);
    assert_string_equal(k1.model, "");
    campaign_entry_key(&e, "settings B", &k3);
    assert_string_not_equal(k1.key, k3.key);
    write_text(dir, "r.csv", "time,x\n0,2\n"); /* one byte changed */
    campaign_entry_key(&e, "settings A", &k3);
    assert_string_not_equal(k1.key, k3.key);
    assert_string_equal(k1.gear, k3.gear);
    assert_string_not_equal(k1.recording, k3.recording);
    e.model_path = mp; /* a model that does not exist yet, then does */
    campaign_entry_key(&e, "settings A", &k3);
    assert_non_null(strstr(k3.model, "unreadable"));
    write_text(dir, "m.ini", "[gear]\n");
    campaign_entry_key(&e, "settings A", &k4);
    assert_string_not_equal(k3.key, k4.key);
    test_support_rmtree(dir);
}

static void manifest_columns_quotes_comments_paths(void **state)
{
    (void)state;
    char *dir = test_support_tmpdir();
    write_text(dir, "m.csv",
               "gear,id,recording,model\n"
               "# a comment line\n"
               "\n"
               "g/a.gear,a1,rec/a.mat,\n"
               "/abs/b.gear, b-2 ,\"rec/with, comma.csv\",models/m.ini\r\n");
    char p[512];
    snprintf(p, sizeof p, "%s/m.csv", dir);
    campaign_manifest m;
    campaign_manifest_init(&m);
    char err[SHIMMY_ERRLEN];
    assert_int_equal(campaign_manifest_read(p, &m, err, sizeof err), SHIMMY_OK);
    assert_int_equal(m.n, 2);
    assert_string_equal(m.entries[0].id, "a1");
    assert_int_equal(m.entries[0].line, 4);
    assert_null(m.entries[0].model);
    assert_null(m.entries[0].model_path);
    char want[600];
    snprintf(want, sizeof want, "%s/rec/a.mat", dir);
    assert_string_equal(m.entries[0].recording_path, want);
    assert_string_equal(m.entries[0].recording, "rec/a.mat");
    assert_string_equal(m.entries[1].id, "b-2");
    assert_int_equal(m.entries[1].line, 5);
    assert_string_equal(m.entries[1].recording, "rec/with, comma.csv");
    assert_string_equal(m.entries[1].gear_path, "/abs/b.gear");
    snprintf(want, sizeof want, "%s/models/m.ini", dir);
    assert_string_equal(m.entries[1].model_path, want);
    campaign_manifest_release(&m);
    campaign_manifest_release(&m); /* twice is harmless */
    test_support_rmtree(dir);
}

static void manifest_errors_name_line(void **state)
{
    (void)state;
    static const struct {
        const char *text, *want;
    } cases[] = {
        {"id,recording,gear\na,r,g\nb,r,g\na,r,g\n", "m.csv:4: id 'a' repeats line 2"},
        {"id,recording\na,r\n", "m.csv:1: header has no 'gear' column"},
        {"id,recording,gear,speed\n", "m.csv:1: column 4: unknown column 'speed'"},
        {"id,recording,gear,id\n", "m.csv:1: column 'id' appears twice"},
        {"id,recording,gear\na,r\n", "m.csv:2: 2 cells, the header has 3"},
        {"id,recording,gear\na,,g\n", "m.csv:2: empty 'recording' cell"},
        {"id,recording,gear\n.hidden,r,g\n", "m.csv:2: id '.hidden' is not usable"},
        {"id,recording,gear\na/b,r,g\n", "m.csv:2: id 'a/b' is not usable"},
        {"id,recording,gear\n", "m.csv: no entries after the header"},
        {"", "m.csv: empty manifest"},
        {"id,recording,gear\na,\"r,g\n", "m.csv:2:"},
    };
    char *dir = test_support_tmpdir();
    char p[512];
    snprintf(p, sizeof p, "%s/m.csv", dir);
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        write_text(dir, "m.csv", cases[i].text);
        campaign_manifest m;
        campaign_manifest_init(&m);
        char err[SHIMMY_ERRLEN] = "";
        assert_int_equal(campaign_manifest_read(p, &m, err, sizeof err), SHIMMY_ERR_FORMAT);
        if (strstr(err, cases[i].want) == NULL)
            fail_msg("case %zu: '%s' does not contain '%s'", i, err, cases[i].want);
        assert_int_equal(m.n, 0);
    }
    snprintf(p, sizeof p, "%s/none.csv", dir);
    campaign_manifest m;
    campaign_manifest_init(&m);
    char err[SHIMMY_ERRLEN];
    assert_int_equal(campaign_manifest_read(p, &m, err, sizeof err), SHIMMY_ERR_IO);
    assert_non_null(strstr(err, "none.csv: cannot open"));
    test_support_rmtree(dir);
}

static void params_check_and_settings_text(void **state)
{
    (void)state;
    campaign_params p;
    campaign_params_init(&p);
    char err[SHIMMY_ERRLEN];
    assert_true(p.jobs >= 1);
    assert_int_equal(p.shard_n, 1);
    assert_int_equal(campaign_params_check(&p, err, sizeof err), SHIMMY_OK);
    p.shard_k = 2;
    p.shard_n = 2;
    assert_int_equal(campaign_params_check(&p, err, sizeof err), SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "shard 2/2"));
    p.shard_k = 0;
    p.timeout_s = 0;
    assert_int_equal(campaign_params_check(&p, err, sizeof err), SHIMMY_ERR_INVALID);
    campaign_params_init(&p);
    char a[512], b[512];
    campaign_settings_text(&p, a, sizeof a);
    assert_non_null(strstr(a, "reference straight_tangent"));
    p.analysis.motion.highpass_hz = 3.0;
    campaign_settings_text(&p, b, sizeof b);
    assert_string_not_equal(a, b);
    p.jobs = 7; /* the number of workers is not a setting of the result */
    p.timeout_s = 5;
    char c[512];
    campaign_settings_text(&p, c, sizeof c);
    assert_string_equal(b, c);
}

static size_t count_hidden(const char *dir)
{
    DIR *d = opendir(dir);
    size_t n = 0;
    struct dirent *e;
    while (d != NULL && (e = readdir(d)) != NULL)
        if (e->d_name[0] == '.' && strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0)
            n++;
    if (d != NULL)
        closedir(d);
    return n;
}

static void screen_failures_are_results(void **state)
{
    (void)state;
    char *dir = test_support_tmpdir();
    write_text(dir, "g.gear", "[recording]\ntime = time\n");
    write_text(dir, "r.csv", "time,x\n0,1\n");
    write_text(dir, "m.csv",
               "id,recording,gear\nmissing,nothere.csv,g.gear\ncrash,r.csv,g.gear\n");
    char p[512], out[512];
    snprintf(p, sizeof p, "%s/m.csv", dir);
    snprintf(out, sizeof out, "%s/out", dir);
    campaign_manifest m;
    campaign_manifest_init(&m);
    char err[SHIMMY_ERRLEN];
    assert_int_equal(campaign_manifest_read(p, &m, err, sizeof err), SHIMMY_OK);
    campaign_params cp;
    campaign_params_init(&cp);
    cp.jobs = 2;
    setenv("SHIMMY_SCREEN_FAULT", "crash:crash", 1);
    campaign_tally t;
    assert_int_equal(campaign_screen(&m, out, &cp, &t, err, sizeof err), SHIMMY_OK);
    assert_int_equal(t.selected, 2);
    assert_int_equal(t.run, 2);
    assert_int_equal(t.failed, 2);
    assert_int_equal(t.ok, 0);
    char ed[600];
    snprintf(ed, sizeof ed, "%s/entries", out);
    assert_int_equal(count_hidden(ed), 0); /* no temporary left */
    char *j = slurp(ed, "crash/entry.json");
    assert_non_null(j);
    assert_non_null(strstr(j, "\"status\": \"error\""));
    assert_non_null(strstr(j, "the worker crashed: signal 11"));
    free(j);
    j = slurp(ed, "missing/entry.json");
    assert_non_null(j);
    assert_non_null(strstr(j, "nothere.csv: cannot open"));
    free(j);
    /* unchanged: nothing runs again */
    assert_int_equal(campaign_screen(&m, out, &cp, &t, err, sizeof err), SHIMMY_OK);
    assert_int_equal(t.run, 0);
    assert_int_equal(t.reused, 2);
    assert_int_equal(t.failed, 2);
    /* retry_errors runs them; the shard selects entry 1 only */
    cp.retry_errors = 1;
    cp.shard_k = 1;
    cp.shard_n = 2;
    assert_int_equal(campaign_screen(&m, out, &cp, &t, err, sizeof err), SHIMMY_OK);
    assert_int_equal(t.selected, 1);
    assert_int_equal(t.run, 1);
    unsetenv("SHIMMY_SCREEN_FAULT");
    cp.shard_k = 0;
    cp.shard_n = 1;
    assert_int_equal(campaign_merge(&m, out, &cp, &t, err, sizeof err), SHIMMY_OK);
    assert_int_equal(t.total, 2);
    assert_int_equal(t.failed, 2);
    assert_int_equal(t.missing, 0);
    char *csv = slurp(out, "campaign.csv");
    assert_non_null(csv);
    assert_non_null(strstr(csv, "id,recording,status,error,verdict,events,t_start_s,f_hz,"
                                "v_mps,lambda_m,eta_m,xi_deg,growth_per_s,w_over_a,"
                                "robustness,predicted_stable,predicted_f_hz,"
                                "predicted_damping_ratio,predicted_max_real_per_s\n"));
    assert_non_null(strstr(csv, "\nmissing,nothere.csv,error,"));
    if (strstr(csv, "\ncrash,r.csv,error,the worker crashed: signal 11") == NULL)
        fail_msg("campaign.csv:\n%s", csv);
    free(csv);
    char *html = slurp(out, "index.html");
    assert_non_null(html);
    assert_non_null(strstr(html, "No stability-circle plot: no events"));
    free(html);
    campaign_manifest_release(&m);
    test_support_rmtree(dir);
}

int test_campaign(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(sha256_fips_vectors),
        cmocka_unit_test(key_follows_content_and_settings),
        cmocka_unit_test(manifest_columns_quotes_comments_paths),
        cmocka_unit_test(manifest_errors_name_line),
        cmocka_unit_test(params_check_and_settings_text),
        cmocka_unit_test(screen_failures_are_results),
    };
    return cmocka_run_group_tests_name("campaign", tests, NULL, NULL);
}
