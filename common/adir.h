/*
 * common/adir.h - an output directory written as one transaction.
 *
 * Everything is written into a temporary directory beside OUTDIR,
 * "<parent>/.<base>.tmp-<pid>-XXXXXX", and put in place on commit in one
 * step: renamed to OUTDIR when it is absent, or exchanged with it
 * (renameat2 RENAME_EXCHANGE) when it exists, so that a reader sees either
 * the whole old directory or the whole new one, never a mix; the old one is
 * removed afterwards. A failed or abandoned run leaves OUTDIR as it was.
 *
 * Left-overs of interrupted runs:
 *  - SIGINT, SIGTERM, SIGHUP, SIGPIPE: a handler removes the open temporary
 *    directories (async-signal-safe calls only), then the signal takes its
 *    default course (an ignored signal stays ignored).
 *  - SIGKILL (or a crash): the temporary directory stays; the next open of
 *    the same OUTDIR removes it. A run holds an flock on "<tmp>/.lock" while
 *    it writes; a temporary directory whose lock can be taken (or, without a
 *    lock file, whose pid in the name is not running) belongs to a dead run.
 *
 * Usage (EXAMPLES.md section 2):
 *   shimmy_adir dir = {0};
 *   st = shimmy_adir_open(&dir, out, force, err, errlen);
 *   ... write files into shimmy_adir_path(&dir) (shimmy_adir_file) ...
 *   if (st == SHIMMY_OK) st = shimmy_adir_commit(&dir, err, errlen);
 *   else shimmy_adir_abort(&dir);
 *
 * Not thread-safe: one thread opens and commits (the command layer).
 */
#ifndef SHIMMY_COMMON_ADIR_H
#define SHIMMY_COMMON_ADIR_H

#include <stddef.h>

#include "common/common.h"

typedef struct shimmy_adir {
    char *path;  /* OUTDIR without trailing slashes (owned) */
    char *tmp;   /* the temporary directory (owned); NULL: not open */
    int lock_fd; /* flock on tmp/.lock, valid while tmp != NULL */
    int slot;    /* signal-cleanup registration, valid while tmp != NULL */
} shimmy_adir;

/*
 * Checks OUTDIR and creates the temporary directory beside it (and OUTDIR's
 * parent directories). OUTDIR may be absent, an empty directory, or - with
 * force - a non-empty directory, which commit then replaces as a whole
 * (files of an earlier run that this one does not write are gone with it).
 * Removes the temporary directories of dead earlier runs for this OUTDIR.
 * Errors (OUTDIR named first): SHIMMY_ERR_INVALID when OUTDIR is not a
 * directory, or is non-empty without force ("give --force"); SHIMMY_ERR_IO
 * when it cannot be read or the temporary cannot be made; SHIMMY_ERR_NOMEM.
 * On failure d is left closed (abort is a no-op).
 */
shimmy_status shimmy_adir_open(shimmy_adir *d, const char *path, int force, char *err,
                               size_t errlen);

/* The temporary directory to write into (NULL when not open). */
const char *shimmy_adir_path(const shimmy_adir *d);

/* "<tmp>/<name>" as an owned string (name may contain '/'; the caller
 * creates subdirectories), or NULL with err filled (out of memory). */
char *shimmy_adir_file(const shimmy_adir *d, const char *name, char *err, size_t errlen);

/* Puts the temporary directory in place as OUTDIR (see above) and closes d.
 * On failure OUTDIR is as before, the temporary is removed, d is closed. */
shimmy_status shimmy_adir_commit(shimmy_adir *d, char *err, size_t errlen);

/* Removes the temporary directory and closes d; a closed or zeroed d is
 * fine. */
void shimmy_adir_abort(shimmy_adir *d);

/* Removes the temporary directories of dead runs beside OUTDIR path (what
 * open does first); returns how many were removed. */
size_t shimmy_adir_clean_stale(const char *path);

#endif /* SHIMMY_COMMON_ADIR_H */
