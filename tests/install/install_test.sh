#!/usr/bin/env bash
# Installs the build into a scratch prefix and builds and runs a consumer project against it.
# Usage: install_test.sh BUILD_DIR WORK_DIR
set -euo pipefail
build=$1
work=$2
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work"
mkdir -p "$work"
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
test -f "$work/prefix/lib/cmake/undulate/undulateConfig.cmake"
test -f "$work/prefix/include/undulate/mechanics/connection.hpp"
test ! -e "$work/prefix/include/undulate/cli"
cmake -S "$here/consumer" -B "$work/consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_PREFIX_PATH="$work/prefix" > "$work/configure.log"
cmake --build "$work/consumer" > "$work/build.log"
"$work/consumer/consumer"
# The MPI plugin beside the libraries, loaded from there by the installed executable under mpirun
# (not from the build tree's copy). OpenMPI as root on this host only, as in tests/cli/mpi_test.sh.
test -f "$work/prefix/lib/undulate/libundulate_mpi.so"
# The thread placement library beside it, found by the installed executable (its RUNPATH).
test -f "$work/prefix/lib/undulate/libundulate_thread_placement.so"
# Run paths without an empty entry (read as the current folder) or the build tree.
for binary in bin/undulate lib/undulate/libundulate_mpi.so; do
  bash "$here/../check_run_paths.sh" "$work/prefix/$binary" "$(cd "$build" && pwd)"
done
ldd "$work/prefix/bin/undulate" > "$work/ldd.log"
grep -q "libundulate_thread_placement.so => .*/lib/undulate/libundulate_thread_placement.so" "$work/ldd.log"
if grep -q "not found" "$work/ldd.log"; then cat "$work/ldd.log"; exit 1; fi
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_btl=self,vader OMPI_MCA_btl_vader_single_copy_mechanism=none OMPI_MCA_plm=isolated
LD_DEBUG=files timeout 120 mpirun --oversubscribe -np 1 "$work/prefix/bin/undulate" --version \
  > "$work/mpi.log" 2>&1
grep -q "^undulate " "$work/mpi.log"
grep -q "calling init: $(realpath "$work")/prefix/bin/../lib/undulate/libundulate_mpi.so" \
  "$work/mpi.log"
