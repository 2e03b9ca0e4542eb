# test_info.sh - `shimmy info`: usage errors, gear-file errors (the gear file
# is read before the recording, so these need no recording).
. tests/e2e/lib.sh

expect_stdout "info --help describes --gear" "--gear GEAR" info --help
expect_stdout "info -h describes --json" "--json" info -h
expect_error "info with no argument" 2 "shimmy info: expected one RECORDING" info
expect_error "info with two recordings" 2 "expected one RECORDING, got 'a.csv' and 'b.csv'" \
    info a.csv b.csv
expect_error "info with an unknown option" 2 "shimmy info: unknown option '--frobnicate'" \
    info a.csv --frobnicate
expect_error "info --gear without a file" 2 "shimmy info: option '--gear' needs a value" \
    info a.csv --gear
expect_error "info --gear= empty" 2 "shimmy info: option '--gear' needs a value" info a.csv --gear=
expect_error "info --gear twice" 2 "shimmy info: --gear given twice" \
    info a.csv --gear x.gear --gear y.gear
expect_error "usage errors suggest --help" 2 "Try 'shimmy info --help'" info

G="$E2E_TMP/bad.gear"
printf '[recording]\ntime = TIME\n[tyre]\nrelaxation_length = 3b\n' > "$G"
expect_error "gear file: a bad length names file and line" 1 \
    "^shimmy: .*/bad.gear:4: \[tyre\] relaxation_length: '3b' is not a length" \
    info rec.csv --gear "$G"
printf '[channel A]\nrole = acceleration\nposition = 0 0 0\n' > "$G"
expect_error "gear file: acceleration without axis" 1 \
    "bad.gear:2: \[channel A\] role acceleration needs 'axis" info rec.csv --gear "$G"
printf '[tyres]\n' > "$G"
expect_error "gear file: unknown section" 1 "bad.gear:1: unknown section \[tyres\]" \
    info rec.csv --gear "$G"
expect_error "gear file missing" 1 "^shimmy: no/such.gear: cannot open" \
    info rec.csv --gear no/such.gear
e2e_finish
