#pragma once

#include <memory>
#include <random>
#include <vector>

#include "followahead/config.hpp"
#include "followahead/map_prediction.hpp"
#include "followahead/plan.hpp"
#include "followahead/qnet.hpp"
#include "followahead/world.hpp"

namespace followahead {

namespace detail {
struct LeadScratch;
}

/// The follow-ahead planner (Alg. 1 of the paper and its baselines). A Planner holds scratch buffers, so one
/// instance serves one thread at a time; many Planners may share one QNet and one World.
class Planner {
 public:
  /// `qnet` may be null; then only SearchMethod::Mcts can plan (the others answer InvalidRequest).
  /// `lead_qnet` is Lead's leaf value (a net trained for a robot that can slow down and wait, `fa-train
  /// --actions lead`); without it Lead's LeafValue::Net uses `qnet`.
  explicit Planner(std::shared_ptr<const QNet> qnet, std::shared_ptr<const QNet> lead_qnet = nullptr);
  ~Planner();
  Planner(Planner&&) noexcept;
  Planner& operator=(Planner&&) noexcept;

  /// Plans into `out`, reusing its storage. Returns out.status. Throws std::invalid_argument only when
  /// `config` fails validate() (a configuration error); bad request data gives PlanStatus::InvalidRequest.
  PlanStatus plan(const PlanRequest& request, const World& world, const SearchConfig& config,
                  const StopCondition& stop, PlanResult& out);

  PlanResult plan(const PlanRequest& request, const World& world, const SearchConfig& config,
                  const StopCondition& stop);

  const std::shared_ptr<const QNet>& qnet() const { return qnet_; }

 private:
  std::shared_ptr<const QNet> qnet_;
  std::shared_ptr<const QNet> lead_qnet_;
  QNet::Workspace ws_;
  std::vector<TimedPose> person_;              ///< the person's prediction, longer than the tree for Lead
  std::vector<Hypothesis> hypotheses_;         ///< Lead: the ways the person may go
  std::vector<PersonDisc> people_;             ///< the request's people that can matter, as discs in the map
  std::vector<PersonDisc> bodies_;             ///< Lead: those people, moved along their velocity instead
  LocalField person_field_;                    ///< Lead: their scratch space
  std::unique_ptr<detail::LeadScratch> lead_;  ///< Lead's buffers, made on its first plan
  std::vector<std::int32_t> frontier_;
  std::vector<float> frontier_key_;
  std::vector<std::int32_t> scratch_;
};

}  // namespace followahead
