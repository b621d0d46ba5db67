"""Writes the worst errors the accuracy tests measured to target/measured/accuracy.md at the
end of a session: the docs state the bounds the tests require, and this generated file the
figures of the last run (per test: its runs and the worst deviation of any output, relative
to that output's peak)."""
import os
from collections import defaultdict

# (test file, test function) -> the worst error of each run, appended by
# test_fmus.worst_relative_error.
MEASURED = defaultdict(list)
HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "..", "..", "target", "measured", "accuracy.md")


def record(worst):
    """Records one run's worst error under the test that is running."""
    current = os.environ.get("PYTEST_CURRENT_TEST", "")
    node = current.split(" ")[0].split("[")[0]
    if "::" in node:
        path, function = node.split("::", 1)
        MEASURED[(os.path.basename(path), function)].append(float(worst))


def pytest_sessionfinish(session, exitstatus):
    if not MEASURED:
        return
    os.makedirs(os.path.dirname(OUT), exist_ok=True)
    lines = [
        "# Measured accuracy of the last Python test run",
        "",
        "Written by tests/python/conftest.py; the bounds the tests require are in docs/.",
        "Each row: a test, its runs (models, designs, step sizes), and the worst deviation of",
        "any output it compares over those runs, relative to that output's peak.",
        "",
        "| test file | test | runs | worst error of peak |",
        "|---|---|---|---|",
    ]
    for (path, function), errors in sorted(MEASURED.items()):
        lines.append(f"| {path} | {function} | {len(errors)} | {max(errors):.1e} |")
    with open(OUT, "w") as f:
        f.write("\n".join(lines) + "\n")
