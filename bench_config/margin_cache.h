// SPDX-License-Identifier: Apache-2.0
// The family-margin analysis (loop_analysis: worst_case) remembered: in the
// process for each distinct gain set, range and law (a bench repeats a module
// type's gains on every joint of that type, a sweep loads the same benches on
// many threads), and on disk across processes, under a SHA-256 of what the
// result depends on: every gain (by its table, so a new parameter joins the
// key), the family range, the law, every point of the analysis grid and the
// closed-loop matrix at probe points spread over it (a change of the loop
// model's code changes them), the sizes of the result's types and a version of
// the reduction from matrices to WorstCase (kMarginCacheVersion: raise it when
// spectrum() or worst_case() change what they make of the matrices). The key
// costs ~1 % of the analysis.
//
// The folder: MRM_MARGIN_CACHE_DIR, else $XDG_CACHE_HOME/mrm-adrc/margins, else
// $HOME/.cache/mrm-adrc/margins; MRM_MARGIN_CACHE_DIR=off keeps it in memory
// only. A file that cannot be read or written, or is not a result, is a miss;
// results are written to a temporary file and renamed, so a reader sees a
// whole one or none.
#pragma once

#include <string>

#include "firmware/control/joint_params.h"
#include "loop_analysis/closed_loop_model.h"

namespace mrm::config {

constexpr int kMarginCacheVersion = 1;

analysis::WorstCase cached_worst_case(const control::JointControlParams& p,
                                      const analysis::FamilyRange& r, analysis::LawVariant law);

// The disk key (64 hex digits) of worst_case(p, r, law).
std::string margin_cache_key(const control::JointControlParams& p, const analysis::FamilyRange& r,
                             analysis::LawVariant law);

// How the calls so far were answered (all threads).
struct MarginCacheStats {
  int memory_hits = 0, disk_hits = 0, computed = 0;
};
MarginCacheStats margin_cache_stats();
// Forgets the process's results and counts (tests: the next call goes to disk).
void clear_margin_cache_memory();

}  // namespace mrm::config
