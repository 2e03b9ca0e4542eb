/* provenance.c - what a result can be traced back to: the SHA-256 of an
 * input file (Nettle) and the build the program came from (common.h). */
#include <errno.h>
#include <nettle/sha2.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "common/common.h"

/* The Makefile defines SHIMMY_BUILD_COMMIT for this file only (`git
 * describe --always --dirty`, or "unknown" outside a git checkout), so a
 * new commit recompiles this one object. */
#ifndef SHIMMY_BUILD_COMMIT
#define SHIMMY_BUILD_COMMIT "unknown"
#endif

const char *shimmy_build_commit(void)
{
    return SHIMMY_BUILD_COMMIT[0] != '\0' ? SHIMMY_BUILD_COMMIT : "unknown";
}

shimmy_status shimmy_sha256_file(const char *path, char hex[SHIMMY_SHA256_HEX], char *err,
                                 size_t errlen)
{
    hex[0] = '\0';
    FILE *fp = fopen(path, "rb");
    if (fp == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_IO, "%s: cannot open: %s", path,
                           strerror(errno));
    struct sha256_ctx ctx;
    sha256_init(&ctx);
    unsigned char buf[65536];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, fp)) > 0)
        sha256_update(&ctx, n, buf);
    int bad = ferror(fp);
    fclose(fp);
    if (bad)
        return shimmy_errf(err, errlen, SHIMMY_ERR_IO, "%s: read error", path);
    unsigned char d[SHA256_DIGEST_SIZE];
    sha256_digest(&ctx, sizeof d, d);
    static const char digits[] = "0123456789abcdef";
    for (size_t i = 0; i < sizeof d; i++) {
        hex[2 * i] = digits[d[i] >> 4];
        hex[2 * i + 1] = digits[d[i] & 15];
    }
    hex[2 * SHA256_DIGEST_SIZE] = '\0';
    return SHIMMY_OK;
}

void shimmy_result_date(char *buf, size_t len)
{
    const char *e = getenv("SOURCE_DATE_EPOCH");
    time_t t = time(NULL);
    if (e != NULL && e[0] != '\0') {
        char *end = NULL;
        long long v = strtoll(e, &end, 10);
        if (end != e && *end == '\0' && v >= 0)
            t = (time_t)v;
    }
    struct tm tm;
    if (gmtime_r(&t, &tm) == NULL || strftime(buf, len, "%Y-%m-%d %H:%M UTC", &tm) == 0)
        snprintf(buf, len, "unknown");
}
