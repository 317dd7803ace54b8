"""The paper report's claims recomputed here, independently of bolter-analyze (plain Python, the
paper's printed numbers as inputs): expected_verdicts(claims) returns, per claim id, the verdict
the test expects and the numbers the report must show, or raises AssertionError naming the
claim. Claims whose numbers need the tuner or fractional-order step responses are checked by
their verdict rule applied to the numbers the report prints.
"""
import cmath
import math
import re

# The paper's printed values (eq. 1, eq. 21, eq. 25, eq. 28, Figs. 6 and 7).
KQ, AP, GAIN, OMEGA_H, XI_H, A2, A1 = 0.155, 3434e-6, 45.1, 20.9, 0.4, 436.81, 0.04
KP, KD, MU = 32.0, 0.189, 0.308
CL_DC = 1.038
ZVD_W, ZVD_Z, ZVD_T = 345.8105, 0.0176, 0.0182
FIG6_FOPD_PEAK, FIG6_PD_PEAK, FIG7_SHAPED_PEAK = 1.4, 1.1, 1.25
TABLE1_D, TABLE1_ROD = 0.080, 0.045  # m, cylinder bore and rod


def numbers(text):
    return [float(x) for x in re.findall(r"[-+]?\d+(?:\.\d+)?(?:e[-+]?\d+)?", text)]


def close(a, b, rel=1e-3):
    return abs(a - b) <= rel * max(abs(a), abs(b))


def char_fn(s, kp, kd, mu):
    """s (s^2/A2 + A1 s + 1) + GAIN kp (1 + kd s^mu): zeros = closed-loop poles (principal s^mu)."""
    return s * (s * s / A2 + A1 * s + 1.0) + GAIN * kp * (1.0 + kd * s ** mu)


def rhp_zeros(kp, kd, mu, radius=1e6, n=400000):
    """Zeros of char_fn with Re s > 0 (argument principle): the large arc adds 3 pi (s^3 term),
    the imaginary axis from +j R to -j R is integrated numerically (log-spaced, both halves)."""
    ws = [radius * 10 ** (-12 * k / n) for k in range(n + 1)]  # R .. 1e-12 R
    path = [1j * w for w in ws] + [-1j * w for w in reversed(ws)]
    total, prev = 0.0, cmath.phase(char_fn(path[0], kp, kd, mu))
    for s in path[1:]:
        ph = cmath.phase(char_fn(s, kp, kd, mu))
        d = (ph - prev + math.pi) % (2 * math.pi) - math.pi
        total += d
        prev = ph
    return round((3 * math.pi + total) / (2 * math.pi))


def pd_step_peak(kp, kd, t_end=0.3, dt=1e-5):
    """Peak of the unit step of the PD loop (ideal derivative): third order, RK4."""
    k = GAIN * kp
    # y''' / A2 + A1 y'' + y' + k kd y' + k y = k kd r' + k r, r = 1 (t > 0): with
    # x = y - (the r' impulse's effect) use the controllable form of N(s)/D(s).
    a3, a2, a1, a0 = 1.0 / A2, A1, 1.0 + k * kd, k
    b1, b0 = k * kd, k
    # x' = A x + B r, y = b0 x1 + b1 x2 (normalised by a3)
    c2, c1, c0 = a2 / a3, a1 / a3, a0 / a3
    d1, d0 = b1 / a3, b0 / a3

    def f(x):
        return (x[1], x[2], 1.0 - c0 * x[0] - c1 * x[1] - c2 * x[2])

    x, peak = (0.0, 0.0, 0.0), 0.0
    for _ in range(int(t_end / dt)):
        k1 = f(x)
        k2 = f(tuple(xi + dt / 2 * ki for xi, ki in zip(x, k1)))
        k3 = f(tuple(xi + dt / 2 * ki for xi, ki in zip(x, k2)))
        k4 = f(tuple(xi + dt * ki for xi, ki in zip(x, k3)))
        x = tuple(xi + dt / 6 * (a + 2 * b + 2 * c + d)
                  for xi, a, b, c, d in zip(x, k1, k2, k3, k4))
        peak = max(peak, d0 * x[0] + d1 * x[1])
    return peak


def load_claim_verdict(text):
    """Claim L: the rule of common/simulation/load_claim.hpp applied to the printed figures."""
    if text.startswith("grid not run"):
        return "cannot be reproduced"

    def fig(label):
        m = re.search(re.escape(label) + r" ([0-9.e+-]+)", text)
        assert m, ("L", label, text)
        return float(m.group(1))

    spread_fo, spread_pd_zvd = fig("spread FO-PD+ZVD"), fig("points, PD+ZVD")
    spread_fo_bare, spread_pd = fig("points, FO-PD"), fig("points, PD")
    settled = "settled yes" in text
    worst, nominal = fig("settling worst"), fig("nominal")
    final_error, load_error = fig("final error"), fig("load error FO-PD")
    band = 0.02 * fig("move")
    stable = settled
    fast = stable and worst <= 1.25 * nominal
    precise = stable and abs(final_error) <= band and abs(load_error) <= band
    insensitive = spread_fo <= max(0.5, 0.5 * spread_pd_zvd)
    flat = spread_fo_bare < 0.5 * spread_pd or (spread_fo_bare <= 0.5 and spread_pd <= 0.5)
    if stable and fast and precise and insensitive and flat:
        return "holds"
    if not stable or not insensitive:
        return "does not hold"
    return "holds in part"


def expected(claims):
    by = {c["id"]: c for c in claims}
    want = {}
    fo_unstable = rhp_zeros(KP, KD, MU) > 0
    pd_unstable = rhp_zeros(KP, KD, 1.0) > 0

    def computed(cid):
        assert cid in by, f"claim {cid} missing from the report"
        return by[cid]["computed"]

    kv = KQ / AP
    assert close(numbers(computed("E1a"))[0], kv, 1e-4), ("E1a", computed("E1a"), kv)
    want["E1a"] = "holds" if abs(kv - GAIN) < 0.05 else "does not hold"
    assert close(numbers(computed("E1b"))[0], OMEGA_H ** 2, 1e-6), ("E1b", computed("E1b"))
    want["E1b"] = "holds" if abs(OMEGA_H ** 2 - A2) < 1e-9 * A2 else "does not hold"
    a1 = 2 * XI_H / OMEGA_H
    assert close(numbers(computed("E1c").split("=", 1)[1])[0], a1, 1e-3), ("E1c", computed("E1c"))
    want["E1c"] = "holds" if abs(a1 - A1) < 5e-4 else "does not hold"
    annulus = math.pi * (TABLE1_D ** 2 - TABLE1_ROD ** 2) / 4
    assert close(numbers(computed("E1d").split("=", 1)[1])[0], annulus, 1e-3), computed("E1d")
    want["E1d"] = "holds" if abs(annulus - AP) < 5e-3 * AP else "does not hold"
    # E1e, E1f need Table 1's bulk modulus, mass and discharge coefficient (common/plant's
    # assumptions): their rule on the printed numbers.
    w_t1 = numbers(computed("E1e").split("rad/s")[0].split()[-1])[0]
    want["E1e"] = "holds" if abs(w_t1 - OMEGA_H) < 0.05 * OMEGA_H else "does not hold"
    kq_t1 = numbers(computed("E1f").split("gives", 1)[1])[0]
    want["E1f"] = "holds" if abs(kq_t1 - KQ) < 0.05 * KQ else "cannot be reproduced"

    # S3: the paper's FO-PD on eq. 1 (its flatness matters only for a stable loop).
    assert ("unstable" in computed("S3")) == fo_unstable, ("S3", computed("S3"), fo_unstable)
    if fo_unstable:
        want["S3"] = "does not hold"
    # E25: a type-1 loop has T(0) = 1 whatever its gains, not eq. 25's 1.038.
    dc = float(re.search(r"T\(0\) = ([0-9.e+-]+)", computed("E25")).group(1))
    assert close(dc, 1.0, 1e-3), ("E25", computed("E25"))
    want["E25"] = "holds" if abs(1.0 - CL_DC) < 5e-3 else "does not hold"
    # E28: a ZVD's last impulse at 2 pi / (w sqrt(1 - z^2)), amplitudes 1 : 2K : K^2.
    wd = ZVD_W * math.sqrt(1 - ZVD_Z ** 2)
    t_last = 2 * math.pi / wd
    kk = math.exp(-ZVD_Z * math.pi / math.sqrt(1 - ZVD_Z ** 2))
    amps = [1 / (1 + kk) ** 2, 2 * kk / (1 + kk) ** 2, kk ** 2 / (1 + kk) ** 2]
    got = numbers(computed("E28"))
    assert close(got[0], t_last, 1e-3) and all(close(g, a, 1e-3) for g, a in zip(got[1:], amps)), \
        ("E28", computed("E28"), t_last, amps)
    want["E28"] = "holds" if abs(t_last - ZVD_T) < 5e-5 else "does not hold"
    # S4, F6a, F6c, F7: with an unstable FO-PD loop there is no mode, peak or settling time.
    if fo_unstable:
        want["S4"] = "does not hold"
        want["F6a"] = "cannot be reproduced"
        want["F6c"] = "does not hold"
        want["F7"] = "cannot be reproduced"
    # F6b: the PD loop's step (third order, simulated here).
    assert not pd_unstable, "the paper's PD loop is stable (Routh: 0.04 x 273.8 > 1443 / 436.8)"
    peak = pd_step_peak(KP, KD)
    got_peak = float(re.search(r"peak ([0-9.e+-]+)", computed("F6b")).group(1))
    assert close(got_peak, peak, 2e-3), ("F6b", computed("F6b"), peak)
    want["F6b"] = "holds" if abs(peak - FIG6_PD_PEAK) < 0.05 else "does not hold"
    if "F7pd" in by:
        want["F7pd"] = "—"  # not a claim of the paper

    # Section 2-3 (the tuner's results): each verdict's rule on the printed numbers.
    s31 = computed("S3.1")
    want["S3.1"] = "holds" if s31.startswith("feasible") else "does not hold"
    if "C2" in by:
        c2 = computed("C2")
        if c2.startswith("tuning infeasible"):
            want["C2"] = "cannot be reproduced"
        else:
            o_fo, o_pd, s_fo, s_pd = numbers(c2.replace("(2 %)", ""))[:4]
            want["C2"] = "holds" if o_fo < o_pd and s_fo < s_pd else "does not hold"
    if "C3" in by:
        o0, o1 = numbers(computed("C3"))[:2]
        want["C3"] = "holds" if o0 > 0 and o1 <= 0.5 * o0 else "does not hold"
    if "R" in by:
        spreads = [float(x) for x in re.findall(r"spread ([0-9.e+-]+) points", computed("R"))]
        want["R"] = "holds" if spreads[0] < 0.5 * spreads[1] else "does not hold"
    if "L" in by:
        want["L"] = load_claim_verdict(computed("L"))
    unknown = set(by) - set(want)
    assert not unknown, f"claims {sorted(unknown)} have no expectation in paper_claims.py"
    return want
