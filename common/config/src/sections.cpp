// The joint's sections (sections.hpp). Each section's keys, types, ranges and defaults are the
// schema's entries (schema.cpp); what is left here is which entries apply and the checks between
// values.
#include "sections.hpp"

#include <yaml-cpp/yaml.h>

#include <array>
#include <sstream>

#include "schema_fields.hpp"

namespace bolter::config::sections {

namespace {

using controller::ControllerGains;
using controller::ControllerType;
using yaml::Ctx;
using yaml::find;
using yaml::Found;
using yaml::join_path;
using yaml::Layer;
using yaml::Layers;

template <typename S>
Layers child(Ctx& ctx, const Layers& ls, std::string_view key,
             std::span<const schema::Field<S>> fields) {
  const auto keys = schema::keys_of(fields);
  return yaml::child(ctx, ls, key, std::span<const std::string_view>(keys));
}

// The plant map: its own entries and the linear / physical sub-maps.
std::vector<std::string_view> plant_keys() {
  auto keys = schema::keys_of(schema::plant_fields());
  keys.insert(keys.end(), {"linear", "physical", "load"});
  return keys;
}

// plant.load: the linear model of presets paper / custom has no moving mass to scale omega_h and
// the load path by, so a load there needs moving_mass_kg; elsewhere moving_mass_kg is an error.
void parse_load(Ctx& ctx, const Layers& plant, PlantConfig& p, double ts) {
  const Layers ls = child(ctx, plant, "load", schema::load_fields());
  schema::apply_defaults(schema::load_fields(), p.load);
  schema::read_fields(ctx, ls, schema::load_fields(), p.load, ts);
  const bool massless = p.model == PlantModel::kLinear &&
                        (p.preset == PlantPreset::kPaper || p.preset == PlantPreset::kCustom);
  const auto mass = find(ls, "moving_mass_kg");
  if (mass && !massless) {
    ctx.error(mass->node, mass->path,
              "only for the linear model with preset paper or custom (the others use "
              "plant.physical.load_mass_kg)");
  }
  if (massless && p.load.any() && !p.load.moving_mass_kg && !ls.present.empty()) {
    const auto f = find(ls, "force_n")        ? find(ls, "force_n")
                   : find(ls, "step_force_n") ? find(ls, "step_force_n")
                                              : find(ls, "payload_mass_kg");
    ctx.error(f->node, f->path,
              "a load on the linear model with preset " + std::string(to_string(p.preset)) +
                  " needs plant.load.moving_mass_kg (the moving mass m_t)");
  }
}

PlantConfig parse_plant(Ctx& ctx, const Layers& joint, double ts) {
  PlantConfig p;
  const auto keys = plant_keys();
  const Layers ls = yaml::child(ctx, joint, "plant", std::span<const std::string_view>(keys));
  schema::apply_defaults(schema::plant_fields(), p);
  schema::read_fields(ctx, ls, schema::plant_fields(), p, ts);
  const std::string preset_name(to_string(p.preset));

  const auto linear = find(ls, "linear");
  if (linear && p.preset != PlantPreset::kCustom) {
    ctx.error(linear->node, linear->path,
              "only with preset custom (preset is " + preset_name + ")");
  }
  const auto physical = find(ls, "physical");
  if (physical && p.preset != PlantPreset::kPhysical && p.preset != PlantPreset::kTable1) {
    ctx.error(physical->node, physical->path,
              "only with preset physical or table1 (preset is " + preset_name + ")");
  }

  switch (p.preset) {
    case PlantPreset::kPaper:
      break;
    case PlantPreset::kTable1:
    case PlantPreset::kPhysical: {
      const Layers phys = child(ctx, ls, "physical", schema::physical_fields());
      const bool all_required = p.preset == PlantPreset::kPhysical;
      // table1: Table 1 with the file's fields on top; physical: every field from the file.
      PhysicalParams pp = all_required ? PhysicalParams{} : table1_physical_params();
      bool rod_ok = true;
      if (all_required && phys.present.empty()) {
        yaml::report_missing(ctx, ls, "physical");
      } else {
        for (const auto& f : schema::physical_fields()) {
          const bool ok = schema::read_field(ctx, phys, f, pp, ts, all_required);
          if (f.info.key == "rod_m") rod_ok = ok;
        }
        if (rod_ok && pp.rod_m > 0.0 && pp.bore_m > 0.0 && pp.rod_m >= pp.bore_m) {
          auto f = find(phys, "rod_m");
          ctx.error(f ? f->node : YAML::Node(), f ? f->path : phys.paths.front() + ".rod_m",
                    "the rod must be thinner than the bore (bore_m)");
        }
      }
      p.physical = pp;
      break;
    }
    case PlantPreset::kCustom: {
      const Layers lin = child(ctx, ls, "linear", schema::linear_fields());
      if (lin.present.empty()) {
        yaml::report_missing(ctx, ls, "linear");
        break;
      }
      plant::LinearPlant lp;
      schema::read_fields(ctx, lin, schema::linear_fields(), lp, ts);
      p.linear = lp;
      break;
    }
  }
  parse_load(ctx, ls, p, ts);
  if (p.model == PlantModel::kLinear && p.valve_overlap != 0.0) {
    const auto f = find(ls, "valve_overlap");
    ctx.error(f->node, f->path,
              "a valve overlap needs the nonlinear model (eq. 1 has no dead band; plant.model is "
              "linear)");
  }
  if (p.model == PlantModel::kNonlinear &&
      (p.preset == PlantPreset::kPaper || p.preset == PlantPreset::kCustom)) {
    const auto f = find(ls, "model");
    ctx.error(
        f->node, f->path,
        "the nonlinear model needs physical parameters: use preset table1 or physical (preset "
        "is " +
            preset_name + ")");
  }
  return p;
}

unsigned law_bit(ControllerType type) {
  switch (type) {
    case ControllerType::kPd:
      return kPd;
    case ControllerType::kPid:
      return kPid;
    case ControllerType::kFoPd:
      return kFoPd;
    case ControllerType::kFoPid:
      return kFoPid;
  }
  return 0;
}

// The fields of law `type` (gains or a tuning spec): its own are read (required as declared),
// other laws' are errors.
template <class S>
S parse_law_fields(Ctx& ctx, const Layers& ls, std::span<const schema::Field<S>> fields,
                   ControllerType type, double ts) {
  S g{};
  const std::string type_name(to_string(type));
  for (const auto& f : fields) {
    if (f.info.laws & law_bit(type)) {
      if (f.info.has_default()) f.set(g, f.info.default_value);
      schema::read_field(ctx, ls, f, g, ts, f.info.need == Need::kRequired);
    } else if (auto found = find(ls, f.info.key)) {
      ctx.error(found->node, found->path, "not a parameter of a " + type_name + " controller");
    }
  }
  return g;
}

ControllerGains parse_gains(Ctx& ctx, const Layers& ls, ControllerType type, double ts) {
  ControllerGains g = parse_law_fields(ctx, ls, schema::gain_fields(), type, ts);
  g.type = type;
  return g;
}

ControllerConfig parse_controller(Ctx& ctx, const Layers& joint, double ts) {
  ControllerConfig c;
  auto keys = schema::keys_of(schema::controller_fields());
  keys.insert(keys.end(), {"gains", "tuning", "approximation", "output_limits"});
  const Layers ls = yaml::child(ctx, joint, "controller", std::span<const std::string_view>(keys));
  schema::apply_defaults(schema::controller_fields(), c);
  schema::apply_defaults(schema::output_limit_fields(), c);
  schema::read_fields(ctx, ls, schema::controller_fields(), c, ts);
  const std::string type_name(to_string(c.type));

  // gains and tuning exclude each other: the first layer that sets either decides.
  std::string_view law_key;
  for (const auto& l : ls.present) {
    const YAML::Node& map = l.node;
    const bool g = map["gains"].IsDefined();
    const bool t = map["tuning"].IsDefined();
    if (g && t) {
      ctx.error(join_path(l.path, "tuning"), "give either gains or tuning, not both");
    }
    if (g || t) {
      law_key = g ? "gains" : "tuning";
      break;
    }
  }
  if (law_key.empty()) {
    ctx.error(join_path(ls.paths.front(), "gains"),
              "missing; set gains or tuning in " + ls.paths.back() + " or " + ls.paths.front());
    c.law = ControllerGains{};
  } else if (law_key == "gains") {
    const Layers gl = child(ctx, ls, "gains", schema::gain_fields());
    c.law = parse_gains(ctx, gl, c.type, ts);
  } else {
    const Layers tl = child(ctx, ls, "tuning", schema::tuning_fields());
    const TuningSpec t = parse_law_fields(ctx, tl, schema::tuning_fields(), c.type, ts);
    // (wcg, phase margin) fix two unknowns (pd) or three with the flat-phase condition (fopd);
    // the laws with an integral take Ki from the integral's corner as well (analysis/tuning.hpp).
    c.law = t;
  }

  // The fractional library's own order bound is the schema's: an order it cannot design is an
  // issue here, with the file and line, not a failure of the controller's set-up later.
  const Layers al = child(ctx, ls, "approximation", schema::approximation_fields());
  auto& a = c.approximation;
  schema::apply_defaults(schema::approximation_fields(), a);
  bool lo_ok = true, hi_ok = true;
  for (const auto& f : schema::approximation_fields()) {
    const bool ok = schema::read_field(ctx, al, f, a, ts, false);
    if (f.info.key == "band_low_rad_s") lo_ok = ok;
    if (f.info.key == "band_high_rad_s") hi_ok = ok;
  }
  if (lo_ok && hi_ok && a.omega_low >= a.omega_high) {
    auto f = find(al, "band_high_rad_s");
    ctx.error(f ? f->node : YAML::Node(),
              f ? f->path : join_path(al.paths.front(), "band_high_rad_s"),
              "must be above band_low_rad_s");
  }

  const Layers ol = child(ctx, ls, "output_limits", schema::output_limit_fields());
  if (schema::read_fields(ctx, ol, schema::output_limit_fields(), c, ts) &&
      c.output_min >= c.output_max) {
    ctx.error(join_path(ol.paths.front(), "max"), "must be above min");
  }
  return c;
}

ShaperConfig parse_shaper(Ctx& ctx, const Layers& joint, double ts) {
  ShaperConfig s;
  const Layers ls = child(ctx, joint, "shaper", schema::shaper_fields());
  schema::apply_defaults(schema::shaper_fields(), s);
  schema::read_fields(ctx, ls, schema::shaper_fields(), s, ts);
  // design: the scalar "auto", or a map {omega_rad_s, zeta} merged over lower layers' maps.
  Layers mode_layers;
  for (const auto& p : ls.paths) mode_layers.paths.push_back(join_path(p, "design"));
  const auto mode_keys = schema::keys_of(schema::mode_fields());
  for (const auto& l : ls.present) {
    const YAML::Node& map = l.node;
    const YAML::Node d = map["design"];
    if (!d.IsDefined()) continue;
    const std::string path = join_path(l.path, "design");
    if (d.IsScalar() && d.Scalar() == "auto") break;
    if (!d.IsMap()) {
      ctx.error(d, path, "must be auto or a mapping {omega_rad_s, zeta}");
      break;
    }
    yaml::check_keys(ctx, d, path, std::span<const std::string_view>(mode_keys));
    mode_layers.present.push_back(Layer{d, path});
  }
  if (!mode_layers.present.empty()) {
    // Impulses half a damped period apart must be at least one sample apart (Nyquist bound).
    ShaperMode m;
    schema::read_fields(ctx, mode_layers, schema::mode_fields(), m, ts);
    s.mode = m;
  }
  return s;
}

JointLimits parse_limits(Ctx& ctx, const Layers& joint, const PlantConfig& plant, double ts) {
  JointLimits lim;
  const Layers ls = child(ctx, joint, "limits", schema::limit_fields());
  bool min_ok = true, max_ok = true, acc_ok = true, stop_ok = true;
  for (const auto& f : schema::limit_fields()) {
    const bool ok = schema::read_field(ctx, ls, f, lim, ts, f.info.need == Need::kRequired);
    if (f.info.key == "position_min_m") min_ok = ok;
    if (f.info.key == "position_max_m") max_ok = ok;
    if (f.info.key == "acceleration_max_m_s2") acc_ok = ok;
    if (f.info.key == "stop_deceleration_m_s2") stop_ok = ok;
  }
  if (acc_ok && stop_ok && lim.stop_deceleration_m_s2 < lim.acceleration_max_m_s2) {
    // A stop that brakes softer than the planned motion would travel further than the plan
    // (past a target that lies next to a limit).
    const auto f = find(ls, "stop_deceleration_m_s2");
    std::ostringstream s;
    s << "must be at least acceleration_max_m_s2 (" << lim.acceleration_max_m_s2
      << "): a stop brakes at least as hard as a planned motion";
    ctx.error(f->node, f->path, s.str());
  }
  if (min_ok && max_ok) {
    const auto fmax = find(ls, "position_max_m");
    if (lim.position_max_m <= lim.position_min_m) {
      ctx.error(fmax->node, fmax->path, "must be above position_min_m");
    } else if (auto stroke = plant.stroke_m(); stroke && lim.position_max_m > *stroke) {
      std::ostringstream s;
      s << "exceeds the cylinder stroke " << *stroke << " m of the plant preset";
      ctx.error(fmax->node, fmax->path, s.str());
    }
  }
  return lim;
}

Timeouts parse_timeouts(Ctx& ctx, const Layers& joint, double ts) {
  Timeouts t;
  const Layers ls = child(ctx, joint, "timeouts", schema::timeout_fields());
  schema::apply_defaults(schema::timeout_fields(), t);
  schema::read_fields(ctx, ls, schema::timeout_fields(), t, ts);
  return t;
}

}  // namespace

constexpr std::array<std::string_view, 5> kSections = {"plant", "controller", "shaper", "limits",
                                                       "timeouts"};

// The keys of defaults (joint == false) or of joints.N: the top-level entries and the sections.
std::vector<std::string_view> joint_keys(bool joint) {
  std::vector<std::string_view> keys;
  for (const auto& f : schema::joint_fields()) {
    if (joint || f.info.key != "name") keys.push_back(f.info.key);
  }
  keys.insert(keys.end(), kSections.begin(), kSections.end());
  return keys;
}

JointConfig parse_joint(Ctx& ctx, int id, const Layers& ls) {
  JointConfig j;
  j.id = id;
  j.name = "joint" + std::to_string(id);
  // Names are per joint: only the joint's own layer (the first, when present) may set one.
  std::optional<Found> f;
  if (!ls.present.empty() && ls.present.front().path != "defaults") {
    const YAML::Node& map = ls.present.front().node;
    if (const YAML::Node n = map["name"]; n.IsDefined()) {
      f = Found{n, ls.present.front().path + ".name"};
    }
  }
  if (f) {
    if (f->node.IsScalar() && yaml::valid_identifier(f->node.Scalar(), 32, false)) {
      j.name = f->node.Scalar();
    } else {
      ctx.error(f->node, f->path,
                "must be a name of 1..32 characters [a-z0-9_] starting with a letter");
    }
  }
  schema::apply_defaults(schema::joint_fields(), j);
  // The sample time first: it bounds the frequencies of the other sections.
  schema::read_fields(ctx, ls, schema::joint_fields(), j, 1.0);
  const double ts = j.sample_time_s;
  j.plant = parse_plant(ctx, ls, ts);
  j.controller = parse_controller(ctx, ls, ts);
  j.shaper = parse_shaper(ctx, ls, ts);
  j.limits = parse_limits(ctx, ls, j.plant, ts);
  j.timeouts = parse_timeouts(ctx, ls, ts);
  return j;
}

}  // namespace bolter::config::sections
