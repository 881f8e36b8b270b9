#!/bin/sh
# Runs the rest of the command line when PROGRAM is installed; otherwise reports a skip (77).
prog=$1; shift
if ! command -v "$prog" > /dev/null 2>&1; then
  echo "$prog is not installed: test skipped"
  exit 77
fi
exec "$@"
