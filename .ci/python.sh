#!/usr/bin/env bash
# The Python package: build the wheel, install it in a fresh virtual environment from the
# wheel directory only (so nothing else is picked up), install the test tools and the peers
# (Tamaas, SurfaceTopography) there, run the pytest suite from outside the source tree (it
# imports the installed wheel and compares with the CLI binary target/debug/roughcontact,
# which `cargo test` has built), run the example and `mypy --strict` on it against the stubs.
set -euo pipefail
cd "$(dirname "$0")/.."
repo="$PWD"
python="${ROUGHCONTACT_PYTHON_FOR_WHEEL:-python3}"
work="$(mktemp -d -t roughcontact-python-XXXXXX)"
trap 'rm -rf "$work"' EXIT

# The builder: maturin in its own venv; the interpreter the wheel is built against is the
# venv's (PYO3_PYTHON), so two Pythons on the machine are not mixed.
"$python" -m venv "$work/build"
"$work/build/bin/pip" install -q "maturin>=1.16,<2"
export PYO3_PYTHON="$work/build/bin/python"
"$work/build/bin/maturin" build --quiet -m python/Cargo.toml -i "$work/build/bin/python" -o "$work/wheels"

# A fresh environment.
"$python" -m venv "$work/test"
# Its one dependency (numpy) and the test tools and peers come first from PyPI, so that the
# wheel itself is installed with --no-index: nothing but the built wheel can be picked up.
"$work/test/bin/pip" install -q numpy pytest mypy "tamaas==2.9.*" SurfaceTopography
"$work/test/bin/pip" install -q --no-index --find-links "$work/wheels" roughcontact

cd "$work"
"$work/test/bin/python" -m pytest -q -p no:cacheprovider --rootdir "$work" "$repo/python/tests"
"$work/test/bin/python" "$repo/examples/python_workflow.py" "$work/example-out"
"$work/test/bin/python" -m mypy --strict --no-incremental "$repo/examples/python_workflow.py"
