#pragma once
// `hapnav study STUDY`: the paper's user study in simulation (sim/study/study_runner.h), written out by
// sim/study/study_report.h and plotted by scripts/plot_study.py.
#include <CLI/CLI.hpp>

namespace hapnav::apps {

/// Adds `study`: writes OUT/trials.csv, OUT/table2.csv, OUT/summary.json and the error-bar plots,
/// and prints Table 2 per support model; OUT defaults to the study's output.dir. Its callback
/// sets `exit_code`.
void AddStudyCommand(CLI::App& app, int* exit_code);

}  // namespace hapnav::apps
