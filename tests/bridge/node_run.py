"""Runs a Node test client (tests/js) in a process group of its own, so that a client that
times out is killed with everything it started: a headless Chromium that puppeteer launched
would otherwise outlive it and load the machine under the tests that follow."""
import os
import signal
import subprocess


def run_node(args, timeout):
    """(returncode, stdout, stderr); returncode None when it was killed after `timeout` s."""
    proc = subprocess.Popen(["node", *map(str, args)], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, start_new_session=True)
    try:
        out, err = proc.communicate(timeout=timeout)
        return proc.returncode, out, err
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        out, err = proc.communicate()
        return None, out, err + f"\n(killed with its process group after {timeout} s)"
