#!/usr/bin/env python3
"""Integration tests of the real bolter-analyze binary: cli_test.py BINARY CASE.

Every case runs the binary in --json mode, requires stdout to be exactly one JSON object, and
checks invariants of the result (never numbers copied from an earlier run).
"""
import json
import math
import os
import re
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import paper_claims  # noqa: E402

BIN = sys.argv[1]
CASE = sys.argv[2]

# A loop that is stable by construction: the integer PD tuned to 60 deg at 15 rad/s comes from
# the tuner itself in the cases that need it; this fixed one has Kp Kv = 13.5 1/s well under the
# P-only limit 2 zeta_h wh = 17.5 1/s and a derivative lead, so it is stable with margin.
STABLE_PD = "pd:kp=0.3,kd=0.05"
PAPER_FOPD = "fopd:kp=32,kd=0.189,mu=0.308"
STEP_KEYS = ["stable", "peak", "overshoot_pct", "peak_time_s", "rise_time_s",
             "settling_time_2pct_s", "settling_time_5pct_s", "steady_state_error"]
METRIC_KEYS = STEP_KEYS[1:]
STABILITY_KEYS = ["stable", "rhp_roots", "phase_margin_deg", "gain_crossover_rad_s",
                  "gain_margin_db", "phase_crossover_rad_s"]


def run(*args, expect_ok=True):
    proc = subprocess.run([BIN, *args, "--json"], capture_output=True, text=True, timeout=300)
    try:
        obj = json.loads(proc.stdout)  # the WHOLE stdout must be one JSON value
    except json.JSONDecodeError as e:
        fail(f"stdout of {args} is not exactly one JSON object ({e}):\n{proc.stdout!r}\n"
             f"stderr: {proc.stderr}")
    if not isinstance(obj, dict):
        fail(f"stdout of {args} is JSON but not an object: {obj!r}")
    if expect_ok and proc.returncode != 0:
        fail(f"{args} exited {proc.returncode}: {proc.stderr}")
    return proc, obj


def fail(msg):
    print("FAIL:", msg, file=sys.stderr)
    sys.exit(1)


def check(cond, msg):
    if not cond:
        fail(msg)


def require_keys(obj, keys, what):
    for k in keys:
        check(k in obj, f"{what}: key {k!r} missing in {sorted(obj)}")


def case_step_continuous():
    _, j = run("step", "--plant", "paper", "--controller", STABLE_PD)
    require_keys(j, STEP_KEYS, "step")
    check(j["stable"] is True, "a stable PD must be reported stable")
    # The plant integrates, so a stable loop's final value is the setpoint; the automatic record
    # lasts 14 time constants of the slowest root, leaving e^-14 ~ 1e-6 of its residue.
    check(abs(j["steady_state_error"]) < 1e-5, f"steady-state error {j['steady_state_error']}")
    check(j["overshoot_pct"] >= 0.0, "overshoot is floored at 0")
    check(j["peak"] >= 1.0 - 1e-6, "the peak of a unit step that settles at 1 is >= 1")
    check(0 < j["rise_time_s"] < j["settling_time_2pct_s"], "rise before 2 % settling")
    check(j["settling_time_5pct_s"] <= j["settling_time_2pct_s"], "5 % band settles first")


def case_step_sampled_matches_continuous():
    _, c = run("step", "--plant", "paper", "--controller", STABLE_PD)
    _, s = run("step", "--plant", "paper", "--controller", STABLE_PD, "--ts", "1e-4")
    check(s["mode"] == "sampled" and c["mode"] == "continuous", "modes")
    check(s["stable"] is True and abs(s["steady_state_error"]) < 1e-5,
          f"sampled loop settles: {s['steady_state_error']}")
    # At Ts = 0.1 ms the sampled response is within ~1e-3 of the continuous one (simulation's
    # convergence test), so the peaks agree to well within 1 %.
    check(abs(s["peak"] - c["peak"]) < 0.01, f"peaks {s['peak']} vs {c['peak']}")


def case_step_feedforward_tracking():
    # Eq. 1 with the paper's coefficients: Kv = 45.1. A ramp of v through the PD loop settles at
    # the error v / (Kp Kv) (final-value theorem; the derivative term vanishes at s -> 0), with
    # the velocity feed-forward 1/Kv at 0 (the plant's integrator makes the sensitivity 0 at DC).
    # The record is 14 time constants of the slowest root: what is left of the transient is
    # below e^-14 ~ 1e-6 of the error, hence the tolerances.
    v = 0.1
    _, plain = run("step", "--plant", "paper", "--controller", STABLE_PD, "--ts", "1e-3")
    _, j = run("step", "--plant", "paper", "--controller", STABLE_PD, "--ts", "1e-3",
               "--feedforward", "--ramp-velocity", str(v))
    t = j["tracking"]
    predicted = v / (0.3 * 45.1)
    check(abs(t["predicted_error_without_m"] - predicted) < 1e-12 * predicted,
          f"predicted {t['predicted_error_without_m']} vs {predicted}")
    check(abs(t["error_without_m"] - predicted) < 1e-4 * predicted,
          f"ramp error without feed-forward {t['error_without_m']} vs v/(Kp Kv) = {predicted}")
    check(abs(t["error_with_m"]) < 1e-4 * predicted, f"with feed-forward {t['error_with_m']}")
    check(abs(t["feedforward_velocity_gain"] - 1 / 45.1) < 1e-12, "gain 1/Kv")
    check("unchanged" in t["poles"], "the poles note")
    # The step itself has no velocity to feed forward: its figures are the same.
    check(j["peak"] == plain["peak"] and j["settling_time_2pct_s"] == plain["settling_time_2pct_s"],
          "step figures changed by --feedforward")
    _, a = run("step", "--plant", "paper", "--controller", STABLE_PD, "--ts", "1e-3",
               "--feedforward-acceleration")
    # 2 zeta_h / (omega_h Kv) = 0.04 / 45.1 (eq. 1's s coefficient over Kv).
    check(abs(a["tracking"]["feedforward_acceleration_gain"] - 0.04 / 45.1) < 1e-12, "acc gain")
    proc, e = run("step", "--plant", "paper", "--controller", STABLE_PD, "--feedforward",
                  expect_ok=False)
    check(proc.returncode == 2 and "--ts" in e.get("error", ""),
          f"continuous --feedforward: exit {proc.returncode}, {e.get('error')!r}")
    _, st = run("stability", "--plant", "paper", "--controller", STABLE_PD)
    check("does not change" in st.get("feedforward", ""), "stability notes the feed-forward")


def case_step_unstable_has_null_metrics():
    _, j = run("step", "--plant", "paper", "--controller", PAPER_FOPD)
    require_keys(j, STEP_KEYS, "step")
    check(j["stable"] is False, "the paper's FO-PD on eq. 1 has RHP roots (stability case)")
    for k in METRIC_KEYS:
        check(j[k] is None, f"{k} must be null for an unstable loop, got {j[k]}")


def case_step_sampled_divergence_is_unstable():
    # Ts = 0.1 s puts the Nyquist frequency (31 rad/s) barely above wh = 20.9 rad/s and adds a
    # ZOH lag of w Ts / 2 of the order of a radian near the crossover: the sampled loop diverges
    # although the continuous one is stable; the tool must say so instead of giving metrics.
    _, c = run("step", "--plant", "paper", "--controller", STABLE_PD)
    _, s = run("step", "--plant", "paper", "--controller", STABLE_PD, "--ts", "0.1")
    check(c["stable"] is True, "continuous loop stable")
    check(s["stable"] is False, f"sampled at 0.1 s reported stable: {s}")
    check(abs(s["final_output"] - 1.0) > 1.0, "the record indeed ends far from the setpoint")
    for k in METRIC_KEYS:
        check(s[k] is None, f"{k} must be null for a diverging sampled loop")


def case_step_writes_csv_and_plot():
    with tempfile.TemporaryDirectory() as d:
        csv = os.path.join(d, "step.csv")
        png = os.path.join(d, "step.png")
        _, j = run("step", "--plant", "paper", "--controller", STABLE_PD, "--ts", "1e-3",
                   "--shaper", "auto:zvd", "--csv", csv, "--plot", png)
        with open(csv) as f:
            lines = f.read().splitlines()
        check(lines[0].split(",")[:4] == ["t_s", "setpoint_m", "reference_m", "position_m"],
              f"csv header {lines[0]}")
        check(len(lines) - 1 == j["samples"], "one csv row per sample")
        with open(png, "rb") as f:
            check(f.read(8) == b"\x89PNG\r\n\x1a\n", "plot is a PNG")
        check(abs(sum(j["shaper"]["amplitudes"]) - 1.0) < 1e-12, "auto ZVD has unit DC gain")
        rows = [[float(c) for c in line.split(",")] for line in lines[1:]]
        t = [r[0] for r in rows]
        y = [r[3] for r in rows]
        over, settle, error = step_figures(t, y, 0.0, 1.0, 0.02)
        check(abs(j["overshoot_pct"] - over) < 1e-9, f"overshoot {j['overshoot_pct']} vs {over}")
        check(settle is not None and abs(j["settling_time_2pct_s"] - settle) < 1e-9,
              f"2 % settling {j['settling_time_2pct_s']} vs {settle}")
        check(abs(j["steady_state_error"] - error) < 1e-12, f"error {j['steady_state_error']}")


def step_figures(t, y, start, target, band):
    """Overshoot (%), settling time and steady-state error of the record t, y.

    An independent check of the binary's figures, by the same definition
    (common/metrics/README.md): relative to the target, the sampled peak beyond it, the last exit
    from the band |y - target| <= band |target - start| interpolated linearly, from t[0].
    """
    step = target - start
    over = 100.0 * max(0.0, max((yk - target) / step for yk in y))
    out = [k for k, yk in enumerate(y) if abs(yk - target) > band * abs(step)]
    if not out:
        settle = 0.0
    elif out[-1] == len(y) - 1:
        settle = None
    else:
        k = out[-1]
        edge = target + (band if y[k] > target else -band) * abs(step)
        settle = t[k] + (edge - y[k]) / (y[k + 1] - y[k]) * (t[k + 1] - t[k]) - t[0]
    return over, settle, target - y[-1]


def case_stability_unstable_gain():
    # kp = 1000: Kp Kv = 45100 1/s, far beyond the P-only limit; the PD's lead cannot save a
    # crossover that high above wh (plant phase near -270 deg there).
    _, j = run("stability", "--plant", "paper", "--controller", "pd:kp=1000,kd=0.0001")
    require_keys(j, STABILITY_KEYS, "stability")
    check(j["stable"] is False, "huge kp must be unstable")
    check(len(j["rhp_roots"]) > 0, "unstable loop lists its RHP roots")
    for r in j["rhp_roots"]:
        check(len(r) == 2 and r[0] >= 0.0, f"rhp root {r} is [re >= 0, im]")


def case_stability_stable():
    _, j = run("stability", "--plant", "paper", "--controller", STABLE_PD)
    require_keys(j, STABILITY_KEYS, "stability")
    check(j["stable"] is True and j["rhp_roots"] == [], "stable PD")
    check(0 < j["phase_margin_deg"] < 180, "phase margin in (0, 180)")


def tune_roundtrip(extra, wcg, pm):
    _, t = run("tune", "--plant", "paper", "--wcg", str(wcg), "--pm", str(pm), *extra)
    check(t["feasible"] is True, f"spec ({wcg}, {pm}) feasible: {t}")
    for k in ["kp", "kd", "mu", "gain_crossover_rad_s", "phase_margin_deg", "phase_slope"]:
        check(k in t, f"tune key {k}")
    _, s = run("stability", "--plant", "paper", "--controller", t["controller"])
    check(abs(s["phase_margin_deg"] - pm) < 1e-6, f"PM {s['phase_margin_deg']} vs {pm}")
    check(abs(s["gain_crossover_rad_s"] - wcg) / wcg < 1e-6,
          f"crossover {s['gain_crossover_rad_s']} vs {wcg}")
    return t, s


def case_tune_fopd_roundtrip():
    t, s = tune_roundtrip([], 15.0, 60.0)
    check(t["type"] == "fopd" and 0.0 < t["mu"] < 2.0, "fopd with mu in (0, 2)")
    # Flat phase (constraint 12) at the crossover.
    check(abs(t["phase_slope"]) < 1e-6, f"phase slope {t['phase_slope']}")
    check(abs(s["phase_slope_rad_per_rad_s"]) < 1e-6, "stability sees the same flat phase")


def case_tune_pd_roundtrip():
    t, _ = tune_roundtrip(["--pd"], 12.0, 55.0)
    check(t["type"] == "pd" and t["mu"] == 1.0, "integer PD")


def case_tune_infeasible():
    # Section 3.1's range mu <= 1 cannot flatten the phase at 15 rad/s (the plant's phase falls
    # too steeply there; see the paper report).
    proc, j = run("tune", "--plant", "paper", "--wcg", "15", "--pm", "60", "--mu-max", "1",
                  expect_ok=False)
    check(proc.returncode != 0, "infeasible spec exits non-zero")
    check(j.get("feasible") is False, "feasible: false")
    check(isinstance(j.get("reason"), str) and j["reason"], "a reason is given")
    check(j["reason"] in proc.stderr, "the reason is also on stderr")


def case_shaper_types():
    with tempfile.TemporaryDirectory() as d:
        for t in ["zv", "zvd", "zvdd", "ei", "ei2", "ei3", "mzv"]:
            png = os.path.join(d, t + ".png")
            _, j = run("shaper", "--type", t, "--w", "345.8105", "--zeta", "0.0176",
                       "--sensitivity", png)
            a, ts = j["amplitudes"], j["times_s"]
            check(abs(sum(a) - 1.0) < 1e-12, f"{t}: amplitudes sum to {sum(a)}")
            check(all(x > 0 for x in a), f"{t}: positive amplitudes")
            check(ts[0] == 0.0 and all(b > a_ for a_, b in zip(ts, ts[1:])), f"{t}: times")
            check(j["duration_s"] == ts[-1], f"{t}: duration is the last impulse time")
            with open(png, "rb") as f:
                check(f.read(4) == b"\x89PNG", f"{t}: sensitivity plot")
            if t in ("zv", "zvd", "zvdd", "mzv"):
                check(j["residual_vibration_at_design"] < 1e-9, f"{t}: zero vibration at design")


def case_paper_report():
    with tempfile.TemporaryDirectory() as d:
        _, j = run("paper", "--out", d)
        report = os.path.join(d, "report.md")
        with open(report) as f:
            text = f.read()
        check("Summary of claims" in text, "report has its summary")
        check("## 5. Load robustness" in text, "report has its load-robustness section")
        check(j["tuning"]["load_robustness"]["verdict"] in ("holds", "holds in part",
                                                            "does not hold"),
              "the load section's verdict is in the JSON")
        check(len(j["plots"]) >= 5, "several plots")
        for p in j["plots"]:
            with open(os.path.join(d, p), "rb") as f:
                check(f.read(4) == b"\x89PNG", f"{p} is a PNG")
            check(f"({p})" in text, f"report links {p}")
        # Every verdict and its numbers against paper_claims.py's own computation.
        try:
            want = paper_claims.expected(j["claims"])
        except AssertionError as e:
            fail(f"the report's numbers differ from the independent computation: {e}")
        for c in j["claims"]:
            check(c["verdict"] == want[c["id"]],
                  f"claim {c['id']}: verdict {c['verdict']!r}, expected {want[c['id']]!r} "
                  f"({c['computed']})")
            check(f"| {c['id']} | " in text and f"**{c['verdict']}**" in text,
                  f"the summary table lacks claim {c['id']} with its verdict")


def case_bench_load():
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "load.md")
        _, j = run("bench-load", "--out", out)
        with open(out) as f:
            text = f.read()
        # 3 laws x 2 shapers x 2 feed-forwards x 2 plants x 3 payloads x 3 gains.
        check(j["cases"] == 216, f"216 cases, got {j['cases']}")
        rows = [l for l in text.splitlines() if l.startswith("| PD |") or
                l.startswith("| FO-PD^μ |") or l.startswith("| FO-PI^λD^μ |")]
        grid = text.split("## Every case", 1)[1]
        check(grid.count("\n| ") == 216 + 1, "one row per case below the header")
        check(len(rows) > 216, "summary rows as well as the grid")
        check(f"**{j['verdict']}**" in text, "the file states the verdict")
        # PD's error under load on eq. 1 at gain x 0.7 is the worst: -F c / (Kp Kv 0.7) with
        # c = 2 zh / (wh m_t) (eq. 1's load path), Kv = 45.1e-3 per unit command, F = 1500 N.
        wh = math.sqrt(436.81)
        c = 2 * (0.04 * wh / 2) / (wh * 2000.0)
        kp = float(re.search(r"\| PD \| ([0-9.e+-]+) \|", text).group(1))
        want = 1500.0 * c / (kp * 45.1e-3 * 0.7)
        check(abs(j["pd_worst_load_error_m"] - want) < 1e-3 * want,
              f"PD's worst load error {j['pd_worst_load_error_m']} vs closed form {want}")


BAD_INPUT = {
    "bad_number": (["stability", "--controller", "fopd:kp=abc,kd=0.189,mu=0.308"], "kp"),
    "unknown_key": (["stability", "--controller", "fopd:kp=32,kd=0.189,mu=0.3,foo=1"], "foo"),
    "mu_out_of_range": (["stability", "--controller", "fopd:kp=32,kd=0.189,mu=2.5"], "mu"),
    "missing_kp": (["stability", "--controller", "fopd:kd=0.189,mu=0.308"], "kp"),
    "unknown_plant_file": (["stability", "--plant", "/nonexistent/plant.yaml",
                            "--controller", STABLE_PD], "/nonexistent/plant.yaml"),
    "nan_wcg": (["tune", "--wcg", "nan", "--pm", "60"], "--wcg"),
    "nan_gain": (["step", "--controller", "pd:kp=nan,kd=0.1"], "kp"),
    "nan_ts": (["step", "--controller", STABLE_PD, "--ts", "nan"], "--ts"),
    "negative_ts": (["step", "--controller", STABLE_PD, "--ts", "-1e-3"], "--ts"),
    "bad_shaper": (["step", "--controller", STABLE_PD, "--shaper", "zvd:w=10"], "zeta"),
    "bad_zeta": (["shaper", "--type", "zvd", "--w", "10", "--zeta", "1.5"], "--zeta"),
    "unknown_shaper": (["shaper", "--type", "foo", "--w", "10", "--zeta", "0.1"], "foo"),
    "unknown_option": (["stability", "--controller", STABLE_PD, "--bogus"], "bogus"),
    "pm_out_of_range": (["tune", "--wcg", "10", "--pm", "200"], "--pm"),
    "bench_load_pm": (["bench-load", "--out", os.devnull, "--pm", "200"], "--pm"),
    "auto_on_unstable": (["step", "--controller", PAPER_FOPD, "--shaper", "auto:zvd"], "stable"),
}


# A parameter file of the services' schema (common/config): every joint the paper's eq. 1 plant
# with the file's FO-PD; joint 2 ("swing") overrides its plant gain and its gains. Ts = 2 ms so
# that a test can tell the file's sample time from the 1 ms default.
JOINTS_FILE = """version: 1
defaults:
  sample_time_s: 0.002
  plant: {model: linear, preset: paper, gain_scale: 1.0}
  controller:
    type: fopd
    gains: {kp: 0.155, kd: 0.1, mu: 0.5}
    approximation: {method: oustaloup, order: 5, band_low_rad_s: 0.01, band_high_rad_s: 1000.0}
    output_limits: {min: -1.0, max: 1.0}
  shaper: {type: zvd, design: auto}
  limits: {position_min_m: 0.02, position_max_m: 1.08, velocity_max_m_s: 0.25,
           acceleration_max_m_s2: 1.0, stop_deceleration_m_s2: 2.0}
joints:
  1: {name: lift}
  2:
    name: swing
    plant: {gain_scale: 2.0}
    controller: {gains: {kp: 0.1, kd: 0.05, mu: 0.7}}
  3: {name: extend}
  4: {name: tilt}
  5: {name: drill_swing}
  6: {name: feed}
"""
# Eq. 1 as printed (the `paper` preset): Kv / (s (s^2 / wh^2 + 2 zeta_h / wh s + 1)).
PAPER_KV, PAPER_WH2, PAPER_2ZETA_OVER_WH = 45.1, 436.81, 0.04


def joints_file(work):
    path = os.path.join(work, "joints.yaml")
    with open(path, "w") as f:
        f.write(JOINTS_FILE)
    return path


def fopd_loop_margin(kp, kd, mu, gain_scale):
    """Gain crossover and phase margin of kp (1 + kd s^mu) * gain_scale * eq. 1, from the
    closed-form frequency response: |L| = 1 by bisection (|L| falls through 1 once here), the
    phase summed from its continuous parts (no wrapping)."""
    def controller(w):  # 1 + kd (jw)^mu
        lead = kd * w**mu
        return complex(1 + lead * math.cos(mu * math.pi / 2), lead * math.sin(mu * math.pi / 2))

    def mag(w):
        g = gain_scale * PAPER_KV / (1j * w * complex(1 - w * w / PAPER_WH2,
                                                      PAPER_2ZETA_OVER_WH * w))
        return abs(kp * controller(w) * g)
    lo, hi = 1e-3, 1e4
    check(mag(lo) > 1 > mag(hi), "the test loop crosses |L| = 1 in (1e-3, 1e4) rad/s")
    for _ in range(200):
        mid = math.sqrt(lo * hi)
        lo, hi = (mid, hi) if mag(mid) > 1 else (lo, mid)
    w = math.sqrt(lo * hi)
    c = controller(w)
    arg_c = math.atan2(c.imag, c.real)  # the lead's phase is in (0, mu pi / 2): no wrap
    arg_g = -math.pi / 2 - math.atan2(PAPER_2ZETA_OVER_WH * w, 1 - w * w / PAPER_WH2)
    return w, 180.0 + math.degrees(arg_c + arg_g)


def case_joint_as_deployed_stability():
    with tempfile.TemporaryDirectory() as work:
        params = joints_file(work)
        for joint, (kp, kd, mu, scale) in (("1", (0.155, 0.1, 0.5, 1.0)),
                                           ("swing", (0.1, 0.05, 0.7, 2.0))):
            _, out = run("stability", "--params", params, "--joint", joint)
            wcg, pm = fopd_loop_margin(kp, kd, mu, scale)
            check(out["stable"] and abs(out["gain_crossover_rad_s"] - wcg) < 1e-6 * wcg
                  and abs(out["phase_margin_deg"] - pm) < 1e-6,
                  f"joint {joint}: crossover {out['gain_crossover_rad_s']} rad/s, margin "
                  f"{out['phase_margin_deg']} deg; closed form {wcg} rad/s, {pm} deg")
            check(out["gains_source"] == "file" and "of " + params in out["joint"],
                  f"joint {joint}: the result names the joint and its file ({out['joint']})")


def zvd_closed_form(omega, zeta):
    """ZVD on (omega, zeta): impulses at 0, T/2, T (T the damped period), amplitudes
    [1, 2K, K^2] / (1 + K)^2 with K = exp(-zeta pi / sqrt(1 - zeta^2))."""
    wd = omega * math.sqrt(1 - zeta * zeta)
    k = math.exp(-zeta * math.pi / math.sqrt(1 - zeta * zeta))
    return [0.0, math.pi / wd, 2 * math.pi / wd], [a / (1 + k) ** 2 for a in (1, 2 * k, k * k)]


def case_joint_as_deployed_step_and_shaper():
    with tempfile.TemporaryDirectory() as work:
        params = joints_file(work)
        for joint in ("1", "swing"):
            _, stab = run("stability", "--params", params, "--joint", joint)
            re_p, im_p = stab["dominant_root"]
            omega = math.hypot(re_p, im_p)
            times, amps = zvd_closed_form(omega, -re_p / omega)
            _, sh = run("shaper", "--params", params, "--joint", joint)
            _, step = run("step", "--params", params, "--joint", joint)
            for what, shaper in (("shaper", sh), ("step's shaper", step["shaper"])):
                check(shaper["type"] == "zvd"
                      and all(abs(a - b) < 1e-9 for a, b in zip(shaper["times_s"], times))
                      and all(abs(a - b) < 1e-9 for a, b in zip(shaper["amplitudes"], amps)),
                      f"joint {joint}: {what} {shaper['times_s']} {shaper['amplitudes']} is ZVD "
                      f"on the loop's dominant mode (closed form {times} {amps})")
            check(step["mode"] == "sampled" and step["ts_s"] == 0.002,
                  f"joint {joint}: the step is the sampled loop at the file's 2 ms "
                  f"({step['mode']}, {step['ts_s']})")
            check(abs(step["final_output"] - 1.0) < 0.02, f"joint {joint}: the step arrives")
        # Joint 1 is the paper plant with the file's gains, realisation, limits and Ts: the
        # command-line specs that say the same give the same sampled response.
        _, sh = run("shaper", "--params", params, "--joint", "1")
        _, by_file = run("step", "--params", params, "--joint", "lift")
        _, by_spec = run("step", "--plant", "paper", "--ts", "0.002", "--controller",
                         "fopd:kp=0.155,kd=0.1,mu=0.5,approx=oustaloup,order=5,wb=0.01,wh=1000,"
                         "umin=-1,umax=1", "--shaper",
                         f"zvd:w={sh['omega_rad_s']!r},zeta={sh['zeta']!r}")
        for k in METRIC_KEYS + ["final_output"]:
            a, b = by_file[k], by_spec[k]
            check(a == b or (a is not None and b is not None and abs(a - b) < 1e-12),
                  f"joint 1 as deployed and as specs: {k} {a} vs {b}")


def case_joint_selection_errors():
    with tempfile.TemporaryDirectory() as work:
        params = joints_file(work)
        for args, words in ((["stability", "--params", params], "--joint"),
                            (["stability", "--joint", "1"], "--params"),
                            (["step", "--params", params, "--joint", "elbow"], "'elbow'"),
                            (["step", "--params", params, "--joint", "1", "--ts", "0.01"],
                             "--ts cannot be given"),
                            (["stability", "--params", params, "--joint", "2", "--controller",
                              STABLE_PD], "--controller cannot be given"),
                            (["shaper", "--params", params, "--joint", "2", "--w", "3"],
                             "--w cannot be given"),
                            (["stability", "--params", os.path.join(work, "none.yaml"),
                              "--joint", "1"], "none.yaml")):
            proc, out = run(*args, expect_ok=False)
            check(proc.returncode == 2 and words in out.get("error", ""),
                  f"{args}: exit {proc.returncode}, error {out.get('error')!r} names {words!r}")


def case_bad_input(name):
    args, needle = BAD_INPUT[name]
    proc, j = run(*args, expect_ok=False)
    check(proc.returncode != 0, f"{name}: exit code 0")
    check("error" in j, f"{name}: JSON has no 'error': {j}")
    check(needle in j["error"], f"{name}: error {j['error']!r} does not name {needle!r}")
    check(needle in proc.stderr, f"{name}: stderr {proc.stderr!r} does not name {needle!r}")


CASES = {
    "step_continuous": case_step_continuous,
    "step_sampled_matches_continuous": case_step_sampled_matches_continuous,
    "step_unstable_has_null_metrics": case_step_unstable_has_null_metrics,
    "step_feedforward_tracking": case_step_feedforward_tracking,
    "step_sampled_divergence_is_unstable": case_step_sampled_divergence_is_unstable,
    "step_writes_csv_and_plot": case_step_writes_csv_and_plot,
    "stability_unstable_gain": case_stability_unstable_gain,
    "stability_stable": case_stability_stable,
    "tune_fopd_roundtrip": case_tune_fopd_roundtrip,
    "tune_pd_roundtrip": case_tune_pd_roundtrip,
    "tune_infeasible": case_tune_infeasible,
    "shaper_types": case_shaper_types,
    "paper_report": case_paper_report,
    "bench_load": case_bench_load,
    "joint_as_deployed_stability": case_joint_as_deployed_stability,
    "joint_as_deployed_step_and_shaper": case_joint_as_deployed_step_and_shaper,
    "joint_selection_errors": case_joint_selection_errors,
}

if __name__ == "__main__":
    if CASE == "list":
        print(";".join(list(CASES) + ["bad_input_" + n for n in BAD_INPUT]))
    elif CASE.startswith("bad_input_"):
        case_bad_input(CASE[len("bad_input_"):])
    else:
        CASES[CASE]()
    print("ok", CASE)
