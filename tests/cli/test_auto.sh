#!/bin/sh
# ridecont export --auto: the Duffing demo's run in AUTO-07p's b/s/d format, loaded by AUTO-07p's
# own Python readers (Debian's auto-07p package: parseB, parseS, parseD) that must see the same
# points, labels, types, stability, parameters, periods and orbits as ridecont's files; then
# `run --from` an exported AUTO s-file continues exactly as from ridecont's own s-file; errors.
. "$(dirname "$0")/lib.sh"
AUTOPY=${RIDECONT_AUTO_PYTHON:-/usr/lib/auto-07p/python}
"$RC" run demos/duffing/duffing.ini --out "$TMP" --name duf --quiet >/dev/null 2>&1 && ok "duffing run" || { notok "duffing run" "failed"; finish; }
expect_exit "export" 0 "AUTO-07p format" "$RC" export --auto "$TMP/b.duf"
for k in b s d; do [ -s "$TMP/auto/$k.duf" ] && ok "auto/$k.duf" || notok "auto/$k.duf" "missing"; done
if PYTHONPATH=$AUTOPY python3 -c 'import auto.parseB, auto.parseS, auto.parseD' 2>/dev/null; then
    out=$(cd "$TMP" && PYTHONPATH=$AUTOPY python3 - <<'PY' 2>&1
import auto.parseB as pb, auto.parseS as ps, auto.parseD as pd
def rows(path):
    names, out = None, []
    for l in open(path):
        if l.startswith('#   BR'): names = l[1:].split()
        elif l.strip() and not l.startswith('#'): out.append(dict(zip(names, l.split())))
    return out
rc = rows('b.duf')
b = pb.parseB('auto/b.duf')
pts = [b[i] for i in range(len(b))]
assert len(pts) == len(rc), (len(pts), len(rc))
# stability: AUTO's list of segment ends, negative for a stable segment
stable, start = [], 0
for e in b.branches[0].stability():
    stable += [e < 0] * (abs(e) - start)
    start = abs(e)
assert len(b.branches) == 1 and len(stable) == len(rc), (len(b.branches), len(stable))
for p, r, sb in zip(pts, rc, stable):
    assert abs(p['omega'] - float(r['omega'])) <= 1e-9 * abs(float(r['omega'])), (p['omega'], r['omega'])
    assert abs(p['L2-NORM'] - float(r['L2'])) <= 1e-9 * abs(float(r['L2']))
    assert sb == (r['STAB'] == '1'), (r['PT'], r['STAB'])
labs = [(int(r['LAB']), r['TY']) for r in rc if r['LAB'] != '0']
assert b.getLabels() == [l for l, t in labs], (b.getLabels(), labs)
for l, t in labs:
    assert b.getLabel(l)['TY name'] == t, (l, b.getLabel(l)['TY name'], t)
s = ps.parseS('auto/s.duf')
assert s.getLabels() == [l for l, t in labs]
# the s-file rows of ridecont: block per label, rows tau x v x(output)
blocks, cur = {}, None
for l in open('s.duf'):
    if l.startswith('#@ label='): cur = int(l.split()[1].split('=')[1]); blocks[cur] = {'rows': []}
    elif l.startswith('#@ par'): blocks[cur]['par'] = dict(w.split('=') for w in l.split()[2:])
    elif l.strip() and not l.startswith('#'): blocks[cur]['rows'].append([float(x) for x in l.split()])
for l, t in labs:
    x, blk = s(l), blocks[l]
    assert x['NTST'] == 40 and x['NCOL'] == 4 and len(x) == 161, (x['NTST'], len(x))
    # PAR(1..4) = zeta gamma F omega (the system's order), PAR(11) = the period 2 pi / omega
    for k, nm in enumerate(['zeta', 'gamma', 'F', 'omega']):
        assert abs(x.PAR[k] - float(blk['par'][nm])) <= 1e-9 * abs(float(blk['par'][nm]))
    T = x.PAR[10]
    assert abs(T - 2 * 3.141592653589793 / x.PAR[3]) <= 1e-9 * T, T
    for i in (0, 57, 160):
        r = blk['rows'][i]
        assert abs(x.indepvararray[i] - r[0]) <= 1e-10
        assert abs(x.coordarray[0][i] - r[1]) <= 1e-9 * max(1, abs(r[1]))
        assert abs(x.coordarray[1][i] - r[2]) <= 1e-9 * max(1, abs(r[2]))
    assert list(x['Active ICP']) == [4], x['Active ICP']
d = pd.parseD('auto/d.duf')
assert len([e for e in d if e['Point number']]) == len(rc)
assert len(d[0]['Multipliers']) == 2
print('points %d labels %d' % (len(rc), len(labs)))
PY
)
    case $out in points*) ok "AUTO-07p's parseB/parseS/parseD read the export ($out)";; *) notok "AUTO-07p's readers" "$out";; esac
else
    echo "ok # SKIP AUTO-07p's Python readers: python3 cannot import auto.parseB from $AUTOPY (apt-get install auto-07p)"
fi
# a restart from the exported AUTO s-file continues as from ridecont's own s-file
lab=$(awk '!/^#/ && $3 == "UZ" { print $4; exit }' "$TMP/b.duf")
"$RC" run demos/duffing/duffing.ini --out "$TMP" --name ra --from "$TMP/auto/s.duf" --restart "$lab" --set NMX=4 --quiet >/dev/null 2>&1
"$RC" run demos/duffing/duffing.ini --out "$TMP" --name rr --from "$TMP/s.duf" --restart "$lab" --set NMX=4 --quiet >/dev/null 2>&1
# the first point is the stored one (AUTO-07p's file has ten digits: equal to 1e-9); the rest
# are the same points, to 1e-12 relative in every column: the corrector removes the ten-digit
# start's difference, and what is left is rounding, which can turn a 14th printed digit
grep -v '^#' "$TMP/b.ra" | awk 'NR > 1 { $NF = ""; print }' > "$TMP/ra.rows"
grep -v '^#' "$TMP/b.rr" | awk 'NR > 1 { $NF = ""; print }' > "$TMP/rr.rows"
d=$(paste -d' ' "$TMP/ra.rows" "$TMP/rr.rows" | awk '{ h = NF / 2; if (NF % 2 || h < 5) bad = 1
    for (i = 1; i <= h; i++) { if ($i ~ /^[A-Z-]+$/) { if ($i != $(i + h)) bad = 1; continue }
        e = $i - $(i + h); e = e < 0 ? -e : e; a = $i < 0 ? -$i : $i; e /= (a > 1 ? a : 1)
        if (e > m) m = e } }
    END { if (bad || !NR) print "differ"; else printf "%.3g", m }')
[ -s "$TMP/ra.rows" ] && [ "$(wc -l < "$TMP/ra.rows")" -eq "$(wc -l < "$TMP/rr.rows")" ] &&
    awk -v d="$d" 'BEGIN { exit !(d + 0 == d && d < 1e-12) }' && ok "restart from the AUTO s-file = from ridecont's ($d)" ||
    notok "restart from the AUTO s-file" "$d: $(head -2 "$TMP/ra.rows") / $(head -2 "$TMP/rr.rows")"
d=$(paste "$TMP/b.ra" "$TMP/b.rr" | awk '!/^#/ { n = NF / 2; m = 0; for (i = 5; i < n; i++) { x = $i - $(i + n); if (x < 0) x = -x; s = $(i + n) < 0 ? -$(i + n) : $(i + n); if (x > m * (1 + s)) m = x / (1 + s) } print m; exit }')
awk -v d="$d" 'BEGIN { exit !(d != "" && d < 1e-9) }' && ok "first point equal to 1e-9 ($d)" || notok "first point" "largest difference $d"
# errors
expect_exit "export existing" 2 "exists and replacing it was not asked for (--force replaces it)" "$RC" export --auto "$TMP/b.duf"
expect_exit "export --force" 0 "" "$RC" export --auto "$TMP/b.duf" --force --quiet
expect_exit "export needs --auto" 2 "usage" "$RC" export "$TMP/b.duf"
expect_exit "export of a non-b file" 2 "not a branch file name" "$RC" export --auto "$TMP/s.duf" --out "$TMP/x"
expect_exit "export onto itself" 2 "its own input" "$RC" export --auto "$TMP/b.duf" --out "$TMP" --force
expect_exit "restart: no such AUTO label" 2 "no label 99" "$RC" run demos/duffing/duffing.ini --out "$TMP" --name e1 --from "$TMP/auto/s.duf" --restart 99
head -30 "$TMP/auto/s.duf" > "$TMP/cut.s"
expect_exit "restart: truncated AUTO s-file" 2 "cut.s:30: the block ends early" "$RC" run demos/duffing/duffing.ini --out "$TMP" --name e2 --from "$TMP/cut.s" --restart 1
expect_exit "restart: AUTO orbit of another system" 2 "has 2 states; the system has" "$RC" run constants/bus-quarter.ini --out "$TMP" --name e3 --from "$TMP/auto/s.duf" --restart 1
finish
