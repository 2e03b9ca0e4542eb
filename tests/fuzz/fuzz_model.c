/* fuzz_model.c - libFuzzer target: the model-file reader (model_gear_read_string,
 * DESIGN.md section 11); a model that reads has finite SI parameters and
 * its state-space model builds or fails with a message. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "model/gear.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size > (1u << 16))
        return 0;
    char *text = malloc(size + 1);
    if (text == NULL)
        return 0;
    memcpy(text, data, size);
    text[size] = '\0';
    model_gear g;
    model_gear_init(&g);
    char err[1024];
    if (model_gear_read_string(text, "fuzz.ini", NULL, 0, &g, err, sizeof err) == SHIMMY_OK) {
        double re;
        (void)model_gear_max_real(&g, 50.0, &re, err, sizeof err);
    }
    model_gear_release(&g);
    free(text);
    return 0;
}
