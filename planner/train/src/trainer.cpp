#include "followahead/train/trainer.hpp"

#include <cmath>
#include <stdexcept>

#include "followahead/train/rng.hpp"

namespace followahead::train {

void TrainConfig::validate() const {
  auto fail = [](const char* what) { throw std::invalid_argument(std::string("TrainConfig.") + what); };
  if (hidden.empty()) fail("hidden must list at least one layer");
  for (int h : hidden)
    if (h < 1 || h > 4096) fail("hidden layer widths must be in 1..4096");
  if (iterations < 1) fail("iterations must be at least 1");
  if (batch < 1) fail("batch must be at least 1");
  if (!(learning_rate > 0.0) || !std::isfinite(learning_rate)) fail("learning_rate must be positive");
  if (target_period < 1) fail("target_period must be at least 1");
  if (!(gamma > 0.0 && gamma <= 1.0)) fail("gamma must be in (0, 1]");
  if (!(huber_delta > 0.0)) fail("huber_delta must be positive");
  if (!(value_scale > 0.0) || !std::isfinite(value_scale)) fail("value_scale must be positive");
  if (curve_period < 1) fail("curve_period must be at least 1");
  if (eval_points < 0) fail("eval_points must not be negative");
}

void doubleDqnTargets(const Mlp& online, const Mlp& target, const Batch& batch, double gamma,
                      Eigen::VectorXf& targets, ForwardCache& scratch_a, ForwardCache& scratch_b,
                      double value_scale) {
  const Eigen::MatrixXf& q_online = online.forward(batch.obs_end, scratch_a);
  const Eigen::MatrixXf& q_target = target.forward(batch.obs_end, scratch_b);
  const Eigen::Index n = batch.obs_end.cols();
  targets.resize(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    Eigen::Index best = 0;
    q_online.col(j).maxCoeff(&best);  // online net chooses, target net values: Double DQN
    const double discount = std::pow(gamma, batch.steps[static_cast<std::size_t>(j)]);
    targets(j) = static_cast<float>(value_scale * batch.ret(j) + discount * q_target(best, j));
  }
}

QNetWeights toQNetWeights(const Mlp& mlp, const DatasetConfig& dc, const Eigen::VectorXf& input_mean,
                          const Eigen::VectorXf& input_scale) {
  QNetWeights w;
  w.observation = dc.observation;
  w.input_mean = input_mean;
  w.input_scale = input_scale;
  w.action_turns = dc.action_turns;
  w.step_length = dc.step_length;
  w.action_steps = dc.action_steps;
  w.time_step = dc.time_step;
  w.layers = mlp.layers();
  return w;
}

TrainResult trainQNet(const Dataset& data, const DatasetConfig& dc, const TrainConfig& c,
                      const EvalConfig& ec, const TrainProgressFn& progress) {
  c.validate();
  ec.validate();
  if (data.size() == 0) throw std::invalid_argument("trainQNet: empty dataset");
  if (std::abs(c.gamma - dc.gamma) > 1e-12)
    throw std::invalid_argument("trainQNet: gamma differs from the dataset's");
  const int inputs = static_cast<int>(data.obs.rows());
  const int actions = static_cast<int>(dc.action_turns.size());

  Eigen::VectorXf mean, scale;
  observationStatistics(data, mean, scale);

  Mlp online = Mlp::glorot(inputs, c.hidden, actions, c.hidden_activation, deriveSeed(c.seed, 1));
  Mlp target = online;
  Adam adam(online, AdamConfig{c.learning_rate});
  Rng rng(deriveSeed(c.seed, 2));

  Batch batch;
  batch.obs.resize(inputs, c.batch);
  batch.obs_end.resize(inputs, c.batch);
  batch.ret.resize(c.batch);
  batch.action.resize(static_cast<std::size_t>(c.batch));
  batch.steps.resize(static_cast<std::size_t>(c.batch));
  ForwardCache cache, scratch_a, scratch_b;
  MlpGradients grads;
  Eigen::VectorXf targets;
  Eigen::MatrixXf d_q;

  const std::int64_t eval_every =
      c.eval_points > 0 ? std::max<std::int64_t>(c.curve_period, c.iterations / c.eval_points) : 0;
  auto circleReturn = [&](const Mlp& mlp) {
    const QNet net(toQNetWeights(mlp, dc, mean, scale));
    const Policy policy = greedyPolicy(net);
    return runWalk(EvalWalk::Circle, policy, ec).reward_sum;
  };

  TrainResult result;
  double period_loss = 0.0;
  std::int64_t period_count = 0;
  const auto n = static_cast<std::uint32_t>(std::min<std::size_t>(data.size(), 0xFFFFFFFFu));
  for (std::int64_t it = 1; it <= c.iterations; ++it) {
    for (int j = 0; j < c.batch; ++j) {
      const Eigen::Index i = rng.below(n);
      batch.obs.col(j) = (data.obs.col(i) - mean).cwiseProduct(scale);
      batch.obs_end.col(j) = (data.obs_end.col(i) - mean).cwiseProduct(scale);
      batch.ret(j) = data.ret(i);
      batch.action[static_cast<std::size_t>(j)] = data.action[static_cast<std::size_t>(i)];
      batch.steps[static_cast<std::size_t>(j)] = data.steps[static_cast<std::size_t>(i)];
    }
    doubleDqnTargets(online, target, batch, c.gamma, targets, scratch_a, scratch_b, c.value_scale);
    const Eigen::MatrixXf& q = online.forward(batch.obs, cache);
    const double loss = huberLoss(q, batch.action, targets, d_q, c.huber_delta);
    if (!std::isfinite(loss)) throw std::runtime_error("trainQNet: the loss diverged (try a smaller --lr)");
    online.backward(cache, d_q, grads);
    adam.step(online, grads);
    if (it % c.target_period == 0) target = online;

    period_loss += loss;
    ++period_count;
    if (it % c.curve_period == 0 || it == c.iterations) {
      CurvePoint p;
      p.iteration = it;
      p.loss = period_loss / static_cast<double>(period_count);
      if (eval_every > 0 && (it % eval_every == 0 || it == c.iterations))
        p.eval_return = circleReturn(online);
      result.curve.push_back(p);
      period_loss = 0.0;
      period_count = 0;
      if (progress) progress(it, c.iterations, p.loss);
    }
  }
  result.final_loss = result.curve.back().loss;
  result.weights = toQNetWeights(online, dc, mean, scale);
  result.eval = evaluate(QNet(result.weights), ec);
  return result;
}

}  // namespace followahead::train
