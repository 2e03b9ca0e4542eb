/* cmd_info.c - `shimmy info RECORDING [--gear GEAR] [--json]`: placeholder
 * listing channel names until the full table lands. */
#include <stdio.h>
#include <string.h>

#include "cli/cli.h"
#include "ingest/ingest.h"

int cli_cmd_info(int argc, char **argv)
{
    if (argc >= 2 && (strcmp(argv[1], "-h") == 0 || strcmp(argv[1], "--help") == 0)) {
        printf("Usage: shimmy info RECORDING [--gear GEAR] [--json]\n");
        return CLI_EXIT_OK;
    }
    if (argc != 2)
        return cli_usage_error("info", "expected one RECORDING");
    char err[SHIMMY_ERRLEN];
    ingest_recording rec;
    ingest_recording_init(&rec);
    shimmy_status st = ingest_read(argv[1], NULL, &rec, err, sizeof err);
    if (st != SHIMMY_OK) {
        cli_error("%s", err);
        return cli_exit_for(st);
    }
    for (size_t i = 0; i < rec.n_channels; i++)
        printf("%s\n", rec.channels[i].name);
    ingest_recording_release(&rec);
    return CLI_EXIT_OK;
}
