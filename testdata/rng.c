/* rng.c - reproducible pseudo-random numbers (xoshiro256**, Blackman and
 * Vigna 2018), seeded with splitmix64; Gaussian numbers by Box-Muller. The
 * C library's rand() is not used: its stream differs between platforms. */
#include "testdata/td_internal.h"

#include <math.h>

static uint64_t splitmix64(uint64_t *x)
{
    uint64_t z = (*x += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

static uint64_t rotl(uint64_t x, int k)
{
    return (x << k) | (x >> (64 - k));
}

static uint64_t next_u64(td_rng *r)
{
    uint64_t *s = r->s;
    uint64_t result = rotl(s[1] * 5, 7) * 9;
    uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    return result;
}

void td_rng_seed(td_rng *r, uint64_t seed)
{
    uint64_t x = seed;
    for (int i = 0; i < 4; i++)
        r->s[i] = splitmix64(&x);
}

void td_rng_seed_label(td_rng *r, uint64_t seed, const char *label)
{
    /* FNV-1a of the label, mixed with the seed. */
    uint64_t h = 0xcbf29ce484222325ULL;
    for (const unsigned char *p = (const unsigned char *)label; *p; p++) {
        h ^= *p;
        h *= 0x100000001b3ULL;
    }
    uint64_t x = h ^ seed;
    td_rng_seed(r, splitmix64(&x) ^ seed);
}

double td_rng_uniform(td_rng *r)
{
    return (double)(next_u64(r) >> 11) * 0x1.0p-53;
}

double td_rng_range(td_rng *r, double lo, double hi)
{
    return lo + (hi - lo) * td_rng_uniform(r);
}

double td_rng_gauss(td_rng *r)
{
    double u1 = 1.0 - td_rng_uniform(r); /* (0, 1]: log is finite */
    double u2 = td_rng_uniform(r);
    return sqrt(-2.0 * log(u1)) * cos(2.0 * M_PI * u2);
}
