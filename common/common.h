/*
 * common.h - what every shimmy library shares: the project-wide status enum,
 * the error-buffer convention, atomic output files and the version string.
 *
 * Conventions (DESIGN.md section 8):
 *  - Library functions return a shimmy_status and, on failure, fill a
 *    caller-supplied buffer `err` of `errlen` bytes with a message that names
 *    the place (`file.csv:12: column 3: 'x' is not a number`). `err` may be
 *    NULL when the caller does not want the text; the buffer is always
 *    NUL-terminated when errlen > 0.
 *  - Only the command layer (cli/) prints and exits.
 */
#ifndef SHIMMY_COMMON_H
#define SHIMMY_COMMON_H

#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>

#define SHIMMY_VERSION "0.1.0"

/* Suggested size of an error buffer; messages are truncated, never overflow. */
#define SHIMMY_ERRLEN 1024

#if defined(__GNUC__)
#define SHIMMY_PRINTF(fmt_index, first_arg) \
    __attribute__((format(printf, fmt_index, first_arg)))
#else
#define SHIMMY_PRINTF(fmt_index, first_arg)
#endif

/* Project-wide status codes. SHIMMY_OK is 0; every failure is non-zero. */
typedef enum shimmy_status {
    SHIMMY_OK = 0,
    SHIMMY_ERR_IO,          /* a file cannot be opened, read or written */
    SHIMMY_ERR_FORMAT,      /* the input is malformed (bad cell, corrupt file) */
    SHIMMY_ERR_INVALID,     /* a parameter or value is out of its valid range */
    SHIMMY_ERR_NOT_FOUND,   /* a named channel, variable or key does not exist */
    SHIMMY_ERR_UNSUPPORTED, /* valid input that this version cannot handle */
    SHIMMY_ERR_NUMERIC,     /* a numerical failure: singular system, no convergence */
    SHIMMY_ERR_NOMEM        /* an allocation failed */
} shimmy_status;

/* A short English name of a status ("format error"); never NULL. */
const char *shimmy_status_str(shimmy_status status);

/*
 * Formats a message into err (if err != NULL and errlen > 0) and returns
 * `status`, so that a failure path reads `return shimmy_errf(err, errlen,
 * SHIMMY_ERR_FORMAT, "%s:%zu: ...", path, line);`.
 */
shimmy_status shimmy_errf(char *err, size_t errlen, shimmy_status status,
                          const char *fmt, ...) SHIMMY_PRINTF(4, 5);

/* Prepends "prefix: " to the message already in err (for adding context). */
void shimmy_err_prefix(char *err, size_t errlen, const char *fmt, ...)
    SHIMMY_PRINTF(3, 4);

/*
 * Atomic output file: data are written to a temporary file in the same
 * directory as `path` and renamed over `path` on commit, so a reader never
 * sees a half-written file and a failed run leaves any previous file intact.
 * A path of "-" writes to stdout directly (commit flushes, abort is a no-op).
 *
 * Usage:
 *   shimmy_afile af;
 *   if (shimmy_afile_open(&af, path, err, errlen)) return ...;
 *   fprintf(af.fp, ...);
 *   return shimmy_afile_commit(&af, err, errlen);  // or shimmy_afile_abort(&af)
 */
typedef struct shimmy_afile {
    FILE *fp;        /* stream to write to; owned by the afile */
    char *path;      /* final path (owned copy) */
    char *tmp_path;  /* temporary path, NULL for stdout (owned) */
} shimmy_afile;

shimmy_status shimmy_afile_open(shimmy_afile *af, const char *path, char *err,
                                size_t errlen);
/* Flushes, fsyncs, closes and renames; on any failure removes the temporary. */
shimmy_status shimmy_afile_commit(shimmy_afile *af, char *err, size_t errlen);
/* Closes and removes the temporary file; accepts an afile that was never opened
 * successfully (all fields NULL). */
void shimmy_afile_abort(shimmy_afile *af);
/* For a writer that found a failed write (ferror, a short fwrite) before
 * commit: aborts af and returns SHIMMY_ERR_IO with "PATH: write failed:
 * REASON" (REASON from errno, e.g. "No space left on device"). */
shimmy_status shimmy_afile_fail(shimmy_afile *af, char *err, size_t errlen);

/* Creates a temporary path next to `path` (for libraries that write files by
 * name, such as matio or the plot driver): *out is an owned string
 * "<dir>/.<base>.tmpXXXXXX" made unique with mkstemp (the empty file exists
 * afterwards), or NULL with err filled and the status of the failure
 * (SHIMMY_ERR_NOMEM or _IO). Rename it with shimmy_rename_into. */
shimmy_status shimmy_temp_path(const char *path, char **out, char *err, size_t errlen);
shimmy_status shimmy_rename_into(const char *tmp_path, const char *path,
                                 char *err, size_t errlen);
/* The one way to finish such a temporary (every writer that writes by name
 * uses it, as shimmy_afile_commit does for streams): flushes it to disk
 * (fsync: delayed write errors surface here), refuses an empty file (a
 * library that lost all its writes to a full disk), then renames it over
 * path. On failure the temporary is removed and err says why
 * ("X.png: write failed: No space left on device"). Libraries that ignore
 * failed writes (matio) need a check of the content as well: see
 * ingest_mat_commit. */
shimmy_status shimmy_commit_temp(const char *tmp_path, const char *path, char *err,
                                 size_t errlen);

/*
 * Refuses an output that would overwrite an input: `output` (named on the
 * command line by `option`, e.g. "-o" or "--json") is the same file as one
 * of the n_inputs inputs, by device and inode (so a hard link, a symbolic
 * link or another spelling of the path counts), or `output` is an existing
 * folder (a report folder that is replaced) holding an input at any depth.
 * "-" (stdout), NULL entries and paths that do not exist yet pass.
 * SHIMMY_ERR_INVALID with err naming both paths.
 */
shimmy_status shimmy_check_output_path(const char *output, const char *option,
                                       const char *const *inputs, size_t n_inputs,
                                       char *err, size_t errlen);

/*
 * Writes v into buf (n >= 32 bytes) with the fewest significant digits
 * (15, 16 or 17, "%.Ng") that read back with strtod to exactly v, so files
 * written for people show 0.52, not 0.52000000000000002. NaN and infinities
 * come out as "nan", "inf", "-inf". Returns buf.
 */
char *shimmy_format_double(char *buf, size_t n, double v);

/* Owned copy of s (NULL for NULL). */
char *shimmy_strdup(const char *s);

/* Provenance of a result: the command line as typed (arguments with blanks
 * or quotes single-quoted), the SHA-256 of the recording and of the gear
 * file ("" when not a regular file, e.g. "-"). */
typedef struct shimmy_provenance {
    char command_line[2048];
    char recording_sha256[65];
    char gear_sha256[65];
} shimmy_provenance;

/* A block of `bytes` for a large array, freed with free(): from 2 MiB up
 * aligned to, rounded up to and advised onto transparent huge pages where
 * the system offers them, so that first-touch page faults of a 1e6-sample
 * column are a few thousand, not 20000 (common/numeric.c). NULL when out of
 * memory; bytes 0 is taken as 1. */
void *shimmy_alloc_large(size_t bytes);

/* Provenance (common/provenance.c). The build's commit (`git describe
 * --always --dirty` at build time), "unknown" when not built from git. */
const char *shimmy_build_commit(void);
/* The date of a result, "YYYY-MM-DD HH:MM UTC" into buf ("unknown" when it
 * cannot be formatted): now, or SOURCE_DATE_EPOCH when set (the
 * reproducible-builds convention, so tests and rebuilt reports agree). */
void shimmy_result_date(char *buf, size_t len);
/* SHA-256 of a file's bytes as 64 lowercase hex digits (what `sha256sum`
 * prints), by Nettle. Errors: SHIMMY_ERR_IO with the path. */
#define SHIMMY_SHA256_HEX 65
shimmy_status shimmy_sha256_file(const char *path, char hex[SHIMMY_SHA256_HEX], char *err,
                                 size_t errlen);

/*
 * Progress on stderr, only when stderr is a terminal (long work shows
 * progress; pipes and CI logs stay clean). `what` names the stage; fraction
 * in [0, 1]. shimmy_progress_done ends the line.
 */
void shimmy_progress(const char *what, double fraction);
void shimmy_progress_done(const char *what);
/* While an outer stage runs inner ones (the segments of a long record,
 * each a whole analysis), only the lines whose `what` starts with prefix
 * are shown; NULL shows every line again. Not thread-safe: set it on the
 * main thread around the work. */
void shimmy_progress_only(const char *prefix);

#endif /* SHIMMY_COMMON_H */
