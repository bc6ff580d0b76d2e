// fa-train: generates the Section III-C dataset, trains the Double DQN Q-net and writes the planner's weights
// JSON with its training curve. Run `fa-train --help`.
#include <cstdio>
#include <exception>
#include <numbers>
#include <string>
#include <thread>

#include <CLI/CLI.hpp>

#include "followahead/train/run.hpp"

namespace {

using followahead::train::RunOptions;

// "64,64" -> {64, 64}; throws std::invalid_argument with a message for the user.
std::vector<int> parseHidden(const std::string& text) {
  std::vector<int> out;
  std::size_t pos = 0;
  if (text.empty()) throw std::invalid_argument("--hidden: the list is empty (e.g. --hidden 64,64)");
  while (pos <= text.size()) {
    const std::size_t comma = std::min(text.find(',', pos), text.size());
    const std::string item = text.substr(pos, comma - pos);
    std::size_t used = 0;
    int v = 0;
    try {
      v = std::stoi(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (item.empty() || used != item.size() || v < 1 || v > 4096)
      throw std::invalid_argument("--hidden: '" + item +
                                  "' is not a layer width in 1..4096 (e.g. --hidden 64,64)");
    out.push_back(v);
    pos = comma + 1;
  }
  return out;
}

// "200000", "200k", "10M" -> count; throws std::invalid_argument.
long long parseCount(const std::string& flag, const std::string& text) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  double mult = 1;
  if (used > 0 && used + 1 == text.size()) {
    const char s = text.back();
    mult = (s == 'k' || s == 'K') ? 1e3 : (s == 'M' || s == 'm') ? 1e6 : (s == 'G' || s == 'g') ? 1e9 : 0;
    if (mult != 0) ++used;
  }
  const double n = v * mult;
  if (used == 0 || used != text.size() || !(n >= 1) || n > 4e9 ||
      n != static_cast<double>(static_cast<long long>(n)))
    throw std::invalid_argument(flag + ": '" + text +
                                "' is not a whole number >= 1 (e.g. 200000, 200k, 10M)");
  return static_cast<long long>(n);
}

std::string joinArgs(int argc, char** argv) {
  std::string s;
  for (int i = 0; i < argc; ++i) {
    if (i) s += ' ';
    const std::string a = argv[i];
    s += a.find_first_of(" \t\"'") == std::string::npos ? a : "'" + a + "'";
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  RunOptions o;
  std::string out, samples = "10M", hidden = "64,64", iterations = std::to_string(o.train.iterations);
  std::string csv, png;
  bool no_curve = false;
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));

  CLI::App app{"fa-train: Double DQN training of the follow-ahead Q-net (paper Section III-C)"};
  app.add_option("--out", out, "weights JSON to write (atomically)")->required();
  app.add_option("--samples", samples, "dataset tuples (o, a, R, o'); 200k, 10M accepted")
      ->capture_default_str();
  app.add_option("--seed", o.data.seed, "seed of the dataset, the initial weights and the batches")
      ->capture_default_str();
  app.add_option("--hidden", hidden, "hidden layer widths, comma separated")->capture_default_str();
  app.add_option("--iterations", iterations, "mini-batch updates")->capture_default_str();
  app.add_option("--batch", o.train.batch, "mini-batch size")->capture_default_str();
  std::string values = "sum";
  app.add_option("--values", values,
                 "sum: Q is the discounted return; mean: (1 - gamma) times it, in [-1, 1]")
      ->check(CLI::IsMember({"sum", "mean"}))
      ->capture_default_str();
  app.add_option("--lr", o.train.learning_rate, "Adam learning rate")->capture_default_str();
  app.add_option("--target-period", o.train.target_period, "iterations between target-net refreshes")
      ->capture_default_str();
  app.add_option("--threads", threads, "dataset generation threads (the result does not depend on it)")
      ->capture_default_str();
  app.add_option("--min-episode-steps", o.data.min_episode_steps, "shortest one-action episode (steps)")
      ->capture_default_str();
  app.add_option("--max-episode-steps", o.data.max_episode_steps, "longest one-action episode (steps)")
      ->capture_default_str();
  app.add_option("--eval-steps", o.eval.steps, "steps of each closed-loop evaluation walk")
      ->capture_default_str();
  std::string action_set = "paper";
  app.add_option(
         "--actions", action_set,
         "paper: turn -45/0/+45 deg and move step_length (eq. 6); lead: those three, a half step straight "
         "on, wait, and turn -45/+45 deg on the spot (a robot that can slow down and wait, as Lead's is)")
      ->check(CLI::IsMember({"paper", "lead"}))
      ->capture_default_str();
  app.add_option("--curve-csv", csv, "training curve CSV (default: OUT without .json + .curve.csv)");
  app.add_option("--curve-png", png, "training curve plot (default: OUT without .json + .curve.png)");
  app.add_flag("--no-curve", no_curve, "write neither the curve CSV nor the plot");
  app.add_flag("--quiet", o.quiet, "no progress output");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }

  try {
    o.data.samples = static_cast<std::size_t>(parseCount("--samples", samples));
    o.train.iterations = parseCount("--iterations", iterations);
    o.train.hidden = parseHidden(hidden);
    if (threads < 1 || threads > 256) throw std::invalid_argument("--threads must be in 1..256");
    if (o.train.batch < 1) throw std::invalid_argument("--batch must be at least 1");
    if (o.train.target_period < 1) throw std::invalid_argument("--target-period must be at least 1");
    if (!(o.train.learning_rate > 0) || o.train.learning_rate > 1)
      throw std::invalid_argument("--lr must be in (0, 1]");
    if (o.data.min_episode_steps < 1 || o.data.max_episode_steps < o.data.min_episode_steps ||
        o.data.max_episode_steps > 255)
      throw std::invalid_argument(
          "episode steps must satisfy 1 <= --min-episode-steps <= --max-episode-steps <= 255");
    if (o.eval.steps < 1) throw std::invalid_argument("--eval-steps must be at least 1");
    if (action_set == "lead") {
      const double q = std::numbers::pi / 4, step = o.data.step_length;
      o.data.action_turns = {-q, 0.0, q, 0.0, 0.0, -q, q};
      o.data.action_steps = {step, step, step, 0.5 * step, 0.0, 0.0, 0.0};
    }
    o.eval.action_turns = o.data.action_turns;
    o.eval.action_steps = o.data.action_steps;
    o.data.threads = threads;
    o.train.seed = o.data.seed;
    o.train.gamma = o.data.gamma;
    o.train.value_scale = values == "mean" ? 1.0 - o.train.gamma : 1.0;
    o.out = out;
    if (!no_curve) {
      std::filesystem::path stem = o.out;
      if (stem.extension() == ".json") stem.replace_extension();
      o.curve_csv =
          csv.empty() ? std::filesystem::path(stem.string() + ".curve.csv") : std::filesystem::path(csv);
      o.curve_png =
          png.empty() ? std::filesystem::path(stem.string() + ".curve.png") : std::filesystem::path(png);
    }
    o.command_line = joinArgs(argc, argv);
    followahead::train::runTraining(o, stderr);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fa-train: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
