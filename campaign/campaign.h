/*
 * campaign.h - screening of a whole flight-test campaign (`shimmy screen`):
 * a manifest of landings, each analysed in an isolated worker process, with
 * results that survive interruption and resume by content hash, shards for
 * GNU parallel and Slurm job arrays, and the campaign tables and page
 * (DESIGN.md section 12).
 *
 * Layers: cli -> campaign -> report -> identify, model. This library forks;
 * it must be called from a single-threaded process (the command layer).
 *
 * Campaign directory (CAMPAIGN_DIR):
 *   campaign.csv          one row per manifest entry (written by the merge)
 *   events.csv            one row per event of every ok entry (merge)
 *   index.html            the campaign page (merge)
 *   entries/ID/           one folder per entry, renamed into place whole:
 *     entry.json          status, message, content hashes, settings, cost
 *     log.txt             everything the worker printed
 *     summary.json        the investigation's summary (ok entries;
 *                         ident_investigation_summary_json), with
 *                         "prediction" when the entry has a model file:
 *                         the model's modes at each event's median speed
 *     characteristics.csv the window table (ok entries)
 *     report/             the full investigation report (--report) of the
 *                         same investigation, as `shimmy analyse` writes
 *                         its OUTDIR (report_investigation_write)
 *   entries/.ID.tmpXXXXXX a folder being built (removed when stale)
 *
 * Ownership: structs documented "caller-owned" use _init/_release.
 */
#ifndef SHIMMY_CAMPAIGN_H
#define SHIMMY_CAMPAIGN_H

#include <stddef.h>

#include "common/common.h"
#include "identify/identify.h"

/* ============================================================ manifest == */

/* Longest entry id (bytes); ids are [A-Za-z0-9._-], not starting with '.'. */
#define CAMPAIGN_MAX_ID 128

typedef struct campaign_entry {
    char *id;             /* unique, a folder name (owned) */
    char *recording;      /* as written in the manifest (owned) */
    char *gear;           /* as written (owned) */
    char *model;          /* as written, NULL when the column is absent/empty */
    char *recording_path; /* resolved against the manifest's folder (owned) */
    char *gear_path;
    char *model_path;     /* NULL when no model */
    size_t line;          /* manifest line (1-based) */
} campaign_entry;

/* Caller-owned (campaign_manifest_init / _release). */
typedef struct campaign_manifest {
    char *path;               /* the manifest file (owned) */
    size_t n;
    campaign_entry *entries;  /* [n], in manifest order (owned) */
} campaign_manifest;

void campaign_manifest_init(campaign_manifest *m);
void campaign_manifest_release(campaign_manifest *m);

/*
 * Reads a manifest: CSV (RFC 4180 quoting) with a header naming the columns
 * id, recording, gear and optionally model, in any order; paths relative to
 * the manifest's folder (absolute paths stay). Blank lines and lines whose
 * first cell starts with '#' are skipped. Errors (SHIMMY_ERR_FORMAT with
 * "MANIFEST:LINE: ..."): a missing or unknown column, an empty id,
 * recording or gear cell, an id that is not a folder name or is repeated
 * (the first line named), a wrong number of cells; no entry at all.
 */
shimmy_status campaign_manifest_read(const char *path, campaign_manifest *m, char *err,
                                     size_t errlen);

/* ============================================================ settings == */

struct campaign_progress;

typedef struct campaign_params {
    unsigned jobs;          /* worker processes, >= 1 (default: online cores) */
    double timeout_s;       /* wall-clock limit per entry, > 0 (default 600 s) */
    double memory_mb;       /* address-space limit per worker (RLIMIT_AS), MiB;
                               0 = none (default 4096; 0 under AddressSanitizer,
                               which reserves terabytes of address space) */
    unsigned shard_k;       /* this process's shard, 0 <= k < n */
    unsigned shard_n;       /* number of shards, >= 1 (1 = the whole manifest);
                               entry i (0-based, manifest order) is in shard i % n */
    int report;             /* non-zero: the full investigation report per
                               entry in entries/ID/report (written by the
                               worker from its investigation) */
    int retry_errors;       /* non-zero: entries that failed are run again even
                               when their inputs are unchanged */
    int progress;           /* non-zero: progress line on stderr */
    /* Called by campaign_screen in the screening process (progress, failed
     * entries); NULL = silent. */
    void (*notify)(const struct campaign_progress *pr, void *ctx);
    void *notify_ctx;
    ident_analysis_params analysis; /* --reference, --highpass */
} campaign_params;

/* Defaults as documented above (jobs = online cores). */
void campaign_params_init(campaign_params *p);

/* Checks p; SHIMMY_ERR_INVALID naming the field. */
shimmy_status campaign_params_check(const campaign_params *p, char *err, size_t errlen);

/*
 * The settings text that enters an entry's key: version, layout of the
 * results, reference model, high-pass corner, report flag. Written into buf
 * (n >= 256).
 */
void campaign_settings_text(const campaign_params *p, char *buf, size_t n);

/* ============================================================= hashing == */

#define CAMPAIGN_HEX 65 /* SHA-256 in hex, with the NUL */

/*
 * SHA-256 (nettle) of a file's content in hex. A file that cannot be read
 * gives "unreadable:" and the reason instead (so the key changes when the
 * file appears), and SHIMMY_ERR_IO.
 */
shimmy_status campaign_hash_file(const char *path, char hex[CAMPAIGN_HEX]);

/* SHA-256 of n bytes in hex. */
void campaign_hash_bytes(const void *data, size_t n, char hex[CAMPAIGN_HEX]);

/* Content hashes of an entry's inputs and its key: SHA-256 of the settings
 * text and the three hashes. */
typedef struct campaign_key {
    char recording[CAMPAIGN_HEX + 64];
    char gear[CAMPAIGN_HEX + 64];
    char model[CAMPAIGN_HEX + 64]; /* "" without a model */
    char key[CAMPAIGN_HEX];
} campaign_key;

void campaign_entry_key(const campaign_entry *e, const char *settings, campaign_key *k);

/* ============================================================ screening == */

/* What a screening or merge did. */
typedef struct campaign_tally campaign_tally;

/* Passed to campaign_params.notify after each finished entry and about
 * twice a second (entry NULL) while workers run. */
typedef struct campaign_progress {
    const campaign_entry *entry; /* the entry just finished, or NULL */
    int ok;                      /* its status */
    const char *message;         /* its error message, NULL when ok */
    const campaign_tally *tally; /* counts so far */
    size_t remaining;            /* entries of this run not finished */
    double rate_per_s;           /* entries finished per second (this run) */
    double left_s;               /* estimated time left (NAN: unknown) */
} campaign_progress;

struct campaign_tally {
    size_t total;        /* manifest entries */
    size_t selected;     /* entries of this shard */
    size_t reused;       /* results of an earlier run, inputs unchanged */
    size_t run;          /* entries run now */
    size_t ok, failed;   /* of the selected (screen) or all (merge) entries */
    size_t missing;      /* merge: entries without a result, or a stale one */
    double elapsed_s;    /* wall clock of the run */
    double worker_s;     /* sum of the workers' wall clock */
    long max_rss_kb;     /* largest worker peak resident set (kB) */
};

/*
 * Screens the entries of shard p->shard_k of m into dir (created): each
 * entry whose key differs from its stored result (or has none, or failed
 * with retry_errors) runs in a worker process (fork; own process group;
 * killed with the screen; RLIMIT_AS; --timeout), at most p->jobs at a time.
 * The worker builds entries/.ID.tmpXXXXXX, the screen adds entry.json and
 * renames it to entries/ID (exchanged with an older result in one step).
 * A failed entry is a result (status error with the message), not a failure
 * of this call. SIGINT and SIGTERM stop the workers, remove their folders
 * and return SHIMMY_ERR_IO ("interrupted"); results finished stay.
 * Test hook, honoured only by the worker: SHIMMY_SCREEN_FAULT="ID:crash,
 * ID:hang,ID:oom" makes entry ID crash (SIGSEGV), hang, or allocate until
 * the memory limit stops it.
 */
shimmy_status campaign_screen(const campaign_manifest *m, const char *dir,
                              const campaign_params *p, campaign_tally *t, char *err,
                              size_t errlen);

/*
 * Builds campaign.csv, events.csv and index.html in dir (atomically) from
 * the entries' folders: an entry without a result, or whose stored key
 * differs from its inputs and settings now (p's analysis settings and
 * report flag), gets status error saying so. Sets t->ok, t->failed,
 * t->missing, t->total.
 */
shimmy_status campaign_merge(const campaign_manifest *m, const char *dir,
                             const campaign_params *p, campaign_tally *t, char *err,
                             size_t errlen);

#endif /* SHIMMY_CAMPAIGN_H */
