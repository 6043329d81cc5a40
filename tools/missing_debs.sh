#!/bin/bash
# Prints the packages of a list file (one per line, '#' comments) that are not installed.
set -eu
list=${1:?usage: missing_debs.sh LIST}
for pkg in $(grep -v '^\s*#' "$list"); do
  status=$(dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null || true)
  [ "$status" = "install ok installed" ] || printf '%s ' "$pkg"
done
