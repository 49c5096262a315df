"""The commands a test runs (syncfmu, python -m campaign, objdump): a command that does not end as the test
expects fails the test with its command line, its exit status and its stderr, so a failure says why."""

import shlex
import subprocess

# The end of a stream is where a failing command says why: at most this many characters of each.
TAIL = 6000


def _tail(text: str) -> str:
    text = text.rstrip()
    return text if len(text) <= TAIL else f"[... {len(text) - TAIL} characters before]\n{text[-TAIL:]}"


def explain(args, returncode, stdout: str | None, stderr: str | None) -> str:
    """What a test shows of a finished command that ended otherwise than expected."""
    lines = [f"$ {shlex.join(str(a) for a in args)}", f"exit status {returncode}"]
    for name, text in (("stderr", stderr), ("stdout", stdout)):
        if text and text.strip():
            lines += [f"--- {name} ---", _tail(text)]
        elif text is not None:
            lines.append(f"--- {name}: empty ---")
    return "\n".join(lines)


def run(args, *, expect: int | None = 0, **kwargs) -> subprocess.CompletedProcess:
    """Runs `args` with stdout and stderr captured as text; fails the test unless the exit status is
    `expect` (None: any status, the test judges it). Other keywords go to subprocess.run."""
    args = [str(a) for a in args]
    done = subprocess.run(args, capture_output=True, text=True, **kwargs)
    if expect is not None and done.returncode != expect:
        raise AssertionError(explain(args, done.returncode, done.stdout, done.stderr))
    return done


def finish(process: subprocess.Popen, *, expect: int | None = 0, timeout: float | None = None) -> tuple[str, str]:
    """Waits for a process started with stdout and stderr piped (as text); its (stdout, stderr). Fails
    the test unless the exit status is `expect`."""
    stdout, stderr = process.communicate(timeout=timeout)
    if expect is not None and process.returncode != expect:
        raise AssertionError(explain(process.args, process.returncode, stdout, stderr))
    return stdout, stderr
