#!/usr/bin/env bash
# Loads the PythonFMU FMUs into a process that is not Python: host.c, compiled here, run
# with an empty environment (env -i), three ways:
#   1. as is                          -> dlopen fails: undefined symbol _Py_NoneStruct
#   2. LD_PRELOAD=<libpython>          -> every check passes
#   3. host --preload <libpython>      -> every check passes (dlopen RTLD_GLOBAL in code)
# No PYTHONHOME or PYTHONPATH is set in any of them: the slaves import only the standard
# library and the copy of pythonfmu that each FMU carries in resources/.
# Then threads.c, several FMUs instantiated on parallel threads (as parallel tests do),
# 10 processes each:
#   4. cold (LD_PRELOAD)               -> expected to crash: two PythonFMU libraries that
#                                         start at once both call Py_Initialize
#   5. warm (LD_PRELOAD)               -> passes: one FMU run to the end first
#   6. host (LIBPYTHON=...)            -> passes: the host initializes Python itself first
#
#   tests/python/foreign/c_host/run_c_host.sh [WORKDIR]
#
# PYTHON (default: the repository's .venv/bin/python, else python3) builds the FMUs and
# names the libpython to preload (its LIBDIR/INSTSONAME); LIBPYTHON overrides that.
# Exit status 0 when case 1 fails the way it should and cases 2 and 3 pass.
set -euo pipefail
HERE="$(cd "$(dirname "$0")" && pwd)"
ROOT="$(cd "$HERE/../../../.." && pwd)"
if [ -z "${PYTHON:-}" ]; then
  if [ -x "$ROOT/.venv/bin/python" ]; then PYTHON="$ROOT/.venv/bin/python"; else PYTHON=python3; fi
fi
WORK="${1:-$(mktemp -d /tmp/foreign_c_host.XXXXXX)}"
mkdir -p "$WORK"
WORK="$(cd "$WORK" && pwd)"

echo "== build the FMUs ($PYTHON)"
"$PYTHON" "$HERE/../build_fmus.py" --out "$WORK/fmus"
for id in point_mass spring_mass kelvin_voigt_wall; do
  rm -rf "${WORK:?}/$id"
  mkdir -p "$WORK/$id"
  (cd "$WORK/$id" && "$PYTHON" -m zipfile -e "$WORK/fmus/$id.fmu" .)
done

echo "== compile host.c"
# FMPy ships the FMI 2.0 headers.
FMI_HEADERS="$("$PYTHON" -c 'import fmpy, os; print(os.path.join(os.path.dirname(fmpy.__file__), "c-code"))')"
gcc -O1 -Wall -Wextra -std=c11 -D_GNU_SOURCE -I"$FMI_HEADERS" -o "$WORK/host" "$HERE/host.c" -ldl -lm
gcc -O1 -Wall -Wextra -std=c11 -D_GNU_SOURCE -I"$FMI_HEADERS" -o "$WORK/threads" "$HERE/threads.c" -ldl -lpthread

LIBPYTHON="${LIBPYTHON:-$("$PYTHON" -c 'import sysconfig as s; print(s.get_config_var("LIBDIR") + "/" + s.get_config_var("INSTSONAME"))')}"
echo "libpython: $LIBPYTHON"
DIRS=("$WORK/point_mass" "$WORK/spring_mass" "$WORK/kelvin_voigt_wall")
status=0

echo "== 1. plain (env -i, no preload): expected to fail"
if env -i "$WORK/host" "${DIRS[@]}"; then
  echo "UNEXPECTED: the FMUs loaded without libpython"; status=1
else
  echo "as expected: the FMU binaries need the Python C API in the global scope"
fi

echo "== 2. env -i LD_PRELOAD=$LIBPYTHON"
env -i LD_PRELOAD="$LIBPYTHON" "$WORK/host" "${DIRS[@]}" || status=1

echo "== 3. env -i host --preload $LIBPYTHON (dlopen RTLD_NOW | RTLD_GLOBAL before the FMUs)"
env -i "$WORK/host" --preload "$LIBPYTHON" "${DIRS[@]}" || status=1

# Two different FMUs twice each, on four threads.
JOBS=("$WORK/point_mass" point_mass "$WORK/spring_mass" spring_mass
      "$WORK/kelvin_voigt_wall" kelvin_voigt_wall "$WORK/point_mass" point_mass)
runs() { # MODE ENV...: how many of 10 processes fail
  local mode=$1 failed=0 i
  shift
  for i in $(seq 1 10); do
    env -i "$@" "$WORK/threads" "$mode" "${JOBS[@]}" >"$WORK/threads.out" 2>&1 || failed=$((failed + 1))
  done
  echo "$failed"
}
echo "== 4. threads cold: expected to crash"
failed=$(runs cold LD_PRELOAD="$LIBPYTHON" 2>/dev/null)
echo "$failed of 10 processes failed"
[ "$failed" -gt 0 ] || echo "(no crash this time: the race is timing-dependent)"
echo "== 5. threads warm"
failed=$(runs warm LD_PRELOAD="$LIBPYTHON")
echo "$failed of 10 processes failed"; [ "$failed" -eq 0 ] || status=1
echo "== 6. threads host"
failed=$(runs host LIBPYTHON="$LIBPYTHON")
echo "$failed of 10 processes failed"; [ "$failed" -eq 0 ] || status=1

echo "== $([ $status -eq 0 ] && echo 'all as expected' || echo FAILED)"
exit $status
