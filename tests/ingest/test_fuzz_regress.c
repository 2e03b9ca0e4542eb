/* test_fuzz_regress.c - every input fuzz_roundtrip (tests/fuzz/) failed on,
 * replayed through the same target in the normal suite: a recording the
 * writers accept must read back the same (the target aborts otherwise,
 * which fails this program). The files: tests/data/fuzz/roundtrip/. */
#include <dirent.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include <cmocka.h>

#include "tests/fuzz/fuzz_common.c"
#include "tests/fuzz/fuzz_roundtrip.c"

#define REGRESS_DIR "tests/data/fuzz/roundtrip"

static void roundtrip_inputs_read_back(void **state)
{
    (void)state;
    DIR *d = opendir(REGRESS_DIR);
    assert_non_null(d);
    size_t n = 0;
    for (struct dirent *e; (e = readdir(d)) != NULL;) {
        if (e->d_name[0] == '.')
            continue;
        char p[512];
        snprintf(p, sizeof p, "%s/%s", REGRESS_DIR, e->d_name);
        FILE *fp = fopen(p, "rb");
        assert_non_null(fp);
        uint8_t buf[4096];
        size_t len = fread(buf, 1, sizeof buf, fp);
        fclose(fp);
        assert_int_equal(LLVMFuzzerTestOneInput(buf, len), 0);
        n++;
    }
    closedir(d);
    assert_true(n >= 1);
}

int test_ingest_fuzz_regress(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(roundtrip_inputs_read_back),
    };
    return cmocka_run_group_tests_name("ingest/fuzz regressions", tests, NULL, NULL);
}
