// System tests of the distributed closed loop started by bolter-launch: against the monolithic
// sampled loop (common/simulation), against the offline analysis (common/analysis) with and
// without shaping, and on the nonlinear plant. Each test case is registered as its own ctest
// test (tests/system/CMakeLists.txt) and so runs in its own network namespace.
#include "system_test_support.hpp"

using namespace bolter::system_test;

// ---------------------------------------------------------------- (a) distributed == monolithic
TEST(DistributedEqualsMonolithic, OnCyclone) {
  expect_distributed_equals_monolithic("cyclone.yaml");
}
TEST(DistributedEqualsMonolithic, OnFast) { expect_distributed_equals_monolithic("fast.yaml"); }
TEST(DistributedEqualsMonolithic, OnMixedVendors) {
  expect_distributed_equals_monolithic("mixed.yaml");
}

// The six controllers composed into one process (one participant, six nodes) compute what six
// processes do: the same trajectory as the monolithic loop.
TEST(DistributedEqualsMonolithic, WithTheControllersComposedInOneProcess) {
  expect_distributed_equals_monolithic("composed.yaml");
}
TEST(DistributedEqualsMonolithic, TwoIdenticalRunsAreIdenticalBitForBit) {
  std::vector<std::string> csvs;
  for (int run_no = 0; run_no < 2; ++run_no) {
    const auto dir = fresh_dir(fmt::format("repeat{}", run_no));
    const auto r = launch("cyclone.yaml",
                          fmt::format("--scenario {} --run-dir {} --quiet",
                                      (kSystemDir / "scenarios/move.txt").string(), dir.string()));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    // Compare the deterministic columns as text: %.17g is an exact image of each double.
    // (r/sp are what the emulator observed of the references, not part of the loop.)
    std::ifstream in(dir / "plant.csv");
    std::string header, line, kept;
    std::getline(in, header);
    std::vector<std::string> names;
    std::stringstream hs(header);
    for (std::string n; std::getline(hs, n, ',');) names.push_back(n);
    while (std::getline(in, line)) {
      std::stringstream ls(line);
      size_t i = 0;
      for (std::string cell; std::getline(ls, cell, ','); ++i)
        if (names[i][0] == 'q' || names[i][0] == 'v' || names[i][0] == 'u' || names[i][0] == 'f' ||
            names[i] == "tick")
          kept += cell + ",";
      kept += "\n";
    }
    csvs.push_back(kept);
    fs::remove_all(dir);
  }
  ASSERT_FALSE(csvs[0].empty());
  EXPECT_TRUE(csvs[0] == csvs[1]) << "two lockstep runs of the same scenario differ";
}

// ---------------------------------------------------------------- (b) shaping
// A step on every joint (setpoint x0 from tick 1, x0 + A_j from tick 2, as
// simulation::simulate_step; A_j differs per joint in size and sign, see step-*.yaml), run
// distributed with and without the ZVD shaper. The loop is linear and never saturates here
// (largest command ~ kp (1 + kd wh^mu) |A| = 0.155 (1 + 0.1 sqrt(1000)) 0.25 = 0.16), so the
// overshoot in percent of the step is the same for every amplitude and sign. The prediction is
// the exact continuous unit-step response of each joint's loop (analysis::closed_loop_step), with
// the same shaper in front for the shaped case.
// Tolerance: the distributed loop is the sampled loop (test (a): equal to 1e-9), which differs
// from the continuous one by the zero-order hold, an error of first order in Ts, and by the
// Oustaloup approximation of s^0.5. Simulating this loop (simulate_step, no shaper) at Ts = 1 ms
// and 0.2 ms gives 5.91 % and 5.64 % against 5.43 % continuous: about 0.34 percentage point per
// ms of sample time, 0.48 pp in all at 1 ms, of which ~0.14 pp remain as Ts -> 0 (the
// approximation). 1 pp keeps a factor 2 over that; the predicted reduction must be at least three
// times the tolerance for the comparison to mean anything (checked).
constexpr double kOvershootTolerancePct = 1.0;
constexpr std::array<double, 6> kStepAmplitude = {0.05, -0.10, 0.15, -0.20, 0.10, 0.25};  // m
constexpr double kStepDuration = 1.5;  // s of simulated time

double measured_overshoot_pct(const bl::Recording& rec, int joint, double x0) {
  const double a = kStepAmplitude[static_cast<size_t>(joint - 1)];
  const auto& q = rec.column(fmt::format("q{}", joint));
  const auto& t = rec.column("t_s");
  // From the tick the step reaches the reference (kStepTick), as simulate_step.
  std::vector<double> tt, yy;
  for (size_t k = bolter::simulation::kStepTick; k < rec.rows; ++k) {
    tt.push_back(t[k]);
    yy.push_back(q[k]);
  }
  // The step from where the joint is when the step reaches the reference to the target.
  return bolter::metrics::step_metrics(tt, yy, {.target = x0 + a, .start = std::nullopt})
      .overshoot_pct;
}

double predicted_overshoot_pct(const bs::JointSetup& s, bool shaped) {
  bolter::analysis::StepOptions opt;
  if (shaped) opt.shaper = s.shaper;
  const auto resp = bolter::analysis::closed_loop_step(s.design_plant, s.controller.gains,
                                                       kStepDuration, s.ts_s, opt);
  return bolter::metrics::step_metrics(resp.time_s, resp.output, {.target = 1.0, .start = 0.0})
      .overshoot_pct;
}

TEST(CompositeController, ShapingReducesEachJointsStepOvershootAsPredicted) {
  std::array<bl::Recording, 2> recs;
  const std::array<std::string, 2> deployments = {"step-unshaped.yaml", "step-shaped.yaml"};
  for (size_t i = 0; i < 2; ++i) {
    const auto dir = fresh_dir(fmt::format("step{}", i));
    const auto r = launch(deployments[i], fmt::format("--duration {} --run-dir {} --quiet",
                                                      kStepDuration, dir.string()));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    recs[i] = bl::read_recording(dir / "plant.csv");
    fs::remove_all(dir);
  }
  const auto params = default_params();
  const auto x0 = bs::initial_positions(params, "home");
  for (int j = 1; j <= kJoints; ++j) {
    const auto setup = bs::joint_setup(params.joint(j));
    ASSERT_TRUE(setup.shaper.has_value()) << "the default parameters shape every joint";
    const double x = x0[static_cast<size_t>(j - 1)];
    const double m_off = measured_overshoot_pct(recs[0], j, x);
    const double m_on = measured_overshoot_pct(recs[1], j, x);
    const double p_off = predicted_overshoot_pct(setup, false);
    const double p_on = predicted_overshoot_pct(setup, true);
    std::cout << fmt::format(
        "joint {}: overshoot without shaper {:.3f} % (predicted {:.3f} %), "
        "with ZVD {:.3f} % (predicted {:.3f} %)\n",
        j, m_off, p_off, m_on, p_on);
    EXPECT_NEAR(m_off, p_off, kOvershootTolerancePct) << "joint " << j;
    EXPECT_NEAR(m_on, p_on, kOvershootTolerancePct) << "joint " << j;
    EXPECT_NEAR(m_off - m_on, p_off - p_on, 2 * kOvershootTolerancePct) << "joint " << j;
    EXPECT_GT(p_off - p_on, 3 * kOvershootTolerancePct)
        << "joint " << j << ": the predicted reduction is too small for this test to mean anything";
  }
}

// The physical preset: six nonlinear Table 1 cylinders in the emulator, FO-PD gains tuned at
// configure time on their small-signal model (tests/system/params/nonlinear.yaml). The planned
// move (0.1 m on every joint, finished after ~0.5 s) must be followed to within the 2 % settling
// band of its step by the end of the 0.8 s scenario, in both directions (extending and
// retracting differ in a single-rod cylinder).
TEST(NonlinearPlant, FollowsAPlannedMoveOnEveryJoint) {
  const auto dir = fresh_dir("nonlinear");
  const auto scenario_file = kSystemDir / "scenarios/move.txt";
  const auto r = launch("nonlinear.yaml", fmt::format("--scenario {} --run-dir {} --quiet",
                                                      scenario_file.string(), dir.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr(" lockstep_timeouts=0 ")) << r.output;
  const auto rec = bl::read_recording(dir / "plant.csv");
  const auto sc = bl::parse_scenario_file(scenario_file);
  const auto x0 = bs::initial_positions(
      bolter::config::load_params((kSystemDir / "params/nonlinear.yaml").string()), "home");
  for (int j = 1; j <= kJoints; ++j) {
    const auto idx = static_cast<size_t>(j - 1);
    const double target = sc.steps[0].goal.targets[idx];
    const auto m = bolter::metrics::step_metrics(
        rec.column("t_s"), rec.column(fmt::format("q{}", j)), {.target = target, .start = x0[idx]});
    EXPECT_TRUE(m.settling_time_2pct_s.has_value())
        << "joint " << j << ": steady-state error " << m.steady_state_error << " m";
  }
  fs::remove_all(dir);
}
