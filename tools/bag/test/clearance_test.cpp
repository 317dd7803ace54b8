// bolter-bag clearance on synthetic two-boom recordings (no DDS): which ticks are compared, the
// least distance and where, and the refusals.
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <bolter/kinematics/clearance.hpp>
#include <cmath>
#include <fstream>
#include <sstream>

#include "bolter/bag/bag_tools.hpp"
#include "bolter/recorder/bag.hpp"
#include "bolter/recorder/sample_codec.hpp"

namespace fs = std::filesystem;
namespace br = bolter::recorder;
namespace bb = bolter::bag;
namespace bk = bolter::kinematics;
namespace msg = bolter::msg;
using ::testing::HasSubstr;

namespace {

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

const fs::path kParams = fs::path(BOLTER_PARAMS_DIR) / "joints.yaml";
const fs::path kGeometry = fs::path(BOLTER_PARAMS_DIR) / "boom-geometry.yaml";

bk::Boom shipped_boom() {
  return bk::Boom(bk::load_geometry(kGeometry.string()), bk::load_joint_limits(kParams.string()));
}

struct Recorded {
  std::vector<std::string> arms = {"right", "left"};
  std::vector<bk::Extensions> poses;  // per tick, both booms at the same rods
  std::optional<std::uint64_t> drop_left_joint6_at;
  bool geometry = true;
};

fs::path write(const std::string& name, const Recorded& r) {
  const fs::path file = fs::temp_directory_path() / (name + std::to_string(::getpid()) + ".bag");
  fs::remove(file);
  br::BagWriter w(file);
  w.add_file("params", "joints.yaml", read(kParams));
  if (r.geometry) w.add_file("geometry", "boom-geometry.yaml", read(kGeometry));
  w.begin();
  std::vector<std::vector<std::byte>> keep;
  std::int64_t n = 0;
  for (const auto& arm : r.arms) {
    const std::string topic = arm.empty() ? "bolter/joint_state" : "bolter/" + arm + "/joint_state";
    const auto t = w.add_topic(topic, "bolter::msg::JointState", "", "q");
    const auto plant = w.add_writer(t, arm + "-plant");
    for (std::uint64_t k = 0; k < r.poses.size(); ++k)
      for (std::uint8_t j = 1; j <= 6; ++j) {
        if (arm == "left" && j == 6 && r.drop_left_joint6_at == k) continue;
        msg::JointState s;
        s.joint(j);
        s.header().tick(k);
        s.position(r.poses[k][j - 1]);
        keep.push_back(br::encode(s));
        ++n;
        w.add_sample({t, plant, n, n, static_cast<std::uint64_t>(n), k, keep.back()});
      }
  }
  w.commit();
  w.finish();
  return file;
}

// Both booms at the same rods are mirror images in y = 0. For links on one side of that plane
// (every endpoint's y of one sign) the least distance between a link set and its mirror image is
// 2 min |y| over the endpoints: |p - R q|^2 = (px-qx)^2 + (py+qy)^2 + (pz-qz)^2 >= (2 min|y|)^2,
// equal for p = q at the endpoint nearest the plane (|y| is linear along a segment).
double mirror_distance(const bk::Boom& boom, const bk::Extensions& s, bool* one_side) {
  double least = std::numeric_limits<double>::infinity();
  int sign = 0;
  *one_side = true;
  for (const auto& seg : bk::links(boom, s))
    for (const auto& p : {seg.a, seg.b}) {
      least = std::min(least, std::abs(p.y()));
      const int sg = p.y() < 0 ? -1 : 1;
      if (sign != 0 && sg != sign) *one_side = false;
      sign = sg;
    }
  return 2.0 * least;
}

}  // namespace

TEST(Clearance, BoomsInMirrorPosesComeTwiceTheirNearestPointsDistanceFromTheCentrePlaneApart) {
  const bk::Boom boom = shipped_boom();
  Recorded r;
  // Four ticks: the middle of every joint's range with the boom swung to four extensions.
  for (const double swing : {0.95, 0.75, 0.55, 0.65}) {
    bk::Extensions s = boom.middle();
    s[1] = boom.limits()[1].min_m + swing * (boom.limits()[1].max_m - boom.limits()[1].min_m);
    r.poses.push_back(s);
  }
  std::vector<double> expected;
  for (const auto& s : r.poses) {
    bool one_side = false;
    expected.push_back(mirror_distance(boom, s, &one_side));
    ASSERT_TRUE(one_side) << "a pose reaching across y = 0: the closed form does not hold";
  }
  const auto least = std::min_element(expected.begin(), expected.end());
  const auto file = write("clearance-mirror", r);
  const auto bag = br::open_recording(file);
  const bb::ClearanceResult c = bb::recorded_clearance(*bag);
  EXPECT_EQ(c.arms, (std::vector<std::string>{"left", "right"}));
  EXPECT_EQ(c.ticks, 4u);
  EXPECT_NEAR(c.least_m, *least, 1e-9);
  EXPECT_EQ(c.tick, static_cast<std::uint64_t>(least - expected.begin()));
  EXPECT_DOUBLE_EQ(c.sample_time_s, 0.001);  // joints.yaml's
  EXPECT_THAT(bb::format_clearance(c), HasSubstr(fmt::format("at tick {}", c.tick)));
  fs::remove(file);
}

TEST(Clearance, ATickWithoutEveryJointOfBothBoomsIsNotCompared) {
  const bk::Boom boom = shipped_boom();
  Recorded r;
  bk::Extensions near = boom.middle(), far = boom.middle();
  near[1] = boom.limits()[1].max_m;  // some swing: whichever is the closer, tick 1 must not count
  far[1] = boom.limits()[1].min_m;
  r.poses = {far, near, far};
  bool one_side = false;
  const double d_far = mirror_distance(boom, far, &one_side);
  const double d_near = mirror_distance(boom, near, &one_side);
  r.drop_left_joint6_at = d_near < d_far ? 1 : 0;  // drop the closer pose's tick
  const auto file = write("clearance-gap", r);
  const auto bag = br::open_recording(file);
  const bb::ClearanceResult c = bb::recorded_clearance(*bag);
  EXPECT_EQ(c.ticks, 2u);
  EXPECT_NE(c.tick, *r.drop_left_joint6_at);
  fs::remove(file);
}

TEST(Clearance, RefusesWhatIsNotATwoBoomRecordingWithItsGeometry) {
  const bk::Boom boom = shipped_boom();
  const auto error = [](const fs::path& file) {
    try {
      (void)bb::recorded_clearance(*br::open_recording(file));
    } catch (const br::BagError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  Recorded one;
  one.arms = {""};
  one.poses = {boom.middle()};
  const auto f1 = write("clearance-one", one);
  EXPECT_THAT(error(f1),
              HasSubstr("the recording holds 0 (one boom, under the plain topic names)"));
  Recorded bare;
  bare.poses = {boom.middle()};
  bare.geometry = false;
  const auto f2 = write("clearance-bare", bare);
  EXPECT_THAT(error(f2),
              HasSubstr("holds no geometry file (record with bolter-recorder --geometry"));
  Recorded gap;
  gap.poses = {boom.middle()};
  gap.drop_left_joint6_at = 0;
  const auto f3 = write("clearance-none", gap);
  EXPECT_THAT(error(f3), HasSubstr("no tick holds every joint state of both booms"));
  for (const auto& f : {f1, f2, f3}) fs::remove(f);
}
