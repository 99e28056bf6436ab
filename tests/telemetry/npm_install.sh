#!/bin/sh
# Installs npm packages for a test into DIR/node_modules, once (kept between runs).
# Exits 77 (CTest's skip) where node or npm are missing or the npm registry cannot be reached,
# saying which; any other install failure fails the test.
# Usage: npm_install.sh DIR PACKAGE@VERSION... (a test script under set -e ends with its status)
npm_dir=$1
shift
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  echo "SKIP: node or npm not installed (scripts/install-deps.sh installs them)"
  exit 77
fi
mkdir -p "$npm_dir"
npm_missing=
for pkg in "$@"; do
  name=${pkg%@*}
  [ -f "$npm_dir/node_modules/$name/package.json" ] || npm_missing="$npm_missing $pkg"
done
if [ -n "$npm_missing" ]; then
  # shellcheck disable=SC2086 # one word per package
  if ! (cd "$npm_dir" && npm install --no-audit --no-fund --no-save --loglevel=error $npm_missing); then
    if ! (cd "$npm_dir" && npm ping >/dev/null 2>&1); then
      echo "SKIP: the npm registry cannot be reached (npm ping failed); needed:$npm_missing"
      exit 77
    fi
    echo "FAIL: npm install$npm_missing failed with the registry reachable"
    exit 1
  fi
fi
