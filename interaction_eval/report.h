// SPDX-License-Identifier: Apache-2.0
// The interaction evaluation's report: the tallies over the cases, written to
// DIR/interaction.md (the tables), DIR/interaction.csv (one row per case and
// detector) and DIR/interaction.png (the monitor's confusion matrix and both
// detectors' onset latencies), drawn by gnuplot from DIR/interaction.gp.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "interaction_eval/evaluation.h"

namespace mrm::eval {

struct Tally {
  Score monitor, baseline;
  uint64_t cases = 0;
  double simulated_s = 0.0, joint_s = 0.0;  // simulated seconds, and times the joints
  void add(const CaseResult& r);
};

struct EvalSummary {
  std::string command;  // the command line that made it
  Tally all;
  std::map<std::string, Tally> by_mode, by_member, by_situation;
  std::vector<CaseResult> cases;  // each case's result without its series
  // Yielding: every beating episode of every joint, off and on, in the same order.
  std::vector<BeatingYield> beating_off, beating_on;
  bool with_yield = false;
  void add(const CaseResult& r);
};

// The tables as Markdown (what interaction.md holds, and the screen shows).
std::string summary_markdown(const EvalSummary& s);
// The targets of docs/interaction.md against the monitor's figures: one line
// each, "met" or by how much it is missed; false when one is missed.
bool targets_met(const EvalSummary& s, std::string* lines);
// interaction.md, interaction.csv, interaction.gp and (gnuplot) interaction.png.
bool write_report(const EvalSummary& s, const std::string& dir, bool picture, std::string* error);

}  // namespace mrm::eval
