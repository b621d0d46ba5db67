"""Rules of the project's files that a reader relies on: no path of the machine the project
was built on (a user has none of them; scripts/fmusim.sh once defaulted to one), and source
files of one job, none over 600 lines (hybrid/mod.rs and numerics/stepper.rs had grown past)."""
import os
import subprocess

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))


def tracked():
    out = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True, check=True)
    return [line for line in out.stdout.splitlines() if line]


def test_no_file_names_a_path_of_the_build_machine():
    # The stored copies of public repositories, the work folders and home folders of the
    # machines this project was built on.
    machine = ("/work/", "/root/", "/home/", ".mirror/")
    found = []
    for path in tracked():
        if path == "Cargo.lock" or path.endswith((".png", ".fmu")):
            continue
        full = os.path.join(ROOT, path)
        if path == "tests/python/test_project_files.py" or not os.path.isfile(full):
            continue
        with open(full, encoding="utf-8", errors="replace") as f:
            for n, line in enumerate(f, 1):
                if any(m in line for m in machine):
                    found.append(f"{path}:{n}: {line.strip()}")
    assert not found, "\n".join(found)


def test_no_source_file_is_over_600_lines():
    long = []
    for path in tracked():
        if path.startswith("crates/") and "/src/" in path and path.endswith(".rs"):
            with open(os.path.join(ROOT, path), encoding="utf-8") as f:
                n = sum(1 for _ in f)
            if n > 600:
                long.append(f"{path}: {n} lines")
    assert not long, long


def test_the_fmi_export_crate_knows_no_brake():
    """fmi-export is a crate for any model (issue 35): no word of the brakes in its sources."""
    import re
    words = re.compile(r"\b(brakes?|pads?|wedges?|ewb)\b", re.IGNORECASE)
    found = []
    for path in tracked():
        if path.startswith("crates/fmi-export/src/") and path.endswith(".rs"):
            with open(os.path.join(ROOT, path), encoding="utf-8") as f:
                for n, line in enumerate(f, 1):
                    if words.search(line):
                        found.append(f"{path}:{n}: {line.strip()}")
    assert not found, "\n".join(found)
