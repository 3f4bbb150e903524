#!/usr/bin/env bash
# The ROS 2 wheels bake the build machine's /opt/python/cp311-cp311 include paths into their
# CMake exports; point them at this venv's interpreter and numpy. Idempotent.
set -euo pipefail
: "${VIRTUAL_ENV:?activate the venv first}"
PYINC=$(python -c 'import sysconfig;print(sysconfig.get_paths()["include"])')
NPINC=$(python -c 'import numpy;print(numpy.get_include())')
{ grep -rlZ '/opt/python/cp311-cp311' "$VIRTUAL_ENV/share" --include='*.cmake' || true; } | xargs -0 -r sed -i \
  -e "s#/opt/python/cp311-cp311/include/python3.11#${PYINC}#g" \
  -e "s#/opt/python/cp311-cp311/lib/python3.11/site-packages/numpy/_core/include#${NPINC}#g"
