#include "bolter/services/rt_options.hpp"

#include <fmt/format.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <unistd.h>

#pragma GCC diagnostic push  // GCC 12: false -Wnull-dereference in CLI11's string helpers
#pragma GCC diagnostic ignored "-Wnull-dereference"
#include <CLI/App.hpp>
#pragma GCC diagnostic pop
#include <cerrno>
#include <cstring>

namespace bolter::services {

void add_rt_options(CLI::App& app, RtOptions& options) {
  app.add_option("--cpu", options.cpu, "Pin the process (and its DDS threads) to this CPU")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--rt-priority", options.rt_priority,
                 "SCHED_FIFO priority 1..99 (applied when permitted)")
      ->check(CLI::Range(1, 99));
  app.add_flag("--mlockall", options.mlockall, "Lock all memory (applied when permitted)");
}

RtReport apply_rt_options(const RtOptions& options) {
  RtReport r;
  if (options.cpu) {
    const long ncpu = ::sysconf(_SC_NPROCESSORS_ONLN);
    if (*options.cpu >= ncpu) {
      r.refused.push_back(fmt::format("cpu {}: only {} CPUs online", *options.cpu, ncpu));
    } else {
      cpu_set_t set;
      CPU_ZERO(&set);
      CPU_SET(static_cast<size_t>(*options.cpu), &set);
      const int e = ::pthread_setaffinity_np(::pthread_self(), sizeof set, &set);
      if (e == 0)
        r.applied.push_back(fmt::format("cpu {}", *options.cpu));
      else
        r.refused.push_back(fmt::format("cpu {}: {}", *options.cpu, std::strerror(e)));
    }
  }
  if (options.rt_priority) {
    sched_param sp{};
    sp.sched_priority = *options.rt_priority;
    const int e = ::pthread_setschedparam(::pthread_self(), SCHED_FIFO, &sp);
    if (e == 0)
      r.applied.push_back(fmt::format("SCHED_FIFO {}", *options.rt_priority));
    else
      r.refused.push_back(fmt::format("SCHED_FIFO {}: {}", *options.rt_priority, std::strerror(e)));
  }
  if (options.mlockall) {
    if (::mlockall(MCL_CURRENT | MCL_FUTURE) == 0)
      r.applied.push_back("mlockall");
    else
      r.refused.push_back(fmt::format("mlockall: {}", std::strerror(errno)));
  }
  return r;
}

std::string describe(const RtReport& report) {
  if (report.applied.empty() && report.refused.empty()) return "rt: defaults";
  std::string s = "rt:";
  if (!report.applied.empty()) {
    s += " applied";
    for (size_t i = 0; i < report.applied.size(); ++i) s += (i ? ", " : " ") + report.applied[i];
  }
  if (!report.refused.empty()) {
    s += report.applied.empty() ? " refused" : "; refused";
    for (size_t i = 0; i < report.refused.size(); ++i) s += (i ? ", " : " ") + report.refused[i];
  }
  return s;
}

}  // namespace bolter::services
