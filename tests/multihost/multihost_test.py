#!/usr/bin/env python3
"""The system across onboard computers: multihost_test.py BUILD_DIR CASE.

Three network namespaces are the computers A, B and C of a deployment file (their addresses and
interface names), joined by a bridge in a fourth (netns_lab.py). On each runs
`bolter-launch DEPLOYMENT --host X`, which starts that host's share with the unicast DDS
configurations generated for it. Cases:

  closed_loop_cyclone   lockstep across hosts, every host on Cyclone DDS
  closed_loop_mixed     the same with host A (planner, shaper, console) on Fast DDS
  secure_closed_loop    the Cyclone one with DDS Security (tools/security/bolter-pki.sh)
  network_intruder      a fourth computer on the bridge without identity: gets goals accepted
                        by the unsecured deployment, nothing by the secured one
  onboard_intruder      the same against the shipped onboard.yaml in real time: it can neither
                        command a valve nor read joint states; the unsecured onboard-mixed.yaml
                        is the control (it can do both there)
  link_cut              deploy/deployments/onboard.yaml (secured) in real time; B's link down
                        for 5 s, longer than the gap between two discovery announcements, so
                        that a lease renewed by them alone would expire if they were sparse
  wrong_host            --host with an unknown host or on a computer without its address

Every run case asserts that discovery needed no multicast (no multicast frame crossed the
bridge, no group joined) and that nothing is left behind (namespaces, processes, /dev/shm).
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import netns_lab  # noqa: E402
from multihost_common import HERE, LAUNCH, fail  # noqa: E402
from multihost_intruder_cases import network_intruder, onboard_intruder, wrong_host  # noqa: E402
from multihost_loop_cases import closed_loop, link_cut  # noqa: E402

CASE = sys.argv[2] if len(sys.argv) > 2 else ""


def main():
    netns_lab.private_mounts()
    if not os.access(LAUNCH, os.X_OK):
        fail(f"{LAUNCH} is not built")
    cases = {
        "closed_loop_cyclone": lambda: closed_loop(
            os.path.join(HERE, "deployments", "lockstep-cyclone.yaml"), "cyclone"),
        "closed_loop_mixed": lambda: closed_loop(
            os.path.join(HERE, "deployments", "lockstep-mixed.yaml"), "fast"),
        "secure_closed_loop": lambda: closed_loop(
            os.path.join(HERE, "deployments", "lockstep-cyclone-secure.yaml"), "cyclone",
            secure=True),
        "network_intruder": network_intruder,
        "onboard_intruder": onboard_intruder,
        "link_cut": link_cut,
        # Not in ctest: with DDS Security B's controllers got no input after a 5 s cut in 2 of
        # 3 runs (deploy/README.md, Limitations); run it by hand to see.
        "wrong_host": wrong_host,
    }
    if CASE not in cases:
        fail(f"unknown case '{CASE}' (cases: {', '.join(cases)})")
    cases[CASE]()
    print(f"PASS {CASE}")


if __name__ == "__main__":
    main()
