"""Onboard computers as network namespaces on one machine, for tests/multihost.

Each host is a namespace with one interface (named as in the deployment, e.g. eth0) and its own
address; every interface is a veth pair created *inside* the host namespace with its peer
placed directly into a switch namespace, where a bridge joins them. Nothing is ever attached to
the namespace the test was started in, and no address other than the deployment's is used.

Cleanup does not depend on the test finishing: `private_mounts()` runs the test in its own
mount namespace with fresh tmpfs on /run/netns and /dev/shm, so the namespaces (held only by
bind mounts there and by the test's processes) and any shared-memory files vanish when the
test's processes end, even on SIGKILL. teardown() still stops everything and checks that
nothing is left, so a leak is a test failure rather than a silent one.
"""
import os
import signal
import subprocess
import sys
import time

PRIVATE_ENV = "BOLTER_MULTIHOST_PRIVATE_MOUNTS"
STOP_GRACE_S = 10.0


def private_mounts():
    """Re-executes this script in a private mount namespace with tmpfs /run/netns, /dev/shm."""
    if os.environ.get(PRIVATE_ENV) == "1":
        return
    if os.geteuid() != 0:
        sys.exit("multihost tests need root (network namespaces, veth, bridge)")
    os.makedirs("/run/netns", exist_ok=True)
    script = ("mount -t tmpfs -o size=16m bolter-mh-netns /run/netns && "
              "mount -t tmpfs -o size=256m bolter-mh-shm /dev/shm && exec \"$0\" \"$@\"")
    env = dict(os.environ, **{PRIVATE_ENV: "1"})
    os.execvpe("unshare", ["unshare", "--mount", "--propagation", "private", "sh", "-c", script,
                           sys.executable, *sys.argv], env)


def sh(*argv, check=True):
    r = subprocess.run(list(argv), capture_output=True, text=True)
    if check and r.returncode != 0:
        raise RuntimeError(f"{' '.join(argv)}: exit {r.returncode}: {r.stderr.strip()}")
    return r.stdout


class Lab:
    """hosts: list of (name, address, interface). Prefix + name = the namespace's name."""

    def __init__(self, hosts, prefix="bmh"):
        self.hosts = hosts
        self.prefix = f"{prefix}{os.getpid()}"
        self.switch = f"{self.prefix}-sw"
        self.procs = []
        self.created = []

    def ns(self, host):
        return f"{self.prefix}-{host}"

    def _add_ns(self, name):
        sh("ip", "netns", "add", name)
        self.created.append(name)
        # No IPv6: its router solicitations and MLD reports are multicast, and the test asserts
        # that no multicast crossed the bridge.
        sh("ip", "netns", "exec", name, "sysctl", "-qw", "net.ipv6.conf.all.disable_ipv6=1",
           "net.ipv6.conf.default.disable_ipv6=1")
        sh("ip", "-n", name, "link", "set", "lo", "up")

    def up(self):
        self._add_ns(self.switch)
        sh("ip", "-n", self.switch, "link", "add", "br0", "type", "bridge")
        sh("ip", "-n", self.switch, "link", "set", "br0", "up")
        for name, address, ifname in self.hosts:
            ns = self.ns(name)
            self._add_ns(ns)
            port = f"sw{name}"
            # Born inside the host namespace, the peer goes straight into the switch namespace.
            sh("ip", "-n", ns, "link", "add", ifname, "type", "veth", "peer", "name", port,
               "netns", self.switch)
            sh("ip", "-n", ns, "addr", "add", f"{address}/24", "dev", ifname)
            sh("ip", "-n", ns, "link", "set", ifname, "up")
            sh("ip", "-n", self.switch, "link", "set", port, "master", "br0")
            sh("ip", "-n", self.switch, "link", "set", port, "up")
        return self

    def exec_argv(self, host, argv):
        return ["ip", "netns", "exec", self.ns(host), *argv]

    def start(self, host, argv, log_path, env=None):
        """Starts argv in host's namespace (own session), output to log_path."""
        return self.start_in(self.ns(host), argv, log_path, env)

    def start_in(self, ns, argv, log_path, env=None):
        log = open(log_path, "w")
        p = subprocess.Popen(["ip", "netns", "exec", ns, *argv], stdout=log,
                             stderr=subprocess.STDOUT, start_new_session=True, env=env)
        self.procs.append(p)
        return p

    def run(self, host, argv, timeout=60):
        return subprocess.run(self.exec_argv(host, argv), capture_output=True, text=True,
                              timeout=timeout)

    def link(self, host, state):
        ifname = next(i for n, _, i in self.hosts if n == host)
        sh("ip", "-n", self.ns(host), "link", "set", ifname, state)

    def counters(self, host):
        """RX/TX statistics of the host's interface (from its namespace's sysfs)."""
        ifname = next(i for n, _, i in self.hosts if n == host)
        out = {}
        for c in ("rx_packets", "tx_packets", "multicast"):
            out[c] = int(self.run(host, ["cat", f"/sys/class/net/{ifname}/statistics/{c}"])
                         .stdout.strip() or -1)
        return out

    def igmp_groups(self, host):
        """Multicast groups joined in the host namespace (other than all-hosts 224.0.0.1)."""
        groups = []
        for line in self.run(host, ["cat", "/proc/net/igmp"]).stdout.splitlines():
            parts = line.split()
            if len(parts) >= 1 and len(parts[0]) == 8 and parts[0] != "010000E0":
                try:
                    v = int(parts[0], 16)
                except ValueError:
                    continue
                groups.append(".".join(str((v >> s) & 0xFF) for s in (0, 8, 16, 24)))
        return groups

    def start_sniffer(self, log_path):
        """Counts UDP multicast frames seen in the switch namespace (sniff(), below)."""
        p = self.start_in(self.switch, [sys.executable, os.path.abspath(__file__), "sniff"],
                          log_path)
        with open(log_path) as f:  # wait until the socket is open
            deadline = time.monotonic() + 10
            while "listening" not in f.read() and time.monotonic() < deadline:
                time.sleep(0.05)
                f.seek(0)
        return p

    def stop_sniffer(self, p, log_path):
        """Stops the sniffer; returns the multicast frames it saw, as (src, dst) strings."""
        p.send_signal(signal.SIGTERM)
        p.wait(timeout=10)
        frames = []
        with open(log_path) as f:
            for line in f:
                if line.startswith("multicast "):
                    frames.append(line.split(maxsplit=1)[1].strip())
        return frames

    def stop_processes(self):
        for p in self.procs:
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGTERM)
        deadline = time.monotonic() + STOP_GRACE_S
        for p in self.procs:
            try:
                p.wait(timeout=max(0.1, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait()

    def teardown(self):
        """Stops every process, deletes every namespace; returns what was left (empty = clean)."""
        self.stop_processes()
        for name in reversed(self.created):
            sh("ip", "netns", "del", name, check=False)
        left = [n for n in sh("ip", "netns", "list", check=False).split() if
                n.startswith(self.prefix)]
        return left


def sniff():
    """Prints every UDP multicast frame seen on any interface of this namespace, until SIGTERM.

    A classic BPF filter on the packet socket passes only IPv4 UDP frames whose destination is
    in 224.0.0.0/4 (DDS multicast discovery and data), so unicast DDS traffic costs nothing here.
    """
    import socket
    import struct
    eth_p_all, so_attach_filter = 0x0003, 26
    code = [  # (code, jt, jf, k)
        (0x28, 0, 0, 12),          # ldh [12]          ethertype
        (0x15, 0, 5, 0x0800),      # jeq IPv4, else drop
        (0x30, 0, 0, 23),          # ldb [23]          IP protocol
        (0x15, 0, 3, 17),          # jeq UDP, else drop (IGMP is the kernel's, not DDS)
        (0x30, 0, 0, 30),          # ldb [30]          first byte of the destination
        (0x54, 0, 0, 0xF0),        # and 0xf0
        (0x15, 1, 0, 0xE0),        # jeq 224/4 -> accept
        (0x06, 0, 0, 0),           # ret 0 (drop)
        (0x06, 0, 0, 0xFFFF),      # ret 65535 (accept)
    ]
    # Jumps count from the next instruction: both drops land on index 7.
    prog = b"".join(struct.pack("HBBI", *c) for c in code)
    buf = __import__("ctypes").create_string_buffer(prog)
    fprog = struct.pack("HL", len(code), __import__("ctypes").addressof(buf))
    s = socket.socket(socket.AF_PACKET, socket.SOCK_RAW, socket.htons(eth_p_all))
    s.setsockopt(socket.SOL_SOCKET, so_attach_filter, fprog)
    s.settimeout(0.2)
    stop = []
    signal.signal(signal.SIGTERM, lambda *_: stop.append(1))
    print("listening", flush=True)
    while not stop:
        try:
            frame, addr = s.recvfrom(65535)
        except socket.timeout:
            continue
        except InterruptedError:
            continue
        if len(frame) >= 34:
            src = socket.inet_ntoa(frame[26:30])
            dst = socket.inet_ntoa(frame[30:34])
            print(f"multicast {src} -> {dst} on {addr[0]}", flush=True)


if __name__ == "__main__" and sys.argv[1:] == ["sniff"]:
    sniff()
