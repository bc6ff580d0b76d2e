// The real fa-train binary: bad input gives a clear message, a non-zero exit and no output file; a tiny run
// writes the weights, the curve CSV and a readable PNG.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "followahead/io/weights_io.hpp"

namespace {

namespace fs = std::filesystem;

std::string binary() {
  const char* env = std::getenv("FA_BINARY_DIR");
  return (fs::path(env ? env : FA_BINARY_DIR) / "planner" / "train" / "fa-train").string();
}

struct CliRun {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

CliRun run(const std::string& args) {
  CliRun r;
  const std::string cmd = binary() + " " + args + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) r.output += buf;
  const int status = ::pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

class FaTrainCli : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(fs::exists(binary())) << binary();
    dir_ = fs::temp_directory_path() / ("fa_train_cli_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    out_ = (dir_ / "w.json").string();
  }
  void TearDown() override { fs::remove_all(dir_); }
  int fileCount() const {
    int n = 0;
    for ([[maybe_unused]] const auto& e : fs::recursive_directory_iterator(dir_)) ++n;
    return n;
  }
  void expectFailure(const std::string& args, const std::string& message_part) {
    const CliRun r = run(args);
    EXPECT_NE(r.exit_code, 0) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(message_part), std::string::npos) << args << "\n" << r.output;
    EXPECT_EQ(fileCount(), 0) << args;
  }
  fs::path dir_;
  std::string out_;
};

constexpr const char* kTiny = " --samples 5000 --iterations 60 --batch 32 --eval-steps 10 --quiet";

TEST_F(FaTrainCli, UnknownFlag) { expectFailure("--out " + out_ + kTiny + " --frobnicate 3", "frobnicate"); }

TEST_F(FaTrainCli, MissingOut) { expectFailure("--samples 1000", "--out"); }

TEST_F(FaTrainCli, ZeroSamples) {
  expectFailure("--out " + out_ + " --samples 0", "--samples");
  expectFailure("--out " + out_ + " --samples -5", "--samples");
  expectFailure("--out " + out_ + " --samples lots", "--samples");
}

TEST_F(FaTrainCli, BadHiddenLists) {
  expectFailure("--out " + out_ + kTiny + " --hidden ''", "--hidden");
  expectFailure("--out " + out_ + kTiny + " --hidden 64,,64", "--hidden");
  expectFailure("--out " + out_ + kTiny + " --hidden 64,0", "--hidden");
  expectFailure("--out " + out_ + kTiny + " --hidden x", "--hidden");
}

TEST_F(FaTrainCli, ImpossibleSizes) {
  expectFailure("--out " + out_ + kTiny + " --batch 0", "--batch");
  expectFailure("--out " + out_ + kTiny + " --iterations 0", "--iterations");
  expectFailure("--out " + out_ + kTiny + " --threads 0", "--threads");
  expectFailure("--out " + out_ + kTiny + " --lr 0", "--lr");
  expectFailure("--out " + out_ + kTiny + " --values median", "--values");
}

TEST_F(FaTrainCli, UnwritableOutput) {
  expectFailure("--out " + (dir_ / "missing" / "w.json").string() + kTiny, "does not exist");
  expectFailure("--out " + dir_.string() + kTiny, "is a directory");
  // A folder that cannot hold files at all even for root: a path below a regular file.
  const fs::path file = dir_ / "plain";
  {
    std::FILE* f = std::fopen(file.c_str(), "w");
    std::fclose(f);
  }
  const CliRun r = run("--out " + (file / "w.json").string() + kTiny);
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("cannot write"), std::string::npos) << r.output;
  EXPECT_EQ(fileCount(), 1);  // only `plain`
}

TEST_F(FaTrainCli, TinyRunWritesWeightsCurveAndPlot) {
  const CliRun r =
      run("--out " + out_ + " --samples 5000 --iterations 200 --batch 32 --eval-steps 20 --threads 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // Not a terminal: plain progress lines, no carriage returns, and the evaluation table.
  EXPECT_EQ(r.output.find('\r'), std::string::npos);
  EXPECT_NE(r.output.find("training: 200 it"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("circle"), std::string::npos) << r.output;
  const followahead::QNetWeights w = followahead::io::readWeightsFile(out_);
  EXPECT_EQ(w.layers.size(), 3u);
  EXPECT_NE(w.metadata.at("command_line").find("--iterations 200"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir_ / "w.curve.csv"));
  const cv::Mat png = cv::imread((dir_ / "w.curve.png").string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(png.empty());
  EXPECT_EQ(png.cols, 900);
  EXPECT_EQ(fileCount(), 3);
}

TEST_F(FaTrainCli, TheLeadActionSetIsWrittenWithItsSteps) {
  expectFailure("--out " + out_ + kTiny + " --actions all", "--actions");
  const CliRun r = run("--out " + out_ + kTiny + " --no-curve --actions lead");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const followahead::QNetWeights w = followahead::io::readWeightsFile(out_);
  ASSERT_EQ(w.action_turns.size(), 7u);
  EXPECT_EQ(w.action_steps, (std::vector<double>{0.3, 0.3, 0.3, 0.15, 0.0, 0.0, 0.0}));
  EXPECT_EQ(w.layers.back().bias.size(), 7);
}

TEST_F(FaTrainCli, NoCurveAndHelp) {
  const CliRun r = run("--out " + out_ + kTiny + " --no-curve --hidden 16");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(fileCount(), 1);
  const followahead::QNetWeights w = followahead::io::readWeightsFile(out_);
  EXPECT_EQ(w.layers.size(), 2u);
  EXPECT_EQ(w.metadata.at("value_scale"), "1");
  ASSERT_EQ(run("--out " + out_ + kTiny + " --no-curve --values mean").exit_code, 0);
  EXPECT_EQ(followahead::io::readWeightsFile(out_).metadata.at("value_scale"), "0.01");
  const CliRun help = run("--help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.output.find("--samples"), std::string::npos);
}

}  // namespace
