#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "followahead/qnet.hpp"
#include "followahead/sim/simulator.hpp"

namespace followahead::sim {

/// Writes one run's steps as CSV (t, robot, person, distance, alpha, reward, occluded, collision, goal,
/// plan_ms).
void writeStepsCsv(const RunResult& run, const std::filesystem::path& path);
/// Header and one row of the per-run metrics CSV.
std::string metricsCsvHeader();
std::string metricsCsvRow(const RunResult& run);

/// Makes the backend for one scenario (library or server).
using BackendFactory =
    std::function<std::unique_ptr<PlanBackend>(const Scenario&, std::shared_ptr<const World>)>;

struct ReportOptions {
  std::filesystem::path scenarios_dir;  ///< examples/scenarios
  std::filesystem::path out_dir;        ///< examples/results
  std::filesystem::path weights_file;   ///< for the report's header (SHA-256, metadata)
  int seeds = 20;                       ///< seeds of the random methods (the paper's 20)
  int jobs = 2;                         ///< threads for the seeds of random methods
  std::string weights_note;             ///< added to the report's header (e.g. "weights not final")
  /// The closed-loop suite (issue #14): its section, runs CSV and figures; empty: left out.
  std::filesystem::path closed_loop_suite;
  std::filesystem::path data_dir;  ///< for the predictor benchmark (ETH/UCY); empty: left out
};

/// Runs the whole suite (examples/scenarios/suite.yaml names the groups), writes REPORT.md, runs.csv, per-run
/// step CSVs of the figures and the PNG figures into out_dir. Returns the number of failed checks of "what it
/// must show" (they are reported, never hidden).
int generateReport(const ReportOptions& options, const BackendFactory& factory,
                   std::shared_ptr<const QNet> qnet);

}  // namespace followahead::sim
