/* output_path.c - refusing an output path that would overwrite an input. */
#include "common/common.h"

#include <errno.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* 1 when the existing directory `dir` (stat dst) holds `input` at any depth:
 * some parent folder of the input's real path is that directory. */
static int inside_dir(const char *input, const struct stat *dst)
{
    char *real = realpath(input, NULL);
    if (real == NULL)
        return 0;
    int found = 0;
    for (char *slash = strrchr(real, '/'); slash != NULL && !found;
         slash = strrchr(real, '/')) {
        if (slash == real)
            slash[1] = '\0'; /* the root folder */
        else
            *slash = '\0';
        struct stat st;
        if (stat(real, &st) == 0 && st.st_dev == dst->st_dev && st.st_ino == dst->st_ino)
            found = 1;
        if (slash == real)
            break;
    }
    free(real);
    return found;
}

shimmy_status shimmy_check_output_path(const char *output, const char *option,
                                       const char *const *inputs, size_t n_inputs,
                                       char *err, size_t errlen)
{
    struct stat out;
    if (output == NULL || strcmp(output, "-") == 0 || stat(output, &out) != 0)
        return SHIMMY_OK; /* stdout, or a new file: it cannot be an input */
    for (size_t i = 0; i < n_inputs; i++) {
        const char *in = inputs[i];
        struct stat st;
        if (in == NULL || strcmp(in, "-") == 0 || stat(in, &st) != 0)
            continue;
        if (st.st_dev == out.st_dev && st.st_ino == out.st_ino)
            return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                               "%s %s: this is the input '%s' (the same file): writing "
                               "it would destroy the input; choose another output name",
                               option, output, in);
        if (S_ISDIR(out.st_mode) && inside_dir(in, &out))
            return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                               "%s %s: the input '%s' lies inside this folder, which "
                               "the output replaces; choose another output folder",
                               option, output, in);
    }
    return SHIMMY_OK;
}
