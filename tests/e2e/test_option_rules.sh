# test_option_rules.sh - the option rules of every command, read from the
# command's own option table (the hidden --list-options, cli/options.h):
# for EVERY command and EVERY option, a second occurrence of an option that
# is not repeatable is a usage error (exit 2) naming it; for every number,
# a value below or above the row's range (the library's, for a library
# parameter) is exit 2 with that range and unit in the message, a text that
# is no number is exit 2, and a whole-number option refuses a fraction;
# every option without a value is exit 2; --help lists every option of the
# table with its metavar.
. tests/e2e/lib.sh
T=$E2E_TMP
TAB=$(printf '\t')

# A valid value for an option whose text its command converts itself.
sample() {
    case "$1" in
        --reference) echo segel ;;
        --band) echo 5,40 ;;
        --shard) echo 0/2 ;;
        --map) echo "a=0:1:2 b=0:1:2" ;;
        *) echo x ;;
    esac
}

# in_range LO HI LO_OPEN KIND: a value inside the range
in_range() {
    awk -v lo="$1" -v hi="$2" -v lo_open="$3" -v kind="$4" 'BEGIN {
        if (lo != "-inf") v = lo_open ? lo + 1 : lo + 0;
        else if (hi != "inf") v = hi - 1;
        else v = 0;
        if (hi != "inf" && v > hi + 0) v = (lo + hi) / 2;
        if (kind == "int") v = int(v + 0.5);
        printf "%.17g\n", v }'
}

# check_command NAME ARGS...: every rule for the command ARGS (e.g. "simulate --model x")
check_command() {
    name=$1; shift
    "$SHIMMY" "$@" --list-options >"$T/opts" 2>"$T/err"
    if [ $? -ne 0 ] || [ ! -s "$T/opts" ]; then fail "$name: --list-options"; return; fi
    "$SHIMMY" "$@" --help >"$T/help" 2>&1 || fail "$name: --help exits 0"
    nopts=0
    while IFS="$TAB" read -r long short kind repeat metavar unit lo hi lo_open hi_open range; do
        nopts=$((nopts + 1))
        shown=$long
        [ "$short" != "-" ] && shown=$short
        # --help lists the option and its metavar
        if [ "$kind" = flag ]; then pat="$long"; else pat="$long $metavar"; fi
        [ "$long" = "-" ] && pat="$short $metavar"
        if grep -Fq -- "$pat" "$T/help"; then ok "$name --help lists $pat"
        else fail "$name --help does not list '$pat'"; fi
        # a valid value (several words for an option of two values)
        case "$kind" in
            double|int) val=$(in_range "$lo" "$hi" "$lo_open" "$kind") ;;
            flag) val= ;;
            *) val=$(sample "$long") ;;
        esac
        opt=$long
        [ "$long" = "-" ] && opt=$short
        # the option without its value (not one the command line already has)
        case " $* " in *" $opt "*) given=1 ;; *) given=0 ;; esac
        if [ "$kind" != flag ] && [ "$given" -eq 0 ]; then
            run_shimmy "$@" "$opt"
            if [ "$rc" -eq 2 ] && grep -Fq -- "option '$opt' needs a value" "$E2E_TMP/err"; then
                ok "$name $opt without a value: exit 2"
            else fail "$name $opt without a value (status $rc)"; sed 's/^/    /' "$E2E_TMP/err" | head -3; fi
        fi
        # repeated
        if [ "$repeat" = once ]; then
            # shellcheck disable=SC2086
            run_shimmy "$@" "$opt" $val "$opt" $val
            if [ "$rc" -eq 2 ] && grep -Fq -- "$shown given twice" "$E2E_TMP/err"; then
                ok "$name $opt twice: exit 2"
            else fail "$name $opt twice (status $rc, expected 2 and '$shown given twice')"
                sed 's/^/    /' "$E2E_TMP/err" | head -3; fi
        fi
        case "$kind" in double|int) ;; *) continue ;; esac
        u=
        [ "$unit" != "-" ] && u=" $unit"
        # out of range at each finite end, with the row's range and unit
        if [ "$lo" != "-inf" ]; then
            bad=$(awk -v lo="$lo" -v o="$lo_open" 'BEGIN { printf "%.17g\n", o ? lo : lo - 1 }')
            run_shimmy "$@" "$opt" "$bad"
            want="$shown: $bad$u: must be $range"
            if [ "$rc" -eq 2 ] && grep -Fq -- "$want" "$E2E_TMP/err"; then
                ok "$name $opt $bad: exit 2 with '$range'"
            else fail "$name $opt $bad (status $rc, expected 2 and '$want')"
                sed 's/^/    /' "$E2E_TMP/err" | head -3; fi
        fi
        if [ "$hi" != "inf" ]; then
            bad=$(awk -v hi="$hi" -v o="$hi_open" 'BEGIN { printf "%.17g\n", o ? hi : hi + 1 }')
            run_shimmy "$@" "$opt" "$bad"
            want="$shown: $bad$u: must be $range"
            if [ "$rc" -eq 2 ] && grep -Fq -- "$want" "$E2E_TMP/err"; then
                ok "$name $opt $bad: exit 2 with '$range'"
            else fail "$name $opt $bad (status $rc, expected 2 and '$want')"
                sed 's/^/    /' "$E2E_TMP/err" | head -3; fi
        fi
        run_shimmy "$@" "$opt" 1x
        if [ "$rc" -eq 2 ] && grep -Fq -- "$shown: '1x' is not a number" "$E2E_TMP/err"; then
            ok "$name $opt 1x: exit 2, not a number"
        else fail "$name $opt 1x (status $rc)"; sed 's/^/    /' "$E2E_TMP/err" | head -3; fi
        if [ "$kind" = int ]; then
            frac=$(awk -v v="$val" 'BEGIN { printf "%.17g\n", v + 0.5 }')
            run_shimmy "$@" "$opt" "$frac"
            if [ "$rc" -eq 2 ] && grep -Fq -- "a whole number" "$E2E_TMP/err"; then
                ok "$name $opt $frac: exit 2, a whole number"
            else fail "$name $opt $frac (status $rc)"; sed 's/^/    /' "$E2E_TMP/err" | head -3; fi
        fi
    done <"$T/opts"
    # the help lists as many options as the table (plus -h, --help)
    listed=$(grep -Ec '^  (-[a-zA-Z], )?--?[a-z]' "$T/help")
    if [ "$listed" -ge "$nopts" ]; then ok "$name --help: $listed option lines for $nopts options"
    else fail "$name --help lists $listed option lines for $nopts options"; fi
    # an unknown option names itself
    run_shimmy "$@" --no-such-option
    if [ "$rc" -eq 2 ] && grep -Fq -- "unknown option '--no-such-option'" "$E2E_TMP/err"; then
        ok "$name: unknown option: exit 2"
    else fail "$name: unknown option (status $rc)"; fi
}

for cmd in info circles simulate motion identify analyse compare stability screen; do
    check_command "$cmd" "$cmd"
done
check_command "simulate --model" simulate --model x

# every command of `shimmy --help` is covered above
for cmd in $("$SHIMMY" --help | awk '/^Commands:/ { on = 1; next } on && /^  [a-z]/ { print $1 }'); do
    case " info circles simulate motion identify analyse compare stability screen " in
        *" $cmd "*) ok "shimmy $cmd: covered" ;;
        *) fail "shimmy $cmd: not covered by test_option_rules.sh" ;;
    esac
done
e2e_finish
