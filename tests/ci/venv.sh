# Sourced by the suites (from the repository root): the Python venv tests/ci/.venv
# with tests/ci/requirements.txt installed (idempotent; tests/ci/install.sh makes it
# first). Sets `venv`.
venv=tests/ci/.venv
if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
fi
"$venv/bin/pip" install -q --disable-pip-version-check -r tests/ci/requirements.txt
