#include "isolation.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <unistd.h>

#include <bolter/app/paths.hpp>
#include <bolter/log/log.hpp>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <iostream>

#include "bolter/launcher/deployment.hpp"
#include "bolter/launcher/netns.hpp"
#include "bolter/launcher/supervisor.hpp"

namespace bolter::launch_cli {

namespace fs = std::filesystem;
namespace bl = bolter::launcher;

fs::path isolated_script() {
  try {
    return bolter::app::self().isolated();
  } catch (const bolter::app::LayoutError& e) {
    spdlog::error("{}", e.what());
    return {};
  }
}

// Installed: the services beside this launcher (PREFIX/bin); else its build tree.
std::vector<fs::path> default_bin_dirs() {
  try {
    return {bolter::app::self().bin_dir};
  } catch (const bolter::app::LayoutError&) {
    return {fs::read_symlink("/proc/self/exe").parent_path()};
  }
}

[[noreturn]] void exec_or_die(const std::vector<std::string>& argv) {
  std::vector<char*> cargs;
  for (const auto& a : argv) cargs.push_back(const_cast<char*>(a.c_str()));
  cargs.push_back(nullptr);
  ::execv(cargs[0], cargs.data());
  spdlog::error("cannot execute {}: {}", argv[0], std::strerror(errno));
  std::exit(2);
}

int attach_main(int argc, char** argv) {
  bolter::log::init({"bolter-launch"});
  const char* usage =
      "usage: bolter-launch attach NAME [--] CMD [ARGS...]\n"
      "       bolter-launch attach --no-netns [--] CMD [ARGS...]\n"
      "       bolter-launch attach --private [--] CMD [ARGS...]\n"
      "Runs CMD in the network namespace NAME of a running `bolter-launch ... --netns NAME`\n"
      "(--no-netns: on this host's loopback with the loopback DDS configuration, as a\n"
      "`bolter-launch --no-netns` system runs; --private: in a fresh namespace of its own).";
  std::vector<std::string> a(argv + 2, argv + argc);
  if (a.empty() || a[0] == "-h" || a[0] == "--help") {
    std::cout << usage << std::endl;
    return a.empty() ? 2 : 0;
  }
  const bool loopback = a[0] == "--no-netns";
  const bool fresh = a[0] == "--private";
  const std::string name = loopback || fresh ? "" : a[0];
  size_t i = 1;
  if (i < a.size() && a[i] == "--") ++i;
  if (i >= a.size()) {
    spdlog::error("attach: no command given\n{}", usage);
    return 2;
  }
  std::vector<std::string> cmd(a.begin() + static_cast<long>(i), a.end());
  if (cmd[0].find('/') == std::string::npos)
    if (auto found = bl::find_binary(cmd[0], default_bin_dirs())) cmd[0] = found->string();
  const auto isolated = isolated_script();
  if (::access(isolated.c_str(), X_OK) != 0) {
    spdlog::error("cannot find bolter-isolated ('{}')", isolated.string());
    return 2;
  }
  if (loopback || fresh) {
    std::vector<std::string> argv2 = {isolated.string()};
    if (loopback) argv2.emplace_back("--loopback");
    argv2.insert(argv2.end(), cmd.begin(), cmd.end());
    exec_or_die(argv2);
  }
  try {
    bl::check_netns_name(name);
    if (!bl::netns_exists(name)) {
      std::string known;
      std::error_code ec;
      for (const auto& e : fs::directory_iterator("/run/netns", ec))
        known += (known.empty() ? "" : ", ") + e.path().filename().string();
      spdlog::error(
          "attach: no network namespace '{}' (start the system with `bolter-launch DEPLOYMENT "
          "--netns {}`; namespaces here: {})",
          name, name, known.empty() ? "none" : known);
      return 2;
    }
    ::setenv("BOLTER_NETNS", name.c_str(), 1);
    exec_or_die(bl::netns_exec_argv(name, isolated, cmd));
  } catch (const bl::NetnsError& e) {
    spdlog::error("attach: {}", e.what());
    return 2;
  }
}

std::optional<int> enter_namespace(const Options& opt, int argc, char** argv) {
  const std::string isolated = isolated_script().string();
  const char* inside = std::getenv("BOLTER_ISOLATED_NETNS");
  const char* in_named = std::getenv("BOLTER_NETNS");
  const bool isolated_here = inside && *inside;
  const bool needs_exec = (!opt.netns.empty() && (!in_named || opt.netns != in_named)) ||
                          (opt.host.empty() && !isolated_here);
  if (needs_exec && (isolated.empty() || ::access(isolated.c_str(), X_OK) != 0)) {
    spdlog::error("cannot find bolter-isolated ('{}')", isolated);
    return 2;
  }
  std::vector<std::string> self_args = {fs::read_symlink("/proc/self/exe").string()};
  for (int i = 1; i < argc; ++i) self_args.emplace_back(argv[i]);
  if (!opt.netns.empty() && (!in_named || opt.netns != in_named)) {
    // This process stays outside: it creates the namespace, runs the launcher inside it, and
    // deletes it when that one has stopped everything (also after Ctrl-C or SIGTERM).
    try {
      const bool created = bl::create_netns(opt.netns);
      std::cout << "bolter-launch: network namespace '" << opt.netns << "' "
                << (created ? "created" : "reused (left by an earlier run, empty)") << std::endl;
      const int rc = bl::run_child_forwarding_signals(
          bl::netns_exec_argv(opt.netns, isolated, self_args), {{"BOLTER_NETNS", opt.netns}});
      const auto left = bl::netns_pids(opt.netns);
      std::string err;
      if (!left.empty())
        spdlog::error("processes still in network namespace '{}' after the run: {}", opt.netns,
                      fmt::join(left, " "));
      if (!bl::delete_netns(opt.netns, &err)) {
        spdlog::error("cannot delete network namespace '{}': {}", opt.netns, err);
        return rc == 0 ? 1 : rc;
      }
      std::cout << "bolter-launch: network namespace '" << opt.netns << "' deleted" << std::endl;
      return left.empty() || rc != 0 ? rc : 1;
    } catch (const bl::NetnsError& e) {
      spdlog::error("{}", e.what());
      return 2;
    }
  }
  if (opt.no_netns && (!inside || std::string(inside) != "loopback")) {
    self_args.insert(self_args.begin(), {isolated, "--loopback"});
    exec_or_die(self_args);
  }
  if (opt.host.empty() && !isolated_here) {
    self_args.insert(self_args.begin(), isolated);
    exec_or_die(self_args);
  }
  return std::nullopt;
}

}  // namespace bolter::launch_cli
