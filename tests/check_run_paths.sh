#!/usr/bin/env bash
# Fails with one line if a run path of BINARY (DT_RUNPATH or DT_RPATH) has an empty entry, which
# the dynamic loader reads as the current folder (a library there would be loaded in place of a
# system one), or an entry containing FORBIDDEN (an installed binary's: the build tree). A binary
# without a run path passes. Usage: check_run_paths.sh BINARY [FORBIDDEN]
set -eu
binary=$1
forbidden=${2:-}
while IFS= read -r path; do
  case ":$path:" in
    *::*) echo "$binary: run path '$path' has an empty entry (the current folder)"; exit 1 ;;
  esac
  if [ -n "$forbidden" ] && [[ "$path" == *"$forbidden"* ]]; then
    echo "$binary: run path '$path' names $forbidden"; exit 1
  fi
done < <(readelf -d "$binary" | sed -n 's/.*(R\(UN\)\{0,1\}PATH).*\[\(.*\)\]$/\2/p')
