#include "followahead/train/run.hpp"

#include <unistd.h>

#include <bit>
#include <chrono>
#include <cstring>
#include <ctime>
#include <stdexcept>

#include "followahead/io/weights_io.hpp"
#include "followahead/train/curve_output.hpp"
#include "followahead/train/progress.hpp"

namespace followahead::train {

static_assert(std::endian::native == std::endian::little, "weightsSha256 hashes native float bytes");

std::string weightsSha256(const QNetWeights& w) {
  std::string bytes;
  auto add = [&bytes](const float* data, Eigen::Index n) {
    bytes.append(reinterpret_cast<const char*>(data), static_cast<std::size_t>(n) * sizeof(float));
  };
  add(w.input_mean.data(), w.input_mean.size());
  add(w.input_scale.data(), w.input_scale.size());
  for (const DenseLayer& l : w.layers) {
    add(l.weight.data(), l.weight.size());  // Eigen's default storage is column-major
    add(l.bias.data(), l.bias.size());
  }
  return io::sha256Hex(bytes);
}

void checkWritableOutput(const std::filesystem::path& path) {
  if (path.empty()) throw std::runtime_error("no output path given");
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw std::runtime_error("cannot write " + path.string() + ": it is a directory");
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  if (!std::filesystem::is_directory(dir, ec))
    throw std::runtime_error("cannot write " + path.string() + ": folder " + dir.string() +
                             " does not exist");
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw std::runtime_error("cannot write " + path.string() + ": folder " + dir.string() +
                             " is not writable: " + std::strerror(errno));
  if (std::filesystem::exists(path, ec) && ::access(path.c_str(), W_OK) != 0)
    throw std::runtime_error("cannot write " + path.string() + ": " + std::strerror(errno));
}

std::string isoTimestampUtc() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

namespace {

std::string num(double v, const char* fmt = "%.6g") {
  char buf[48];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

std::string hiddenText(const std::vector<int>& hidden) {
  std::string s;
  for (std::size_t i = 0; i < hidden.size(); ++i) {
    if (i) s += ',';
    s += std::to_string(hidden[i]);  // appended separately: GCC 12 gives a false -Wrestrict on "," + string
  }
  return s;
}

}  // namespace

TrainResult runTraining(const RunOptions& o, std::FILE* log) {
  o.data.validate();
  o.train.validate();
  o.eval.validate();
  checkWritableOutput(o.out);
  if (!o.curve_csv.empty()) checkWritableOutput(o.curve_csv);
  if (!o.curve_png.empty()) checkWritableOutput(o.curve_png);
  const auto t0 = std::chrono::steady_clock::now();

  Dataset data;
  {
    Progress bar("dataset", static_cast<std::int64_t>(o.data.samples), "tuples", log);
    data = generateDataset(o.data, [&](std::size_t done, std::size_t) {
      if (!o.quiet) bar.update(static_cast<std::int64_t>(done));
    });
    if (!o.quiet) bar.finish();
  }
  const double gen_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  TrainResult result;
  {
    Progress bar("training", o.train.iterations, "it", log);
    char extra[48];
    result = trainQNet(data, o.data, o.train, o.eval, [&](std::int64_t done, std::int64_t, double loss) {
      std::snprintf(extra, sizeof extra, "loss %.4g", loss);
      if (!o.quiet) bar.update(done, extra);
    });
    std::snprintf(extra, sizeof extra, "final loss %.4g", result.final_loss);
    if (!o.quiet) bar.finish(extra);
  }
  const double total_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!o.quiet)
    std::fprintf(log, "evaluation (%d steps of %.2g s, free space):\n%s", o.eval.steps, o.eval.time_step,
                 formatEval(result.eval).c_str());

  auto& m = result.weights.metadata;
  m["trainer"] = "fa-train (Double DQN, n-step targets over one-action episodes)";
  m["command_line"] = o.command_line;
  m["seed"] = std::to_string(o.data.seed);
  m["samples"] = std::to_string(o.data.samples);
  m["hidden"] = hiddenText(o.train.hidden);
  m["iterations"] = std::to_string(o.train.iterations);
  m["batch"] = std::to_string(o.train.batch);
  m["learning_rate"] = num(o.train.learning_rate);
  m["target_period"] = std::to_string(o.train.target_period);
  m["gamma"] = num(o.train.gamma);
  m["value_scale"] = num(o.train.value_scale);
  m["final_loss"] = num(result.final_loss);
  m["train_seconds"] = num(total_seconds, "%.1f");
  m["dataset_seconds"] = num(gen_seconds, "%.1f");
  m["eval_steps"] = std::to_string(o.eval.steps);
  m["eval_random_runs"] = std::to_string(o.eval.random_runs);
  for (std::size_t w = 0; w < kEvalWalks.size(); ++w) {
    const std::string name = toString(kEvalWalks[w]);
    m["eval_" + name + "_drl_return"] = num(result.eval.drl[w].reward_sum);
    m["eval_" + name + "_drl_mean_distance"] = num(result.eval.drl[w].mean_distance);
    m["eval_" + name + "_random_return"] = num(result.eval.random[w].reward_sum);
    m["eval_" + name + "_random_mean_distance"] = num(result.eval.random[w].mean_distance);
  }
  m["created"] = isoTimestampUtc();
  m["weights_sha256"] = weightsSha256(result.weights);
  m["weights_sha256_of"] =
      "float32 LE bytes: input_mean, input_scale, per layer weight (column-major) then bias";

  io::writeWeightsFile(result.weights, o.out);
  if (!o.curve_csv.empty()) writeFileAtomic(o.curve_csv, curveCsv(result.curve));
  if (!o.curve_png.empty())
    writeFileAtomic(o.curve_png, curvePng(result.curve, result.eval.random[1].reward_sum));
  if (!o.quiet)
    std::fprintf(log, "wrote %s (%zu parameters, sha256 %s) in %.1f s\n", o.out.c_str(),
                 QNet(result.weights).parameterCount(), m["weights_sha256"].c_str(), total_seconds);
  return result;
}

}  // namespace followahead::train
