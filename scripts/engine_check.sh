#!/usr/bin/env bash
# Engine check: build LAMMPS from source with Open MPI (PLUGIN + GRANULAR and the two packages
# the decks use), build tropdem against it with find_package(LAMMPS), and run the plugin tests
# with that lmp under Open MPI's mpirun on 1 and 2 ranks.
#
#   make engine-check LAMMPS_SRC=<LAMMPS source tree, or a Debian lammps_*.orig.tar.*>
#   make engine-check LAMMPS_DEB=20250204+dfsg.1-2    (that Debian source package, fetched
#                                                     with apt-get source)
#
# Needs Debian's libopenmpi-dev (mpi.h) and openmpi-bin, cmake, g++ (each installed with
# apt-get if missing), and the project's .venv (for pytest and the post-processor).
#
# LAMMPS is built once per machine into a cache outside the clone, ENGINE_CACHE (default
# /var/cache/tropdem/engine, or ~/.cache/tropdem/engine where that is not writable):
#   src/                    fetched tarballs and unpacked source trees
#   <version>-<hash>/       one build: prefix/ (the installed LAMMPS; its lmp finds its
#                           liblammps.so by rpath), lammps-build.log, COMPLETE (written last;
#                           a folder without it is deleted and built again)
# <hash> is made of the CMake options, the source, Open MPI's and the compiler's versions.
# The tropdem build, the test logs and RESULT.txt land in build/engine/<version>/ of the clone.
#
# Environment: ENGINE_JOBS (default 2), ENGINE_NICE (default 10), ENGINE_PYTEST (pytest
# selection, default: tests, the quick suite: -m "not slow"; e.g. tests/plugin for the plugin's
# tests alone), ENGINE_RANKS (ranks of the deck runs, default "1 2"), ENGINE_API_ONLY=1 (only
# compile the plugin's sources against the source tree's headers: which API an older LAMMPS
# lacks), ENGINE_DEB_SUITES (Debian suites searched for LAMMPS_DEB's source when apt has no
# deb-src for it, default "trixie sid"), ENGINE_README=0 (leave the result block of docs/engines.md, or README.md, alone).
set -euo pipefail
for a in "$@"; do case "$a" in *=*) export "${a?}" ;; *) echo "usage: $0 [LAMMPS_SRC=...|LAMMPS_DEB=...]" >&2; exit 2 ;; esac; done
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
cd "$ROOT"
JOBS="${ENGINE_JOBS:-2}"
NICE="nice -n ${ENGINE_NICE:-10}"
RANKS="${ENGINE_RANKS:-1 2}"
T0=$(date +%s)
say() { printf '== engine-check: %s\n' "$*"; }
die() { printf 'ERROR: engine-check: %s\n' "$*" >&2; exit 1; }

# --- what the build needs, from Debian: checked by what is used (Open MPI's mpi.h, not a
# binary that another package, e.g. liggghts -> openmpi-bin + libopenmpi3, may have brought) ---
installed() { [ "$(dpkg-query -W -f='${Status}' "$1" 2>/dev/null)" = "install ok installed" ]; }
MPICXX=/usr/bin/mpicxx.openmpi
MPIRUN=/usr/bin/mpirun.openmpi
MPI_H=/usr/lib/x86_64-linux-gnu/openmpi/include/mpi.h
need=()
{ installed libopenmpi-dev && [ -x "$MPICXX" ] && [ -f "$MPI_H" ]; } || need+=(libopenmpi-dev)
{ installed openmpi-bin && [ -x "$MPIRUN" ]; } || need+=(openmpi-bin)
command -v cmake >/dev/null || need+=(cmake)
command -v g++ >/dev/null || need+=(g++)
command -v xz >/dev/null || need+=(xz-utils)
if [ ${#need[@]} -gt 0 ]; then
  say "installing ${need[*]}"
  apt-get update -q && DEBIAN_FRONTEND=noninteractive apt-get install -y -q "${need[@]}" \
    || die "apt-get install ${need[*]} failed"
fi
MPI_INC=$($MPICXX --showme:incdirs 2>/dev/null | tr ' ' '\n' | sed -n 1p)
[ -f "${MPI_INC:-/nonexistent}/mpi.h" ] || die "Open MPI's wrapper $MPICXX names include folder '$MPI_INC' without mpi.h (dpkg -L libopenmpi-dev | grep mpi.h)"

# --- the cache outside the clone ----------------------------------------------------------
CACHE="${ENGINE_CACHE:-/var/cache/tropdem/engine}"
if ! mkdir -p "$CACHE" 2>/dev/null || [ ! -w "$CACHE" ]; then
  [ -z "${ENGINE_CACHE:-}" ] || die "ENGINE_CACHE=$CACHE is not writable"
  CACHE="${XDG_CACHE_HOME:-$HOME/.cache}/tropdem/engine"
  mkdir -p "$CACHE"
fi
mkdir -p "$CACHE/src"
# one LAMMPS build at a time per cache (a second check waits, then reuses the first one's)
exec 9>"$CACHE/.lock"
flock 9

# --- LAMMPS source ------------------------------------------------------------------------
# apt-get source with the machine's own sources; where they have no deb-src for the version,
# with a private list (under the cache, the machine's apt set-up untouched) of deb-src entries
# for ENGINE_DEB_SUITES on the machine's Debian mirror
fetch_deb() {  # $1 Debian version of lammps; the orig tarball lands in $CACHE/src
  local upstream="${1%-*}" dir="$CACHE/src" apt=("apt-get" "-q") list mirror codename
  (cd "$dir" && apt-get -q source --download-only "lammps=$1" >/dev/null 2>&1 || true)
  ls "$dir"/lammps_"$upstream".orig.tar.* >/dev/null 2>&1 && return 0
  codename=$(. /etc/os-release && echo "${VERSION_CODENAME:-}")
  mirror=$(apt-get indextargets --format '$(REPO_URI) $(RELEASE) $(CREATED_BY)' 2>/dev/null \
           | awk -v c="$codename" '$2 == c && $3 == "Packages" {print $1; exit}')
  [ -n "$mirror" ] || die "no deb-src for lammps=$1 and no Debian mirror for '$codename' in apt's sources"
  list="$CACHE/apt"
  mkdir -p "$list/lists/partial" "$list/cache/archives/partial"
  : > "$list/sources.list"
  for s in ${ENGINE_DEB_SUITES:-trixie sid}; do echo "deb-src $mirror $s main" >> "$list/sources.list"; done
  apt+=(-o "Dir::Etc::SourceList=$list/sources.list" -o "Dir::Etc::SourceParts=$list/none"
        -o "Dir::State::Lists=$list/lists" -o "Dir::Cache=$list/cache")
  say "apt has no deb-src for lammps=$1: fetching it from ${ENGINE_DEB_SUITES:-trixie sid} of $mirror (private list $list/sources.list)"
  "${apt[@]}" update >"$list/update.log" 2>&1 || { tail -5 "$list/update.log"; die "apt-get update of $list/sources.list failed"; }
  # only the upstream tarball is used; apt-get may fail on the other files of the package
  (cd "$dir" && "${apt[@]}" source --download-only "lammps=$1" >"$list/source.log" 2>&1 || true)
  ls "$dir"/lammps_"$upstream".orig.tar.* >/dev/null 2>&1 \
    || { tail -5 "$list/source.log"; die "apt-get source lammps=$1 brought no orig tarball (versions: $("${apt[@]}" -qq showsrc lammps 2>/dev/null | sed -n 's/^Version: //p' | tr '\n' ' '))"; }
}
SRC="${LAMMPS_SRC:-}"
if [ -z "$SRC" ]; then
  [ -n "${LAMMPS_DEB:-}" ] || die "give LAMMPS_SRC=<source tree or orig tarball> or LAMMPS_DEB=<Debian version>"
  upstream="${LAMMPS_DEB%-*}"    # Debian version without its revision
  ls "$CACHE"/src/lammps_"$upstream".orig.tar.* >/dev/null 2>&1 || fetch_deb "$LAMMPS_DEB"
  SRC=$(ls "$CACHE"/src/lammps_"$upstream".orig.tar.* | sed -n 1p)
fi
if [ -f "$SRC" ]; then
  dest="$CACHE/src/$(basename "$SRC" | sed 's/\.orig\.tar\..*//; s/\.tar\..*//')"
  if [ ! -f "$dest/.unpacked" ]; then   # written last: a cut unpacking is done again
    say "unpacking $SRC"
    rm -rf "$dest" "$dest.tmp"; mkdir -p "$dest.tmp"
    tar xf "$SRC" -C "$dest.tmp"
    # Debian's orig tarballs come with or without a top folder
    if [ -f "$dest.tmp/cmake/CMakeLists.txt" ]; then
      mv "$dest.tmp" "$dest"
    else
      top=$(find "$dest.tmp" -mindepth 2 -maxdepth 3 -path '*/cmake/CMakeLists.txt' | sed -n 1p)
      [ -n "$top" ] || die "$SRC holds no cmake/CMakeLists.txt (not a LAMMPS source)"
      mv "$(dirname "$(dirname "$top")")" "$dest"; rm -rf "$dest.tmp"
    fi
    touch "$dest/.unpacked"
  fi
  SRC="$dest"
fi
SRC="$(cd "$SRC" && pwd)"
[ -f "$SRC/cmake/CMakeLists.txt" ] || die "$SRC has no cmake/CMakeLists.txt (not a LAMMPS source tree)"
VERSION=$(sed -n 's/^#define LAMMPS_VERSION "\(.*\)"/\1/p' "$SRC/src/version.h" | tr -d ' ')
[ -n "$VERSION" ] || die "$SRC/src/version.h names no LAMMPS_VERSION"
OUT="$ROOT/build/engine/$VERSION"
mkdir -p "$OUT"
say "LAMMPS $VERSION from $SRC ($($MPICXX --showme:version 2>&1 | sed -n 1p))"

# --- API check only: compile the plugin's sources against this LAMMPS' src/ headers ---------
if [ "${ENGINE_API_ONLY:-0}" = 1 ]; then
  say "API check: plugin sources against $SRC/src (no LAMMPS build)"
  bad=0
  for f in pair_styles/src/*.cpp; do
    if ! $MPICXX -std=c++17 -DLAMMPS_SMALLBIG -fsyntax-only -I pair_styles/src -I "$SRC/src" "$f" \
        > "$OUT/api-$(basename "$f").log" 2>&1; then
      bad=1
      grep 'error:' "$OUT/api-$(basename "$f").log" | sed 's/^/  /'
    fi
  done
  [ $bad = 0 ] && say "API check: all plugin sources compile against LAMMPS $VERSION"
  exit $bad
fi

# --- LAMMPS build with Open MPI, once per machine (cached) ----------------------------------
# the installed lmp finds its liblammps.so by rpath ($ORIGIN/../lib): no LD_LIBRARY_PATH
LAMMPS_OPTS=(
  -D CMAKE_BUILD_TYPE=Release -D CMAKE_INSTALL_LIBDIR=lib -D 'CMAKE_INSTALL_RPATH=$ORIGIN/../lib'
  -D BUILD_MPI=on -D MPI_CXX_COMPILER="$MPICXX" -D BUILD_OMP=off -D BUILD_SHARED_LIBS=on
  -D LAMMPS_EXCEPTIONS=on -D BUILD_TOOLS=off -D BUILD_DOC=off
  -D WITH_JPEG=off -D WITH_PNG=off -D WITH_FFMPEG=off -D WITH_GZIP=on -D WITH_CURL=off
  -D PKG_PLUGIN=on -D PKG_GRANULAR=on -D PKG_EXTRA-FIX=on -D PKG_EXTRA-COMPUTE=on
)
HASH=$( { printf '%s\n' "${LAMMPS_OPTS[@]}" "$SRC"; $MPICXX --showme:version 2>&1; $MPICXX --version | sed -n 1p; } \
        | sha256sum | cut -c1-10)
KEY="$CACHE/$VERSION-$HASH"
PREFIX="$KEY/prefix"
LMP="$PREFIX/bin/lmp"
installed_ok() {  # lmp, its CMake package, and liblammps found without LD_LIBRARY_PATH (the
                  # tests run lmp with the environment they are given)
  [ -x "$LMP" ] || { echo "no $LMP"; return 1; }
  [ -n "$(find "$PREFIX" -name LAMMPSConfig.cmake)" ] || { echo "no LAMMPSConfig.cmake under $PREFIX"; return 1; }
  local libs; libs=$(env -u LD_LIBRARY_PATH ldd "$LMP" 2>&1 || true)   # (no grep -q in a pipe: SIGPIPE)
  grep -q 'liblammps.*=> /' <<< "$libs" || { echo "$libs"; echo "$LMP does not find its liblammps.so"; return 1; }
}
if [ -f "$KEY/COMPLETE" ] && installed_ok; then
  say "reusing LAMMPS $VERSION built $(cat "$KEY/COMPLETE") in $KEY"
else
  # no stamp: a missing, cut or failed build; its CMake cache must not poison this one
  rm -rf "$KEY"; mkdir -p "$KEY"
  say "configuring LAMMPS $VERSION into $KEY (log: $KEY/lammps-build.log)"
  { printf '%s ' cmake -S "$SRC/cmake" -B "$KEY/lammps" -D CMAKE_INSTALL_PREFIX="$PREFIX" "${LAMMPS_OPTS[@]}"; echo; } > "$KEY/lammps-build.log"
  cmake -S "$SRC/cmake" -B "$KEY/lammps" -D CMAKE_INSTALL_PREFIX="$PREFIX" "${LAMMPS_OPTS[@]}" \
    >> "$KEY/lammps-build.log" 2>&1 || { tail -30 "$KEY/lammps-build.log"; die "LAMMPS cmake configure failed (log: $KEY/lammps-build.log; the next run starts afresh)"; }
  say "building LAMMPS with -j$JOBS (log: $KEY/lammps-build.log)"
  start=$(date +%s)
  $NICE cmake --build "$KEY/lammps" -j"$JOBS" >> "$KEY/lammps-build.log" 2>&1 \
    || { grep -m5 -B2 -A5 'error' "$KEY/lammps-build.log"; die "LAMMPS build failed (log: $KEY/lammps-build.log)"; }
  cmake --install "$KEY/lammps" >> "$KEY/lammps-build.log" 2>&1 || die "LAMMPS install failed (log: $KEY/lammps-build.log)"
  # An installed header may include one that LAMMPS does not install (4 Jul 2026: variable.h
  # and citeme.h include safe_pointers.h, missing from the install list): copy it from the source
  INC="$PREFIX/include/lammps"
  for h in "$INC"/*.h; do
    [ -f "$h" ] || continue
    for i in $(sed -n 's/^#include "\(.*\)"/\1/p' "$h"); do
      if [ ! -f "$INC/$i" ] && [ -f "$SRC/src/$i" ]; then
        say "LAMMPS $VERSION installs $(basename "$h") but not $i, which it includes: copying $i from the source"
        cp "$SRC/src/$i" "$INC/$i"
      fi
    done
  done
  installed_ok || die "LAMMPS $VERSION installed into $PREFIX is not usable (see above)"
  rm -rf "$KEY/lammps"   # the objects (the installed prefix is what is used)
  echo "$(date -u +%Y-%m-%dT%H:%MZ) in $(( $(date +%s) - start )) s" > "$KEY/COMPLETE"
  say "LAMMPS built in $(( $(date +%s) - start )) s"
fi
CFG=$(dirname "$(find "$PREFIX" -name LAMMPSConfig.cmake | sed -n 1p)")
exec 9>&-   # a complete build is never deleted: other checks may use it from here on
[ "${ENGINE_BUILD_ONLY:-0}" = 1 ] && { say "LAMMPS ready: $LMP"; exit 0; }

# --- tropdem against it, as README.md says ------------------------------------------------
say "building tropdem with find_package(LAMMPS) from $CFG"
rm -rf "$OUT/tropdem"
cmake -S pair_styles -B "$OUT/tropdem" -DLAMMPS_DIR="$CFG" -DMPI_CXX_COMPILER="$MPICXX" \
  > "$OUT/tropdem-build.log" 2>&1 || { cat "$OUT/tropdem-build.log"; die "tropdem configure failed"; }
$NICE cmake --build "$OUT/tropdem" -j"$JOBS" >> "$OUT/tropdem-build.log" 2>&1 \
  || { grep -m20 -A3 'error' "$OUT/tropdem-build.log"; die "tropdem build against LAMMPS $VERSION failed"; }
PLUGDIR="$OUT/tropdem"
[ -f "$PLUGDIR/tropdemplugin.so" ] || die "no tropdemplugin.so in $PLUGDIR"

# --- the plugin tests with this lmp and Open MPI's mpirun ---------------------------------
make -s all >/dev/null   # the .venv: pytest, numpy and the post-processor
# the engine the tests use (tests/helpers/lmprun.py); no LD_LIBRARY_PATH: lmp finds liblammps itself
export TROPDEM_LMP="$LMP" TROPDEM_MPIRUN="$MPIRUN" TROPDEM_PLUGIN_PATH="$PLUGDIR" LAMMPS_PLUGIN_PATH="$PLUGDIR"
# Open MPI refuses root without these; 2 ranks on 2 busy cores may need oversubscription
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
echo 'plugin list' > "$OUT/in.plugins"
"$LMP" -nocite -log none -in "$OUT/in.plugins" > "$OUT/plugins.txt" 2>&1 || { cat "$OUT/plugins.txt"; die "lmp failed to start"; }
grep -q 'granular/tropdem' "$OUT/plugins.txt" || { cat "$OUT/plugins.txt"; die "lmp did not load tropdemplugin.so"; }
SELECT=${ENGINE_PYTEST:-tests}
status=0
say "pytest $SELECT -m 'not slow' with $LMP (LAMMPS $VERSION, Open MPI's mpirun for the tests' 2- and 4-rank cases)"
t_py=$(date +%s)
# shellcheck disable=SC2086
$NICE .venv/bin/python -m pytest -q -p no:cacheprovider -rfEs $SELECT -m "not slow" 2>&1 | tee "$OUT/pytest.log" || status=$?
t_py=$(( $(date +%s) - t_py ))
# pytest's closing line (e.g. "370 passed, 4 skipped, 49 deselected in 600.00s")
PYLINE=$(grep -E '^=*.* (passed|failed|error|errors|skipped|deselected)( |,).* in [0-9.]+s' "$OUT/pytest.log" | tail -1 | sed 's/^=* *//; s/ *=*$//')
decks=()
for n in $RANKS; do
  # the deck smoke run on n ranks (a quick prepare + triaxial step) with this engine
  say "quick drained triaxial deck on $n Open MPI rank(s)"
  rm -rf "$OUT/deck$n"; mkdir -p "$OUT/deck$n"
  if ( cd "$OUT/deck$n" && ln -sf "$ROOT/decks" decks && \
       $NICE "$MPIRUN" -np "$n" "$LMP" -nocite -log log.lammps -in decks/triaxial_drained.in \
         -var preset quick -var ea_max 0.002 > out.txt 2>&1 ) && [ -f "$OUT/deck$n/runs/triaxial_drained/summary.json" ]; then
    decks+=("on $n rank(s): ran to the end")
  else
    tail -20 "$OUT/deck$n/out.txt"; status=1; decks+=("on $n rank(s): FAILED")
  fi
done
built=$(cat "$KEY/COMPLETE")
commit="$(git rev-parse --short HEAD)$([ -z "$(git status --porcelain -- . ':(exclude)README.md' ':(exclude)docs/engines.md')" ] || echo ' (dirty)')"
{
  echo "date: $(date -u +%Y-%m-%dT%H:%MZ)"
  echo "tropdem: $commit"
  echo "LAMMPS: $VERSION from $SRC, cached in $KEY (built $built)"
  echo "MPI: $($MPIRUN --version 2>&1 | sed -n 1p)"
  echo "compiler: $($MPICXX --version | sed -n 1p)"
  echo "pytest: ${PYLINE:-none} (${t_py} s)"
  echo "quick drained deck: $(IFS=';'; echo "${decks[*]}")"
  echo "engine-check: $(( $(date +%s) - T0 )) s"
  echo "status: $status"
} | tee "$OUT/RESULT.txt"

# --- the engine block of docs/engines.md (or README.md): one line per LAMMPS version, this
# run's replacing its own ---
DOC=$(grep -l '^<!-- engine-check: begin' docs/engines.md README.md 2>/dev/null | sed -n 1p || true)
if [ "${ENGINE_README:-1}" = 1 ] && [ -n "$DOC" ]; then
  verdict=$([ $status = 0 ] && echo passed || echo FAILED)
  line="- LAMMPS $VERSION ($(basename "$SRC")), Open MPI $(dpkg-query -W -f='${Version}' openmpi-bin): **$verdict** at tropdem $commit, $(date -u +%Y-%m-%d\ %H:%MZ): pytest \`-m \"not slow\"\` ${PYLINE:-(no summary)}; the quick drained deck $(IFS=';'; echo "${decks[*]}" | sed 's/;/, /g')"
  ENGINE_DOC="$DOC" ENGINE_LINE="$line" ENGINE_VERSION="$VERSION" .venv/bin/python - <<'PY'
import os, re
path = os.environ["ENGINE_DOC"]
text = open(path).read()
begin = re.search(r"^<!-- engine-check: begin.*-->\n", text, re.M)
end = re.search(r"^<!-- engine-check: end -->\n", text, re.M)
if begin and end and end.start() >= begin.end():
    key = f"- LAMMPS {os.environ['ENGINE_VERSION']} "
    lines = [ln for ln in text[begin.end():end.start()].splitlines() if ln and not ln.startswith(key)]
    lines = sorted(lines + [os.environ["ENGINE_LINE"]])
    open(path, "w").write(text[:begin.end()] + "".join(ln + "\n" for ln in lines) + text[end.start():])
PY
  say "$DOC's engine block: $line"
fi
exit $status
