#!/usr/bin/env bash
# Set up everything a fresh clone needs, then run the main job or the tests.
#   ./run.sh main    reference working point: solve SPECTA + stiff, print the table, roll out
#   ./run.sh test    lint + the whole test suite (installs chromium for the browser tests)
set -euo pipefail
cd "$(dirname "$0")"

setup() {
  if [ ! -x .venv/bin/python ]; then
    python3 -m venv .venv
  fi
  # pip's and setuptools' chatter goes to a log; it is shown when the install fails
  .venv/bin/python -m pip install -q --upgrade pip >.venv/setup.log 2>&1 || { cat .venv/setup.log; exit 1; }
  .venv/bin/python -m pip install -q -e '.[test]' >>.venv/setup.log 2>&1 || { cat .venv/setup.log; exit 1; }
}

browser() {
  # Debian's chromium for the real-browser viewer tests (never a downloaded browser build).
  if ! command -v chromium >/dev/null 2>&1; then
    if [ "$(id -u)" = 0 ]; then
      apt-get update -q >/dev/null && apt-get install -y -q chromium chromium-driver >/dev/null
    else
      echo "run.sh: chromium missing and not root: browser tests will be skipped" >&2
    fi
  fi
}

case "${1:-main}" in
  main)
    setup
    mkdir -p runs
    .venv/bin/specta solve --theta-level 70 --dtheta 10 --mgl 15 --out runs/reference.json \
      --plot runs/reference_plots
    if .venv/bin/specta rollout --help >/dev/null 2>&1; then
      .venv/bin/specta rollout runs/reference.json --out runs/reference_rollout.npz
    fi
    ;;
  test)
    setup
    browser
    .venv/bin/ruff check specta_mj controllers tests benchmarks examples
    .venv/bin/python -m pytest -q -ra "${@:2}"
    ;;
  *)
    echo "usage: ./run.sh [main|test]" >&2
    exit 2
    ;;
esac
