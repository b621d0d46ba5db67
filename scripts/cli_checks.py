"""Checks the three scripts make of their command lines before any work, so that a bad
option ends in a message and exit status 2, not a traceback after a long run."""
import os


def writable_folder(path):
    """Why `path` cannot take the output files (an existing file, or a place where no
    folder can be made or written to), or None. Makes the folder."""
    if os.path.exists(path) and not os.path.isdir(path):
        return f"--out = {path!r} is a file, not a folder: name a folder for the output"
    probe = os.path.join(path, ".probe")
    try:
        os.makedirs(path, exist_ok=True)
        with open(probe, "w"):
            pass
        os.remove(probe)
    except OSError as e:
        return f"--out = {path!r} cannot be written ({e.strerror}): name a folder you can write to"
    return None


def names(ap, flag, text, allowed, noun):
    """The comma-separated names of `text`, each one of `allowed` (a `noun` each) and at
    least one (else ap.error, exit 2)."""
    chosen = [n.strip() for n in text.split(",") if n.strip()]
    if not chosen:
        ap.error(f"{flag} = {text!r} names none: give one or more of {', '.join(allowed)}")
    for n in chosen:
        if n not in allowed:
            ap.error(f"unknown {noun} {n!r}: the {noun}s are {', '.join(allowed)}")
    return chosen
