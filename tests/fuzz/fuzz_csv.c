/* fuzz_csv.c - libFuzzer target: the CSV reader (ingest_read_csv) on the
 * input, and its number conversion against strtod: every token of the
 * input (split at delimiters, line ends and spaces) that
 * ingest_csv_parse_number accepts must be what strtod reads in the C locale,
 * all of it, bit for bit (with a decimal comma: strtod of the text with a
 * point). A mismatch aborts. */
#include "tests/fuzz/fuzz_common.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ingest/csv_internal.h"
#include "ingest/ingest.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* The token s[0..n) through the fast converter and through strtod. */
static void check_number(const char *s, size_t n, int decimal_comma)
{
    double fast;
    int r = ingest_csv_parse_number(s, n, decimal_comma, &fast);
    if (r != 1)
        return;
    char buf[256];
    if (n >= sizeof buf)
        return;
    memcpy(buf, s, n);
    buf[n] = '\0';
    if (decimal_comma) {
        char *comma = strchr(buf, ',');
        if (comma != NULL)
            *comma = '.';
    }
    char *end = NULL;
    double slow = strtod(buf, &end);
    if (end != buf + n || memcmp(&fast, &slow, sizeof fast) != 0) {
        fprintf(stderr, "number '%s': fast %.17g, strtod %.17g (consumed %td of %zu)\n", buf,
                fast, slow, end - buf, n);
        abort();
    }
}

static void check_numbers(const uint8_t *data, size_t size)
{
    const char *s = (const char *)data;
    size_t i = 0;
    while (i < size) {
        size_t j = i;
        while (j < size && !strchr(",;\t\n\r |", s[j] != '\0' ? s[j] : ','))
            j++;
        if (j > i) {
            check_number(s + i, j - i, 0);
            check_number(s + i, j - i, 1);
        }
        i = j + 1;
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size > (1u << 20))
        return 0;
    check_numbers(data, size);
    const char *path = fuzz_input_file(data, size, ".csv");
    if (path == NULL)
        return 0;
    ingest_read_options opt;
    ingest_read_options_init(&opt);
    opt.threads = 1;
    ingest_recording rec;
    ingest_recording_init(&rec);
    char err[1024];
    (void)ingest_read_csv(path, &opt, &rec, err, sizeof err);
    ingest_recording_release(&rec);
    return 0;
}
