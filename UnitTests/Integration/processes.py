"""Stopping a process the checks started, by its handle: a signal, a bounded wait, then SIGKILL."""

import signal
import subprocess


def stop(process, sig=signal.SIGTERM, timeout=60):
    """Sends `sig` unless the process has exited, waits up to `timeout` s, kills it after that;
    returns its exit code."""
    if process.poll() is None:
        process.send_signal(sig)
        try:
            process.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait()
    return process.returncode
