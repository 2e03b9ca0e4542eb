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
 * The worker, in the forked child: analyses entry e into the existing
 * folder tmp (summary.json, characteristics.csv; with p->report the whole
 * report, by exec of p->self_exe analyse). stdout and stderr already go to
 * tmp/log.txt. Never returns: exits 0 on success, 1 with the message in
 * tmp/error.txt on failure.
 */
void campaign_worker_run(const campaign_entry *e, const char *tmp, const campaign_params *p)
    __attribute__((noreturn));

/* The stored entry.json of dir/entries/ID (new reference) or NULL. */
struct json_t *campaign_entry_load(const char *dir, const char *id);

#endif /* SHIMMY_CAMPAIGN_INTERNAL_H */
