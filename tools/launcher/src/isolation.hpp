// Where bolter-launch runs its processes: in a private network namespace (re-executing itself
// through bolter-isolated), a named one others join (--netns, `bolter-launch attach`), or the
// host's own network with the loopback DDS files (--no-netns).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "options.hpp"

namespace bolter::launch_cli {

// Where bolter-isolated is (it brings up loopback and selects the loopback DDS files); empty
// when this binary is neither installed nor in a build tree (the caller says so).
std::filesystem::path isolated_script();

// Installed: the services beside this launcher (PREFIX/bin); else its build tree.
std::vector<std::filesystem::path> default_bin_dirs();

// Replaces this process with argv (argv[0] a path); on failure logs and exits with status 2.
[[noreturn]] void exec_or_die(const std::vector<std::string>& argv);

// bolter-launch attach NAME [--] CMD [ARGS...]   (or attach --no-netns [--] CMD ...):
// runs CMD in the named network namespace of a running `bolter-launch --netns NAME`, with the
// same loopback DDS configuration as the system there. A bolter-* CMD is found in the build
// tree or install prefix this launcher belongs to, anything else on PATH.
int attach_main(int argc, char** argv);

// Every process of the run shares one network namespace: a private one (re-exec through
// bolter-isolated unless already inside one), a named one others can join (--netns), or the
// host's own with the loopback DDS files (--no-netns). A host's share runs where its address
// is (checked by prepare), with its own DDS files. Returns the exit status when this process
// is not the one that runs the deployment (it ran it in a named namespace, or cannot start);
// re-executes itself for a private or loopback namespace; nullopt: run here.
std::optional<int> enter_namespace(const Options& opt, int argc, char** argv);

}  // namespace bolter::launch_cli
