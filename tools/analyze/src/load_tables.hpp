#pragma once
// The load-robustness grid (common/simulation, load_robustness.hpp) as Markdown: the summary
// tables the `paper` report's load section and `bench-load` share, and the whole grid, which
// only `bench-load` writes (tools/bench/LOAD-RESULTS.md).
#include <string>

#include "bolter/simulation/load_claim.hpp"
#include "bolter/simulation/load_robustness.hpp"
#include "commands.hpp"

namespace bolter::analyze {

// What the grid ran: the spec, the tuned laws and their ZVDs, the payload and gain mapping.
std::string load_setup_markdown(const simulation::LoadGrid& g);

// The summaries: overshoot spread over the gains, the payload's effect, the constant load
// (with eq. 1's closed form for PD), the feed-forward's effect on tracking.
std::string load_summary_markdown(const simulation::LoadGrid& g);

// The verdict on the paper's claim with its thresholds and figures.
std::string load_verdict_markdown(const simulation::LoadClaimVerdict& v,
                                  const simulation::LoadClaimThresholds& t);

// Every case, one row each.
std::string load_grid_markdown(const simulation::LoadGrid& g);

struct BenchLoadOptions {
  std::string out;                 // the Markdown body (the script adds the header)
  std::optional<std::string> wcg;  // section 3's spec; default the paper report's
  std::optional<std::string> pm;
};
// Runs the grid, writes setup, summary, verdict and the whole grid to `out`, returns the verdict
// and its figures.
CommandResult run_bench_load(const BenchLoadOptions& opt);

}  // namespace bolter::analyze
