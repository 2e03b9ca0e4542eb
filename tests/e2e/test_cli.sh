# test_cli.sh - the command's contract: help, version, exit codes.
. tests/e2e/lib.sh

expect_stdout "--help lists the commands" "^  info " --help
expect_stdout "--version prints the version" "^shimmy [0-9]+\.[0-9]+\.[0-9]+" --version
expect_error "unknown command is a usage error" 2 "unknown command 'frobnicate'" frobnicate
expect_status "no command is a usage error" 2
expect_stdout "info --help" "Usage: shimmy info" info --help
expect_error "info without a recording is a usage error" 2 "shimmy info: " info
expect_error "info on a missing file names it" 1 "no/such/file.csv" info no/such/file.csv
e2e_finish
