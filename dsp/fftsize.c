/* fftsize.c - FFT lengths with only the factors 2, 3, 5, 7 (fast in FFTW). */
#include <stdint.h>

#include "dsp/dsp.h"

size_t dsp_fftsize_good(size_t n)
{
    if (n <= 1)
        return 1;
    size_t best = 0;
    /* Every 7-smooth m >= n is 2^a * r with r = 3^b 5^c 7^d; for each r the
     * smallest such m doubles r until it reaches n. */
    for (size_t p7 = 1; p7 > 0; p7 = p7 <= SIZE_MAX / 7 ? p7 * 7 : 0) {
        for (size_t p5 = p7; p5 > 0; p5 = p5 <= SIZE_MAX / 5 ? p5 * 5 : 0) {
            for (size_t p3 = p5; p3 > 0; p3 = p3 <= SIZE_MAX / 3 ? p3 * 3 : 0) {
                size_t m = p3;
                while (m < n && m <= SIZE_MAX / 2)
                    m *= 2;
                if (m >= n && (best == 0 || m < best))
                    best = m;
                if (p3 >= n)
                    break;
            }
            if (p5 >= n)
                break;
        }
        if (p7 >= n)
            break;
    }
    return best;
}
