"""The model catalog of `ewb models --json`, made from the Rust tables, for the scripts: the
models in order, and what each keeps and neglects. The scripts keep no copies of it."""
import json
import os
import subprocess

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EWB = os.path.join(ROOT, "target", "release", "ewb")


def load():
    """Model ID -> its catalog entry, in the models' order."""
    if not os.path.exists(EWB):
        raise SystemExit(f"{EWB} is missing: build it with ./build_fmu.sh")
    out = subprocess.run([EWB, "models", "--json"], capture_output=True, text=True, check=True)
    return {m["model"]: m for m in json.loads(out.stdout)}


CATALOG = load()
MODELS = list(CATALOG)
ORDER = {m: e["order"] for m, e in CATALOG.items()}
NEGLECTS = {m: [n["parameter"] for n in e["neglects"]] for m, e in CATALOG.items()}
