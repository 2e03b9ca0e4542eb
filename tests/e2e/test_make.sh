# test_make.sh - `make check` and `make demo` share their objects (issue 13):
# the flags stamp that invalidates the objects is the same with and without
# -Werror (so alternating `make check` and `make demo` rebuilds nothing),
# and still changes with a flag that changes the objects (-O1); every object
# keeps its compiler warnings in OBJ.warn, which `make check` inspects.
# Nothing is built here (the suite may run while the tree is edited).
. tests/e2e/lib.sh
: "${BUILD:=build}"
if ! command -v make >/dev/null 2>&1 || [ ! -f Makefile ]; then
    ok "make not available here: skipped"
    e2e_finish
    exit $?
fi
pm() { env -u MAKEFLAGS -u MAKELEVEL -u MFLAGS make --no-print-directory -s "$@" print-flags-stamp; }
a=$(pm)
b=$(pm WERROR=-Werror)
c=$(pm OPT=-O1)
[ -n "$a" ] && [ "$a" = "$b" ] && ok "the flags stamp is the same with and without -Werror (objects shared)" ||
    fail "the flags stamp differs with -Werror"
[ "$a" != "$c" ] && ok "the flags stamp changes with -O1 (objects rebuilt)" || fail "the flags stamp ignores OPT"
n=0; missing=0
# objects of sources that still exist (a build folder may hold objects of
# files since moved or removed, built before warnings files existed)
for o in $(find "$BUILD/obj" -name '*.o' 2>/dev/null); do
    src=${o#"$BUILD/obj/"}; [ -f "${src%.o}.c" ] || continue
    n=$((n + 1)); [ -f "$o.warn" ] || missing=$((missing + 1))
done
[ "$n" -gt 0 ] && [ "$missing" -eq 0 ] && ok "every object keeps its warnings file ($n)" ||
    fail "objects $n, $missing without a warnings file"
e2e_finish
