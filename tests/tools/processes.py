"""What the install and package tests share: running a command with its output kept,
and the same that fails the test when the command fails."""
import subprocess


def run(args, **kw):
    """Runs args, returns the CompletedProcess (text output)."""
    return subprocess.run(args, capture_output=True, text=True, **kw)


def checked(args, **kw):
    """run(), raising AssertionError with both outputs when the command exits non-zero."""
    p = run(args, **kw)
    if p.returncode != 0:
        raise AssertionError(f"{' '.join(args)} exited {p.returncode}:\n{p.stdout}\n{p.stderr}")
    return p
