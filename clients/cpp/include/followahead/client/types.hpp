#pragma once

#include "followahead/api/types.hpp"

// The client speaks the API's own types (followahead/api/types.hpp, shared with fa-server and its codec);
// these names keep robot code written against the client library's namespace working.
namespace followahead::client {

using api::HumanSample;
using api::MapInfo;
using api::MapRef;
using api::NodeStatus;
using api::OccupancyGridMap;
using api::Person;
using api::PlanAnswer;
using api::PlanOptions;
using api::PlanRequest;
using api::PlanStats;
using api::Pose;
using api::TimedPose;
using api::TreeNode;

}  // namespace followahead::client
