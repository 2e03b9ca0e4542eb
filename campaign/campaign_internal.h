/* campaign_internal.h - shared by the files of campaign/ (not installed). */
#ifndef SHIMMY_CAMPAIGN_INTERNAL_H
#define SHIMMY_CAMPAIGN_INTERNAL_H

#include "campaign/campaign.h"

#include <errno.h>
#include <stdio.h>
#include <sys/types.h>

struct json_t;

/* "a/b" (owned; NULL when out of memory). */
char *campaign_join(const char *a, const char *b);
/* Owned copy of the first n bytes of s. */
char *campaign_strndup(const char *s, size_t n);
/* mkdir -p; 0 on success (errno set otherwise). */
int campaign_mkdirs(const char *path);
/* Removes path and everything below it (no symlinks followed); 0 on success. */
int campaign_rmtree(const char *path);
/* Whole file into an owned NUL-terminated buffer, NULL on failure (errno). */
char *campaign_slurp(const char *path, size_t *len);

/* Writes one CSV cell, quoted when it holds ',', '"' or a line break. */
void campaign_csv_cell(FILE *fp, const char *s);

/*
 * The worker, in the forked child: investigates entry e (ident_investigate,
 * single-threaded) into the existing folder tmp: summary.json (with the
 * model's "prediction" when e has a model), characteristics.csv, and with
 * p->report the investigation's report in tmp/report
 * (report_investigation_write). k: the entry's content hashes (the
 * summary's provenance). stdout and stderr already go to tmp/log.txt. Never
 * returns: exits 0 on success, 1 with the message in tmp/error.txt on
 * failure.
 */
void campaign_worker_run(const campaign_entry *e, const campaign_key *k, const char *tmp,
                         const campaign_params *p) __attribute__((noreturn));

/* The stored entry.json of dir/entries/ID (new reference) or NULL. */
struct json_t *campaign_entry_load(const char *dir, const char *id);

#endif /* SHIMMY_CAMPAIGN_INTERNAL_H */
