/* hash.c - content hashes (SHA-256, nettle) of an entry's inputs, the
 * settings, and the key that decides whether a stored result is current. */
#include "campaign/campaign_internal.h"

#include <nettle/sha2.h>
#include <string.h>

static void to_hex(const unsigned char *d, size_t n, char *hex)
{
    static const char digits[] = "0123456789abcdef";
    for (size_t i = 0; i < n; i++) {
        hex[2 * i] = digits[d[i] >> 4];
        hex[2 * i + 1] = digits[d[i] & 15];
    }
    hex[2 * n] = '\0';
}

void campaign_hash_bytes(const void *data, size_t n, char hex[CAMPAIGN_HEX])
{
    struct sha256_ctx c;
    unsigned char d[SHA256_DIGEST_SIZE];
    sha256_init(&c);
    sha256_update(&c, n, data);
    sha256_digest(&c, sizeof d, d);
    to_hex(d, sizeof d, hex);
}

shimmy_status campaign_hash_file(const char *path, char hex[CAMPAIGN_HEX])
{
    /* one SHA-256 of a file for the whole program (common/provenance.c) */
    char err[SHIMMY_ERRLEN];
    shimmy_status st = shimmy_sha256_file(path, hex, err, sizeof err);
    if (st != SHIMMY_OK) {
        const char *why = strrchr(err, ':'); /* "PATH: cannot open: REASON" */
        snprintf(hex, CAMPAIGN_HEX, "unreadable: %.50s", why != NULL ? why + 2 : err);
    }
    return st;
}

void campaign_entry_key(const campaign_entry *e, const char *settings, campaign_key *k)
{
    memset(k, 0, sizeof *k);
    campaign_hash_file(e->recording_path, k->recording);
    campaign_hash_file(e->gear_path, k->gear);
    if (e->model_path != NULL)
        campaign_hash_file(e->model_path, k->model);
    struct sha256_ctx c;
    unsigned char d[SHA256_DIGEST_SIZE];
    sha256_init(&c);
    /* each part with a label and a terminator, so no two inputs collide */
    const char *parts[][2] = {{"settings", settings},
                              {"recording", k->recording},
                              {"gear", k->gear},
                              {"model", k->model}};
    for (size_t i = 0; i < sizeof parts / sizeof parts[0]; i++) {
        sha256_update(&c, strlen(parts[i][0]) + 1, (const uint8_t *)parts[i][0]);
        sha256_update(&c, strlen(parts[i][1]) + 1, (const uint8_t *)parts[i][1]);
    }
    sha256_digest(&c, sizeof d, d);
    to_hex(d, sizeof d, k->key);
}
