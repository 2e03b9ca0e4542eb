#!/bin/sh
# run.sh - the browser test (make check-browser): headless Chromium (Debian's
# chromium) opens report.html of `shimmy analyse` on flight228, and that of
# `shimmy compare` (flight228 against a simulated motion), from disk with
# the network disabled (host resolver mapped to nothing and a proxy to a
# closed port), saves a screenshot, dumps the rendered DOM and logs its
# network activity; tests/browser/check_browser.py checks them. A control
# page with an external image and no verdict must fail the same checks (so
# the test can fail). Ends with one summary line.
# Environment: SHIMMY (binary), BUILD (build folder), PYTHON, CHROMIUM.
set -u
SHIMMY=${SHIMMY:-build/shimmy}
BUILD=${BUILD:-build}
PYTHON=${PYTHON:-/usr/bin/python3}
CHROMIUM=${CHROMIUM:-chromium}
dir=$BUILD/browser
rm -rf "$dir"
mkdir -p "$dir"
dir=$(cd "$dir" && pwd)
passed=0
failed=0
count() { # $1 = log
    p=$(grep -c '^\[       OK \]' "$1")
    f=$(grep -c '^\[  FAILED  \]' "$1")
    passed=$((passed + p))
    failed=$((failed + f))
}

if ! command -v "$CHROMIUM" >/dev/null 2>&1; then
    echo "[  FAILED  ] browser: $CHROMIUM not found (make deps-browser installs it)"
    echo "shimmy browser test summary: 0 passed, 1 failed"
    exit 1
fi

# browser PAGE OUTPREFIX: screenshot, DOM and network log of a page
browser() {
    for mode in shot dom; do
        profile=$(mktemp -d)
        if [ "$mode" = shot ]; then
            out="--screenshot=$2.png"
        else
            out="--dump-dom"
        fi
        # shellcheck disable=SC2086
        timeout 120 "$CHROMIUM" --headless --no-sandbox --disable-gpu \
            --disable-background-networking --disable-component-update --disable-sync \
            --no-first-run --no-default-browser-check --disable-extensions \
            --user-data-dir="$profile" \
            --host-resolver-rules="MAP * ~NOTFOUND" --proxy-server="http://127.0.0.1:9" \
            --hide-scrollbars --window-size=1280,1600 --virtual-time-budget=5000 \
            --log-net-log="$2.$mode.netlog.json" \
            $out "file://$1" >"$2.$mode.out" 2>"$2.$mode.err"
        rc=$?
        rm -rf "$profile"
        [ "$mode" = dom ] && mv "$2.dom.out" "$2.dom.html"
        if [ "$rc" -ne 0 ]; then
            echo "[  FAILED  ] browser: chromium exited with $rc on $1 ($mode)"
            sed 's/^/    /' "$2.$mode.err" | grep -v dbus | tail -5
            failed=$((failed + 1))
        fi
    done
}

t0=$(date +%s)
if "$SHIMMY" analyse testdata/flight228.csv --gear testdata/flight228.gear -o "$dir/out" \
    >"$dir/analyse.out" 2>"$dir/analyse.err"; then
    echo "[       OK ] browser: shimmy analyse flight228"
    passed=$((passed + 1))
else
    echo "[  FAILED  ] browser: shimmy analyse flight228"
    sed 's/^/    /' "$dir/analyse.err" | head -5
    failed=$((failed + 1))
fi
verdict=$(sed -n 's/^verdict: //p' "$dir/analyse.out")

browser "$dir/out/report.html" "$dir/report"
"$PYTHON" tests/browser/check_browser.py "$dir/report.png" "$dir/report.dom.html" \
    "$dir/report.dom.netlog.json" "${verdict:-shimmy}" >"$dir/check.log" 2>&1
cat "$dir/check.log"
count "$dir/check.log"
# the screenshot run's network log too
if "$PYTHON" - "$dir/report.shot.netlog.json" <<'PY'
import json, sys
log = json.load(open(sys.argv[1]))
t = {v: k for k, v in log["constants"]["logEventTypes"].items()}
bad = [e["params"]["url"] for e in log["events"] if t.get(e["type"]) == "URL_REQUEST_START_JOB"
       and "file://" in (e.get("params") or {}).get("network_isolation_key", "")]
sys.exit(1 if bad else 0)
PY
then echo "[       OK ] browser: no network request while taking the screenshot"; passed=$((passed + 1))
else echo "[  FAILED  ] browser: network requests while taking the screenshot"; failed=$((failed + 1)); fi

# The comparison report of `shimmy compare`: flight228 against a simulated
# motion (tests/e2e/gen_motion.py); the page must show the summary's
# frequency sentence.
printf '[tyre]\nhalf_contact_length = 0.085\n' >"$dir/tyre.gear"
"$PYTHON" tests/e2e/gen_motion.py "$dir/sim228.csv" --rate 400 --duration 6 --onset 0.7 \
    --f 12.6 --eta 0.38 --xi 222 --amp 13 --grow 2.4 --decay 2.5 --v 57.1 --seed 3
if "$SHIMMY" compare testdata/flight228.csv "$dir/sim228.csv" --gear testdata/flight228.gear \
    --sim-gear "$dir/tyre.gear" -o "$dir/compare" >"$dir/compare.out" 2>"$dir/compare.err"; then
    echo "[       OK ] browser: shimmy compare flight228 with a simulation"
    passed=$((passed + 1))
else
    echo "[  FAILED  ] browser: shimmy compare flight228 with a simulation"
    sed 's/^/    /' "$dir/compare.err" | head -5
    failed=$((failed + 1))
fi
sentence=$("$PYTHON" -c '
import json, re, sys
s = json.load(open(sys.argv[1]))["summary"]
m = re.search(r"frequency is [^(]*\([0-9.]+ Hz against [0-9.]+ Hz", s)
print(m.group(0) if m else "no frequency sentence")' "$dir/compare/comparison.json" 2>/dev/null)
browser "$dir/compare/report.html" "$dir/compare_report"
"$PYTHON" tests/browser/check_browser.py "$dir/compare_report.png" \
    "$dir/compare_report.dom.html" "$dir/compare_report.dom.netlog.json" \
    "text:${sentence:-no sentence}" >"$dir/compare_check.log" 2>&1
sed 's/browser: /browser: compare report: /' "$dir/compare_check.log"
count "$dir/compare_check.log"

# Control: an external image, a relative one, no verdict; every check but
# the screenshot must fail.
cat >"$dir/control.html" <<'HTML'
<!DOCTYPE html><html><head><title>control</title></head><body>
<section class="verdict"><p>no verdict here</p></section>
<img src="http://example.invalid/x.png"><img src="missing.png"></body></html>
HTML
browser "$dir/control.html" "$dir/control"
"$PYTHON" tests/browser/check_browser.py "$dir/control.png" "$dir/control.dom.html" \
    "$dir/control.dom.netlog.json" shimmy >"$dir/control.log" 2>&1
n_bad=$(grep -c '^\[  FAILED  \]' "$dir/control.log")
if [ "$n_bad" -ge 3 ] && grep -q "FAILED.*Verdict" "$dir/control.log" &&
    grep -q "FAILED.*network request" "$dir/control.log" &&
    grep -q "FAILED.*nothing external" "$dir/control.log"; then
    echo "[       OK ] browser: the checks catch a page with external loads and no verdict"
    passed=$((passed + 1))
else
    echo "[  FAILED  ] browser: the control page passed checks it must fail"
    sed 's/^/    /' "$dir/control.log"
    failed=$((failed + 1))
fi
t1=$(date +%s)
echo "screenshot: $dir/report.png ($((t1 - t0)) s)"
echo
echo "shimmy browser test summary: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
