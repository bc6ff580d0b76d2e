#include "followahead/io/weights_io.hpp"

#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include <gtest/gtest.h>

namespace followahead::io {
namespace {

QNetWeights randomWeights(std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> n(0.0f, 1.0f);
  QNetWeights w;
  w.observation = ObservationKind::RobotFramePoseSinCos;
  w.input_mean = Eigen::Vector4f(0.1f, -0.2f, 0.3f, 0.0f);
  w.input_scale = Eigen::Vector4f(0.7f, 1.3f, 1.0f / 3.0f, 2.0f);
  w.action_turns = {-std::numbers::pi / 4, 0.0, std::numbers::pi / 4};
  const int sizes[] = {4, 16, 16, 3};
  const Activation acts[] = {Activation::Tanh, Activation::Relu, Activation::Identity};
  for (int l = 0; l < 3; ++l) {
    DenseLayer d;
    d.weight.resize(sizes[l + 1], sizes[l]);
    for (Eigen::Index i = 0; i < d.weight.size(); ++i) {
      d.weight.data()[i] = n(rng) / 3.0f;
    }
    d.bias.resize(sizes[l + 1]);
    for (Eigen::Index i = 0; i < d.bias.size(); ++i) {
      d.bias(i) = n(rng) * 1e-3f;
    }
    d.activation = acts[l];
    w.layers.push_back(d);
  }
  w.metadata = {{"trainer", "test"}, {"episodes", "12"}};
  return w;
}

void expectSame(const QNetWeights& a, const QNetWeights& b) {
  EXPECT_EQ(a.observation, b.observation);
  EXPECT_EQ(a.input_mean, b.input_mean);
  EXPECT_EQ(a.input_scale, b.input_scale);
  EXPECT_EQ(a.action_turns, b.action_turns);
  EXPECT_EQ(a.step_length, b.step_length);
  EXPECT_EQ(a.time_step, b.time_step);
  EXPECT_EQ(a.metadata, b.metadata);
  ASSERT_EQ(a.layers.size(), b.layers.size());
  for (std::size_t l = 0; l < a.layers.size(); ++l) {
    EXPECT_EQ(a.layers[l].weight, b.layers[l].weight);  // bit for bit
    EXPECT_EQ(a.layers[l].bias, b.layers[l].bias);
    EXPECT_EQ(a.layers[l].activation, b.layers[l].activation);
  }
}

TEST(WeightsJson, RoundTripGivesIdenticalQValues) {
  const QNetWeights w = randomWeights(42);
  const QNetWeights back = parseWeightsJson(weightsToJson(w));
  expectSame(w, back);
  const QNet a(w), b(back);
  QNet::Workspace ws;
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int i = 0; i < 100; ++i) {
    const Pose2D robot{u(rng), u(rng), u(rng)}, person{u(rng), u(rng), u(rng)};
    float qa[3], qb[3];
    a.evaluateOne(robot, person, qa, ws);
    b.evaluateOne(robot, person, qb, ws);
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(qa[k], qb[k]);
    }
  }
  EXPECT_EQ(weightsToJson(back), weightsToJson(w));
}

TEST(WeightsJson, EveryFiniteFloatReadsBackBitForBit) {
  // Shapes are not parsing's concern, so one long vector carries random bit patterns (denormals included).
  std::mt19937 rng(99);
  QNetWeights w = randomWeights(1);
  w.input_mean.resize(100000);
  for (Eigen::Index i = 0; i < w.input_mean.size(); ++i) {
    float f;
    do {
      const std::uint32_t bits = rng();
      std::memcpy(&f, &bits, sizeof f);
    } while (!std::isfinite(f));
    w.input_mean(i) = f;
  }
  const QNetWeights back = parseWeightsJson(weightsToJson(w));
  ASSERT_EQ(back.input_mean.size(), w.input_mean.size());
  EXPECT_EQ(std::memcmp(back.input_mean.data(), w.input_mean.data(), sizeof(float) * 100000), 0);
}

TEST(WeightsJson, FileRoundTripIsAtomic) {
  const std::filesystem::path dir = std::filesystem::path(FA_BINARY_DIR) / "weights_io_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const QNetWeights w = randomWeights(7);
  writeWeightsFile(w, dir / "net.json");
  writeWeightsFile(w, dir / "net.json");  // overwriting works
  expectSame(w, readWeightsFile(dir / "net.json"));
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) {
    ++files;
  }
  EXPECT_EQ(files, 1u);  // no temporary left behind
  EXPECT_THROW(readWeightsFile(dir / "missing.json"), WeightsError);
  EXPECT_THROW(writeWeightsFile(w, dir / "no_such_dir" / "net.json"), WeightsError);
}

std::string parseError(const std::string& text) {
  try {
    parseWeightsJson(text);
  } catch (const WeightsError& e) {
    return e.what();
  }
  return "";
}

// A valid document with `from` replaced by `to` (first occurrence).
std::string edited(const std::string& from, const std::string& to) {
  std::string text = R"({"version": 1, "observation": "robot_frame_pose", "input_mean": [0, 0, 0],
    "input_scale": [1, 1, 1], "action_turns": [-0.785, 0, 0.785], "step_length": 0.3, "time_step": 0.5,
    "layers": [{"weight": [[1, 0, 0], [0, 1, 0]], "bias": [0, 0], "activation": "tanh"},
               {"weight": [[1, 0], [0, 1], [1, 1]], "bias": [0, 0, 0], "activation": "identity"}],
    "metadata": {"source": "hand"}})";
  if (!from.empty()) {
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  }
  return text;
}

TEST(WeightsJson, ErrorsCarryAJsonPointer) {
  EXPECT_EQ(parseError(edited("", "")), "");
  EXPECT_NO_THROW(QNet(parseWeightsJson(edited("", ""))));
  EXPECT_NE(parseError(edited("[[1, 0], [0, 1], [1, 1]]", "[[1, 0], [0, 1, 2], [1, 1]]"))
                .find("/layers/1/weight/1: has 3 numbers"),
            std::string::npos);
  EXPECT_NE(parseError(edited("\"bias\": [0, 0, 0]", "\"bias\": [0, \"x\", 0]")).find("/layers/1/bias/1:"),
            std::string::npos);
  EXPECT_NE(
      parseError(edited("[[1, 0, 0], [0, 1, 0]]", "[[1, 0, 0], [0, 1e999, 0]]")).find("number overflow"),
      std::string::npos);
  EXPECT_NE(parseError(edited("[[1, 0, 0], [0, 1, 0]]", "[[1, 0, 0], [0, 1e300, 0]]"))
                .find("/layers/0/weight/1/1: outside the range of a 32-bit float"),
            std::string::npos);
  EXPECT_NE(parseError(edited("\"tanh\"", "\"sigmoid\"")).find("/layers/0/activation:"), std::string::npos);
  EXPECT_NE(parseError(edited(", \"activation\": \"identity\"", "")).find("/layers/1/activation: missing"),
            std::string::npos);
  EXPECT_NE(parseError(edited("\"time_step\"", "\"timestep\"")).find("/timestep: unknown field"),
            std::string::npos);
  EXPECT_NE(parseError(edited("\"hand\"", "3")).find("/metadata/source:"), std::string::npos);
  EXPECT_NE(parseError(edited("\"version\": 1", "\"version\": 2")).find("/version"), std::string::npos);
  EXPECT_NE(parseError(edited("robot_frame_pose\"", "polar\"")).find("/observation"), std::string::npos);
  EXPECT_NE(parseError(edited("\"layers\": [{", "\"layers\": [7, {")).find("/layers/0: expected an object"),
            std::string::npos);
  EXPECT_NE(parseError("{\"version\": 1,").find("not valid JSON"), std::string::npos);
  EXPECT_NE(parseError("[]").find("expected an object"), std::string::npos);
  // Shapes are QNet's job, and it names the layer.
  const QNetWeights bad = parseWeightsJson(edited("\"bias\": [0, 0, 0]", "\"bias\": [0, 0]"));
  try {
    QNet net(bad);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("layer 1: bias"), std::string::npos) << e.what();
  }
}

TEST(WeightsJson, ActionStepsRoundTripAndAreChecked) {
  const std::string base = edited("", "");
  const std::size_t at = base.find("\"step_length\"");
  ASSERT_NE(at, std::string::npos);
  std::string with = base;
  with.insert(at, "\"action_steps\": [0.3, 0.15, 0],\n  ");
  const QNetWeights w = parseWeightsJson(with);
  EXPECT_EQ(w.action_steps, (std::vector<double>{0.3, 0.15, 0.0}));
  EXPECT_EQ(parseWeightsJson(weightsToJson(w)).action_steps, w.action_steps);
  EXPECT_TRUE(parseWeightsJson(base).action_steps.empty());  // optional
  std::string two = base;
  two.insert(at, "\"action_steps\": [0.3, 0.15],\n  ");
  EXPECT_NE(parseError(two).find("/action_steps: has 2 entries"), std::string::npos) << parseError(two);
  std::string negative = base;
  negative.insert(at, "\"action_steps\": [0.3, -0.1, 0],\n  ");
  EXPECT_NE(parseError(negative).find("/action_steps/1: must be >= 0"), std::string::npos)
      << parseError(negative);
}

TEST(Sha256, KnownVectors) {
  EXPECT_EQ(sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256Hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  // Padding edges (reference values from Python's hashlib).
  EXPECT_EQ(sha256Hex(std::string(55, 'a')),
            "9f4390f8d30c2dd92ec9f095b65e2b9ae9b0a925a5258e241c9f1e910f734318");
  EXPECT_EQ(sha256Hex(std::string(56, 'a')),
            "b35439a4ac6f0948b6d6f9e3c6af0f5f590ce20f1bde7090ef7970686ec6738a");
  EXPECT_EQ(sha256Hex(std::string(63, 'a')),
            "7d3e74a05d7db15bce4ad9ec0658ea98e3f06eeecf16b4c6fff2da457ddc2f34");
  EXPECT_EQ(sha256Hex(std::string(64, 'a')),
            "ffe054fe7ae0cb6dc65c3af9b61d5209f439851db43d0ba5997337df154668eb");
  EXPECT_EQ(sha256Hex(std::string(119, 'a')),
            "31eba51c313a5c08226adf18d4a359cfdfd8d2e816b13f4af952f7ea6584dcfb");
}

}  // namespace
}  // namespace followahead::io
