// Inverse kinematics per solve on the shipped geometry: random reachable targets (random rods
// within joints.yaml's limits, the feed at the positioning extension -> forward kinematics), each
// solve timed alone; median, p99 and max into a Markdown file it rewrites (BENCH.md).
//   kinematics_bench [--count N] [--out FILE]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "bolter/kinematics/boom.hpp"

namespace bk = bolter::kinematics;

namespace {

struct Row {
  std::string name;
  std::vector<double> us;
  int failures = 0;
  double iterations = 0;
};

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5);
  return v[std::min(i, v.size() - 1)];
}

// refuse: the target mirrored to behind the swing pivot (x' = 2 x_pivot - x), out of the swing's
// reach but within the chain's length, so the whole search runs; a failure is a solve not
// refused as unreachable.
Row run(const bk::Boom& boom, bk::Redundancy mode, const char* name, int count,
        bool refuse = false) {
  std::mt19937 rng(2024);
  Row row{name, {}, 0, 0.0};
  row.us.reserve(static_cast<std::size_t>(count));
  for (int n = 0; n < count; ++n) {
    bk::Extensions s{};
    for (int i = 0; i < bk::kJointCount; ++i) {
      const bk::RodLimits& l = boom.limits()[static_cast<std::size_t>(i)];
      s[static_cast<std::size_t>(i)] =
          std::uniform_real_distribution<double>(l.min_m, l.max_m)(rng);
    }
    s[bk::kDrillFeed] = boom.geometry().positioning_feed_extension_m;
    bk::ToolPose t = boom.forward(s);
    if (refuse) t.position_m.x() = 2.0 * boom.geometry().swing_pivot_m.x() - t.position_m.x();
    bk::IkOptions o;
    o.redundancy = mode;
    const auto t0 = std::chrono::steady_clock::now();
    const bk::IkResult r = boom.inverse(t.position_m, t.direction, o);
    const auto t1 = std::chrono::steady_clock::now();
    row.us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    row.iterations += r.iterations;
    if (r.status != (refuse ? bk::IkStatus::kUnreachable : bk::IkStatus::kOk)) ++row.failures;
  }
  row.iterations /= count;
  return row;
}

}  // namespace

int main(int argc, char** argv) {
  int count = 20000;
  std::string out = "BENCH.md";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--count" && i + 1 < argc) {
      count = std::atoi(argv[++i]);
    } else if (a == "--out" && i + 1 < argc) {
      out = argv[++i];
    } else {
      std::cerr << "usage: kinematics_bench [--count N] [--out FILE]\n";
      return 2;
    }
  }
  if (count < 1) {
    std::cerr << "kinematics_bench: --count must be at least 1\n";
    return 2;
  }
  try {
    const std::string dir = BOLTER_PARAMS_DIR;
    const bk::Boom boom(bk::load_geometry(dir + "/boom-geometry.yaml"),
                        bk::load_joint_limits(dir + "/joints.yaml"));
    (void)run(boom, bk::Redundancy::kFixedFeed, "warm-up", std::min(count, 1000));
    const std::vector<Row> rows = {
        run(boom, bk::Redundancy::kFixedFeed, "fixed feed (default)", count),
        run(boom, bk::Redundancy::kLeastNormStep, "least-norm step", count),
        run(boom, bk::Redundancy::kFixedFeed, "refusal: unreachable (behind the boom)",
            std::max(1, count / 20), true)};
    std::ofstream f(out);
    if (!f) {
      std::cerr << "kinematics_bench: cannot write " << out << "\n";
      return 1;
    }
    f << "# Inverse kinematics per solve\n\n"
      << "Written by `kinematics_bench --count " << count << " --out <file>` (common/kinematics/"
      << "bench/ik_bench.cpp; RelWithDebInfo build). Targets: random rods within joints.yaml's "
      << "limits with the feed at the positioning extension, through forward kinematics, on the "
      << "shipped boom-geometry.yaml; each solve timed alone (steady_clock), seed the middle of "
      << "the limits. The refusal row: the same targets mirrored to behind the swing pivot, within "
         "the chain's length (every start runs out, within the limits and then within the strokes; "
         "a target beyond the chain's length is refused without a search). "
      << std::thread::hardware_concurrency()
      << " CPUs, shared with whatever else runs. Target: <= 50 us per solve.\n\n"
      << "| mode | solves | failures | mean iterations | median us | p99 us | max us |\n"
      << "|---|---|---|---|---|---|---|\n";
    char line[256];
    for (const Row& r : rows) {
      std::snprintf(line, sizeof line, "| %s | %zu | %d | %.1f | %.2f | %.2f | %.2f |\n",
                    r.name.c_str(), r.us.size(), r.failures, r.iterations, percentile(r.us, 0.5),
                    percentile(r.us, 0.99), *std::max_element(r.us.begin(), r.us.end()));
      f << line;
      std::cout << line;
    }
    for (const Row& r : rows) {
      if (r.failures > 0) {
        std::cerr << "kinematics_bench: " << r.failures << " solves failed (" << r.name << ")\n";
        return 1;
      }
    }
  } catch (const std::exception& e) {
    std::cerr << "kinematics_bench: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
