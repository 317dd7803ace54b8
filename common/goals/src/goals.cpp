#include "bolter/goals/goals.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace bolter::goals {

namespace {

constexpr std::string_view kGoalCommands =
    "move, pose, jog, stop, hold, estop, drill-at, approach, retract";
constexpr std::size_t kMaxPoseName = 64;  // OperatorGoal.pose_name is a string<64>

bool is_pose_name(std::string_view s) {
  return !s.empty() && s.size() <= kMaxPoseName && std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-';
  });
}

// Why a message's number cannot stand in a goal line (nullopt: it can).
std::optional<std::string> number_problem(double v, bool is_duration) {
  if (!std::isfinite(v)) return fmt::format("{} is not a finite number", v);
  if (is_duration && v < 0) return fmt::format("{} is negative", v);
  return std::nullopt;
}

bool has_duration(Kind k) { return k == Kind::kMove || k == Kind::kPose || k == Kind::kToolPose; }

// Text from a file or the network, shown with control and non-ASCII bytes escaped.
std::string printable(std::string_view text) {
  std::string out;
  for (char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\\')
      out += "\\\\";
    else if (u < 0x20 || u >= 0x7F)
      out += fmt::format("\\x{:02x}", u);
    else
      out += c;
  }
  return out;
}

struct Parser {
  std::span<const std::string> w;
  JointNames names;
  GoalResult r;
  Goal g;

  bool fail(std::string msg) {
    r.error = std::move(msg);
    return false;
  }

  bool number(std::size_t i, std::string_view what, double& out) {
    const auto v = parse_number(w[i], what, r.error);
    if (v) out = *v;
    return v.has_value();
  }

  // Optional "duration S" from word `from` on (move, pose).
  bool duration_tail(std::size_t from) {
    const std::string& name = w[0];
    if (w.size() == from) return true;
    if (w.size() != from + 2 || w[from] != "duration")
      return fail(fmt::format("{}: unexpected '{}' (optional: duration SECONDS)", name, w[from]));
    if (!number(from + 1, fmt::format("{} duration", name), g.duration)) return false;
    if (g.duration <= 0.0)
      return fail(fmt::format(
          "{} duration: must be > 0 s (omit it to move as fast as the limits allow)", name));
    return true;
  }

  bool joint(const std::string& word) {
    if (word.size() == 1 && word[0] >= '1' && word[0] <= '6') {
      g.joint = word[0] - '0';
      return true;
    }
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (names[i] == word) {
        g.joint = static_cast<int>(i) + 1;
        return true;
      }
    }
    if (names.empty())
      return fail(fmt::format(
          "jog: joint '{}' is not one of 1..6 (joint names need the joints' parameter file)",
          word));
    std::string known;
    for (const auto& n : names) known += fmt::format("{}{}", known.empty() ? "" : ", ", n);
    return fail(fmt::format("jog: unknown joint '{}' (1..6 or {})", word, known));
  }

  bool move() {
    g.kind = Kind::kMove;
    std::size_t numbers = 0;
    while (1 + numbers < w.size() && w[1 + numbers] != "duration") ++numbers;
    std::string ignored;
    if (numbers > 6 && !parse_number(w[7], "", ignored))  // a misspelt keyword, not a 7th number
      return fail(fmt::format("move: unexpected '{}' (optional: duration SECONDS)", w[7]));
    if (numbers != 6)
      return fail(fmt::format("move needs six positions (m, joints 1..6), got {}", numbers));
    for (std::size_t i = 0; i < 6; ++i)
      if (!number(1 + i, fmt::format("move joint {}", i + 1), g.targets[i])) return false;
    return duration_tail(7);
  }

  bool pose() {
    g.kind = Kind::kPose;
    if (w.size() < 2) return fail("pose needs a pose name");
    if (!is_pose_name(w[1]))
      return fail(fmt::format(
          "pose: '{}' is not a pose name (letters, digits, '_', '.', '-'; at most {} characters)",
          w[1], kMaxPoseName));
    g.pose = w[1];
    return duration_tail(2);
  }

  // jog JOINT VELOCITY [for SECONDS]; the bare "jog JOINT VELOCITY SECONDS" is read too.
  bool jog() {
    g.kind = Kind::kJog;
    if (w.size() < 3) return fail("jog needs JOINT VELOCITY [for SECONDS]");
    if (!joint(w[1])) return false;
    if (!number(2, "jog velocity", g.velocity)) return false;
    if (g.velocity == 0.0) return fail("jog velocity: must not be 0 (m/s, signed)");
    std::size_t s = 3;
    if (w.size() > s && w[s] == "for") {
      if (w.size() == s + 1) return fail("jog: 'for' needs SECONDS");
      ++s;
    } else if (w.size() > s + 1) {
      return fail(fmt::format("jog: unexpected '{}' (optional: for SECONDS)", w[s]));
    }
    if (w.size() == s) return true;
    if (w.size() > s + 1)
      return fail(fmt::format("jog: unexpected '{}' (optional: for SECONDS)", w[s + 1]));
    if (!number(s, "jog seconds", g.jog_seconds)) return false;
    if (g.jog_seconds <= 0.0) return fail("jog seconds: must be > 0 (omit it to jog to the limit)");
    return true;
  }

  bool no_arguments(Kind k) {
    g.kind = k;
    if (w.size() > 1) return fail(fmt::format("{} takes no arguments, got '{}'", w[0], w[1]));
    return true;
  }

  bool estop() {
    g.kind = Kind::kEstop;
    if (w.size() < 2) return fail("estop needs on or off");
    if (w[1] != "on" && w[1] != "off")
      return fail(fmt::format("estop needs on or off, got '{}'", w[1]));
    if (w.size() > 2) return fail(fmt::format("estop: unexpected '{}' (estop on|off)", w[2]));
    g.engage = w[1] == "on";
    return true;
  }

  // drill-at X Y Z [DX DY DZ] [duration S]: machine frame, m; the direction defaults to up.
  bool drill_at() {
    g.kind = Kind::kToolPose;
    std::size_t numbers = 0;
    while (1 + numbers < w.size() && w[1 + numbers] != "duration") ++numbers;
    if (numbers != 3 && numbers != 6)
      return fail(fmt::format(
          "drill-at needs X Y Z [DX DY DZ] (m, machine frame; the feed direction defaults to "
          "0 0 1, up), got {} numbers",
          numbers));
    static constexpr std::array<std::string_view, 6> kWhat{"x", "y", "z", "dx", "dy", "dz"};
    for (std::size_t i = 0; i < numbers; ++i) {
      double& out = i < 3 ? g.tool_position[i] : g.tool_direction[i - 3];
      if (!number(1 + i, fmt::format("drill-at {}", kWhat[i]), out)) return false;
    }
    if (g.tool_direction == std::array<double, 3>{0.0, 0.0, 0.0})
      return fail("drill-at: the feed direction 0 0 0 has no direction");
    return duration_tail(1 + numbers);
  }

  // approach D / retract D: D > 0 m along the feed axis, into / out of the hole.
  bool feed(bool into) {
    g.kind = Kind::kFeed;
    if (w.size() != 2)
      return fail(fmt::format("{} needs one DISTANCE (m along the feed axis, > 0)", w[0]));
    double d = 0.0;
    if (!number(1, fmt::format("{} distance", w[0]), d)) return false;
    if (d <= 0.0)
      return fail(fmt::format("{} distance: must be > 0 m ({} moves {} the hole)", w[0], w[0],
                              into ? "into" : "out of"));
    g.feed = into ? d : -d;
    return true;
  }

  bool run() {
    if (w.empty()) return fail(fmt::format("no goal (goals: {})", kGoalCommands));
    const std::string& c = w[0];
    if (c == "move") return move();
    if (c == "pose") return pose();
    if (c == "jog") return jog();
    if (c == "stop") return no_arguments(Kind::kStop);
    if (c == "hold") return no_arguments(Kind::kHold);
    if (c == "estop") return estop();
    if (c == "drill-at") return drill_at();
    if (c == "approach") return feed(true);
    if (c == "retract") return feed(false);
    return fail(fmt::format("unknown command '{}' (goals: {})", c, kGoalCommands));
  }
};

}  // namespace

std::vector<std::string> split_words(std::string_view line) {
  std::vector<std::string> words;
  std::istringstream in{std::string(line.substr(0, line.find('#')))};
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

std::optional<double> parse_number(const std::string& word, std::string_view what,
                                   std::string& error) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(word.c_str(), &end);
  if (word.empty() || end != word.c_str() + word.size() || errno == ERANGE) {
    error = fmt::format("{}: '{}' is not a number", what, word);
    return std::nullopt;
  }
  if (!std::isfinite(v)) {
    error = fmt::format("{}: '{}' is not a finite number", what, word);
    return std::nullopt;
  }
  return v;
}

bool is_goal_command(std::string_view word) {
  return word == "move" || word == "pose" || word == "jog" || word == "stop" || word == "hold" ||
         word == "estop" || word == "drill-at" || word == "approach" || word == "retract";
}

std::string_view goal_commands() { return kGoalCommands; }

GoalResult parse(std::span<const std::string> words, JointNames names) {
  Parser p{words, names, {}, {}};
  if (p.run()) p.r.goal = p.g;
  return p.r;
}

GoalResult parse(std::string_view text, JointNames names) {
  const auto words = split_words(text);
  return parse(std::span<const std::string>(words), names);
}

// fmt's "{}" writes a double as the shortest text that reads back as the same value.
std::string format(const Goal& g) {
  std::string out;
  const auto duration = [&] {
    if (g.duration > 0.0) out += fmt::format(" duration {}", g.duration);
  };
  switch (g.kind) {
    case Kind::kMove:
      out = "move";
      for (double t : g.targets) out += fmt::format(" {}", t);
      duration();
      break;
    case Kind::kPose:
      out = fmt::format("pose {}", g.pose);
      duration();
      break;
    case Kind::kJog:
      out = fmt::format("jog {} {}", g.joint, g.velocity);
      if (g.jog_seconds > 0.0) out += fmt::format(" for {}", g.jog_seconds);
      break;
    case Kind::kStop:
      out = "stop";
      break;
    case Kind::kHold:
      out = "hold";
      break;
    case Kind::kEstop:
      out = g.engage ? "estop on" : "estop off";
      break;
    case Kind::kToolPose:
      out = "drill-at";
      for (double v : g.tool_position) out += fmt::format(" {}", v);
      for (double v : g.tool_direction) out += fmt::format(" {}", v);
      duration();
      break;
    case Kind::kFeed:
      out = fmt::format("{} {}", g.feed > 0.0 ? "approach" : "retract", std::abs(g.feed));
      break;
  }
  return out;
}

msg::OperatorGoal to_message(const Goal& g) {
  msg::OperatorGoal m;
  switch (g.kind) {
    case Kind::kMove:
      m.kind(msg::GOAL_MOVE_JOINTS);
      m.target(g.targets);
      break;
    case Kind::kPose:
      m.kind(msg::GOAL_NAMED_POSE);
      m.pose_name(g.pose);
      break;
    case Kind::kJog:
      m.kind(msg::GOAL_JOG);
      m.jog_joint(static_cast<std::uint8_t>(g.joint));
      m.jog_velocity(g.velocity);
      m.jog_duration_s(g.jog_seconds);
      break;
    case Kind::kStop:
      m.kind(msg::GOAL_STOP);
      break;
    case Kind::kHold:
      m.kind(msg::GOAL_HOLD);
      break;
    case Kind::kToolPose: {
      m.kind(msg::GOAL_TOOL_POSE);
      std::array<double, 6> t{};
      for (std::size_t i = 0; i < 3; ++i) {
        t[i] = g.tool_position[i];
        t[3 + i] = g.tool_direction[i];
      }
      m.target(t);
      break;
    }
    case Kind::kFeed: {
      m.kind(msg::GOAL_FEED);
      std::array<double, 6> t{};
      t[0] = g.feed;
      m.target(t);
      break;
    }
    case Kind::kEstop:
      throw std::invalid_argument("estop is an EmergencyStop, not an OperatorGoal");
  }
  m.duration_s(has_duration(g.kind) ? g.duration : 0.0);
  return m;
}

GoalResult from_message(const msg::OperatorGoal& m) {
  GoalResult r;
  const auto bad = [&](std::string_view field, const std::string& problem) {
    r.error = fmt::format("{}: {}", field, problem);
    return r;
  };
  Goal g;
  switch (m.kind()) {
    case msg::GOAL_MOVE_JOINTS:
      g.kind = Kind::kMove;
      for (std::size_t i = 0; i < g.targets.size(); ++i) {
        if (auto p = number_problem(m.target()[i], false))
          return bad(fmt::format("target[{}]", i), *p);
        g.targets[i] = m.target()[i];
      }
      break;
    case msg::GOAL_NAMED_POSE:
      g.kind = Kind::kPose;
      g.pose = m.pose_name().to_string();
      if (!is_pose_name(g.pose))
        return bad("pose_name", fmt::format("'{}' is not a pose name", printable(g.pose)));
      break;
    case msg::GOAL_JOG:
      g.kind = Kind::kJog;
      g.joint = m.jog_joint();
      if (auto p = number_problem(m.jog_velocity(), false)) return bad("jog_velocity", *p);
      if (auto p = number_problem(m.jog_duration_s(), true)) return bad("jog_duration_s", *p);
      g.velocity = m.jog_velocity();
      g.jog_seconds = m.jog_duration_s();
      break;
    case msg::GOAL_STOP:
      g.kind = Kind::kStop;
      break;
    case msg::GOAL_HOLD:
      g.kind = Kind::kHold;
      break;
    case msg::GOAL_TOOL_POSE:
      g.kind = Kind::kToolPose;
      for (std::size_t i = 0; i < 6; ++i) {
        if (auto p = number_problem(m.target()[i], false))
          return bad(fmt::format("target[{}]", i), *p);
        (i < 3 ? g.tool_position[i] : g.tool_direction[i - 3]) = m.target()[i];
      }
      if (g.tool_direction == std::array<double, 3>{0.0, 0.0, 0.0})
        return bad("target[3..5]", "the feed direction 0 0 0 has no direction");
      break;
    case msg::GOAL_FEED:
      g.kind = Kind::kFeed;
      if (auto p = number_problem(m.target()[0], false)) return bad("target[0]", *p);
      if (m.target()[0] == 0.0) return bad("target[0]", "a feed distance of 0 m moves nothing");
      g.feed = m.target()[0];
      break;
    default:
      return bad("kind", fmt::format("{} is not a goal kind", static_cast<int>(m.kind())));
  }
  if (has_duration(g.kind)) {
    if (auto p = number_problem(m.duration_s(), true)) return bad("duration_s", *p);
    g.duration = m.duration_s();
  }
  r.goal = g;
  return r;
}

std::string_view state_name(msg::GoalState s) {
  // The IDL's names in lower case ("GOAL_ACCEPTED" -> "accepted"), made once.
  constexpr auto& kNames = msgs::EnumTraits<msg::GoalState>::kNames;
  static const std::array<std::string, kNames.size()> kLower = [] {
    std::array<std::string, kNames.size()> out;
    for (std::size_t i = 0; i < kNames.size(); ++i)
      for (char c : msgs::enum_short_name(static_cast<msg::GoalState>(i)))
        out[i] += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return out;
  }();
  const auto i = static_cast<std::size_t>(s);
  return i < kLower.size() ? std::string_view(kLower[i]) : std::string_view("?");
}

std::string_view help_text() {
  return R"(  move X1 X2 X3 X4 X5 X6 [duration S]   move all six joints to these positions (m)
  pose NAME [duration S]                move to a named pose of the parameter file
  jog JOINT VELOCITY [for SECONDS]      jog one joint (1..6 or its name) at VELOCITY m/s
  stop | hold                           controlled stop, then hold / hold where it is
  estop on|off                          engage / release the networked emergency stop
  drill-at X Y Z [DX DY DZ] [duration S] the bit to X Y Z (m, machine frame), feed along DX DY DZ
                                        (default 0 0 1: up), feed retracted; straight if it can
  approach D | retract D                the bit D m into / out of the hole along the feed axis
)";
}

}  // namespace bolter::goals
