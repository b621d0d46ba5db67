#!/usr/bin/env bash
# Builds fmusim, the Reference-FMUs' simulator (tag v0.0.39: fmusim left master later), from its
# C sources into target/fmusim/fmusim, against Debian's libxml2, minizip, zlib and SUNDIALS
# (CVODE 6.4, whose SUNContext_Create takes a NULL communicator where 7.x takes SUN_COMM_NULL;
# the only difference fmusim meets). The sources come from the git directory of a clone of
# modelica/Reference-FMUs that REFERENCE_FMUS_GIT names (git clone
# https://github.com/modelica/Reference-FMUs, then REFERENCE_FMUS_GIT=Reference-FMUs/.git; a
# bare clone's directory serves too); there is no default. Installs the libraries with apt-get
# once (as root). Exits 2, saying why, where the sources are missing.
set -euo pipefail
cd "$(dirname "$0")/.."
TAG=v0.0.39
GIT="${REFERENCE_FMUS_GIT:-}"
if [ -z "$GIT" ]; then
    echo "fmusim.sh: REFERENCE_FMUS_GIT is not set: clone https://github.com/modelica/Reference-FMUs and set it to the clone's .git directory (tag $TAG is needed)" >&2
    exit 2
fi
OUT=target/fmusim
PACKAGES="libxml2-dev libminizip-dev zlib1g-dev libsundials-dev"
if [ -x "$OUT/fmusim" ] && [ "$(cat "$OUT/source" 2>/dev/null)" = "$GIT $TAG" ]; then
    exit 0
fi
if ! git --git-dir="$GIT" rev-parse --verify -q "$TAG^{commit}" >/dev/null 2>&1; then
    echo "fmusim.sh: no git directory of modelica/Reference-FMUs with tag $TAG at $GIT; set REFERENCE_FMUS_GIT to one (e.g. a clone of https://github.com/modelica/Reference-FMUs)" >&2
    exit 2
fi
present() {
    [ -f /usr/include/libxml2/libxml/parser.h ] && [ -f /usr/include/minizip/unzip.h ] &&
        [ -f /usr/include/cvode/cvode.h ] && [ -f /usr/include/zlib.h ]
}
if ! present && [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
    echo "fmusim.sh: installing $PACKAGES (once)"
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $PACKAGES >/dev/null 2>&1 || {
        apt-get update -qq >/dev/null 2>&1
        DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $PACKAGES >/dev/null 2>&1
    }
fi
present || { echo "fmusim.sh: $PACKAGES are needed: sudo apt-get install -y $PACKAGES" >&2; exit 1; }
rm -rf "$OUT" && mkdir -p "$OUT/src"
# (git notes a missing large file of fmusim-gui, which is not archived, on stderr.)
git --git-dir="$GIT" archive "$TAG" fmusim include src 2>"$OUT/archive.log" | tar -x -C "$OUT/src"
# CVODE 7 passes SUN_COMM_NULL, CVODE 6 (Debian's) a NULL pointer.
comm=""
grep -q "SUN_COMM_NULL" /usr/include/sundials/*.h 2>/dev/null || comm="-DSUN_COMM_NULL=NULL"
(cd "$OUT/src/fmusim" && gcc -O2 -w -o ../../fmusim "-DFMUSIM_VERSION=\"$TAG\"" $comm \
    -I. -I../include -I/usr/include/libxml2 -I/usr/include/minizip \
    ../src/FMI.c ../src/FMI1.c ../src/FMI2.c ../src/FMI3.c \
    ../src/structured_variable_name.yy.c ../src/structured_variable_name.tab.c \
    csv.c FMIUtil.c FMIEuler.c FMICVode.c FMIModelDescription.c FMIRecorder.c FMIZip.c \
    FMISimulation.c FMIStaticInput.c FMI1CSSimulation.c FMI1MESimulation.c FMI2CSSimulation.c \
    FMI2MESimulation.c FMI3CSSimulation.c FMI3MESimulation.c FMIBuildDescription.c fmusim.c \
    miniunzip.c -lxml2 -lminizip -lz -lsundials_cvode -lsundials_nvecserial -lm -ldl)
echo "$GIT $TAG" > "$OUT/source"
echo "fmusim.sh: $OUT/fmusim ($TAG, from $GIT)"
