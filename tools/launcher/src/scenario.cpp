#include "bolter/launcher/scenario.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <sstream>

namespace bolter::launcher {

namespace {

[[noreturn]] void fail(const std::filesystem::path& file, int line, const std::string& what) {
  throw ScenarioError(fmt::format("{}:{}: {}", file.string(), line, what));
}

double number(const std::filesystem::path& file, int line, const std::string& tok,
              const char* what) {
  try {
    size_t used = 0;
    const double v = std::stod(tok, &used);
    if (used == tok.size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  fail(file, line, fmt::format("{} '{}' is not a finite number", what, tok));
}

}  // namespace

Scenario parse_scenario(const std::string& text, const std::filesystem::path& file) {
  Scenario sc;
  sc.file = file;
  std::istringstream in(text);
  std::string raw;
  int line_no = 0;
  bool ended = false;
  double last_time = 0.0;
  while (std::getline(in, raw)) {
    ++line_no;
    const auto hash = raw.find('#');
    const std::string body = raw.substr(0, hash);
    std::istringstream ls(body);
    std::vector<std::string> tok;
    for (std::string t; ls >> t;) tok.push_back(t);
    if (tok.empty()) continue;
    if (ended) fail(file, line_no, "a step after 'end' (end must be the last line)");
    if (tok.size() < 2) fail(file, line_no, "expected '<time_s> <command> ...'");
    const double t = number(file, line_no, tok[0], "time");
    if (t < 0) fail(file, line_no, fmt::format("time {} is negative", t));
    if (t < last_time)
      fail(file, line_no,
           fmt::format("time {} is earlier than the previous step's {}", t, last_time));
    last_time = t;
    ScenarioStep st;
    st.time_s = t;
    st.line = line_no;
    st.text = body;
    if (tok.back() == "expect-reject") {
      st.expect_reject = true;
      tok.pop_back();
    }
    const std::string& cmd = tok[1];
    // Optional "<key> <value>" tail after the positional arguments.
    auto tail = [&](size_t from, const char* key, double& out) {
      if (tok.size() == from) return;
      if (tok.size() != from + 2 || tok[from] != key)
        fail(file, line_no,
             fmt::format("'{}': unexpected '{}' (optional tail: {} <s>)", cmd, tok[from], key));
      out = number(file, line_no, tok[from + 1], key);
      if (out < 0) fail(file, line_no, fmt::format("{} must be >= 0", key));
    };
    if (cmd == "end") {
      if (tok.size() != 2 || st.expect_reject) fail(file, line_no, "'end' takes no arguments");
      sc.end_time_s = t;
      ended = true;
      continue;
    } else if (cmd == "move") {
      st.kind = ScenarioStep::Kind::kMove;
      if (tok.size() < 8) fail(file, line_no, "'move' needs six joint targets (m)");
      for (size_t j = 0; j < 6; ++j)
        st.target[j] = number(file, line_no, tok[2 + j], "joint target");
      tail(8, "duration", st.duration_s);
    } else if (cmd == "pose") {
      st.kind = ScenarioStep::Kind::kPose;
      if (tok.size() < 3) fail(file, line_no, "'pose' needs a pose name");
      st.pose = tok[2];
      if (st.pose.size() > 64) fail(file, line_no, "pose name longer than 64 characters");
      tail(3, "duration", st.duration_s);
    } else if (cmd == "jog") {
      st.kind = ScenarioStep::Kind::kJog;
      if (tok.size() < 4) fail(file, line_no, "'jog' needs a joint id and a velocity (m/s)");
      const double j = number(file, line_no, tok[2], "joint id");
      if (j != std::floor(j) || j < 1 || j > 6)
        fail(file, line_no, fmt::format("joint id '{}' is not one of 1..6", tok[2]));
      st.jog_joint = static_cast<int>(j);
      st.jog_velocity = number(file, line_no, tok[3], "jog velocity");
      tail(4, "for", st.jog_duration_s);
    } else if (cmd == "stop" || cmd == "hold") {
      st.kind = cmd == "stop" ? ScenarioStep::Kind::kStop : ScenarioStep::Kind::kHold;
      if (tok.size() != 2) fail(file, line_no, fmt::format("'{}' takes no arguments", cmd));
    } else {
      fail(file, line_no,
           fmt::format("unknown command '{}' (move | pose | jog | stop | hold | end)", cmd));
    }
    sc.steps.push_back(st);
  }
  if (!ended) fail(file, line_no, "missing the final '<time_s> end' line");
  return sc;
}

Scenario parse_scenario_file(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw ScenarioError(fmt::format("{}: cannot open the scenario file", file.string()));
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_scenario(ss.str(), file);
}

}  // namespace bolter::launcher
