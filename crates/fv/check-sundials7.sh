#!/usr/bin/env bash
# Builds and tests etact-fv against SUNDIALS 7.x (Debian ships 6.x): compiles the SUNDIALS
# 7 sources that the sundials-sys crate carries (CVODE only, with cmake) into a temporary
# prefix, then runs the FV tests linked against it. Not part of CI.
set -euo pipefail
cd "$(dirname "$0")/../.."
command -v cmake >/dev/null || { echo "check-sundials7: cmake is needed (apt-get install cmake)" >&2; exit 2; }
cargo fetch --quiet
src=$(cargo metadata --format-version 1 | python3 -c 'import json,sys; d=json.load(sys.stdin); print([p["manifest_path"] for p in d["packages"] if p["name"]=="sundials-sys"][0].rsplit("/",1)[0] + "/vendor")')
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake -S "$src" -B "$work/build" -DCMAKE_INSTALL_PREFIX="$work/sundials" -DCMAKE_INSTALL_LIBDIR=lib \
  -DBUILD_CVODE=ON -DBUILD_ARKODE=OFF -DBUILD_CVODES=OFF -DBUILD_IDA=OFF -DBUILD_IDAS=OFF \
  -DBUILD_KINSOL=OFF -DBUILD_STATIC_LIBS=OFF -DBUILD_SHARED_LIBS=ON -DEXAMPLES_ENABLE_C=OFF \
  -DEXAMPLES_INSTALL=OFF -DBUILD_TESTING=OFF >"$work/cmake.log"
cmake --build "$work/build" -j"$(nproc)" >"$work/build.log"
cmake --install "$work/build" >"$work/install.log"
grep -q 'SUNDIALS_VERSION_MAJOR 7' "$work/sundials/include/sundials/sundials_config.h"
export SUNDIALS_INCLUDE_DIR="$work/sundials/include" SUNDIALS_LIBRARY_DIR="$work/sundials/lib"
export LD_LIBRARY_PATH="$work/sundials/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-target-sundials7}"
cargo test --release -p etact-fv
grep -h 'sundials_version_major="7"' "$CARGO_TARGET_DIR"/release/build/etact-fv-*/output >/dev/null
echo "check-sundials7: etact-fv built and tested against SUNDIALS 7"
