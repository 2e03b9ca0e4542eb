/* adir.c - the output directory as one transaction (common/adir.h). */
#define _GNU_SOURCE /* renameat2, RENAME_EXCHANGE */
#include "common/adir.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <unistd.h>

#define LOCK_NAME ".lock"
#define TMP_TAG ".tmp-"

/* ------------------------------------------ removal, signal-safe part -- */

/* The record getdents64 returns (linux/dirent.h, not exported by glibc). */
struct raw_dirent64 {
    uint64_t d_ino;
    int64_t d_off;
    unsigned short d_reclen;
    unsigned char d_type;
    char d_name[];
};

/* Removes name (a file, or a directory with everything in it) relative to
 * the directory parent_fd. Only async-signal-safe calls (openat, the raw
 * getdents64 system call, unlinkat, close, lseek), no allocation: the
 * signal handler uses it too. Depth is bounded (shimmy writes two levels). */
static void remove_at(int parent_fd, const char *name, int depth)
{
    if (unlinkat(parent_fd, name, 0) == 0 || errno == ENOENT)
        return;
    if (depth > 16)
        return;
    int fd = openat(parent_fd, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    if (fd < 0)
        return;
    char buf[4096] __attribute__((aligned(8)));
    /* several passes: removing entries while reading a directory may make
     * the reader skip some */
    for (int pass = 0; pass < 8; pass++) {
        int found = 0;
        if (lseek(fd, 0, SEEK_SET) != 0)
            break;
        for (;;) {
            long n = syscall(SYS_getdents64, fd, buf, sizeof buf);
            if (n <= 0)
                break;
            for (long off = 0; off < n;) {
                const struct raw_dirent64 *e = (const struct raw_dirent64 *)(buf + off);
                off += e->d_reclen;
                if (e->d_name[0] == '.' &&
                    (e->d_name[1] == '\0' || (e->d_name[1] == '.' && e->d_name[2] == '\0')))
                    continue;
                found = 1;
                remove_at(fd, e->d_name, depth + 1);
            }
        }
        if (!found)
            break;
    }
    close(fd);
    unlinkat(parent_fd, name, AT_REMOVEDIR);
}

static void remove_tree(const char *path)
{
    remove_at(AT_FDCWD, path, 0);
}

/* ------------------------------------------------- signal clean-up -- */

#define N_SLOTS 8
#define SLOT_PATH 4096
static volatile sig_atomic_t slot_used[N_SLOTS];
static char slot_path[N_SLOTS][SLOT_PATH];
static const int clean_signals[] = {SIGINT, SIGTERM, SIGHUP, SIGPIPE};
#define N_CLEAN_SIGNALS (sizeof clean_signals / sizeof clean_signals[0])
static struct sigaction old_actions[N_CLEAN_SIGNALS];
static int handlers_installed;

static void on_signal(int sig)
{
    int saved = errno;
    for (int i = 0; i < N_SLOTS; i++)
        if (slot_used[i]) {
            slot_used[i] = 0;
            remove_tree(slot_path[i]);
        }
    /* then the signal's own course: the action before ours (default here,
     * since an ignored signal never gets this handler) */
    for (size_t k = 0; k < N_CLEAN_SIGNALS; k++)
        if (clean_signals[k] == sig)
            sigaction(sig, &old_actions[k], NULL);
    errno = saved;
    raise(sig);
}

static void install_handlers(void)
{
    if (handlers_installed)
        return;
    handlers_installed = 1;
    for (size_t k = 0; k < N_CLEAN_SIGNALS; k++) {
        struct sigaction sa;
        memset(&sa, 0, sizeof sa);
        if (sigaction(clean_signals[k], NULL, &old_actions[k]) != 0)
            continue;
        if (old_actions[k].sa_handler == SIG_IGN)
            continue; /* nohup and friends: stay ignored */
        sa.sa_handler = on_signal;
        sigemptyset(&sa.sa_mask);
        for (size_t j = 0; j < N_CLEAN_SIGNALS; j++)
            sigaddset(&sa.sa_mask, clean_signals[j]);
        sa.sa_flags = SA_RESETHAND;
        sigaction(clean_signals[k], &sa, NULL);
    }
}

/* Registers path for removal on a signal; returns the slot or -1 (too long,
 * or all slots taken: then only the next run's stale check removes it). */
static int register_path(const char *path)
{
    size_t n = strlen(path);
    if (n >= SLOT_PATH)
        return -1;
    for (int i = 0; i < N_SLOTS; i++)
        if (!slot_used[i]) {
            memcpy(slot_path[i], path, n + 1);
            slot_used[i] = 1;
            install_handlers();
            return i;
        }
    return -1;
}

static void unregister_path(int slot)
{
    if (slot >= 0 && slot < N_SLOTS)
        slot_used[slot] = 0;
}

/* --------------------------------------------------------- helpers -- */

/* Splits path into an owned parent ("." when none) and the position of its
 * base name. */
static char *parent_of(const char *path, const char **base)
{
    const char *slash = strrchr(path, '/');
    *base = slash ? slash + 1 : path;
    if (slash == NULL)
        return shimmy_strdup(".");
    if (slash == path)
        return shimmy_strdup("/");
    size_t n = (size_t)(slash - path);
    char *p = malloc(n + 1);
    if (p != NULL) {
        memcpy(p, path, n);
        p[n] = '\0';
    }
    return p;
}

static char *join(const char *a, const char *b)
{
    size_t n = strlen(a) + strlen(b) + 2;
    char *s = malloc(n);
    if (s != NULL)
        snprintf(s, n, "%s/%s", a, b);
    return s;
}

/* mkdir -p of dir; 0 on success. */
/* 0, or -1 with errno (ENOMEM when out of memory). */
static int mkdir_all(const char *dir)
{
    char *p = shimmy_strdup(dir);
    if (p == NULL) {
        errno = ENOMEM;
        return -1;
    }
    int bad = 0;
    for (char *c = p + 1; !bad; c++) {
        if (*c != '/' && *c != '\0')
            continue;
        char keep = *c;
        *c = '\0';
        bad = mkdir(p, 0777) != 0 && errno != EEXIST;
        *c = keep;
        if (keep == '\0')
            break;
    }
    free(p);
    return bad ? -1 : 0;
}

/* 1: a directory with entries, 0: absent (*exists 0) or empty directory,
 * -1: error in err and *st. */
static int dir_state(const char *path, int *exists, shimmy_status *st, char *err,
                     size_t errlen)
{
    struct stat sb;
    *exists = 0;
    if (stat(path, &sb) != 0) {
        if (errno == ENOENT)
            return 0;
        *st = shimmy_errf(err, errlen, SHIMMY_ERR_IO, "%s: %s", path, strerror(errno));
        return -1;
    }
    if (!S_ISDIR(sb.st_mode)) {
        *st = shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "%s: exists and is not a directory",
                          path);
        return -1;
    }
    *exists = 1;
    DIR *h = opendir(path);
    if (h == NULL) {
        *st = shimmy_errf(err, errlen, SHIMMY_ERR_IO, "%s: cannot read: %s", path,
                          strerror(errno));
        return -1;
    }
    int nonempty = 0;
    struct dirent *e;
    while (!nonempty && (e = readdir(h)) != NULL)
        nonempty = strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0;
    closedir(h);
    return nonempty;
}

/* 1 when the temporary directory dir (a path) belongs to a run that is
 * gone: its lock can be taken, or it has no lock file and the pid in its
 * name (after the tag) is not a running process. */
static int is_stale(const char *dir, const char *after_tag)
{
    char *lock = join(dir, LOCK_NAME);
    if (lock == NULL)
        return 0;
    int fd = open(lock, O_RDWR | O_CLOEXEC | O_NOFOLLOW);
    free(lock);
    if (fd >= 0) {
        int free_lock = flock(fd, LOCK_EX | LOCK_NB) == 0;
        close(fd);
        return free_lock;
    }
    if (errno != ENOENT)
        return 0;
    char *end = NULL;
    long pid = strtol(after_tag, &end, 10);
    if (end == after_tag || *end != '-' || pid <= 0)
        return 0;
    if (pid == (long)getpid())
        return 0;
    return kill((pid_t)pid, 0) != 0 && errno == ESRCH;
}

/* shimmy_adir_clean_stale; *nomem set to 1 when out of memory (what could
 * not be looked at stays). */
static size_t clean_stale(const char *path, int *nomem)
{
    const char *base;
    char *parent = parent_of(path, &base);
    if (parent == NULL || base[0] == '\0') {
        *nomem |= parent == NULL;
        free(parent);
        return 0;
    }
    size_t plen = strlen(base) + strlen(TMP_TAG) + 2;
    char *prefix = malloc(plen);
    *nomem |= prefix == NULL;
    DIR *h = prefix ? opendir(parent) : NULL;
    size_t removed = 0;
    if (h != NULL) {
        snprintf(prefix, plen, ".%s" TMP_TAG, base);
        size_t pn = strlen(prefix);
        struct dirent *e;
        while ((e = readdir(h)) != NULL) {
            if (strncmp(e->d_name, prefix, pn) != 0)
                continue;
            char *full = join(parent, e->d_name);
            *nomem |= full == NULL;
            struct stat st;
            if (full != NULL && lstat(full, &st) == 0 && S_ISDIR(st.st_mode) &&
                is_stale(full, e->d_name + pn)) {
                remove_tree(full);
                removed++;
            }
            free(full);
        }
        closedir(h);
    }
    free(prefix);
    free(parent);
    return removed;
}

size_t shimmy_adir_clean_stale(const char *path)
{
    int nomem = 0;
    return clean_stale(path, &nomem);
}

/* ------------------------------------------------------------- API -- */

static void close_dir(shimmy_adir *d)
{
    if (d->tmp != NULL) {
        unregister_path(d->slot);
        if (d->lock_fd >= 0)
            close(d->lock_fd);
    }
    free(d->tmp);
    free(d->path);
    d->tmp = d->path = NULL;
    d->lock_fd = -1;
    d->slot = -1;
}

shimmy_status shimmy_adir_open(shimmy_adir *d, const char *path, int force, char *err,
                               size_t errlen)
{
    memset(d, 0, sizeof *d);
    d->lock_fd = d->slot = -1;
    if (path == NULL || path[0] == '\0')
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "no output directory given");
    size_t n = strlen(path);
    while (n > 1 && path[n - 1] == '/')
        n--;
    if (n == 1 && path[0] == '/')
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "/: the root directory cannot be an output directory");
    d->path = malloc(n + 1);
    if (d->path == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "%s: out of memory", path);
    memcpy(d->path, path, n);
    d->path[n] = '\0';

    int exists = 0;
    shimmy_status st = SHIMMY_OK;
    int state = dir_state(d->path, &exists, &st, err, errlen);
    if (state < 0) {
        close_dir(d);
        return st;
    }
    if (state == 1 && !force) {
        st = shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                         "%s: exists and is not empty: give --force to replace it", d->path);
        close_dir(d);
        return st;
    }

    const char *base;
    char *parent = parent_of(d->path, &base);
    if (parent == NULL) {
        close_dir(d);
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "%s: out of memory", path);
    }
    if (mkdir_all(parent) != 0) {
        st = errno == ENOMEM ? shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "%s: out of memory",
                                           d->path)
                             : shimmy_errf(err, errlen, SHIMMY_ERR_IO, "%s: cannot create %s: %s",
                                           d->path, parent, strerror(errno));
        free(parent);
        close_dir(d);
        return st;
    }
    int nomem = 0;
    clean_stale(d->path, &nomem);
    if (nomem) {
        free(parent);
        close_dir(d);
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "%s: out of memory", path);
    }

    size_t tn = strlen(parent) + strlen(base) + 64;
    char *tmp = malloc(tn);
    if (tmp == NULL) {
        free(parent);
        close_dir(d);
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "%s: out of memory", path);
    }
    snprintf(tmp, tn, "%s/.%s" TMP_TAG "%ld-XXXXXX", parent, base, (long)getpid());
    free(parent);
    if (mkdtemp(tmp) == NULL) {
        st = shimmy_errf(err, errlen, SHIMMY_ERR_IO,
                         "%s: cannot create a temporary directory beside it: %s", d->path,
                         strerror(errno));
        free(tmp);
        close_dir(d);
        return st;
    }
    /* the signal handler knows it from here on */
    d->tmp = tmp;
    d->slot = register_path(tmp);
    /* mkdtemp makes it private; the output gets the usual permissions */
    mode_t mask = umask(0);
    umask(mask);
    if (chmod(tmp, 0777 & ~mask) != 0) {
        /* stays private: still a correct output */
    }
    char *lock = join(tmp, LOCK_NAME);
    if (lock == NULL) {
        st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "%s: out of memory", d->path);
        shimmy_adir_abort(d);
        return st;
    }
    d->lock_fd = open(lock, O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
    free(lock);
    if (d->lock_fd < 0 || flock(d->lock_fd, LOCK_EX) != 0) {
        st = shimmy_errf(err, errlen, SHIMMY_ERR_IO, "%s: cannot lock its temporary %s: %s",
                         d->path, tmp, strerror(errno));
        shimmy_adir_abort(d);
        return st;
    }
    return SHIMMY_OK;
}

const char *shimmy_adir_path(const shimmy_adir *d)
{
    return d->tmp;
}

char *shimmy_adir_file(const shimmy_adir *d, const char *name, char *err, size_t errlen)
{
    char *p = d->tmp ? join(d->tmp, name) : NULL;
    if (p == NULL)
        shimmy_errf(err, errlen, d->tmp ? SHIMMY_ERR_NOMEM : SHIMMY_ERR_INVALID, "%s: %s",
                    d->path ? d->path : "output directory",
                    d->tmp ? "out of memory" : "not open");
    return p;
}

/* For file systems without RENAME_EXCHANGE: OUTDIR aside (under a name the
 * stale check knows), the new one in, the old one removed. Interrupted
 * between the two renames, OUTDIR is missing for a moment, never mixed. */
static shimmy_status replace_in_two_steps(shimmy_adir *d, int *gone, char *err, size_t errlen)
{
    size_t n = strlen(d->tmp) + 8;
    char *old = malloc(n);
    if (old == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "%s: out of memory", d->path);
    snprintf(old, n, "%s-old", d->tmp);
    shimmy_status st = SHIMMY_OK;
    if (rename(d->path, old) != 0) {
        st = shimmy_errf(err, errlen, SHIMMY_ERR_IO, "%s: cannot move it aside: %s", d->path,
                         strerror(errno));
    } else if (rename(d->tmp, d->path) != 0) {
        st = shimmy_errf(err, errlen, SHIMMY_ERR_IO, "%s: cannot replace it: %s", d->path,
                         strerror(errno));
        if (rename(old, d->path) != 0) {
            /* the old directory stays under the temporary name */
        }
    } else {
        remove_tree(old);
        *gone = 1; /* the temporary name is free now */
    }
    free(old);
    return st;
}

shimmy_status shimmy_adir_commit(shimmy_adir *d, char *err, size_t errlen)
{
    if (d->tmp == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "%s: output directory not open",
                           d->path ? d->path : "?");
    /* the lock file is ours, not part of the output; the lock itself stays
     * held on the open descriptor until close_dir */
    char *lock = join(d->tmp, LOCK_NAME);
    if (lock == NULL) {
        shimmy_status nst =
            shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "%s: out of memory", d->path);
        shimmy_adir_abort(d);
        return nst;
    }
    unlink(lock);
    free(lock);

    shimmy_status st = SHIMMY_OK;
    int gone = 0; /* 1: nothing is left under the temporary name */
    if (rename(d->tmp, d->path) == 0) {
        /* OUTDIR was absent or an empty directory: in place in one step */
        gone = 1;
    } else if (errno == EEXIST || errno == ENOTEMPTY) {
        /* OUTDIR has content (--force): swap the two directories in one step;
         * the temporary path then holds the old OUTDIR, removed below (or,
         * if interrupted, by the signal handler or the next run: the path
         * stays registered until close_dir) */
        if (renameat2(AT_FDCWD, d->tmp, AT_FDCWD, d->path, RENAME_EXCHANGE) != 0)
            st = errno == EINVAL || errno == ENOSYS || errno == EOPNOTSUPP
                     ? replace_in_two_steps(d, &gone, err, errlen)
                     : shimmy_errf(err, errlen, SHIMMY_ERR_IO, "%s: cannot replace it: %s",
                                   d->path, strerror(errno));
    } else {
        st = shimmy_errf(err, errlen, SHIMMY_ERR_IO, "%s: cannot create it: %s", d->path,
                         strerror(errno));
    }
    if (!gone)
        remove_tree(d->tmp); /* the old OUTDIR, or the unfinished new one */
    close_dir(d);
    return st;
}

void shimmy_adir_abort(shimmy_adir *d)
{
    if (d->tmp != NULL)
        remove_tree(d->tmp);
    close_dir(d);
}
