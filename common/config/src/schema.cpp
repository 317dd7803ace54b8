// The joint-parameter schema: one entry per parameter (schema.hpp, schema_fields.hpp).
#include <array>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "bolter/fractional/oustaloup.hpp"
#include "bolter/plant/plant_fields.hpp"
#include "bolter/shaping/shaper.hpp"
#include "schema_fields.hpp"

namespace bolter::config {

std::string num(double v);

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNone = std::numeric_limits<double>::quiet_NaN();

constexpr Range positive() { return Range{0.0, kInf, false, false, false}; }
constexpr Range non_negative() { return Range{0.0, kInf, true, false, false}; }
constexpr Range open(double lo, double hi) { return Range{lo, hi, false, false, false}; }
constexpr Range closed(double lo, double hi) { return Range{lo, hi, true, true, false}; }
constexpr Range below_nyquist() { return Range{0.0, kInf, false, false, true}; }
constexpr Range whole(double lo, double hi) { return closed(lo, hi); }

constexpr std::array<ChoiceName, 2> kPlantModels{{
    {"linear", static_cast<int>(PlantModel::kLinear)},
    {"nonlinear", static_cast<int>(PlantModel::kNonlinear)},
}};
constexpr std::array<ChoiceName, 4> kPlantPresets{{
    {"paper", static_cast<int>(PlantPreset::kPaper)},
    {"table1", static_cast<int>(PlantPreset::kTable1)},
    {"physical", static_cast<int>(PlantPreset::kPhysical)},
    {"custom", static_cast<int>(PlantPreset::kCustom)},
}};
constexpr std::array<ChoiceName, 4> kControllerTypes{{
    {"fopd", static_cast<int>(controller::ControllerType::kFoPd)},
    {"pd", static_cast<int>(controller::ControllerType::kPd)},
    {"pid", static_cast<int>(controller::ControllerType::kPid)},
    {"fopid", static_cast<int>(controller::ControllerType::kFoPid)},
}};
constexpr std::array<ChoiceName, 3> kFeedForwardModes{{
    {controller::mode_name(FeedForwardMode::kNone), static_cast<int>(FeedForwardMode::kNone)},
    {controller::mode_name(FeedForwardMode::kVelocity),
     static_cast<int>(FeedForwardMode::kVelocity)},
    {controller::mode_name(FeedForwardMode::kAcceleration),
     static_cast<int>(FeedForwardMode::kAcceleration)},
}};
constexpr std::array<ChoiceName, 3> kFractionalMethods{{
    {"oustaloup", static_cast<int>(fractional::Method::kOustaloup)},
    {"refined_oustaloup", static_cast<int>(fractional::Method::kRefinedOustaloup)},
    {"gl", static_cast<int>(fractional::Method::kGrunwaldLetnikov)},
}};
constexpr std::array<ChoiceName, 8> kShaperTypes{{
    {"zvd", static_cast<int>(ShaperType::kZvd)},
    {"zv", static_cast<int>(ShaperType::kZv)},
    {"zvdd", static_cast<int>(ShaperType::kZvdd)},
    {"ei", static_cast<int>(ShaperType::kEi)},
    {"ei2", static_cast<int>(ShaperType::kEi2)},
    {"ei3", static_cast<int>(ShaperType::kEi3)},
    {"mzv", static_cast<int>(ShaperType::kMzv)},
    {"none", static_cast<int>(ShaperType::kNone)},
}};

// Every member of an entry, so none is left to a default by accident.
ParamInfo info(std::string_view section, std::string_view key, ParamType type,
               std::string_view unit, Range range, double default_value,
               std::string_view default_note, Need need, std::string_view doc,
               std::span<const ChoiceName> choices = {}, unsigned laws = kAllLaws) {
  ParamInfo p;
  p.section = section;
  p.key = key;
  p.type = type;
  p.unit = unit;
  p.range = range;
  p.default_value = default_value;
  p.default_note = default_note;
  p.need = need;
  p.doc = doc;
  p.choices = choices;
  p.laws = laws;
  return p;
}

template <typename>
struct MemberOf;
template <typename S, typename T>
struct MemberOf<T S::*> {
  using Struct = S;
  using Type = T;
};
template <typename T>
struct IsOptional : std::false_type {};
template <typename T>
struct IsOptional<std::optional<T>> : std::true_type {};

// The entry for struct member M: its accessor converts to and from the table's double.
template <auto M>
schema::Field<typename MemberOf<decltype(M)>::Struct> field(ParamInfo info) {
  using S = typename MemberOf<decltype(M)>::Struct;
  using T = typename MemberOf<decltype(M)>::Type;
  return {info,
          [](const S& s) -> double {
            if constexpr (IsOptional<T>::value) {
              return (s.*M).value_or(kNone);
            } else if constexpr (std::is_enum_v<T>) {
              return static_cast<double>(static_cast<int>(s.*M));
            } else {
              return static_cast<double>(s.*M);
            }
          },
          [](S& s, double v) {
            if constexpr (IsOptional<T>::value) {
              s.*M = v;
            } else if constexpr (std::is_enum_v<T>) {
              s.*M = static_cast<T>(static_cast<int>(v));
            } else {
              s.*M = static_cast<T>(v);
            }
          }};
}

// A described-only entry (parsed by its section's own code).
template <typename S>
schema::Field<S> text(ParamInfo info) {
  return {info, nullptr, nullptr};
}

// A plant parameter shared with the plant files (common/plant's plant_fields.hpp).
template <auto M>
schema::Field<typename MemberOf<decltype(M)>::Struct> shared(std::string_view section,
                                                             std::string_view key, Need need,
                                                             std::string_view note) {
  const plant::PlantField& f = plant::plant_field(key);
  return field<M>(info(section, f.key, ParamType::kNumber, f.unit,
                       Range{f.lo, f.hi, f.lo_closed, f.hi_closed, false}, f.default_value, note,
                       need, f.doc));
}

constexpr double d(int v) { return static_cast<double>(v); }
constexpr controller::FractionalApproximation kApprox{};  // common/controller owns these defaults

using controller::ControllerGains;
using controller::FractionalApproximation;

constexpr std::string_view kTable1Note = "Table 1";

// Built on first use (not at static initialisation: other files' statics may ask for entries).
struct Tables {
  std::vector<schema::Field<JointConfig>> kJoint = {
      text<JointConfig>(info("", "name", ParamType::kText, "-", {}, kNone, "jointN",
                             Need::kOptional,
                             "joints.N only: [a-z][a-z0-9_]*, at most 32, unique")),
      field<&JointConfig::sample_time_s>(
          info("", "sample_time_s", ParamType::kNumber, "s", Range{0.0, 0.1, false, true, false},
               1e-3, "", Need::kOptional, "control period Ts, the same for every joint")),
  };
  std::vector<schema::Field<PlantConfig>> kPlant = {
      field<&PlantConfig::model>(
          info("plant", "model", ParamType::kChoice, "-", {},
               d(static_cast<int>(PlantModel::kLinear)), "", Need::kOptional,
               "nonlinear needs physical parameters (preset table1 or physical)", kPlantModels)),
      field<&PlantConfig::preset>(
          info("plant", "preset", ParamType::kChoice, "-", {},
               d(static_cast<int>(PlantPreset::kPaper)), "", Need::kOptional,
               "paper: eq. 1 as printed; table1: Table 1 (physical may override); physical: every "
               "physical field; custom: plant.linear",
               kPlantPresets)),
      field<&PlantConfig::gain_scale>(
          info("plant", "gain_scale", ParamType::kNumber, "-", Range{0.0, 10.0, false, true, false},
               1.0, "", Need::kOptional, "multiplies Kv (model mismatch studies)")),
      field<&PlantConfig::valve_overlap>(
          info("plant", "valve_overlap", ParamType::kNumber, "-",
               Range{0.0, 1.0, true, false, false}, 0.0, "", Need::kOptional,
               "model nonlinear only: spool overlap, the fraction of spool travel either side of "
               "centre that passes no flow (the valve's dead band)")),
  };
  std::vector<schema::Field<plant::LinearPlant>> kLinear = {
      shared<&plant::LinearPlant::velocity_gain>("plant.linear", "velocity_gain", Need::kRequired,
                                                 "preset custom"),
      shared<&plant::LinearPlant::omega_h>("plant.linear", "omega_h_rad_s", Need::kRequired,
                                           "preset custom"),
      shared<&plant::LinearPlant::zeta_h>("plant.linear", "zeta_h", Need::kRequired,
                                          "preset custom"),
  };
  std::vector<schema::Field<PhysicalParams>> kPhysical = {
      shared<&PhysicalParams::stroke_m>("plant.physical", "stroke_m", Need::kOptional, kTable1Note),
      shared<&PhysicalParams::bore_m>("plant.physical", "bore_m", Need::kOptional, kTable1Note),
      shared<&PhysicalParams::rod_m>("plant.physical", "rod_m", Need::kOptional, kTable1Note),
      shared<&PhysicalParams::load_mass_kg>("plant.physical", "load_mass_kg", Need::kOptional,
                                            kTable1Note),
      shared<&PhysicalParams::bulk_modulus_pa>("plant.physical", "bulk_modulus_pa", Need::kOptional,
                                               kTable1Note),
      shared<&PhysicalParams::damping_ratio>("plant.physical", "damping_ratio", Need::kOptional,
                                             kTable1Note),
      shared<&PhysicalParams::valve_area_gradient_m>("plant.physical", "valve_area_gradient_m",
                                                     Need::kOptional, kTable1Note),
      shared<&PhysicalParams::valve_rated_pressure_drop_pa>(
          "plant.physical", "valve_rated_pressure_drop_pa", Need::kOptional, kTable1Note),
      shared<&PhysicalParams::oil_density_kg_m3>("plant.physical", "oil_density_kg_m3",
                                                 Need::kOptional, kTable1Note),
  };
  // plant.load: the emulated joint's external load (bolter/plant/load.hpp).
  std::vector<schema::Field<LoadConfig>> kLoad = {
      field<&LoadConfig::force_n>(info("plant.load", "force_n", ParamType::kNumber, "N",
                                       open(-1e7, 1e7), 0.0, "", Need::kOptional,
                                       "constant force on the rod from t = 0, positive extends")),
      field<&LoadConfig::step_time_s>(info("plant.load", "step_time_s", ParamType::kNumber, "s",
                                           non_negative(), 0.0, "", Need::kOptional,
                                           "plant time at which step_force_n is added")),
      field<&LoadConfig::step_force_n>(info("plant.load", "step_force_n", ParamType::kNumber, "N",
                                            open(-1e7, 1e7), 0.0, "", Need::kOptional,
                                            "force added at step_time_s, positive extends")),
      field<&LoadConfig::payload_mass_kg>(info("plant.load", "payload_mass_kg", ParamType::kNumber,
                                               "kg", Range{0.0, 1e6, true, false, false}, 0.0, "",
                                               Need::kOptional,
                                               "added to the moving mass (lowers omega_h)")),
      field<&LoadConfig::moving_mass_kg>(
          info("plant.load", "moving_mass_kg", ParamType::kNumber, "kg", positive(), kNone, "none",
               Need::kOptional,
               "m_t of the linear model with presets paper and custom, needed there with a load")),
  };
  std::vector<schema::Field<ControllerConfig>> kController = {
      field<&ControllerConfig::type>(
          info("controller", "type", ParamType::kChoice, "-", {}, kNone, "", Need::kRequired,
               "control law; give gains or tuning (not both)", kControllerTypes)),
      field<&ControllerConfig::force_unstable>(
          info("controller", "force_unstable", ParamType::kBool, "-", {}, 0.0, "", Need::kOptional,
               "activate gains the stability analysis finds unstable")),
      field<&ControllerConfig::feedforward>(
          info("controller", "feedforward", ParamType::kChoice, "-", {},
               d(static_cast<int>(FeedForwardMode::kNone)), "", Need::kOptional,
               "reference feed-forward from the shaped reference: velocity adds v_ref / Kv, "
               "acceleration also 2 zeta_h a_ref / (omega_h Kv) (Kv, omega_h, zeta_h of the design "
               "model); outside the loop, so stability is unchanged",
               kFeedForwardModes)),
      field<&ControllerConfig::feedforward_ramp_s>(
          info("controller", "feedforward_ramp_s", ParamType::kNumber, "s", closed(0.0, 10.0), 0.05,
               "", Need::kOptional,
               "the feed-forward's weight ramps 0 -> 1 over this time when it starts (bumpless: "
               "the command moves by at most abs(u_ff) Ts / ramp per tick from it)")),
      field<&ControllerConfig::deadband_jump>(info(
          "controller", "deadband_jump", ParamType::kNumber, "-",
          Range{0.0, 1.0, true, false, false}, 0.0, "", Need::kOptional,
          "dead-band compensation: J sat(e / deadband_window_m) added to the normalised command, "
          "J the valve's spool overlap (fraction of travel); 0 = off")),
      field<&ControllerConfig::deadband_window_m>(
          info("controller", "deadband_window_m", ParamType::kNumber, "m", positive(), 1e-4, "",
               Need::kOptional,
               "error over which the compensation ramps from 0 to J; the small-error gain becomes "
               "kp + J / window, which must stay stable")),
  };
  std::vector<schema::Field<ControllerGains>> kGains = {
      field<&ControllerGains::kp>(info("controller.gains", "kp", ParamType::kNumber, "1/m",
                                       positive(), kNone, "", Need::kRequired,
                                       "proportional gain (valve command per m of error)")),
      field<&ControllerGains::kd>(info("controller.gains", "kd", ParamType::kNumber, "s^mu",
                                       non_negative(), kNone, "", Need::kRequired,
                                       "derivative gain")),
      field<&ControllerGains::ki>(info("controller.gains", "ki", ParamType::kNumber, "1/s^lambda",
                                       non_negative(), kNone, "", Need::kRequired, "integral gain",
                                       {}, kPid | kFoPid)),
      field<&ControllerGains::mu>(info("controller.gains", "mu", ParamType::kNumber, "-",
                                       open(0.0, 2.0), kNone, "", Need::kRequired,
                                       "fractional derivative order", {}, kFoPd | kFoPid)),
      field<&ControllerGains::lambda>(info("controller.gains", "lambda", ParamType::kNumber, "-",
                                           open(0.0, 2.0), kNone, "", Need::kRequired,
                                           "fractional integral order", {}, kFoPid)),
      field<&ControllerGains::derivative_filter_s>(info(
          "controller.gains", "derivative_filter_s", ParamType::kNumber, "s", non_negative(), 0.0,
          "", Need::kOptional, "Tf of the integer derivative Kd s / (1 + Tf s)", {}, kPd | kPid)),
  };
  std::vector<schema::Field<TuningSpec>> kTuning = {
      field<&TuningSpec::wcg_rad_s>(info("controller.tuning", "wcg_rad_s", ParamType::kNumber,
                                         "rad/s", below_nyquist(), kNone, "", Need::kRequired,
                                         "gain crossover the tuner designs for")),
      field<&TuningSpec::phase_margin_deg>(
          info("controller.tuning", "phase_margin_deg", ParamType::kNumber, "deg", open(0.0, 180.0),
               kNone, "", Need::kRequired, "phase margin at that crossover")),
      field<&TuningSpec::integral_corner_ratio>(
          info("controller.tuning", "integral_corner_ratio", ParamType::kNumber, "-",
               open(1.0, kInf), 10.0, "", Need::kOptional,
               "w_cg over the integral's corner, where |Ki (jw)^-lambda| = 1", {}, kPid | kFoPid)),
      field<&TuningSpec::integral_order>(
          info("controller.tuning", "integral_order", ParamType::kNumber, "-", open(0.0, 2.0), 1.0,
               "", Need::kOptional, "lambda of the designed fopid", {}, kFoPid)),
  };
  std::vector<schema::Field<FractionalApproximation>> kApproximation = {
      field<&FractionalApproximation::method>(
          info("controller.approximation", "method", ParamType::kChoice, "-", {},
               d(static_cast<int>(kApprox.method)), "", Need::kOptional,
               "discrete realisation of s^mu (fractional laws only)", kFractionalMethods)),
      field<&FractionalApproximation::order>(
          info("controller.approximation", "order", ParamType::kInteger, "-",
               whole(1, fractional::kMaxOustaloupOrder), d(kApprox.order), "", Need::kOptional,
               "Oustaloup order N (2N+1 zero/pole pairs)")),
      field<&FractionalApproximation::omega_low>(
          info("controller.approximation", "band_low_rad_s", ParamType::kNumber, "rad/s",
               positive(), kApprox.omega_low, "", Need::kOptional, "low end of the fitting band")),
      field<&FractionalApproximation::omega_high>(
          info("controller.approximation", "band_high_rad_s", ParamType::kNumber, "rad/s",
               below_nyquist(), kApprox.omega_high, "", Need::kOptional,
               "high end of the fitting band, above band_low_rad_s")),
      field<&FractionalApproximation::gl_memory>(
          info("controller.approximation", "gl_memory", ParamType::kInteger, "samples",
               whole(1, 1e6), static_cast<double>(kApprox.gl_memory), "", Need::kOptional,
               "Gruenwald-Letnikov memory (method gl)")),
  };
  std::vector<schema::Field<ControllerConfig>> kOutputLimits = {
      field<&ControllerConfig::output_min>(
          info("controller.output_limits", "min", ParamType::kNumber, "-", closed(-1.0, 0.0), -1.0,
               "", Need::kOptional, "lowest normalised spool command")),
      field<&ControllerConfig::output_max>(
          info("controller.output_limits", "max", ParamType::kNumber, "-", closed(0.0, 1.0), 1.0,
               "", Need::kOptional, "highest normalised spool command, above min")),
  };
  std::vector<schema::Field<ShaperConfig>> kShaper = {
      field<&ShaperConfig::type>(info(
          "shaper", "type", ParamType::kChoice, "-", {}, d(static_cast<int>(ShaperType::kZvd)), "",
          Need::kOptional, "input shaper of the reference (none: pass-through)", kShaperTypes)),
      text<ShaperConfig>(info("shaper", "design", ParamType::kText, "-", {}, kNone, "auto",
                              Need::kOptional,
                              "auto (the identified closed-loop mode) or {omega_rad_s, zeta}")),
      field<&ShaperConfig::tolerance>(info("shaper", "tolerance", ParamType::kNumber, "-",
                                           open(0.0, 1.0), shaping::kDefaultEiTolerance, "",
                                           Need::kOptional,
                                           "EI family: residual vibration allowed")),
  };
  std::vector<schema::Field<ShaperMode>> kMode = {
      field<&ShaperMode::omega_rad_s>(info("shaper.design", "omega_rad_s", ParamType::kNumber,
                                           "rad/s", below_nyquist(), kNone, "", Need::kRequired,
                                           "natural frequency of the mode to cancel")),
      field<&ShaperMode::zeta>(info("shaper.design", "zeta", ParamType::kNumber, "-",
                                    Range{0.0, 1.0, true, false, false}, kNone, "", Need::kRequired,
                                    "damping ratio of that mode")),
  };
  std::vector<schema::Field<JointLimits>> kLimits = {
      field<&JointLimits::position_min_m>(
          info("limits", "position_min_m", ParamType::kNumber, "m", non_negative(), kNone, "",
               Need::kRequired, "lowest position (rod extension from the retracted stop)")),
      field<&JointLimits::position_max_m>(
          info("limits", "position_max_m", ParamType::kNumber, "m", positive(), kNone, "",
               Need::kRequired, "highest position, above min and within the stroke")),
      field<&JointLimits::velocity_max_m_s>(info("limits", "velocity_max_m_s", ParamType::kNumber,
                                                 "m/s", positive(), kNone, "", Need::kRequired,
                                                 "planner speed limit")),
      field<&JointLimits::acceleration_max_m_s2>(
          info("limits", "acceleration_max_m_s2", ParamType::kNumber, "m/s^2", positive(), kNone,
               "", Need::kRequired, "planner acceleration limit")),
      field<&JointLimits::jerk_max_m_s3>(
          info("limits", "jerk_max_m_s3", ParamType::kNumber, "m/s^3", positive(), kNone, "none",
               Need::kOptional, "planner jerk limit (none: the profile bounds jerk)")),
      field<&JointLimits::stop_deceleration_m_s2>(
          info("limits", "stop_deceleration_m_s2", ParamType::kNumber, "m/s^2", positive(), kNone,
               "", Need::kRequired, "operator stop, at least acceleration_max_m_s2")),
  };
  std::vector<schema::Field<Timeouts>> kTimeouts = {
      field<&Timeouts::command_timeout_ticks>(
          info("timeouts", "command_timeout_ticks", ParamType::kInteger, "ticks", whole(1, 100000),
               3.0, "", Need::kOptional, "plant holds the valve after this many silent ticks")),
      field<&Timeouts::input_timeout_ticks>(
          info("timeouts", "input_timeout_ticks", ParamType::kInteger, "ticks", whole(1, 100000),
               3.0, "", Need::kOptional, "controller holds after this many ticks without inputs")),
  };
  // The top-level planner: section (not per joint).
  std::vector<schema::Field<PlannerConfig>> kPlanner = {
      field<&PlannerConfig::authority_timeout_s>(
          info("planner", "authority_timeout_s", ParamType::kNumber, "s",
               Range{0.0, 3600.0, false, true, false}, 5.0, "", Need::kOptional,
               "a station's command authority lapses after this long without a keep-alive (counted "
               "in plant ticks: round(value / Ts), at least 1)")),
  };
  // The top-level gravity: section (the whole boom).
  std::vector<schema::Field<GravityConfig>> kGravity = {
      field<&GravityConfig::bit_mass_kg>(
          info("gravity", "bit_mass_kg", ParamType::kNumber, "kg",
               Range{0.0, 1e5, true, false, false}, 0.0, "", Need::kOptional,
               "point mass at the drill bit whose weight loads each joint by the pose (the plant "
               "emulator, with --geometry); 0 = no gravity load")),
      field<&GravityConfig::acceleration_m_s2>(
          info("gravity", "acceleration_m_s2", ParamType::kNumber, "m/s^2",
               Range{0.0, 100.0, false, true, false}, 9.80665, "", Need::kOptional,
               "gravitational acceleration g, along -z of the machine frame")),
  };
};

const Tables& tables() {
  static const Tables t;
  return t;
}

template <typename S>
void collect(std::vector<ParamInfo>& out, const std::vector<schema::Field<S>>& fields) {
  for (const auto& f : fields) out.push_back(f.info);
}

const std::vector<ParamInfo>& all_entries() {
  static const std::vector<ParamInfo> all = [] {
    std::vector<ParamInfo> v;
    collect(v, tables().kJoint);
    collect(v, tables().kPlant);
    collect(v, tables().kLinear);
    collect(v, tables().kPhysical);
    collect(v, tables().kLoad);
    collect(v, tables().kController);
    collect(v, tables().kGains);
    collect(v, tables().kTuning);
    collect(v, tables().kApproximation);
    collect(v, tables().kOutputLimits);
    collect(v, tables().kShaper);
    collect(v, tables().kMode);
    collect(v, tables().kLimits);
    collect(v, tables().kTimeouts);
    return v;
  }();
  return all;
}

}  // namespace

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

namespace schema {
std::span<const Field<JointConfig>> joint_fields() { return tables().kJoint; }
std::span<const Field<PlantConfig>> plant_fields() { return tables().kPlant; }
std::span<const Field<plant::LinearPlant>> linear_fields() { return tables().kLinear; }
std::span<const Field<PhysicalParams>> physical_fields() { return tables().kPhysical; }
std::span<const Field<LoadConfig>> load_fields() { return tables().kLoad; }
std::span<const Field<ControllerConfig>> controller_fields() { return tables().kController; }
std::span<const Field<ControllerGains>> gain_fields() { return tables().kGains; }
std::span<const Field<TuningSpec>> tuning_fields() { return tables().kTuning; }
std::span<const Field<FractionalApproximation>> approximation_fields() {
  return tables().kApproximation;
}
std::span<const Field<ControllerConfig>> output_limit_fields() { return tables().kOutputLimits; }
std::span<const Field<ShaperConfig>> shaper_fields() { return tables().kShaper; }
std::span<const Field<ShaperMode>> mode_fields() { return tables().kMode; }
std::span<const Field<JointLimits>> limit_fields() { return tables().kLimits; }
std::span<const Field<Timeouts>> timeout_fields() { return tables().kTimeouts; }
std::span<const Field<PlannerConfig>> planner_fields() { return tables().kPlanner; }
std::span<const Field<GravityConfig>> gravity_fields() { return tables().kGravity; }
std::span<const ChoiceName> controller_type_choices() { return kControllerTypes; }
}  // namespace schema

std::string Range::describe(bool integer) const {
  const std::string prefix = integer ? "an integer " : "";
  const auto num = [integer](double v) {
    return integer ? std::to_string(static_cast<long long>(v)) : config::num(v);
  };
  if (hi == kInf && !hi_nyquist) return prefix + (lo_closed ? ">= " : "> ") + num(lo);
  if (lo == -kInf) return prefix + (hi_closed ? "<= " : "< ") + num(hi);
  const std::string high = hi_nyquist ? "pi/Ts" : num(hi);
  return prefix + "in " + (lo_closed ? "[" : "(") + num(lo) + ", " + high + (hi_closed ? "]" : ")");
}

std::string Range::notation(bool integer) const {
  const auto num = [integer](double v) {
    return integer ? std::to_string(static_cast<long long>(v)) : config::num(v);
  };
  if (hi == kInf && !hi_nyquist) return std::string(lo_closed ? "≥ " : "> ") + num(lo);
  const std::string high = hi_nyquist ? "π/Ts" : num(hi);
  return std::string(lo_closed ? "[" : "(") + num(lo) + ", " + high + (hi_closed ? "]" : ")");
}

std::string_view ParamInfo::choice_name(int value) const {
  for (const auto& c : choices) {
    if (c.value == value) return c.name;
  }
  return "";
}

std::span<const ParamInfo> joint_schema() { return all_entries(); }

template <typename S>
std::vector<ParamInfo> entries_of(const std::vector<schema::Field<S>>& fields) {
  std::vector<ParamInfo> v;
  collect(v, fields);
  return v;
}
std::span<const ParamInfo> planner_schema() {
  static const auto entries = entries_of(tables().kPlanner);
  return entries;
}
std::span<const ParamInfo> gravity_schema() {
  static const auto entries = entries_of(tables().kGravity);
  return entries;
}

const ParamInfo& param(std::string_view path) {
  for (const auto entries : {joint_schema(), planner_schema(), gravity_schema()}) {
    for (const auto& p : entries) {
      if (p.path() == path) return p;
    }
  }
  throw std::out_of_range("no parameter " + std::string(path));
}

std::string_view to_string(PlantModel v) {
  return param("plant.model").choice_name(static_cast<int>(v));
}
std::string_view to_string(PlantPreset v) {
  return param("plant.preset").choice_name(static_cast<int>(v));
}
std::string_view to_string(controller::ControllerType v) {
  return param("controller.type").choice_name(static_cast<int>(v));
}
std::string_view to_string(fractional::Method v) {
  return param("controller.approximation.method").choice_name(static_cast<int>(v));
}
std::string_view to_string(ShaperType v) {
  return param("shaper.type").choice_name(static_cast<int>(v));
}

}  // namespace bolter::config
