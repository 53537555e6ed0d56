#!/bin/sh
# ridecont family: a small family of forced Duffing oscillators (demos/duffing) run by the local
# process pool, by `mpirun -np 2` and member by member as Slurm array tasks would, with
# identical indexes; restarts that run only the missing members (also after a rank was killed
# mid-family); a failed member recorded with its reason; the bad inputs.
. "$(dirname "$0")/lib.sh"
MODEL=$(pwd)/demos/duffing/duffing.ini
export OMP_NUM_THREADS=1
cat > "$TMP/fam.ini" <<EOF
; 2 x 3 members: forcing amplitude x damping
[family]
model = $MODEL
F = 0.1, 0.3
zeta = 0.04:0.03:0.1
outputs = max(x)
EOF
# the index without the run time (its last column)
strip() { sed 's/,[^,]*$//' "$1"; }
rows() { grep -c '^m0' "$1"; }

# 1. the local engine
out=$("$RC" family "$TMP/fam.ini" --out "$TMP/local" -j 2 2>&1)
[ $? -eq 0 ] && ok "local: exit 0" || notok "local: exit 0" "$out"
I=$TMP/local/index.csv
head -1 "$I" | grep -q '^member,F,zeta,status,points,LP,LP at,PD,PD at,TR,TR at,BP,MX,peak max(x),at max(x),comfort,reason,seconds$' &&
    ok "index header" || notok "index header" "$(head -1 "$I")"
[ "$(rows "$I")" = 6 ] && ok "index: 6 members" || notok "index: 6 members" "$(cat "$I")"
[ "$(grep -c ',ok,' "$I")" = 6 ] && ok "every member ok" || notok "every member ok" "$(cat "$I")"
# the grid in the file's order, the last name fastest; 0.04:0.03:0.1 is 0.04, 0.07, 0.1
[ "$(cut -d, -f1-3 "$I" | tr '\n' ' ')" = "member,F,zeta m0001,0.1,0.04 m0002,0.1,0.07 m0003,0.1,0.1 m0004,0.3,0.04 m0005,0.3,0.07 m0006,0.3,0.1 " ] &&
    ok "members: the grid" || notok "members: the grid" "$(cut -d, -f1-3 "$I")"
# the numbers are the run command's: member 4's branch is `ridecont run` at F = 0.3, zeta = 0.04
"$RC" run "$MODEL" --out "$TMP/single" --name one --set F=0.3 --set zeta=0.04 --quiet >/dev/null 2>&1
[ "$(grep -v '^#' "$TMP/single/b.one")" = "$(grep -v '^#' "$TMP/local/m0004/b.run")" ] && ok "member = ridecont run" ||
    notok "member = ridecont run" "b-files differ"
lp=$(awk '!/^#/ && $3 == "LP" { printf "%s%.6g", n++ ? ";" : "", $5 }' "$TMP/single/b.one")
grep -q "^m0004,0.3,0.04,ok,[0-9]*,2,$lp," "$I" && ok "index: the folds of member 4 ($lp)" ||
    notok "index: the folds of member 4" "$(grep m0004 "$I"), expected $lp"
peak=$(awk '/^# *BR/ { for (i = 1; i <= NF; i++) if ($i == "max(x)") c = i - 1; next }
    /^#/ || !NF { next } $(NF - 1) == 1 && $c > m { m = $c } END { printf "%.8g", m }' "$TMP/single/b.one")
grep -q "^m0004,.*,$peak," "$I" && ok "index: the stable peak of max(x) ($peak)" ||
    notok "index: the stable peak" "$(grep m0004 "$I"), expected $peak"
for f in family-peak.png family-map.png family-peak.gp; do
    [ -s "$TMP/local/$f" ] && ok "plot $f" || notok "plot $f" "missing"
done
# the map's cells tile the grid: halfway to the neighbouring values, mirrored at the ends
grep -q '^0.1 0.04 0 0.2 0.025 0.055 ' "$TMP/local/family-map.gp" && grep -q 'boxxyerror' "$TMP/local/family-map.gp" &&
    ok "map: cells of the grid" || notok "map: cells of the grid" "$(grep '^0.1 ' "$TMP/local/family-map.gp")"
echo "$out" | grep -q "family: m0006 done: .* 0 failed" && ok "progress lines" || notok "progress lines" "$out"

# 2. restartable: a second run runs nothing and keeps every result
sum=$(cat "$TMP"/local/m*/result.csv | cksum)
out=$("$RC" family "$TMP/fam.ini" --out "$TMP/local" 2>&1)
echo "$out" | grep -q "6 members, 0 to run" && [ "$(cat "$TMP"/local/m*/result.csv | cksum)" = "$sum" ] &&
    ok "restart: nothing to run" || notok "restart: nothing to run" "$out"
rm -r "$TMP/local/m0002"
out=$("$RC" family "$TMP/fam.ini" --out "$TMP/local" 2>&1)
echo "$out" | grep -q "6 members, 1 to run" && [ "$(rows "$I")" = 6 ] && [ -f "$TMP/local/m0002/result.csv" ] &&
    ok "restart: the missing member alone" || notok "restart: the missing member alone" "$out"

# 3. the MPI engine is a module the command loads under mpirun only: the command is not linked
# with libmpi, and a missing, broken or foreign module is an error naming it
readelf -d "$RC" | grep -q 'NEEDED.*libmpi' && notok "mpi: command not linked with libmpi" \
    "$(readelf -d "$RC" | grep NEEDED | grep -i mpi)" || ok "mpi: command not linked with libmpi"
expect_exit "mpi: missing module" 1 "module family_mpi.so is in none of $TMP/none " \
    env OMPI_COMM_WORLD_SIZE=1 RIDECONT_MODULE_DIR="$TMP/none" "$RC" family "$TMP/fam.ini" --out "$TMP/nomod"
mkdir -p "$TMP/junk" "$TMP/foreign"
echo "not a shared object" > "$TMP/junk/family_mpi.so"
expect_exit "mpi: a module that does not load" 1 "cannot load the MPI module: $TMP/junk/family_mpi.so" \
    env OMPI_COMM_WORLD_SIZE=1 RIDECONT_MODULE_DIR="$TMP/junk" "$RC" family "$TMP/fam.ini" --out "$TMP/nomod"
echo 'const char rc_family_mpi_version[] = "0.0.1"; int rc_family_mpi_run(void *f) { return f != 0; }' > "$TMP/foreign.c"
if ${CC:-cc} -shared -fPIC -o "$TMP/foreign/family_mpi.so" "$TMP/foreign.c" 2>"$TMP/foreign.log"; then
    expect_exit "mpi: a module of another version" 1 "not the MPI module of ridecont .* (its version 0.0.1)" \
        env OMPI_COMM_WORLD_SIZE=1 RIDECONT_MODULE_DIR="$TMP/foreign" "$RC" family "$TMP/fam.ini" --out "$TMP/nomod"
else
    notok "mpi: a module of another version" "$(cat "$TMP/foreign.log")"
fi
[ ! -e "$TMP/nomod/index.csv" ] && ok "mpi: no module, no index" || notok "mpi: no module, no index" "written"

# 4. MPI, two ranks: the same index; the progress lines on the terminal, not in the logs
# (under make sanitize: OpenMPI's dlopened components keep memory until exit, in stacks that
# LeakSanitizer cannot name, so leak detection is off for the MPI runs only)
MPIRUN="env ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0 mpirun --oversubscribe"
[ "$(id -u)" -eq 0 ] && MPIRUN="$MPIRUN --allow-run-as-root"
if ! command -v mpirun >/dev/null 2>&1; then
    notok "mpirun" "not installed (make deps)"
else
    out=$($MPIRUN -np 2 "$RC" family "$TMP/fam.ini" --out "$TMP/mpi" 2>&1)
    [ $? -eq 0 ] && ok "mpi: exit 0" || notok "mpi: exit 0" "$out"
    [ "$(strip "$TMP/mpi/index.csv")" = "$(strip "$I")" ] && ok "mpi: index identical to the local one" ||
        notok "mpi: index identical" "$(diff "$TMP/mpi/index.csv" "$I")"
    echo "$out" | grep -q "2 MPI ranks" && ok "mpi: two ranks" || notok "mpi: two ranks" "$out"
    [ "$(echo "$out" | grep -c '^family: m000[1-6] done, rank [01]:')" = 6 ] && ok "mpi: a progress line per member" ||
        notok "mpi: a progress line per member" "$out"
    grep -l "^family:" "$TMP"/mpi/m*/log >/dev/null 2>&1 && notok "mpi: logs" "progress lines in a member's log" ||
        ok "mpi: no progress line in a member's log"

    # 5. a rank killed mid-family, then a restart that completes only the missing members
    sed 's/^zeta = .*/zeta = 0.04:0.01:0.1/' "$TMP/fam.ini" > "$TMP/big.ini" # 14 members
    $MPIRUN -np 2 "$RC" family "$TMP/big.ini" --out "$TMP/kill" --quiet >"$TMP/kill.out" 2>&1 &
    mp=$!
    n=0
    while [ "$(ls "$TMP"/kill/m*/result.csv 2>/dev/null | wc -l)" -lt 3 ] && [ $n -lt 600 ]; do
        sleep 0.05
        n=$((n + 1))
    done
    victim=$(pgrep -P "$mp" | head -1)
    [ -n "$victim" ] && kill -9 "$victim"
    wait "$mp"
    rc=$?
    before=$(ls "$TMP"/kill/m*/result.csv 2>/dev/null | wc -l)
    if [ "$rc" -ne 0 ] && [ "$before" -lt 14 ]; then
        ok "kill: mpirun failed with $before of 14 members finished"
    else
        notok "kill: a killed rank stops the family" "exit $rc, $before finished: $(cat "$TMP/kill.out")"
    fi
    sums=$(for f in "$TMP"/kill/m*/result.csv; do echo "$f $(cksum < "$f")"; done)
    out=$($MPIRUN -np 2 "$RC" family "$TMP/big.ini" --out "$TMP/kill" 2>&1)
    [ $? -eq 0 ] && echo "$out" | grep -q "14 members, $((14 - before)) to run" &&
        ok "kill: the restart runs the $((14 - before)) missing members" || notok "kill: restart" "$out"
    echo "$sums" | while read -r f s; do
        [ "$(cksum < "$f")" = "$s" ] || echo "$f"
    done | grep -q . && notok "kill: finished members untouched" "rewritten" ||
        ok "kill: finished members untouched"
    "$RC" family "$TMP/big.ini" --out "$TMP/kill-local" --quiet >/dev/null 2>&1
    [ "$(strip "$TMP/kill/index.csv")" = "$(strip "$TMP/kill-local/index.csv")" ] &&
        ok "kill: the completed index equals the local engine's" ||
        notok "kill: index" "$(diff "$TMP/kill/index.csv" "$TMP/kill-local/index.csv")"
fi

# 6. Slurm: the job-array script over the pending members; tasks run here by hand; --collect
out=$("$RC" family "$TMP/fam.ini" --out "$TMP/slurm" --slurm 2>&1)
S=$TMP/slurm/family.sbatch
[ $? -eq 0 ] && [ -f "$S" ] && ok "slurm: script written" || notok "slurm: script written" "$out"
grep -q '^#SBATCH --array=1-6$' "$S" && ok "slurm: array 1-6" || notok "slurm: array" "$(cat "$S")"
grep -q "^exec '$(cd "$(dirname "$RC")" && pwd -P)/ridecont' family '$TMP/fam.ini' --out '$TMP/slurm' --member \"\$SLURM_ARRAY_TASK_ID\"$" "$S" &&
    ok "slurm: the task command" || notok "slurm: the task command" "$(grep exec "$S")"
for k in 2 5; do SLURM_ARRAY_TASK_ID=$k "$RC" family "$TMP/fam.ini" --out "$TMP/slurm" --member $k; done
"$RC" family "$TMP/fam.ini" --out "$TMP/slurm" --slurm >/dev/null 2>&1
grep -q '^#SBATCH --array=1,3-4,6$' "$S" && ok "slurm: a second script covers the pending members" ||
    notok "slurm: pending members" "$(grep array "$S")"
out=$("$RC" family "$TMP/fam.ini" --out "$TMP/slurm" --collect 2>&1)
[ $? -eq 1 ] && grep -q '^m0001,0.1,0.04,pending' "$TMP/slurm/index.csv" && echo "$out" | grep -q "2 done, 0 failed, 4 pending" &&
    ok "collect: pending members listed, exit 1" || notok "collect: pending" "$out"
for k in 1 3 4 6; do "$RC" family "$TMP/fam.ini" --out "$TMP/slurm" --member $k; done
"$RC" family "$TMP/fam.ini" --out "$TMP/slurm" --collect >/dev/null 2>&1 &&
    [ "$(strip "$TMP/slurm/index.csv")" = "$(strip "$I")" ] && ok "collect: index identical to the local one" ||
    notok "collect: index identical" "$(diff "$TMP/slurm/index.csv" "$I")"

# 7. a failed member is recorded with its reason and does not stop the others
cat > "$TMP/bad.ini" <<EOF
[family]
model = $MODEL
combine = list
F = 0.1, 0.3
NTST = 40, 0
EOF
out=$("$RC" family "$TMP/bad.ini" --out "$TMP/bad" 2>&1)
[ $? -eq 1 ] && ok "failed member: exit 1" || notok "failed member: exit 1" "$out"
grep -q '^m0001,0.1,40,ok,' "$TMP/bad/index.csv" && grep -q '^m0002,0.3,0,failed,0,.*NTST.*,0\.[0-9]*$' "$TMP/bad/index.csv" &&
    ok "failed member: status and reason" || notok "failed member: status and reason" "$(cat "$TMP/bad/index.csv")"
echo "$out" | grep -q "m0002 FAILED: .* 1 failed" && ok "failed member: progress" || notok "failed member: progress" "$out"

# 8. restarts: each member continues from its UZ label in F as well (a second branch)
cat > "$TMP/rs.ini" <<EOF
[family]
model = $MODEL
F = 0.1, 0.3
restart = UZ
restart_set = parameter=F STOP=0.05,0.6
EOF
"$RC" family "$TMP/rs.ini" --out "$TMP/rs" --quiet 2>&1
nb=$(awk '!/^#/ && NF { print $1 }' "$TMP/rs/m0002/b.run" | sort -u | tr '\n' ' ')
np=$(grep -v '^#' "$TMP/rs/m0002/b.run" | grep -c .)
[ "$nb" = "1 2 " ] && grep -q "^m0002,0.3,ok,$np," "$TMP/rs/index.csv" && ok "restart: a second branch per member" ||
    notok "restart: a second branch per member" "branches $nb; $(cat "$TMP/rs/index.csv")"

# 9. bad input: file:line, exit 2, nothing run
bad() { # NAME PATTERN [family] LINES...
    name=$1 pat=$2
    shift 2
    printf '[family]\nmodel = %s\n' "$MODEL" > "$TMP/e.ini"
    printf '%s\n' "$@" >> "$TMP/e.ini"
    expect_exit "bad: $name" 2 "$pat" "$RC" family "$TMP/e.ini" --out "$TMP/e"
}
bad "range" "e.ini:3: \[family\]: F = '0.1:0.2': expected FIRST:STEP:LAST" "F = 0.1:0.2"
bad "range numbers" "e.ini:3: .*three numbers" "F = 0.1:x:0.3"
bad "range step" "e.ini:3: .*the step does not lead" "F = 0.3:0.1:0.1"
bad "empty entry" "e.ini:3: .*an empty list entry" "F = 0.1,,0.3"
bad "list lengths" "e.ini:3: .*combine = list needs lists of one length" "combine = list" "F = 0.1, 0.2" "zeta = 0.1"
bad "combine" "e.ini:3: .*expected grid or list" "combine = all"
bad "restart type" "e.ini:3: .*expected a special-point type" "restart = XX"
bad "restart_set" "e.ini:4: .*expected NAME=VALUE" "restart = PD" "restart_set = parameter"
bad "restart_set alone" "e.ini:1: .*restart_set needs restart" "restart_set = a=1"
bad "unknown section" "e.ini:3: .*unknown" "[fam]"
bad "unknown name" "e.ini:4: \[family\]: 'zeta2' is neither a parameter of $MODEL nor a run key" "F = 0.1" "zeta2 = 0.1"
printf '[family]\nmodel = nonexistent.ini\nF = 1\n' > "$TMP/nm.ini"
expect_exit "bad: missing model file" 2 "nm.ini: \[family\] model: .*nonexistent.ini" "$RC" family "$TMP/nm.ini" --out "$TMP/e"
[ -e "$TMP/e" ] && notok "bad input: nothing written" "$TMP/e exists" || ok "bad input: nothing written"
printf '[run]\nNTST = 4\n' > "$TMP/nofam.ini"
expect_exit "bad: no [family]" 2 "nofam.ini: no \[family\] section" "$RC" family "$TMP/nofam.ini"
printf '[family]\nF = 1\n' > "$TMP/nomodel.ini"
expect_exit "bad: no model" 2 "nomodel.ini:1: \[family\]: missing key 'model'" "$RC" family "$TMP/nomodel.ini"
expect_exit "bad: -j" 2 "-j 0: expected a number" "$RC" family "$TMP/fam.ini" -j 0
expect_exit "bad: --member" 2 "the family has 6 members" "$RC" family "$TMP/fam.ini" --out "$TMP/local" --member 7
expect_exit "bad: option" 2 "unknown option '--bogus'" "$RC" family "$TMP/fam.ini" --bogus
expect_exit "bad: two modes" 2 "exclude each other" "$RC" family "$TMP/fam.ini" --slurm --collect
finish
