# fa_bridge's private parameters (roslaunch loads this file into the node's namespace: ~period, ...).
# Every parameter is also a command-line flag of fa-bridge (--period, ...); a flag, or its environment variable
# (FA_SERVER, FA_BRIDGE_MAP, ...), wins over the parameter. Units: m, s, rad unless the name says deg (REP-103).

# The service
server: http://127.0.0.1:8080    # fa-server's base URL
write_token_file: ""             # file with the bearer token for map uploads, once fa-server asks for one
call_deadline: 0.4               # s per plan call, retries included; later = "holding: service too slow"
connect_timeout: 0.5             # s per connection attempt
attempts: 3                      # HTTP attempts per call (connection errors and 503 are retried)

# Frames (REP-105)
map_frame: map                   # goals, and every pose sent to the service, are in this frame
base_frame: base_link            # the robot pose is the tf transform map_frame -> base_frame ...
robot_pose: tf                   # ... (tf), or odometry already in map_frame on the odom topic (odom)
robot_pose_timeout: 0.5          # s; a robot pose (its tf stamp) older than this: hold
transform_wait: 0.2              # s a person pose waits for the transform at its stamp, then it is refused

# The loop and its safety rules
period: 0.5                      # s between plan requests (the paper's receding horizon)
history: 3.0                     # s of person poses sent
person_timeout: 1.0              # s; older person poses are refused
occlusion_after: 0.5             # s unseen = occluded: plan on the last prediction ...
occlusion_tolerance: 1.5         # s ... for this long, then seek ...
seek_time: 8.0                   # s planning from the last history at the robot's time, then "holding: person lost"
reacquire_near: 0.0              # m; while unseen, a goal this close to the robot becomes where the person was last seen (0: off)
people_max_age: 0.5              # s; other people seen this recently go with each plan, to be planned round (0: none)
lock_release: 5.0                # s lost before the lock on a person is released (not a picked target)
start_distance: 2.2              # m; start following once the person is this close
goal_min_move: 0.15              # m; a new goal is sent only if it moved more than this ...
goal_min_turn_deg: 11.459        # deg; ... or turned more than this
association_gate: 1.0            # m; a PoseArray person farther than this from every track starts a new track
track_id: ""                     # follow only this track id (NDJSON/UDP ids; PoseArray tracks are p1, p2, ...)
person_heading: true             # send the person's heading (an all-zero quaternion = none)

# The robot's map
upload_map: true                 # upload the map topic's map and plan only on it
map_id: ""                       # the service's map id ("" = the node's name, e.g. robot1.fa_bridge)
map_upload_timeout: 5.0          # s per upload call
map_retry_max: 10.0              # s; longest wait between upload retries (backoff from 0.5 s)

# The search (unset = the service's defaults)
robot_radius: 0.3                # m; the footprint radius
safety_margin: 0.0               # m added to the radius for planned moves (like a costmap's inflation)
tree: full                       # full | path | none: what the service returns (full for rviz)
# method: lead                   # lead | mcts_drl (the paper's) | mcts | drl
# max_speed: 0.65                # m/s; lead: the robot's top speed (its navigation stack's limit)
# acceleration: 1.0              # m/s^2; lead: its speed-up and braking
# expansions: 300
# predictor: cv                  # cv | linear | ctrv (the service's default: cv for lead)
# seed: 0

# Topics: relative names resolve in the node's namespace, "~" names in its own; "" turns one off.
odom_topic: odom                             # nav_msgs/Odometry in (robot_pose: odom only)
person_topic: person_pose                    # geometry_msgs/PoseStamped in: one person
people_topic: people                         # geometry_msgs/PoseArray in: several people
map_topic: map                               # nav_msgs/OccupancyGrid in (latched)
goal_topic: move_base_simple/goal            # geometry_msgs/PoseStamped out
cancel_topic: move_base/cancel               # actionlib_msgs/GoalID out on every hold
tree_topic: "~tree"                          # visualization_msgs/MarkerArray out: the search tree
people_markers_topic: "~people"              # visualization_msgs/MarkerArray out: who is followed
state_topic: "~state"                        # std_msgs/String out, latched
select_target_topic: "~select_target"        # std_msgs/String in: follow this track ("" = the nearest)
select_target_point_topic: "~select_target_point"  # geometry_msgs/PointStamped in: the person nearest to it
marker_lifetime: 1.5                         # s; markers not renewed vanish (a hold clears the tree)
