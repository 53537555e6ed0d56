#!/bin/sh
# The AUTO-07p peer regression suite: runs AUTO-07p's demos translated to ridecont and compares
# every special point with AUTO-07p's reference output (test/hyper.all) and, where one exists,
# with the exact value.
#
#   tests/peers/auto07p/run.sh [DEMO...]      (default: every demo directory)
#
# Each demo directory holds its C system, one .ini per AUTO run and two tables:
#   runs      NAME INI [FROM:POINT] [--set KEY=VALUE]...
#             run INI as NAME; FROM:POINT restarts from a special point of the earlier run FROM
#             (HB1 = its first HB row, UZ2 = its second UZ row, ...).
#   expected  RUN POINT COLUMN AUTO TOL_AUTO EXACT TOL_EXACT
#             the value of COLUMN (a b-file column name) at POINT of RUN, against AUTO-07p's
#             value and the exact one (`-`: none), each within its absolute tolerance;
#             COLUMN cvode:max(NAME) or cvode:min(NAME): the extreme of state NAME of the
#             orbit at POINT integrated over one period by $PEERS_ORBIT (orbit_max.c; without
#             it these checks are skipped);
#             RUN types TY...: the special points of RUN (EP excluded), in order.
#   xfail     RUN POINT COLUMN REASON...  checks known to fail, reported as XFAIL with the reason
# PEERS_OUT=DIR keeps the output files in DIR/DEMO (default: a temporary directory).
# RIDECONT_BIN=PATH runs that binary; without it, the tree's bin/ridecont, which must be
# newer than every file under src/ (else exit 2: results of another version).
# Each check prints `ok` or `not ok` (XFAIL/XPASS marked); then the XFAIL and XPASS counts and
# last "N passed, N failed". Exit 1 if any check failed (an XFAIL is not a failure, nor counted
# as passed; an XPASS is counted as passed and reported, so the list can be pruned).
set -u
HERE=$(cd "$(dirname "$0")" && pwd)
RC=${RIDECONT_BIN:-$HERE/../../../bin/ridecont}
# the tree's own binary (no RIDECONT_BIN) must be built from the tree's sources: one older
# than a source or header file gives another version's results (`make` first, or `make
# check-peers`); a binary named by RIDECONT_BIN is taken as it is (comparing builds)
TOP=$(cd "$HERE/../../.." && pwd)
if [ -z "${RIDECONT_BIN:-}" ] && [ -d "$TOP/src" ]; then
    if [ ! -x "$TOP/bin/ridecont" ]; then
        echo "run.sh: no $TOP/bin/ridecont: run make first" >&2
        exit 2
    fi
    newer=$(find "$TOP/src" -name '*.[ch]' -newer "$TOP/bin/ridecont" | head -1)
    if [ -n "$newer" ]; then
        echo "run.sh: $TOP/bin/ridecont is older than ${newer#"$TOP/"}: run make first" >&2
        exit 2
    fi
fi
TMP=$(mktemp -d "${TMPDIR:-/tmp}/ridecont-peers.XXXXXX")
trap 'rm -rf "$TMP"' EXIT
export OPENBLAS_NUM_THREADS=${OPENBLAS_NUM_THREADS:-1}
# a fresh compile cache: the systems include peer.h, which ridecont's cache key does not cover
export RIDECONT_CACHE="$TMP/cache"
npass=0 nfail=0 nxfail=0 nxpass=0 nskip=0

# xfail_reason DEMO RUN POINT COLUMN: the reason listed for this check, or nothing
xfail_reason() {
    [ -f "$HERE/$1/xfail" ] || return 0
    awk -v r="$2" -v p="$3" -v c="$4" '!/^#/ && $1 == r && $2 == p && $3 == c {
        $1 = $2 = $3 = ""; sub(/^ +/, ""); print; exit }' "$HERE/$1/xfail"
}

# report DEMO RUN POINT COLUMN PASSED MESSAGE
report() {
    why=$(xfail_reason "$1" "$2" "$3" "$4")
    if [ "$5" -eq 1 ] && [ -z "$why" ]; then
        echo "ok $1/$2 $3 $4: $6"; npass=$((npass + 1))
    elif [ "$5" -eq 1 ]; then
        echo "ok $1/$2 $3 $4: $6 # XPASS (listed as known failure: $why)"
        npass=$((npass + 1)) nxpass=$((nxpass + 1))
    elif [ -n "$why" ]; then
        echo "not ok $1/$2 $3 $4: $6 # XFAIL $why"; nxfail=$((nxfail + 1))
    else
        echo "not ok $1/$2 $3 $4: $6"; nfail=$((nfail + 1))
    fi
}

# special B-FILE: the TY column of the rows that are special points (EP and ordinary excluded)
special() {
    awk '!/^#/ && NF > 3 && $3 != "--" && $3 != "EP" { printf "%s%s", s, $3; s = " " }' "$1"
}

# value B-FILE POINT COLUMN: COLUMN at the n-th row of type TY (POINT = TYn), or nothing
value() {
    [ -f "$1" ] || return 0
    awk -v pt="$2" -v col="$3" '
        BEGIN { ty = pt; sub(/[0-9]+$/, "", ty); n = substr(pt, length(ty) + 1) + 0 }
        /^# *BR / { for (i = 2; i <= NF; i++) name[i - 1] = $i; nc = NF - 1; next }
        /^#/ || NF < 4 { next }
        $3 == ty && ++k == n { for (i = 1; i <= nc; i++) if (name[i] == col) print $i; exit }' "$1"
}

# label B-FILE POINT: the LAB column of POINT
label() { value "$1" "$2" LAB; }

# integrated DEMO RUN POINT cvode:max(NAME): the extreme of NAME along the integrated orbit
integrated() {
    what=${4#cvode:}
    ext=${what%%(*} state=${what#*(}
    state=${state%)}
    lab=$(label "$OUT/b.$2" "$3")
    ini=$(awk -v r="$2" '$1 == r { print $2 }' "$OUT/.runs")
    src=$(sed -n 's/^source *= *\([^ ;]*\).*/\1/p' "$HERE/$1/$ini")
    [ -n "$lab" ] && [ -n "$src" ] || return 0
    "$PEERS_ORBIT" "$HERE/$1/$src" "$OUT/s.$2" "$lab" |
        awk -v s="$state" -v e="$ext" '$1 == s { print (e == "max") ? $2 : $3 }'
}

# check_value DEMO RUN POINT COLUMN AUTO TOL_AUTO EXACT TOL_EXACT
check_value() {
    case $4 in
        cvode:*)
            if [ -z "${PEERS_ORBIT:-}" ]; then
                nskip=$((nskip + 1))
                return
            fi
            got=$(integrated "$@") ;;
        *) got=$(value "$OUT/b.$2" "$3" "$4") ;;
    esac
    if [ -z "$got" ]; then
        report "$1" "$2" "$3" "$4" 0 "no $3 point (or no column $4) in b.$2"
        return
    fi
    msg=$(awk -v v="$got" -v a="$5" -v ta="$6" -v e="$7" -v te="$8" 'BEGIN {
        ok = 1; m = sprintf("%.10g", v)
        if (a != "-") { da = v - a; if (da < 0) da = -da; ok = da <= ta + 0
            m = m sprintf("; AUTO %s (|d| %.2g <= %s)", a, da, ta) }
        if (e != "-") { de = v - e; if (de < 0) de = -de; ok = ok && de <= te + 0
            m = m sprintf("; exact %s (|d| %.2g <= %s)", e, de, te) }
        print ok " " m }')
    report "$1" "$2" "$3" "$4" "${msg%% *}" "${msg#* }"
}

# run_demo DEMO
run_demo() {
    D=$HERE/$1
    OUT=${PEERS_OUT:-$TMP}/$1
    mkdir -p "$OUT"
    : > "$OUT/.runs"
    while read -r name ini rest; do
        case $name in '' | '#'*) continue ;; esac
        echo "$name $ini" >> "$OUT/.runs"
        set -- "$RC" run "$D/$ini" --out "$OUT" --name "$name" --quiet --force
        case $rest in
            *:*)
                from=${rest%%:*} rest=${rest#*:}
                pt=${rest%% *}
                case $rest in *' '*) rest=${rest#* } ;; *) rest= ;; esac
                lab=$(label "$OUT/b.$from" "$pt")
                if [ -z "$lab" ]; then
                    report "$demo" "$name" start run 0 "no $pt point in run $from to restart from"
                    continue
                fi
                set -- "$@" --from "$OUT/s.$from" --restart "$lab" ;;
        esac
        # shellcheck disable=SC2086 # rest is a list of --set options without blanks
        if log=$("$@" $rest 2>&1); then
            report "$demo" "$name" run status 1 "ridecont run $ini $rest"
        else
            report "$demo" "$name" run status 0 "ridecont run $ini $rest: $(echo "$log" | tail -1)"
        fi
    done < "$D/runs"
    while read -r run pt col rest; do
        case $run in '' | '#'*) continue ;; esac
        if [ "$pt" = types ]; then
            want="$col $rest"; want=${want% }
            [ -f "$OUT/b.$run" ] && got=$(special "$OUT/b.$run") || got="(no b-file)"
            [ "$got" = "$want" ]
            report "$demo" "$run" types special $((1 - $?)) "found '$got', AUTO '$want'"
        else
            # shellcheck disable=SC2086 # AUTO TOL_AUTO EXACT TOL_EXACT
            check_value "$demo" "$run" "$pt" "$col" $rest
        fi
    done < "$D/expected"
}

if [ $# -eq 0 ]; then
    set -- $(cd "$HERE" && ls -d */ | tr -d /)
fi
for demo in "$@"; do
    if [ ! -f "$HERE/$demo/runs" ]; then
        echo "run.sh: no demo $demo in $HERE" >&2
        exit 2
    fi
    run_demo "$demo"
done
[ "$nskip" -eq 0 ] || echo "$nskip checks by time integration skipped (PEERS_ORBIT not set)"
echo "$nxfail xfail (known failures), $nxpass xpass (listed as known failures but passing)"
echo "$npass passed, $nfail failed"
[ "$nfail" -eq 0 ]
