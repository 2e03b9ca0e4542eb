# test_make.sh - `make check` and `make demo` share their objects (issue 13):
# after the suite's build (with -Werror), a build without -Werror (what
# `make demo` and `make` do) compiles nothing (only common/provenance.c may
# recompile, when the working tree's git state changed since). -Werror is
# kept out of the flags stamp; warnings are kept in OBJ.warn and `make
# check` refuses while any is non-empty.
. tests/e2e/lib.sh
: "${BUILD:=build}"
if ! command -v make >/dev/null 2>&1 || [ ! -f Makefile ]; then
    ok "make not available here: skipped"
    e2e_finish
    exit $?
fi
# the outer `make check` passes WERROR=-Werror down in MAKEFLAGS: drop it
plain_make() { env -u MAKEFLAGS -u MAKELEVEL -u MFLAGS make --no-print-directory "$@"; }
plain_make BUILD="$BUILD" all >"$E2E_TMP/log1" 2>&1
grep -E '^cc .* -c [^ ]+\.c -o ' "$E2E_TMP/log1" | grep -v 'common/provenance.c' >"$E2E_TMP/compiles"
if [ ! -s "$E2E_TMP/compiles" ]; then
    ok "make all after make check compiles nothing (objects shared)"
else
    fail "make all after make check recompiled $(wc -l <"$E2E_TMP/compiles") files"
    head -3 "$E2E_TMP/compiles" | cut -c1-200 | sed 's/^/    /'
fi
plain_make BUILD="$BUILD" WERROR=-Werror all >"$E2E_TMP/log2" 2>&1
grep -E '^cc .* -c [^ ]+\.c -o ' "$E2E_TMP/log2" | grep -v 'common/provenance.c' >"$E2E_TMP/compiles2"
[ ! -s "$E2E_TMP/compiles2" ] && ok "and back with -Werror: nothing either" ||
    fail "make WERROR=-Werror all recompiled $(wc -l <"$E2E_TMP/compiles2") files"
n=0; missing=0
for o in $(find "$BUILD/obj" -name '*.o'); do
    n=$((n + 1)); [ -f "$o.warn" ] || missing=$((missing + 1))
done
[ "$n" -gt 0 ] && [ "$missing" -eq 0 ] && ok "every object keeps its warnings file ($n)" ||
    fail "objects $n, $missing without a warnings file"
e2e_finish
