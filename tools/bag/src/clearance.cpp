// How close a two-boom recording's booms came (bag_tools.hpp).
#include <fmt/format.h>

#include <array>
#include <bolter/kinematics/clearance.hpp>
#include <bolter/transport/catalogue.hpp>
#include <cmath>
#include <limits>
#include <map>

#include "bolter/bag/bag_tools.hpp"
#include "recorded.hpp"

namespace bolter::bag {
namespace msg = bolter::msg;

namespace {

// One boom's recorded rod extensions per tick; `have` marks the joints seen at that tick.
struct Pose {
  kinematics::Extensions s{};
  unsigned have = 0;
};
constexpr unsigned kAllJoints = (1u << kinematics::kJointCount) - 1;

std::map<std::uint64_t, Pose> poses(const Recording& bag, const std::string& topic) {
  std::map<std::uint64_t, Pose> out;
  for (const auto& st : samples_of<msg::JointState>(bag, topic)) {
    const int j = st.joint();
    if (j < 1 || j > kinematics::kJointCount)
      throw recorder::BagError(fmt::format("{}: {}: joint {} (a boom has joints 1..{})",
                                           bag.file().string(), topic, j, kinematics::kJointCount));
    if (!std::isfinite(st.position()))
      throw recorder::BagError(
          fmt::format("{}: {}: joint {} at tick {}: position {} is not a "
                      "finite number",
                      bag.file().string(), topic, j, st.header().tick(), st.position()));
    Pose& p = out[st.header().tick()];
    p.s[static_cast<std::size_t>(j - 1)] = st.position();  // a re-delivery holds the same value
    p.have |= 1u << (j - 1);
  }
  return out;
}

}  // namespace

ClearanceResult recorded_clearance(const Recording& bag, const Progress& progress) {
  ClearanceResult r;
  r.arms = recorded_arms(bag);
  if (r.arms.size() != 2)
    throw recorder::BagError(
        fmt::format("{}: clearance compares a machine's two booms; the recording holds {} ({})",
                    bag.file().string(), r.arms.size(),
                    r.arms.empty() ? std::string("one boom, under the plain topic names")
                                   : fmt::format("{}", fmt::join(r.arms, ", "))));
  const auto geometry_text = stored_file(bag, "geometry", "geometry file", [](const auto& t) {
    (void)kinematics::parse_geometry(t, "geometry.yaml");
  });
  if (!geometry_text)
    throw recorder::BagError(bag.file().string() +
                             ": the recording holds no geometry file (record with "
                             "bolter-recorder --geometry FILE)");
  const std::string params_text = checked_recorded_params(bag);
  const config::Params params = config::parse_params(params_text, "params.yaml");
  r.sample_time_s = params.sample_time_s();
  const kinematics::Limits limits = kinematics::joint_limits(params, "params.yaml");
  // Each recorded arm's boom is the geometry file's boom of its name, as the planner's.
  const kinematics::Geometry g = kinematics::parse_geometry(*geometry_text, "geometry.yaml");
  const kinematics::Boom first(kinematics::boom_geometry(g, r.arms[0]), limits),
      second(kinematics::boom_geometry(g, r.arms[1]), limits);
  const auto a = poses(bag, transport::arm_topic(r.arms[0], "bolter/joint_state"));
  const auto b = poses(bag, transport::arm_topic(r.arms[1], "bolter/joint_state"));
  std::uint64_t done = 0;
  for (const auto& [tick, pa] : a) {
    if (progress && ++done % 4096 == 0) progress(done, a.size());
    const auto it = b.find(tick);
    if (pa.have != kAllJoints || it == b.end() || it->second.have != kAllJoints) continue;
    const kinematics::Separation sep = kinematics::separation(
        kinematics::links(first, pa.s), kinematics::links(second, it->second.s));
    ++r.ticks;
    if (sep.distance_m < r.least_m) {
      r.least_m = sep.distance_m;
      r.tick = tick;
      r.link_a = sep.link_a;
      r.link_b = sep.link_b;
    }
  }
  if (progress) progress(a.size(), a.size());
  if (r.ticks == 0)
    throw recorder::BagError(bag.file().string() +
                             ": no tick holds every joint state of both booms");
  return r;
}

std::string format_clearance(const ClearanceResult& r) {
  return fmt::format(
      "booms {} and {}: least distance between their links {:.4f} m at tick {} (t = {:.3f} s), "
      "{}'s {} to {}'s {}; {} ticks compared\n",
      r.arms[0], r.arms[1], r.least_m, r.tick, static_cast<double>(r.tick) * r.sample_time_s,
      r.arms[0], kinematics::link_name(r.link_a), r.arms[1], kinematics::link_name(r.link_b),
      r.ticks);
}

}  // namespace bolter::bag
