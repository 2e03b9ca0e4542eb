/* fuzz_common.c - the per-process temporary input file of the fuzz targets. */
#include "tests/fuzz/fuzz_common.h"

#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static char input_path[4096];

static void remove_input(void)
{
    if (input_path[0] != '\0')
        unlink(input_path);
}

const char *fuzz_input_file(const uint8_t *data, size_t size, const char *suffix)
{
    if (input_path[0] == '\0') {
        const char *dir = getenv("TMPDIR");
        snprintf(input_path, sizeof input_path, "%s/shimmy-fuzz-%ld%s", dir && *dir ? dir : "/tmp",
                 (long)getpid(), suffix);
        atexit(remove_input);
    }
    int fd = open(input_path, O_WRONLY | O_CREAT | O_TRUNC, 0600);
    if (fd < 0)
        return NULL;
    size_t done = 0;
    while (done < size) {
        ssize_t w = write(fd, data + done, size - done);
        if (w <= 0) {
            close(fd);
            return NULL;
        }
        done += (size_t)w;
    }
    close(fd);
    return input_path;
}
