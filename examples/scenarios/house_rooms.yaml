# A walk on a real map: the AWS small house (examples/maps/aws_small_house), from the west room through the
# middle of the house to the north-east, 0.5 m/s with slower corners.
description: "AWS small house: west room -> hall -> north-east, polyline at 0.5 m/s, 0.3 m/s around corners"
map: ../maps/aws_small_house.yaml
person:
  path:
    waypoints: [[-7.0, -0.5], [-1.5, -0.5], [-1.5, 2.5], [2.8, 2.5]]
    speeds: [0.5, 0.3, 0.5]
robot:
  drive: direct               # the paper's robot (the reproduction of its Section IV)
  start_relative: {ahead: 1.5}
observation: ideal            # the paper's simulation: exact, complete observations with heading
