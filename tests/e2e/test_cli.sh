# test_cli.sh - the command's contract: help, version, exit codes.
. tests/e2e/lib.sh

expect_stdout "--help lists the commands" "^  info " --help
expect_stdout "--version prints the version" "^shimmy [0-9]+\.[0-9]+\.[0-9]+" --version
expect_error "unknown command is a usage error" 2 "unknown command 'frobnicate'" frobnicate
expect_status "no command is a usage error" 2
expect_stdout "info --help" "Usage: shimmy info" info --help
expect_error "info without a recording is a usage error" 2 "shimmy info: " info
expect_error "info on a missing file names it" 1 "no/such/file.csv" info no/such/file.csv

# The plotting module (cli/plot_module.c): the commands that draw nothing run
# without it; one that draws says which file it could not load, exits 1 and
# leaves no output folder; the binary does not link the plotting libraries.
SHIMMY_PLOT_MODULE=/no/such/module.so
export SHIMMY_PLOT_MODULE
expect_stdout "identify runs without the plotting module" "^verdict: shimmy" \
    identify testdata/flight228.csv --gear testdata/flight228.gear -o "$E2E_TMP/c.csv" \
    --json "$E2E_TMP/s.json"
expect_error "a report without the plotting module names it" 1 \
    "cannot load the plotting module /no/such/module.so" \
    analyse testdata/flight228.csv --gear testdata/flight228.gear -o "$E2E_TMP/report"
if [ ! -e "$E2E_TMP/report" ]; then ok "no report folder without the module"; else
    fail "no report folder without the module"; fi
unset SHIMMY_PLOT_MODULE
if command -v ldd >/dev/null 2>&1 && [ -f "$(dirname "$SHIMMY")/shimmy-plot.so" ]; then
    if ldd "$SHIMMY" | grep -Eq "libplplot|libcairo|libpango"; then
        fail "the binary does not link the plotting libraries"
    else ok "the binary does not link the plotting libraries"; fi
    if ldd "$(dirname "$SHIMMY")/shimmy-plot.so" | grep -q libplplot; then
        ok "the module links PLplot"; else fail "the module links PLplot"; fi
fi
expect_status "a figure with the module beside the binary" 0 \
    circles --a 0.1 --sigma 3a --tp 0.5a --lambda 20a -o "$E2E_TMP/circles.svg"
if grep -q "<svg" "$E2E_TMP/circles.svg" 2>/dev/null; then ok "the figure is an SVG"; else
    fail "the figure is an SVG"; fi
e2e_finish
