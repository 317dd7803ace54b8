"""The bridge tests' verdict: every failed check printed as it happens, the script's exit code
and last line from all of them (a test reports every broken expectation, not just the first)."""
import sys


class Verdict:
    def __init__(self, name):
        self.name = name
        self.failures = []

    def check(self, ok, what):
        if not ok:
            self.failures.append(what)
            print("FAIL:", what)
        return ok

    def finish(self):
        print(f"{self.name}: {'OK' if not self.failures else f'{len(self.failures)} failures'}")
        sys.exit(1 if self.failures else 0)
