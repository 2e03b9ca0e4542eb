# test_tyreload.sh - `shimmy identify` with a from the strut load: the
# bundled flight228 with a gear file variant without half_contact_length
# (sigma = 3a, t_p = 0.5a, so both follow a). The a_m column varies, every
# usable window's a is within 1 % of a computed here from the recording's
# strut deflection with the truth file's eq. 5.1 constants and tyre data
# (eq. 4.85 written out in Python), a averages 85 mm over 16.0-17.6 s
# (thesis section 6.1), the summary says where a came from, and the verdict
# and the figure 6.11 ranges (lambda/a 50-60, eta/a 5-6) still hold. From a
# motion file (no strut pressure) a comes from the deflection and eq. 5.1;
# without those constants the message says why; with half_contact_length
# as well (the bundled gear file) the gear file's a is used, with a note.
. tests/e2e/lib.sh

T=$E2E_TMP
G=testdata/flight228.gear
sed -e '/^half_contact_length/d' -e 's/^relaxation_length = .*/relaxation_length = 3a/' \
    -e 's/^pneumatic_trail = .*/pneumatic_trail = 0.5a/' "$G" >"$T/load.gear"

if "$SHIMMY" identify testdata/flight228.csv --gear "$T/load.gear" -o "$T/c.csv" \
    --json "$T/s.json" >"$T/out" 2>"$T/err" &&
    "$PYTHON" - "$T/c.csv" "$T/s.json" testdata/flight228.truth.json testdata/flight228.csv \
        tests/schema/summary.schema.json >"$T/check" 2>&1 <<'PY'
import json, sys
import numpy as np, pandas as pd, jsonschema
ch = pd.read_csv(sys.argv[1])
sm = json.load(open(sys.argv[2]))
tr = json.load(open(sys.argv[3]))
rec = pd.read_csv(sys.argv[4], comment="#")
jsonschema.validate(sm, json.load(open(sys.argv[5])))
tyre = sm["settings"]["characteristics"]["tyre"]
assert tyre["a_source"].startswith("strut load: strut_pressure channel STRUT_P"), tyre
assert tyre["sigma_follows_a"] and tyre["t_p_follows_a"], tyre
# a independently: eq. 5.1 on the recorded deflection, then the chain
st, ty = tr["strut"], tr["tyre"]
t = rec["time [s]"].to_numpy()
s = np.maximum(rec["STRUT_DEFL [mm]"].to_numpy() * 1e-3, 0.0)
p = st["p0_pa"] * (st["v0_m3"] / (st["v0_m3"] - st["a0_m2"] * s)) ** st["n_polytropic"] - st["pb_pa"]
x = p * st["a0_m2"] / ty["wheels_per_strut"] / ty["vertical_stiffness_npm"] / ty["unloaded_radius_m"]
a_ref = 0.4 * ty["unloaded_radius_m"] * (x + 2.25 * np.sqrt(x))
use = ch[ch["usable"] == 1]
err = []
for _, w in use.iterrows():
    sel = (t >= w["t_start_s"] - 1e-6) & (t <= w["t_end_s"] + 1e-6)
    err.append(abs(w["a_m"] / a_ref[sel].mean() - 1))
err = np.array(err)
assert len(err) > 100 and err.max() < 0.01, "a off the truth by up to %.3f %%" % (100 * err.max())
assert use["a_m"].std() > 1e-4, "a_m does not vary"
mid = use[(use["t_mid_s"] >= 16.0) & (use["t_mid_s"] <= 17.6)]
a611 = mid["a_m"].mean()
assert abs(a611 / 0.085 - 1) < 0.01, "mean a over 16.0-17.6 s %.4f m" % a611
assert np.allclose(use["lambda_over_a"], use["lambda_m"] / use["a_m"], rtol=1e-8, equal_nan=True)  # %.10g cells
assert sm["verdict"] == "shimmy", sm["verdict"]
e = sm["events"][0]
assert 15.3 < e["t_start_s"] < 16.2, e["t_start_s"]
assert e["a_m_min"] < e["a_m"] < e["a_m_max"], (e["a_m_min"], e["a_m"], e["a_m_max"])
assert 50 < e["lambda_over_a"] < 60 and 5 < e["eta_over_a"] < 6, (e["lambda_over_a"], e["eta_over_a"])
assert all(e["inside"].values()), e["inside"]
print("a from the strut pressure: %d usable windows, worst %.3f %% off eq. 5.1 on the recorded "
      "deflection; mean a over 16.0-17.6 s %.2f mm; event 1 a %.2f mm (%.2f-%.2f), "
      "lambda/a %.1f, eta/a %.2f" % (len(err), 100 * err.max(), 1e3 * a611, 1e3 * e["a_m"],
                                     1e3 * e["a_m_min"], 1e3 * e["a_m_max"],
                                     e["lambda_over_a"], e["eta_over_a"]))
PY
then ok "identify: a from the strut pressure on flight228"; sed 's/^/    /' "$T/check"
else fail "identify: a from the strut pressure on flight228"; sed 's/^/    /' "$T/err" "$T/check" | tail -8
fi

# from a motion file: the deflection and eq. 5.1 (no pressure in motion files)
if "$SHIMMY" motion testdata/flight228.csv --gear "$T/load.gear" -o "$T/m.csv" 2>"$T/err" &&
    "$SHIMMY" identify "$T/m.csv" --gear "$T/load.gear" -o "$T/cm.csv" --json "$T/sm.json" \
        >/dev/null 2>>"$T/err" &&
    "$PYTHON" - "$T/c.csv" "$T/cm.csv" "$T/sm.json" >"$T/check" 2>&1 <<'PY'
import json, sys
import numpy as np, pandas as pd
a, b = pd.read_csv(sys.argv[1]), pd.read_csv(sys.argv[2])
sm = json.load(open(sys.argv[3]))
src = sm["settings"]["characteristics"]["tyre"]["a_source"]
assert src.startswith("strut load: strut_deflection channel STRUT_DEFL and eq. 5.1"), src
u = (a["usable"] == 1) & (b["usable"] == 1)
d = np.abs(b["a_m"][u] / a["a_m"][u] - 1).max()
assert u.sum() > 100 and d < 0.005, d
assert sm["verdict"] == "shimmy"
print("from the motion file (deflection, eq. 5.1): within %.3f %% of the pressure's a" % (100 * d))
PY
then ok "identify: a from the strut deflection on a motion file"; sed 's/^/    /' "$T/check"
else fail "identify: a from the strut deflection on a motion file"; sed 's/^/    /' "$T/err" "$T/check" | tail -8
fi

grep -v '^precharge_pressure\|^initial_gas_volume\|^polytropic_exponent\|^ambient_pressure' \
    "$T/load.gear" >"$T/nodefl.gear"
expect_error "identify: motion file, tyre data but no eq. 5.1 constants" 1 \
    "half_contact_length \(a, m\) is needed.*a motion file does not carry" \
    identify "$T/m.csv" --gear "$T/nodefl.gear" -o "$T/o.csv"

# both: the gear file's a is used, the strut load's noted
if "$SHIMMY" identify testdata/flight228.csv --gear "$G" -o "$T/cg.csv" --json "$T/sg.json" \
    >/dev/null 2>"$T/err" &&
    "$PYTHON" - "$T/sg.json" "$T/cg.csv" <<'PY' 2>"$T/check"
import json, sys
import pandas as pd
sm = json.load(open(sys.argv[1]))
assert sm["settings"]["characteristics"]["tyre"]["a_source"] == "gear file"
assert any(n.startswith("a = 0.085 m from the gear file is used; the strut load: ") for n in sm["notes"]), sm["notes"]
assert (pd.read_csv(sys.argv[2])["a_m"] == 0.085).all()
assert sm["events"][0]["a_m_min"] == sm["events"][0]["a_m_max"] == 0.085
PY
then ok "identify: half_contact_length wins over the strut load, with a note"
else fail "identify: half_contact_length wins over the strut load, with a note"; cat "$T/err" "$T/check" | tail -5
fi
e2e_finish
