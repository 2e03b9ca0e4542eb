/* params.c - screening settings: defaults, checks, the settings text. */
#include "campaign/campaign_internal.h"

#include <math.h>
#include <string.h>
#include <unistd.h>

#if defined(__SANITIZE_ADDRESS__)
#define DEFAULT_MEMORY_MB 0.0 /* ASan reserves terabytes of address space */
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define DEFAULT_MEMORY_MB 0.0
#endif
#endif
#ifndef DEFAULT_MEMORY_MB
#define DEFAULT_MEMORY_MB 4096.0
#endif

void campaign_params_init(campaign_params *p)
{
    memset(p, 0, sizeof *p);
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    p->jobs = n > 0 ? (unsigned)n : 1u;
    p->timeout_s = 600.0;
    p->memory_mb = DEFAULT_MEMORY_MB;
    p->shard_k = 0;
    p->shard_n = 1;
    ident_analysis_params_init(&p->analysis);
}

shimmy_status campaign_params_check(const campaign_params *p, char *err, size_t errlen)
{
    if (p->jobs < 1 || p->jobs > 1024)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "jobs = %u: expected 1..1024",
                           p->jobs);
    if (!(p->timeout_s > 0.0) || !isfinite(p->timeout_s))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "timeout = %g s: expected a finite number > 0", p->timeout_s);
    if (!(p->memory_mb >= 0.0) || !isfinite(p->memory_mb))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "memory = %g MiB: expected >= 0 (0: no limit)", p->memory_mb);
    if (p->shard_n < 1 || p->shard_k >= p->shard_n)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "shard %u/%u: expected K/N with 0 <= K < N", p->shard_k,
                           p->shard_n);
    return SHIMMY_OK;
}

void campaign_settings_text(const campaign_params *p, char *buf, size_t n)
{
    const ident_analysis_params *a = &p->analysis;
    /* "results 2": the entry is one investigation with the model's
     * prediction (results of an earlier layout are recomputed) */
    snprintf(buf, n, "shimmy %s; results 2; reference %s; highpass %.17g Hz; report %s",
             SHIMMY_VERSION, model_tyre_model_name(a->chr.reference), a->motion.highpass_hz,
             p->report ? "yes" : "no");
}
