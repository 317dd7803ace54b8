#include "bolter/plant_emulator/engine.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>

namespace bolter::plant_emulator {

JointModel JointModel::linear(const plant::LinearPlant& plant, double ts_s, double x0) {
  JointModel m;
  plant::DiscreteLinearPlant p(plant, ts_s);
  p.reset(x0);
  m.model_ = p;
  m.ts_ = ts_s;
  return m;
}

JointModel JointModel::nonlinear(const plant::NonlinearCylinderParams& params, double ts_s,
                                 double x0) {
  JointModel m;
  auto p = params;
  p.initial_position_m = x0;
  m.model_.emplace<plant::NonlinearCylinder>(p);
  m.ts_ = ts_s;
  m.takes_load_ = true;
  return m;
}

namespace {
// Eq. 1 with its load path for `payload_kg` on the moving mass m_t of `plant`, sampled at Ts.
// Throws std::invalid_argument for a bad plant, mass or payload.
plant::DiscreteLinearPlant sampled_with_payload(const plant::LinearPlant& plant,
                                                double moving_mass_kg, double payload_kg,
                                                double ts_s) {
  const auto loaded = plant::with_payload(plant, moving_mass_kg, payload_kg);
  const auto path = plant::linear_load_path(loaded, moving_mass_kg + payload_kg);
  plant::DiscreteLinearPlant p(loaded, ts_s);
  p.set_load_path(path.compliance_m_s_n, path.lead_s);
  return p;
}
}  // namespace

JointModel JointModel::linear(const plant::LinearPlant& plant, double ts_s, double x0,
                              const plant::LoadSpec& load, double moving_mass_kg) {
  plant::validate(load);
  JointModel m;
  auto p = sampled_with_payload(plant, moving_mass_kg, load.payload_mass_kg, ts_s);
  p.reset(x0);
  m.model_ = p;
  m.ts_ = ts_s;
  m.load_ = load;
  m.takes_load_ = true;
  m.base_mass_ = moving_mass_kg;
  m.base_plant_ = plant;
  return m;
}

JointModel JointModel::nonlinear(const plant::NonlinearCylinderParams& params, double ts_s,
                                 double x0, const plant::LoadSpec& load) {
  plant::validate(load);
  JointModel m = nonlinear(params, ts_s, x0);
  m.load_ = load;
  m.base_force_ = params.external_force_n - load.force_n;
  m.base_mass_ = params.mass_kg - load.payload_mass_kg;
  return m;
}

void JointModel::set_payload(double payload_kg) noexcept {
  if (!takes_load_ || !(payload_kg >= 0.0 && std::isfinite(payload_kg))) return;
  if (auto* cyl = std::get_if<plant::NonlinearCylinder>(&model_)) {
    cyl->set_mass(base_mass_ + payload_kg);
  } else {
    auto& lin = std::get<plant::DiscreteLinearPlant>(model_);
    // It throws only for a bad plant, mass or payload, which the joint's own plant and mass and
    // a finite payload >= 0 do not give; stepping goes on as it was if so.
    try {
      auto next = sampled_with_payload(base_plant_, base_mass_, payload_kg, lin.sample_time());
      next.set_state(lin.state());
      next.set_force(lin.force());
      lin = next;
    } catch (...) {
      return;
    }
  }
  load_.payload_mass_kg = payload_kg;
}

void JointModel::step(double spool) noexcept {
  spool_ = spool;
  const double force = load_.force_at(static_cast<double>(steps_) * ts_) + gravity_force_;
  ++steps_;
  if (auto* lin = std::get_if<plant::DiscreteLinearPlant>(&model_)) {
    lin->step(spool, force);
  } else {
    auto& cyl = std::get<plant::NonlinearCylinder>(model_);
    cyl.set_external_force(base_force_ + force);
    cyl.step(spool * cyl.params().spool_max_m, ts_);
  }
}

JointReading JointModel::reading() const noexcept {
  JointReading r;
  if (const auto* lin = std::get_if<plant::DiscreteLinearPlant>(&model_)) {
    r.position = lin->position();
    r.velocity = lin->velocity();
    r.spool = spool_;
  } else {
    const auto& cyl = std::get<plant::NonlinearCylinder>(model_);
    const auto& s = cyl.state();
    r.position = s.position;
    r.velocity = s.velocity;
    r.pressure_a = s.pressure_a;
    r.pressure_b = s.pressure_b;
    r.spool = s.spool;
    if (s.position <= 0.0) r.flags |= kAtLowerStop;
    if (s.position >= cyl.params().stroke_m) r.flags |= kAtUpperStop;
  }
  return r;
}

namespace {
std::array<int, kJointCount> filled(int v) {
  std::array<int, kJointCount> a{};
  a.fill(v);
  return a;
}
}  // namespace

Engine::Engine(std::array<JointModel, kJointCount> joints,
               const std::array<int, kJointCount>& command_timeout_ticks, double ts_s)
    : joints_(std::move(joints)), ts_(ts_s) {
  for (std::size_t j = 0; j < kJointCount; ++j) {
    guards_[j] = ValveGuard(command_timeout_ticks[j]);
    readings_[j] = joints_[j].reading();
  }
}

Engine::Engine(std::array<JointModel, kJointCount> joints, int command_timeout_ticks, double ts_s)
    : Engine(std::move(joints), filled(command_timeout_ticks), ts_s) {}

std::uint64_t Engine::stage_load(int joint, const LoadChange& c) noexcept {
  const auto j = static_cast<std::size_t>(joint - 1);
  auto& s = *loads_;
  s.lock.lock();
  const auto replaced = s.is_staged[j] ? s.staged[j].id : 0;
  s.staged[j] = c;
  s.is_staged[j] = true;
  s.any.store(true, std::memory_order_release);
  s.lock.unlock();
  return replaced;
}

LoadApplied Engine::applied_load(int joint) const noexcept {
  LoadApplied a;
  loads_->applied[static_cast<std::size_t>(joint - 1)].load(a);
  return a;
}

// Before stepping from tick_: every staged change due at it (only when one is staged).
void Engine::take_over_loads() noexcept {
  auto& s = *loads_;
  s.lock.lock();
  bool left = false;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    if (!s.is_staged[j]) continue;
    if (tick_ < s.staged[j].at_tick) {
      left = true;
      continue;
    }
    joints_[j].set_force(s.staged[j].force_n);
    if (std::isfinite(s.staged[j].payload_kg)) joints_[j].set_payload(s.staged[j].payload_kg);
    if (gravity_ && s.staged[j].bit_mass_kg >= 0.0 && std::isfinite(s.staged[j].bit_mass_kg))
      gravity_->bit_mass_kg = s.staged[j].bit_mass_kg;
    s.applied[j].store(
        {s.staged[j].id, tick_, s.staged[j].force_n, joints_[j].payload_kg(), bit_mass_kg()});
    s.is_staged[j] = false;
  }
  s.any.store(left, std::memory_order_release);
  s.lock.unlock();
}

void Engine::set_gravity(GravityLoad gravity) {
  // Validates the mass and g (throws) at the current positions.
  apply_gravity_at(gravity, readings_);
  gravity_ = std::move(gravity);
  apply_gravity();
}

// The rod forces at the positions of tick_ (clamped into the strokes, where the kinematics is
// defined; the emulated rods stay within them).
std::array<double, kJointCount> Engine::apply_gravity_at(
    const GravityLoad& g, const std::array<JointReading, kJointCount>& readings) {
  kinematics::Extensions s{};
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const double stroke = g.boom.geometry().joints[j].stroke_m;
    s[j] = std::clamp(readings[j].position, 0.0, stroke);
  }
  return kinematics::gravity_rod_forces(g.boom, s, g.bit_mass_kg, g.gravity_m_s2);
}

void Engine::apply_gravity() noexcept {
  if (!gravity_) return;
  std::array<double, kJointCount> f{};
  try {
    f = apply_gravity_at(*gravity_, readings_);
  } catch (...) {
    return;  // validated in set_gravity(): not reached
  }
  for (std::size_t j = 0; j < kJointCount; ++j) joints_[j].set_gravity_force(f[j]);
}

void Engine::advance(const std::array<std::optional<ValveInput>, kJointCount>& fresh) noexcept {
  if (loads_->any.load(std::memory_order_acquire)) take_over_loads();
  apply_gravity();
  for (std::size_t j = 0; j < kJointCount; ++j) {
    decisions_[j] = guards_[j].decide(fresh[j]);
    if (estop_) {
      decisions_[j].spool = 0.0;
      decisions_[j].flags |= kValveHeld | kEmergencyStop;
    }
    joints_[j].step(decisions_[j].spool);
    readings_[j] = joints_[j].reading();
    readings_[j].flags |= decisions_[j].flags;
  }
  if (estop_) ++estop_ticks_;
  ++tick_;
}

std::string Recorder::write_csv(const std::string& path) const {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) return "cannot write " + path + ": " + std::strerror(errno);
  std::fputs("tick,t_s", f);
  for (int j = 1; j <= kJointCount; ++j)
    std::fprintf(f, ",q%d,v%d,u%d,r%d,sp%d,f%d", j, j, j, j, j, j);
  std::fputc('\n', f);
  for (const auto& row : rows_) {
    std::fprintf(f, "%llu,%.17g", static_cast<unsigned long long>(row.tick), row.t_s);
    for (const auto& j : row.joints)
      std::fprintf(f, ",%.17g,%.17g,%.17g,%.17g,%.17g,%u", j.q, j.v, j.u, j.r, j.sp, j.f);
    std::fputc('\n', f);
  }
  const bool ok = std::fclose(f) == 0;
  return ok ? "" : "error closing " + path;
}

}  // namespace bolter::plant_emulator
