# Sourced by the scripts: makes sure .venv has the Python packages of scripts/requirements.txt.
if [ ! -x .venv/bin/python ] || ! .venv/bin/python -c "import fmpy, numpy, scipy, mpmath, pytest, matplotlib, libcosimpy, dask.distributed" 2>/dev/null; then
    echo "creating .venv with scripts/requirements.txt"
    python3 -m venv .venv
    .venv/bin/pip install --quiet --disable-pip-version-check -r scripts/requirements.txt
fi
