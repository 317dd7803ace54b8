"""What the operator tests share: a user's environment, stopping a terminal's processes, and
running a block of README.md as a user would."""
import os
import re
import signal
import subprocess
import tempfile

# Set by the test harness (ctest's bolter-isolated) or a launcher; a user's shell has none.
HARNESS_VARIABLES = ("BOLTER_ISOLATED_NETNS", "BOLTER_NETNS", "CYCLONEDDS_URI",
                     "FASTRTPS_DEFAULT_PROFILES_FILE")


def user_env(build=None, **extra):
    """The environment of a user's shell, with build/bin on PATH when `build` is given, plus
    `extra`."""
    env = {k: v for k, v in os.environ.items() if k not in HARNESS_VARIABLES}
    if build:
        env["PATH"] = os.path.join(build, "bin") + os.pathsep + env.get("PATH", "")
    env.update(extra)
    return env


def interrupt(proc, timeout=20):
    """Ctrl-C to the process group of `proc` (a Popen started with start_new_session), as a
    terminal sends it; SIGKILL to the group if it has not ended after `timeout` s."""
    if proc.poll() is not None:
        return proc.returncode
    os.killpg(proc.pid, signal.SIGINT)
    try:
        return proc.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        return proc.wait()


def started_pids(launch_log_text):
    """The pids of a run, from the launcher's "bolter-launch: started name=pid ..." line."""
    line = launch_log_text.split("bolter-launch: started ", 1)[1].split("\n")[0]
    return [int(p) for p in re.findall(r"=(\d+)", line)]


def readme_block(src, name):
    """The commands (no blank lines, no comments) of the sh block between
    `<!-- NAME:begin -->` and `<!-- NAME:end -->` in src/README.md; None when there is none."""
    readme = open(os.path.join(src, "README.md")).read()
    m = re.search(rf"<!-- {name}:begin -->\s*```sh\n(.*?)```\s*<!-- {name}:end -->", readme, re.S)
    if not m:
        return None
    return [l for l in m.group(1).splitlines() if l.strip() and not l.lstrip().startswith("#")]


def run_in_checkout(build, src, commands, timeout):
    """Runs `commands` in one bash with `set -e`, as a user's shell would (user_env: the
    block's own `export PATH=...` sets PATH), from a new directory that looks like the
    repository (deploy/ and build/ linked in), so that what they write lands there. Returns
    (that directory, the exit status, stdout + stderr with each command echoed before it)."""
    work = tempfile.mkdtemp(prefix="bolter-readme-")
    os.symlink(os.path.join(src, "deploy"), os.path.join(work, "deploy"))
    os.symlink(build, os.path.join(work, "build"))
    script = "set -e\n" + "".join(f"echo '+ {c}'\n{c}\n" for c in commands)
    r = subprocess.run(["bash", "-c", script], cwd=work, env=user_env(), capture_output=True,
                       text=True, timeout=timeout)
    return work, r.returncode, r.stdout + r.stderr

