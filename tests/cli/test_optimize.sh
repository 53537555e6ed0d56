#!/bin/sh
# ridecont optimize: the bus quarter car at 30 mm, damper scale and air-spring rate free, the
# seat's weighted RMS minimised without folds in 0.5-30 Hz and with the travel below the
# rebound stop; a small budget (a population of 3, then COBYLA, 5 evaluations). Checks the
# history against direct runs, the best design against the history, and the bad inputs.
. "$(dirname "$0")/lib.sh"
MODEL=$(pwd)/constants/bus-quarter.ini
export OMP_NUM_THREADS=1
cat > "$TMP/q.ini" <<EOF
[optimize]
model = $MODEL
objective = wrms(seat)
band = 0.5, 30
no_fold = yes
limit = max(travel) 0.08
set = A=0.03
population = 3
maxeval = 5
[design eps]
lower = 0.3
upper = 2.5
start = 1
[design k_air]
lower = 1e5
upper = 3e5
start = 1.5e5
EOF
out=$("$RC" optimize "$TMP/q.ini" --out "$TMP/o" -j 2 2>&1)
[ $? -eq 0 ] && ok "optimize: exit 0" || notok "optimize: exit 0" "$out"
H=$TMP/o/history.csv
head -1 "$H" | grep -q '^eval,dir,eps,k_air,status,objective,fold,unstable,limit,LP,feasible$' &&
    ok "history header" || notok "history header" "$(head -1 "$H")"
n=$(($(wc -l < "$H") - 1))
# the start, 3 designs, then COBYLA's first (known: no run) and up to 4 more
[ "$n" -ge 5 ] && [ "$n" -le 8 ] && ok "history: $n evaluations" || notok "history: evaluations" "$n: $(cat "$H")"
# the population: the start, then the Halton points (1/2, 1/3), (1/4, 2/3), (3/4, 1/9)
[ "$(sed -n '2,5p' "$H" | cut -d, -f3,4 | tr '\n' ' ')" = "1,150000 1.4,166666.6667 0.85,233333.3333 1.95,122222.2222 " ] &&
    ok "population: start and Halton points" || notok "population" "$(sed -n '2,5p' "$H")"
# the start's measures are those of `ridecont run` at the start
"$RC" run "$MODEL" --out "$TMP/r" --name start --set A=0.03 --quiet >/dev/null 2>&1
nlp=$(awk '!/^#/ && $3 == "LP" { n++ } END { print n + 0 }' "$TMP/r/b.start")
sed -n 2p "$H" | grep -q ",ok,[0-9.]*,[0-9.e-]*,0,[0-9.e-]*,$nlp,no$" && [ "$nlp" -gt 0 ] &&
    ok "start: $nlp folds, infeasible" || notok "start: folds" "$(sed -n 2p "$H"), $nlp LP in the run"
peak=$(awk '/^# *BR/ { for (i = 1; i <= NF; i++) if ($i == "wrms(seat)") c = i - 1; next }
    /^#/ || !NF { next } $(NF - 1) == 1 && $c > m { m = $c } END { printf "%.8g", m }' "$TMP/r/b.start")
sed -n 2p "$H" | grep -q ",ok,$peak," && ok "start: objective = the run's stable peak ($peak)" ||
    notok "start: objective" "$(sed -n 2p "$H"), expected $peak"
# the best design: the lowest objective among the feasible rows, reported and re-run
best=$(awk -F, 'NR > 1 && $NF == "yes" && (b == "" || $6 < b) { b = $6; r = $3 " " $4 } END { print r " " b }' "$H")
set -- $best
echo "$out" | grep -q "best   eps = $(printf '%.6g' "$1") .*objective $(printf '%.6g' "$3"); folds 0 .*: feasible" &&
    ok "report: the best feasible design ($best)" || notok "report: best" "$out; history best $best"
B=$TMP/o/final/m0002/b.run
grep -q -- "--set eps=$1 --set k_air=$2" "$B" && [ "$(awk '!/^#/ && $3 == "LP"' "$B" | wc -l)" -eq 0 ] &&
    ok "final: the best design re-run, no fold" || notok "final: best re-run" "$(grep command "$B")"
[ -s "$TMP/o/optimize.png" ] && ok "plot" || notok "plot" "missing"

# no design meets the constraints: exit 1 with the reason
sed 's/^limit = .*/limit = max(travel) 0.001/; s/^maxeval = 5/maxeval = 0/; s/^population = 3/population = 1/' "$TMP/q.ini" > "$TMP/inf.ini"
expect_exit "infeasible: exit 1" 1 "no design met the constraints" "$RC" optimize "$TMP/inf.ini" --out "$TMP/inf"

bad() { # NAME PATTERN TEXT
    printf '%s\n' "$3" > "$TMP/e.ini"
    expect_exit "bad: $1" 2 "$2" "$RC" optimize "$TMP/e.ini" --out "$TMP/e"
}
D='[design eps]
lower = 0.3
upper = 2.5
start = 1'
bad "no section" "e.ini: no \[optimize\] section" "[run]"
bad "no objective" "e.ini:1: .*missing key 'objective'" "[optimize]
model = $MODEL
$D"
bad "no design" "e.ini: no \[design NAME\] section" "[optimize]
model = $MODEL
objective = wrms(seat)"
bad "bounds" "e.ini:4: \[design eps\]: needs lower < upper and start between them" "[optimize]
model = $MODEL
objective = wrms(seat)
[design eps]
lower = 2
upper = 1
start = 1"
bad "band" "e.ini:4: .*band = '30, 0.5': expected LO, HI with LO < HI" "[optimize]
model = $MODEL
objective = wrms(seat)
band = 30, 0.5
$D"
bad "limit" "e.ini:4: .*limit = 'max(travel)': expected COLUMN VALUE" "[optimize]
model = $MODEL
objective = wrms(seat)
limit = max(travel)
$D"
TAB=$(printf '\t')
bad "limit with a tab: read, the next error is the design's" "e.ini:5: \[design eps\]: needs lower" "[optimize]
model = $MODEL
objective = wrms(seat)
limit = max(travel)${TAB}0.1
[design eps]
lower = 2
upper = 1
start = 1"
bad "limit of three words" "e.ini:4: .*limit = 'max(travel) 0.1 2': expected COLUMN VALUE" "[optimize]
model = $MODEL
objective = wrms(seat)
limit = max(travel) 0.1 2
$D"
bad "no_fold" "e.ini:4: .*no_fold = 'maybe': expected yes or no" "[optimize]
model = $MODEL
objective = wrms(seat)
no_fold = maybe
$D"
bad "unknown key" "e.ini:4: .*unknown" "[optimize]
model = $MODEL
objective = wrms(seat)
colour = blue
$D"
bad "model" "cannot be read" "[optimize]
model = /nonexistent.ini
objective = wrms(seat)
$D"
[ -e "$TMP/e" ] && notok "bad input: nothing written" "$TMP/e exists" || ok "bad input: nothing written"
finish
