// The committed models/qnet-default.json: loads in the planner's QNet, carries its metadata, and its greedy
// policy beats the random policy clearly in free space.
#include <filesystem>

#include <gtest/gtest.h>

#include "followahead/config.hpp"
#include "followahead/io/weights_io.hpp"
#include "followahead/qnet.hpp"
#include "followahead/train/evaluate.hpp"
#include "followahead/train/run.hpp"

namespace followahead::train {
namespace {

const std::filesystem::path kBundled = std::filesystem::path(FA_SOURCE_DIR) / "models" / "qnet-default.json";

TEST(BundledWeights, LoadAndMatchThePlannerSettings) {
  const QNetWeights w = io::readWeightsFile(kBundled);
  const QNet net(w);
  EXPECT_EQ(w.observation, ObservationKind::RobotFramePoseSinCos);
  EXPECT_EQ(net.inputSize(), 4);
  EXPECT_EQ(w.action_turns, SearchConfig{}.action_turns);
  EXPECT_DOUBLE_EQ(w.step_length, SearchConfig{}.step_length);
  EXPECT_DOUBLE_EQ(w.time_step, SearchConfig{}.time_step);
  EXPECT_EQ(net.parameterCount(), 4u * 64 + 64 + 64 * 64 + 64 + 64 * 3 + 3);
  EXPECT_EQ(w.metadata.at("weights_sha256"), weightsSha256(w));
  EXPECT_EQ(w.metadata.at("samples"), "10000000");
  EXPECT_LT(std::filesystem::file_size(kBundled), 400'000u);
}

// models/qnet-lead.json, Lead's leaf value (fa-train --actions lead): the paper's three moves, a half step, a
// wait and turns on the spot.
TEST(BundledLeadWeights, LoadWithTheLeadActionSetAndTheirProvenance) {
  const QNetWeights w = io::readWeightsFile(FA_SOURCE_DIR "/models/qnet-lead.json");
  ASSERT_EQ(w.action_turns.size(), 7u);
  ASSERT_EQ(w.action_steps.size(), 7u);
  EXPECT_DOUBLE_EQ(w.action_steps[3], 0.5 * w.step_length);
  EXPECT_DOUBLE_EQ(w.action_steps[4], 0.0);
  EXPECT_EQ(w.metadata.at("weights_sha256"), weightsSha256(w));
  EXPECT_EQ(w.metadata.at("samples"), "10000000");
  EXPECT_NE(w.metadata.at("command_line").find("--actions lead"), std::string::npos);
}

TEST(BundledLeadWeights, BeatRandomOnTheStraightAndSWalks) {
  // Measured when the file was made: straight 60.00 vs random -51.56, S 2.76 vs -51.24; on the circle the
  // greedy policy of this net is no better than random (-40.58 vs -41.04): it is a leaf value, not a policy.
  const QNetWeights w = io::readWeightsFile(FA_SOURCE_DIR "/models/qnet-lead.json");
  const QNet net(w);
  EvalConfig c;
  c.action_turns = w.action_turns;
  c.action_steps = w.action_steps;
  const EvalResult r = evaluate(net, c);
  EXPECT_GT(r.drl[0].reward_sum, r.random[0].reward_sum + 20.0) << formatEval(r);
  EXPECT_GT(r.drl[2].reward_sum, r.random[2].reward_sum + 20.0) << formatEval(r);
  EXPECT_NEAR(std::stod(w.metadata.at("eval_s_drl_return")), r.drl[2].reward_sum, 1e-3);
}

TEST(BundledWeights, BeatRandomClearly) {
  // Measured when the file was made (EvalConfig defaults: 60 steps, the robot 1.5 m ahead, random = mean of
  // 32 seeded runs), sums of eq. 1:
  //   straight  drl  60.0  random -47.2  (margin +107.2)
  //   circle    drl -20.3  random -43.3  (margin  +23.0)
  //   s         drl  22.2  random -51.3  (margin  +73.5)
  // The evaluation is deterministic, so these bounds only fail when the file or the simulation changes.
  const QNet net(io::readWeightsFile(kBundled));
  const EvalResult r = evaluate(net, EvalConfig{});
  for (std::size_t w = 0; w < kEvalWalks.size(); ++w)
    EXPECT_GT(r.drl[w].reward_sum, r.random[w].reward_sum + 20.0) << toString(kEvalWalks[w]) << "\n"
                                                                  << formatEval(r);
  // The figures stored in the metadata are the ones this evaluation reproduces.
  const QNetWeights w = io::readWeightsFile(kBundled);
  EXPECT_NEAR(std::stod(w.metadata.at("eval_circle_drl_return")), r.drl[1].reward_sum, 1e-3);
  EXPECT_NEAR(std::stod(w.metadata.at("eval_circle_random_return")), r.random[1].reward_sum, 1e-3);
}

}  // namespace
}  // namespace followahead::train
