#!/bin/sh
# The vehicle models of constants/: `ridecont modes` on each, a run of the quarter and full bus
# (columns, weighted rms, the linear model), and the error paths of `modes`.
. "$(dirname "$0")/lib.sh"
for f in constants/*.ini; do
    name=$(basename "$f" .ini)
    expect_exit "modes $name" 0 "undamped natural frequencies" "$RC" modes "$f"
done
# the quarter car of the reference: frequencies and damping ratios in the table
cat > "$TMP/q.ini" <<'EOI'
[body sprung]
mass = 250
dofs = z
[body wheel]
mass = 35
dofs = z
[element s]
law = spring
from = sprung
to = wheel
direction = z
k = ks
[element d]
law = damper
from = sprung
to = wheel
direction = z
c = 1.0e3
[element t]
law = spring
from = wheel
to = ground
direction = z
k = 160e3
[parameter ks]
value = 16e3
EOI
expect_exit "modes quarter" 0 "1.213276" "$RC" modes "$TMP/q.ini"
expect_exit "modes zeta" 0 "0.217817" "$RC" modes "$TMP/q.ini"
expect_exit "modes --set" 0 "1.1" "$RC" modes "$TMP/q.ini" --set ks=14e3
out=$("$RC" modes "$TMP/q.ini" --set ks=14e3)
echo "$out" | grep -q "1.213276" && notok "--set changes the model" "same frequency" || ok "--set changes the model"
expect_exit "modes --shapes" 0 "shape: sprung.z" "$RC" modes "$TMP/q.ini" --shapes
expect_exit "modes unknown --set" 2 "neither a run key nor a parameter" "$RC" modes "$TMP/q.ini" --set nope=1
expect_exit "modes bad value" 2 "not a number" "$RC" modes "$TMP/q.ini" --set ks=abc
expect_exit "modes run key accepted" 0 "" "$RC" modes "$TMP/q.ini" --set NTST=80
expect_exit "modes C system" 2 "needs a vehicle model" "$RC" modes demos/duffing/duffing.ini
expect_exit "modes no file" 2 "no constants file" "$RC" modes
expect_exit "modes missing file" 2 "cannot open" "$RC" modes "$TMP/none.ini"
expect_exit "modes unknown option" 2 "unknown option" "$RC" modes "$TMP/q.ini" --bogus
expect_exit "modes comfort flags" 0 "FLAGGED" "$RC" modes constants/rail-full.ini
expect_exit "modes rail names" 0 "carbody lower roll" "$RC" modes constants/rail-full.ini

# runs: the quarter bus over 0.5-30 Hz, the full bus for a few points
expect_exit "run bus-quarter" 0 "" "$RC" run constants/bus-quarter.ini --out "$TMP/bq" --quiet
B="$TMP/bq/b.bus-quarter"
hdr=$(grep '^#' "$B" | tail -1)
case "$hdr" in *"wrms(seat)"*"max(travel)"*"min(tyre_force)"*) ok "monitor columns";; *) notok "monitor columns" "$hdr";; esac
last=$(grep -v '^#' "$B" | grep . | tail -1 | awk '{print $3, $5}')
case "$last" in "EP 3.0"*) ok "reaches 30 Hz";; *) notok "reaches 30 Hz" "$last";; esac
expect_exit "run linear" 0 "" "$RC" run constants/bus-quarter.ini --out "$TMP/bql" --quiet --set model=linear
grep -q "model: .*" "$TMP/bql/b.bus-quarter" && ok "linear b-file" || notok "linear b-file" "missing"
expect_exit "run bus-full" 0 "" "$RC" run constants/bus-full.ini --out "$TMP/bf" --quiet --set STOP=2
hdr=$(grep '^#' "$TMP/bf/b.bus-full" | tail -1)
case "$hdr" in *"wrms(driver)"*"wrms(passenger)"*"wrms(roof)"*"max(tyre_fl)"*) ok "bus-full monitors";; *) notok "bus-full monitors" "$hdr";; esac
expect_exit "run --set parameter" 0 "" "$RC" run constants/bus-full.ini --out "$TMP/bf2" --quiet --set STOP=1 --set eps=0.4
finish
