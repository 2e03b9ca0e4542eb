# test_circles.sh - `shimmy circles`: CSV contract, numbers against eq. 2.25,
# measured points, Bode data, the stability-circle figure, and the usage errors.
. tests/e2e/lib.sh

T=$E2E_TMP
BASE="--a 0.085 --sigma 3a --tp 0.5a"

expect_stdout "circles --help" "^Usage: shimmy circles" circles --help
expect_stdout "circles --help documents the columns" "inside_is_unstable" circles --help
expect_stdout "shimmy --help lists circles" "^  circles " --help

# shellcheck disable=SC2086
run_shimmy circles $BASE --lambda 50a,60a -o "$T/c.csv"
if [ "$rc" -eq 0 ] && [ "$(head -1 "$T/c.csv")" = \
    "model,lambda_m,lambda_over_a,xc_over_a,yc_over_a,r_over_a,xc_m,yc_m,r_m,inside_is_unstable" ] &&
    [ "$(wc -l <"$T/c.csv")" -eq 21 ]; then ok "circles: header and one row per model and wavelength"
else fail "circles: header and one row per model and wavelength (status $rc)"; fi

# straight tangent at 60a: centre eq. 2.25 = (-1.75a, -(60/(4 pi) - 3 pi 1.5 / 60)a),
# basis point (t_p, 0) on the circle
if awk -F, '$1 == "straight_tangent" && $3 == 60 {
        pi = atan2(0, -1); yc = -(60 / (4 * pi) - pi * 3 / 60 * 1.5)
        d = sqrt(($4 - 0.5)^2 + $5^2)
        ok = ($4 + 1.75)^2 < 1e-16 && ($5 - yc)^2 < 1e-16 && (d - $6)^2 < 1e-14 && $10 == 1
        n++ }
        END { exit !(n == 1 && ok) }' "$T/c.csv"; then ok "circles: straight tangent is eq. 2.25"
else fail "circles: straight tangent is eq. 2.25"; fi
if awk -F, 'NR > 1 && ($7 - 0.085 * $4)^2 > 1e-20 { bad = 1 } END { exit bad }' "$T/c.csv"
then ok "circles: metres are multiples of a"; else fail "circles: metres are multiples of a"; fi

# shellcheck disable=SC2086
run_shimmy circles $BASE --lambda 0.3 --models segel,straight_tangent -o -
if [ "$rc" -eq 0 ] && [ "$(wc -l <"$T/out")" -eq 3 ] && grep -q '^segel,0.3,' "$T/out" &&
    grep -q "note: segel: t_p = 0.7708a from the string (eq. 4.23) replaces the given 0.5a" "$T/err"
then ok "circles: --models list to stdout, Segel's trail is noted"
else fail "circles: --models list to stdout, Segel's trail is noted"; fi

# the section 6.1 event: inside every circle for the whole tyre-parameter box
# shellcheck disable=SC2086
run_shimmy circles $BASE --lambda 55a --point 5.5a,225 --point 0.4675,-135 --point 5.5a,45 \
    -o "$T/p.csv"
if [ "$rc" -eq 0 ] && [ "$(head -1 "$T/p.points.csv")" = \
    "model,lambda_m,lambda_over_a,eta_m,eta_over_a,xi_deg,W_over_a,inside,robustness" ] &&
    awk -F, 'NR > 1 { n++; if ($6 == 225) { u += ($8 == 1 && $9 == 1 && $7 > 0) }
                      else if ($6 == 45) { s += ($8 == 0 && $9 == 0 && $7 < 0) } }
             END { exit !(n == 30 && u == 20 && s == 10) }' "$T/p.points.csv"
then ok "circles: section 6.1 point inside for every model, mirrored point outside"
else fail "circles: section 6.1 point inside for every model, mirrored point outside"; fi

# shellcheck disable=SC2086
run_shimmy circles $BASE --lambda 50a --models rogers,moreland --bode -o "$T/b.csv"
if [ "$rc" -eq 0 ] && [ "$(wc -l <"$T/b.bode.csv")" -eq 401 ] &&
    head -1 "$T/b.bode.csv" | grep -q '^model,a_over_lambda,fy_alpha_mag,fy_alpha_phase_deg,' &&
    awk -F, '$1 == "rogers" && $2 == 0.001 { exit !(($3 - 1)^2 < 1e-4) }' "$T/b.bode.csv"
then ok "circles --bode: transfer functions per model"; else fail "circles --bode (status $rc)"; fi

# the stability-circle figure (figure 2.15) in the three formats
okfig=1
for ext in svg png pdf; do
    # shellcheck disable=SC2086
    run_shimmy circles $BASE --lambda 20a,40a,60a,80a --models straight_tangent \
        --point 5.5a,225 -o "$T/fig.$ext"
    [ "$rc" -eq 0 ] && [ -s "$T/fig.$ext" ] || okfig=0
done
if [ "$okfig" = 1 ] && "$PYTHON" - "$T/fig" <<'PY'
import struct, subprocess, sys, xml.etree.ElementTree as ET
p = sys.argv[1]
assert ET.parse(p + ".svg").getroot().tag.endswith("svg")
head = open(p + ".png", "rb").read(24)
assert head[:8] == b"\x89PNG\r\n\x1a\n" and struct.unpack(">II", head[16:24])[0] > 500
text = " ".join(subprocess.run(["pdftotext", p + ".pdf", "-"], capture_output=True,
                               text=True).stdout.split())
for t in ("W = 0 circles, straight_tangent", "λ = 20a", "λ = 80a", "measured points",
          "W > 0 (unstable side)"):
    assert t in text, t
PY
then ok "circles: the stability-circle figure as SVG, PNG and PDF"
else fail "circles: the stability-circle figure"; fi
expect_error "circles: too many circles for one figure" 2 "30 circles .* do not fit one figure" \
    circles $BASE --lambda 50a,60a,70a -o "$T/many.svg"
expect_error "circles: --bode with a figure is a usage error" 2 "--bode writes CSV" \
    circles $BASE --lambda 50a --bode -o "$T/b.svg"
if [ ! -e "$T/many.svg" ] && [ ! -e "$T/b.svg" ]; then ok "circles: no figure on a usage error"
else fail "circles: figure written despite a usage error"; fi
expect_error "circles: unwritable output is an error" 1 "no/such/dir" \
    circles $BASE --lambda 50a -o "$T/no/such/dir/c.csv"

# usage errors: status 2 and a message
expect_error "circles: no arguments" 2 "required" circles
# an out-of-range model parameter is a usage error with the library's range
expect_error "circles: --smiley-n beyond the library's order range" 2 \
    "--smiley-n: 100: must be in \\[1, 16\\]" \
    circles --a 0.085 --sigma 3a --tp 0.5a --lambda 50a --smiley-n 100 -o "$T/x.csv"
expect_error "circles: negative a" 2 "--a: -0.085 m: must be > 0 \\(half contact length a\\)" \
    circles --a -0.085 --sigma 3a --tp 0.5a --lambda 50a -o "$T/x.csv"
expect_error "circles: sigma = 0" 2 "--sigma: 0a = 0 m: must be > 0" \
    circles --a 0.085 --sigma 0a --tp 0.5a --lambda 50a -o "$T/x.csv"
expect_error "circles: negative sigma" 2 "--sigma: -3a = -0.255 m: must be > 0" \
    circles --a 0.085 --sigma -3a --tp 0.5a --lambda 50a -o "$T/x.csv"
expect_error "circles: negative t_p" 2 "--tp: -0.1a = -0.0085 m: must be >= 0" \
    circles --a 0.085 --sigma 3a --tp -0.1a --lambda 50a -o "$T/x.csv"
expect_error "circles: negative wavelength" 2 "--lambda: -50a = -4.25 m: must be > 0" \
    circles $BASE --lambda 50a,-50a -o "$T/x.csv"
expect_error "circles: malformed wavelength list" 2 "--lambda '50a,,60a'" \
    circles $BASE --lambda 50a,,60a -o "$T/x.csv"
expect_error "circles: trailing comma" 2 "--lambda '50a,'" \
    circles $BASE --lambda 50a, -o "$T/x.csv"
expect_error "circles: not a length" 2 "--lambda 'fifty': expected a length" \
    circles $BASE --lambda fifty -o "$T/x.csv"
expect_error "circles: unknown model" 2 "unknown model 'pacejka'" \
    circles $BASE --lambda 50a --models segel,pacejka -o "$T/x.csv"
expect_error "circles: repeated model" 2 "repeated model 'segel'" \
    circles $BASE --lambda 50a --models segel,segel -o "$T/x.csv"
expect_error "circles: malformed point" 2 "--point '5a': expected ETA,XI" \
    circles $BASE --lambda 50a --point 5a -o "$T/x.csv"
expect_error "circles: unknown option" 2 "unknown option '--sigmaa'" \
    circles --sigmaa 3a
expect_error "circles: option without value" 2 "option '-o' needs a value" \
    circles $BASE --lambda 50a -o
expect_error "circles: other extensions" 2 "must end in .csv" \
    circles $BASE --lambda 50a -o "$T/x.txt"
expect_error "circles: companions need a file" 2 "give -o a file name" \
    circles $BASE --lambda 50a --bode -o -
expect_error "circles: tau needs a speed" 2 "moreland: moreland tau makes the model speed dependent" \
    circles $BASE --lambda 50a --moreland-tau 0.01 -o "$T/x.csv"
expect_error "circles: bad order" 2 "--kluiters-n: 0: must be in \\[1, 16\\]" \
    circles $BASE --lambda 50a --kluiters-n 0 -o "$T/x.csv"
if [ ! -e "$T/x.csv" ]; then ok "circles: nothing written on a usage error"
else fail "circles: nothing written on a usage error"; fi
e2e_finish
