#!/bin/sh
# The AUTO-07p peer suite refuses the tree's own binary when a source or header file is newer
# than it (such a binary gives another version's results: a tree merged after its last build
# showed PD6/PD7 of tor/bp missing), and takes a binary named by RIDECONT_BIN as it is.
. "$(dirname "$0")/lib.sh"
T=$TMP/tree
mkdir -p "$T/src/cont" "$T/bin" "$T/tests/peers/auto07p"
cp tests/peers/auto07p/run.sh "$T/tests/peers/auto07p/"
printf 'int x;\n' > "$T/src/cont/step.c"
printf '#!/bin/sh\nexit 0\n' > "$T/bin/ridecont"
chmod +x "$T/bin/ridecont"
touch -d '2001-01-01 00:00' "$T/bin/ridecont"
touch -d '2001-01-02 00:00' "$T/src/cont/step.c"
expect_exit "peers: a binary older than src/cont/step.c is refused" 2 \
    "bin/ridecont is older than src/cont/step.c: run make first" \
    env -u RIDECONT_BIN sh "$T/tests/peers/auto07p/run.sh" nosuch
expect_exit "peers: RIDECONT_BIN is taken as it is" 2 "no demo nosuch" \
    env RIDECONT_BIN="$T/bin/ridecont" sh "$T/tests/peers/auto07p/run.sh" nosuch
touch -d '2001-01-03 00:00' "$T/bin/ridecont"
expect_exit "peers: a binary newer than the sources is run" 2 "no demo nosuch" \
    env -u RIDECONT_BIN sh "$T/tests/peers/auto07p/run.sh" nosuch
rm "$T/bin/ridecont"
expect_exit "peers: no binary is an error" 2 "bin/ridecont: run make first" \
    env -u RIDECONT_BIN sh "$T/tests/peers/auto07p/run.sh" nosuch
finish
