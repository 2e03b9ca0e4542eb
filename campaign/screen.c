/* screen.c - the scheduler: which entries need work (content hash against
 * the stored result), at most `jobs` worker processes at a time, each
 * isolated (own process group, killed with the screen, address-space limit,
 * wall-clock limit), and the result folder renamed into place whole. */
#define _GNU_SOURCE /* renameat2, RENAME_EXCHANGE */
#include "campaign/campaign_internal.h"

#include <dirent.h>
#include <fcntl.h>
#include <jansson.h>
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

json_t *campaign_entry_load(const char *dir, const char *id)
{
    char *ed = campaign_join(dir, "entries");
    char *d = ed ? campaign_join(ed, id) : NULL;
    char *f = d ? campaign_join(d, "entry.json") : NULL;
    json_t *j = f ? json_load_file(f, 0, NULL) : NULL;
    free(ed);
    free(d);
    free(f);
    if (j != NULL && !json_is_object(j)) {
        json_decref(j);
        j = NULL;
    }
    return j;
}

/* ----------------------------------------------------------- workers -- */

typedef struct slot {
    pid_t pid;           /* 0: free */
    size_t entry;        /* index into the manifest */
    size_t key;          /* index into the keys */
    char *tmp;           /* entries/.ID.tmpXXXXXX */
    double t0;
    int timed_out;
} slot;

static void child(const campaign_entry *e, const campaign_key *k, const char *tmp,
                  const campaign_params *p, const sigset_t *old_mask, pid_t parent)
{
    setpgid(0, 0);
    /* the worker dies with the screen (Ctrl-C, SIGKILL, a lost job) */
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent)
        _exit(1);
    /* default dispositions: a crash must end the worker (a host program, a
     * test runner say, may have handlers of its own) */
    static const int sigs[] = {SIGINT, SIGTERM, SIGHUP, SIGCHLD, SIGSEGV,
                               SIGBUS, SIGFPE,  SIGILL, SIGABRT, SIGPIPE};
    for (size_t i = 0; i < sizeof sigs / sizeof sigs[0]; i++)
        signal(sigs[i], SIG_DFL);
    sigprocmask(SIG_SETMASK, old_mask, NULL);
    char *log = campaign_join(tmp, "log.txt");
    int fd = log ? open(log, O_WRONLY | O_CREAT | O_TRUNC, 0666) : -1;
    int nul = open("/dev/null", O_RDONLY);
    if (fd < 0 || nul < 0)
        _exit(1);
    dup2(nul, 0);
    dup2(fd, 1);
    dup2(fd, 2);
    close(fd);
    close(nul);
    free(log);
    setvbuf(stdout, NULL, _IOLBF, 0);
    struct rlimit core = {0, 0};
    setrlimit(RLIMIT_CORE, &core); /* a crash is a message, not a core file */
    if (p->memory_mb > 0.0) {
        rlim_t bytes = (rlim_t)(p->memory_mb * 1048576.0);
        struct rlimit as = {bytes, bytes};
        if (setrlimit(RLIMIT_AS, &as) != 0)
            fprintf(stderr, "shimmy: cannot set the memory limit: %s\n", strerror(errno));
    }
    campaign_worker_run(e, k, tmp, p);
}

/* The last line of log that starts with "shimmy: " (without it), else the
 * last line; "" when none. */
static void last_message(const char *tmp, char *out, size_t n)
{
    out[0] = '\0';
    char *log = campaign_join(tmp, "log.txt");
    char *text = log ? campaign_slurp(log, NULL) : NULL;
    free(log);
    if (text == NULL)
        return;
    const char *best = NULL, *last = NULL;
    size_t best_len = 0, last_len = 0;
    for (char *s = text; *s;) {
        size_t len = strcspn(s, "\n");
        if (len > 0) {
            last = s;
            last_len = len;
            if (strncmp(s, "shimmy: ", 8) == 0) {
                best = s + 8;
                best_len = len - 8;
            }
        }
        s += len;
        if (*s == '\n')
            s++;
    }
    if (best == NULL) {
        best = last;
        best_len = last_len;
    }
    if (best != NULL)
        snprintf(out, n, "%.*s", (int)best_len, best);
    free(text);
}

static void fsync_path(const char *path, int dir)
{
    int fd = open(path, dir ? O_RDONLY | O_DIRECTORY : O_RDONLY);
    if (fd >= 0) {
        fsync(fd);
        close(fd);
    }
}

/* Result of a finished worker: entry.json in its folder, then the folder
 * renamed to entries/ID. Returns 1 when ok, 0 when the entry failed, -1
 * when the result could not be stored (message in err). */
static int finish(const char *dir, const campaign_entry *e, const campaign_key *k,
                  const char *settings, double p_timeout, int p_report, const slot *s,
                  int status,
                  const struct rusage *ru,
                  char *msg, size_t msglen, char *err, size_t errlen)
{
    double elapsed = now_s() - s->t0;
    char last[600];
    last_message(s->tmp, last, sizeof last);
    char *errfile = campaign_join(s->tmp, "error.txt");
    char *sumfile = campaign_join(s->tmp, "summary.json");
    int ok = 0;
    msg[0] = '\0';
    if (s->timed_out)
        snprintf(msg, msglen, "timed out: still running after %g s (--timeout); the "
                              "worker was stopped",
                 p_timeout);
    else if (WIFSIGNALED(status)) {
        int sig = WTERMSIG(status);
        snprintf(msg, msglen, "the worker %s: signal %d (%s)%s%s",
                 sig == SIGKILL ? "was killed (out of memory?)" : "crashed", sig,
                 strsignal(sig), last[0] ? "; its last message: " : "", last);
    } else if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
        struct stat st;
        ok = sumfile != NULL && stat(sumfile, &st) == 0;
        if (!ok)
            snprintf(msg, msglen, "the worker wrote no summary.json");
        char *rep = campaign_join(s->tmp, "report/report.html");
        if (ok && p_report && (rep == NULL || stat(rep, &st) != 0)) {
            ok = 0;
            snprintf(msg, msglen, "the report was not written (see log.txt)");
        }
        free(rep);
    } else {
        char *text = errfile ? campaign_slurp(errfile, NULL) : NULL;
        if (text != NULL) {
            text[strcspn(text, "\n")] = '\0';
            snprintf(msg, msglen, "%s", text);
            free(text);
        } else if (last[0])
            snprintf(msg, msglen, "%s", last);
        else
            snprintf(msg, msglen, "the worker exited with status %d", WEXITSTATUS(status));
    }
    if (errfile != NULL)
        unlink(errfile);
    if (ok) {
        fsync_path(sumfile, 0);
        char *csv = campaign_join(s->tmp, "characteristics.csv");
        if (csv != NULL)
            fsync_path(csv, 0);
        free(csv);
    }
    free(errfile);
    free(sumfile);

    json_t *j = json_object();
    json_t *in = json_object();
    if (j == NULL || in == NULL) {
        json_decref(j);
        json_decref(in);
        shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
        return -1;
    }
    json_object_set_new(j, "id", json_string(e->id));
    json_object_set_new(j, "recording", json_string(e->recording));
    json_object_set_new(j, "gear", json_string(e->gear));
    json_object_set_new(j, "model", e->model ? json_string(e->model) : json_null());
    json_object_set_new(j, "status", json_string(ok ? "ok" : "error"));
    json_object_set_new(j, "error", ok ? json_null() : json_string(msg));
    json_object_set_new(j, "key", json_string(k->key));
    json_object_set_new(in, "recording", json_string(k->recording));
    json_object_set_new(in, "gear", json_string(k->gear));
    json_object_set_new(in, "model", k->model[0] ? json_string(k->model) : json_null());
    json_object_set_new(j, "sha256", in);
    json_object_set_new(j, "settings", json_string(settings));
    json_object_set_new(j, "elapsed_s", json_real(elapsed));
    json_object_set_new(j, "max_rss_kb", json_integer(ru->ru_maxrss));
    json_object_set_new(j, "cpu_s", json_real((double)ru->ru_utime.tv_sec +
                                              1e-6 * (double)ru->ru_utime.tv_usec +
                                              (double)ru->ru_stime.tv_sec +
                                              1e-6 * (double)ru->ru_stime.tv_usec));
    char *ej = campaign_join(s->tmp, "entry.json");
    int bad = ej == NULL ||
              json_dump_file(j, ej, JSON_INDENT(2) | JSON_PRESERVE_ORDER |
                                        JSON_REAL_PRECISION(15)) != 0;
    json_decref(j);
    if (!bad)
        fsync_path(ej, 0);
    free(ej);
    if (bad) {
        shimmy_errf(err, errlen, SHIMMY_ERR_IO, "%s: cannot write entry.json", s->tmp);
        return -1;
    }
    fsync_path(s->tmp, 1);

    /* into place in one step: rename, or exchange with the older result */
    char *ed = campaign_join(dir, "entries");
    char *final = ed ? campaign_join(ed, e->id) : NULL;
    int rc = -1;
    if (final != NULL) {
        rc = rename(s->tmp, final);
        if (rc != 0 && (errno == EEXIST || errno == ENOTEMPTY || errno == EISDIR)) {
            rc = renameat2(AT_FDCWD, s->tmp, AT_FDCWD, final, RENAME_EXCHANGE);
            if (rc == 0)
                campaign_rmtree(s->tmp); /* now the older result */
            else {
                /* no exchange on this file system: move the old one aside */
                size_t n = strlen(s->tmp) + 8;
                char *old = malloc(n);
                if (old != NULL) {
                    snprintf(old, n, "%s.old", s->tmp);
                    rc = rename(final, old);
                    if (rc == 0)
                        rc = rename(s->tmp, final);
                    campaign_rmtree(old);
                    free(old);
                }
            }
        }
    }
    if (rc != 0)
        shimmy_errf(err, errlen, SHIMMY_ERR_IO, "%s: cannot rename into place: %s",
                    final ? final : e->id, strerror(errno));
    else
        fsync_path(ed, 1);
    free(ed);
    free(final);
    return rc != 0 ? -1 : ok;
}

/* Removes the folders .ID.tmp* of the selected entries that an interrupted
 * run left behind (another shard's are not touched). */
static void remove_stale(const char *entries, const campaign_manifest *m,
                         const campaign_params *p)
{
    DIR *d = opendir(entries);
    if (d == NULL)
        return;
    struct dirent *de;
    while ((de = readdir(d)) != NULL) {
        const char *name = de->d_name;
        const char *tag = strstr(name, ".tmp");
        if (name[0] != '.' || tag == NULL || tag == name)
            continue;
        size_t idlen = (size_t)(tag - name - 1);
        for (size_t i = p->shard_k; i < m->n; i += p->shard_n) {
            const char *id = m->entries[i].id;
            if (strlen(id) == idlen && strncmp(id, name + 1, idlen) == 0) {
                char *path = campaign_join(entries, name);
                if (path != NULL)
                    campaign_rmtree(path);
                free(path);
                break;
            }
        }
    }
    closedir(d);
}

static void notify(const campaign_params *p, const campaign_entry *e, int ok,
                   const char *msg, const campaign_tally *t, size_t todo, size_t done,
                   double t0)
{
    if (p->notify == NULL)
        return;
    double el = now_s() - t0;
    campaign_progress pr = {
        .entry = e,
        .ok = ok,
        .message = ok ? NULL : msg,
        .tally = t,
        .remaining = todo - done,
        .rate_per_s = done > 0 && el > 0 ? (double)done / el : NAN,
    };
    pr.left_s = done > 0 ? (double)(todo - done) / pr.rate_per_s : NAN;
    p->notify(&pr, p->notify_ctx);
}

shimmy_status campaign_screen(const campaign_manifest *m, const char *dir,
                              const campaign_params *p, campaign_tally *t, char *err,
                              size_t errlen)
{
    memset(t, 0, sizeof *t);
    t->total = m->n;
    shimmy_status st = campaign_params_check(p, err, errlen);
    if (st != SHIMMY_OK)
        return st;
    double t_start = now_s();
    char *entries = campaign_join(dir, "entries");
    if (entries == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    if (campaign_mkdirs(entries) != 0) {
        st = shimmy_errf(err, errlen, SHIMMY_ERR_IO, "%s: cannot create: %s", entries,
                         strerror(errno));
        free(entries);
        return st;
    }
    remove_stale(entries, m, p);

    char settings[512];
    campaign_settings_text(p, settings, sizeof settings);
    size_t nsel = 0;
    for (size_t i = p->shard_k; i < m->n; i += p->shard_n)
        nsel++;
    t->selected = nsel;
    campaign_key *keys = calloc(nsel ? nsel : 1, sizeof *keys);
    size_t *todo = calloc(nsel ? nsel : 1, sizeof *todo);
    slot *slots = calloc(p->jobs, sizeof *slots);
    if (keys == NULL || todo == NULL || slots == NULL) {
        free(keys);
        free(todo);
        free(slots);
        free(entries);
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    }
    /* which entries need work */
    size_t ntodo = 0;
    for (size_t s = 0, i = p->shard_k; i < m->n; i += p->shard_n, s++) {
        campaign_entry_key(&m->entries[i], settings, &keys[s]);
        json_t *old = campaign_entry_load(dir, m->entries[i].id);
        const char *okey = old ? json_string_value(json_object_get(old, "key")) : NULL;
        const char *ost = old ? json_string_value(json_object_get(old, "status")) : NULL;
        int current = okey != NULL && ost != NULL && strcmp(okey, keys[s].key) == 0 &&
                      (strcmp(ost, "ok") == 0 || !p->retry_errors);
        if (current) {
            t->reused++;
            if (strcmp(ost, "ok") == 0)
                t->ok++;
            else
                t->failed++;
        } else
            todo[ntodo++] = s;
        json_decref(old);
    }

    sigset_t mask, old_mask;
    sigemptyset(&mask);
    sigaddset(&mask, SIGCHLD);
    sigaddset(&mask, SIGINT);
    sigaddset(&mask, SIGTERM);
    sigaddset(&mask, SIGHUP);
    sigprocmask(SIG_BLOCK, &mask, &old_mask);
    pid_t self = getpid();
    size_t next = 0, running = 0, done = 0;
    int stop = 0;
    double t_run = now_s(), last_note = 0.0;
    char msg[SHIMMY_ERRLEN];
    while (st == SHIMMY_OK || running > 0) {
        /* start workers */
        while (st == SHIMMY_OK && !stop && running < p->jobs && next < ntodo) {
            size_t s = todo[next++];
            size_t i = p->shard_k + s * p->shard_n;
            const campaign_entry *e = &m->entries[i];
            slot *sl = NULL;
            for (unsigned k = 0; k < p->jobs; k++)
                if (slots[k].pid == 0) {
                    sl = &slots[k];
                    break;
                }
            size_t n = strlen(entries) + strlen(e->id) + 16;
            char *tmp = malloc(n);
            if (tmp == NULL) {
                st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
                break;
            }
            snprintf(tmp, n, "%s/.%s.tmpXXXXXX", entries, e->id);
            if (mkdtemp(tmp) == NULL) {
                st = shimmy_errf(err, errlen, SHIMMY_ERR_IO, "%s: cannot create: %s", tmp,
                                 strerror(errno));
                free(tmp);
                break;
            }
            chmod(tmp, 0777 & ~(mode_t)022);
            fflush(NULL);
            pid_t pid = fork();
            if (pid < 0) {
                st = shimmy_errf(err, errlen, SHIMMY_ERR_IO, "cannot start a worker: %s",
                                 strerror(errno));
                campaign_rmtree(tmp);
                free(tmp);
                break;
            }
            if (pid == 0)
                child(e, &keys[s], tmp, p, &old_mask, self);
            setpgid(pid, pid);
            *sl = (slot){.pid = pid, .entry = i, .key = s, .tmp = tmp, .t0 = now_s()};
            running++;
            t->run++;
        }
        if (running == 0)
            break;

        struct timespec ts = {0, 200000000L};
        siginfo_t info;
        int sig = sigtimedwait(&mask, &info, &ts);
        if ((sig == SIGINT || sig == SIGTERM || sig == SIGHUP) && !stop) {
            stop = 1;
            st = shimmy_errf(err, errlen, SHIMMY_ERR_IO,
                             "interrupted (%s): %zu entries finished are kept; run the "
                             "same command again to go on",
                             strsignal(sig), done);
            for (unsigned k = 0; k < p->jobs; k++)
                if (slots[k].pid > 0)
                    kill(-slots[k].pid, SIGKILL);
        }
        /* reap */
        int status;
        struct rusage ru;
        pid_t pid;
        while ((pid = wait4(-1, &status, WNOHANG, &ru)) > 0) {
            slot *sl = NULL;
            for (unsigned k = 0; k < p->jobs; k++)
                if (slots[k].pid == pid)
                    sl = &slots[k];
            if (sl == NULL)
                continue;
            kill(-pid, SIGKILL); /* anything the worker left running */
            running--;
            if (stop) {
                campaign_rmtree(sl->tmp);
            } else {
                const campaign_entry *e = &m->entries[sl->entry];
                int r = finish(dir, e, &keys[sl->key], settings, p->timeout_s, p->report, sl, status, &ru, msg,
                               sizeof msg, err, errlen);
                if (r < 0) {
                    st = SHIMMY_ERR_IO;
                    campaign_rmtree(sl->tmp);
                } else {
                    done++;
                    t->worker_s += now_s() - sl->t0;
                    if (ru.ru_maxrss > t->max_rss_kb)
                        t->max_rss_kb = ru.ru_maxrss;
                    if (r)
                        t->ok++;
                    else
                        t->failed++;
                    notify(p, e, r, msg, t, ntodo, done, t_run);
                    last_note = now_s();
                }
            }
            free(sl->tmp);
            *sl = (slot){0};
        }
        /* timeouts */
        double now = now_s();
        for (unsigned k = 0; k < p->jobs; k++)
            if (slots[k].pid > 0 && !slots[k].timed_out && now - slots[k].t0 > p->timeout_s) {
                slots[k].timed_out = 1;
                kill(-slots[k].pid, SIGKILL);
            }
        if (now - last_note > 0.5 && !stop) {
            notify(p, NULL, 1, NULL, t, ntodo, done, t_run);
            last_note = now;
        }
        if (st != SHIMMY_OK && !stop)
            for (unsigned k = 0; k < p->jobs; k++)
                if (slots[k].pid > 0)
                    kill(-slots[k].pid, SIGKILL);
    }
    sigprocmask(SIG_SETMASK, &old_mask, NULL);
    t->elapsed_s = now_s() - t_start;
    free(keys);
    free(todo);
    free(slots);
    free(entries);
    return st;
}
