#include "followahead/sim/synthetic_maps.hpp"

#include <cmath>

#include "followahead/io/map_io.hpp"

namespace followahead::sim {

std::vector<SyntheticMap> suiteMaps() {
  std::vector<SyntheticMap> maps;
  // A 14 x 14 m room centred on the origin: the arena of the walks with and without obstacles.
  SyntheticMap room;
  room.origin_x = -7.0, room.origin_y = -7.0, room.width = 14.0, room.height = 14.0;

  SyntheticMap empty = room;
  empty.name = "room_empty";
  empty.description = "14 x 14 m walled room, no obstacle";
  maps.push_back(empty);

  // Table I circle: the person walks a 1 m circle around (0, 0); two boxes stand where a robot 1-2 m ahead
  // goes.
  SyntheticMap circle = room;
  circle.name = "room_circle_obstacles";
  circle.description = "room with two boxes just outside a 1 m circle around the origin";
  circle.boxes = {{0.0, 2.3, 1.2, 0.5}, {-2.3, -0.4, 0.5, 1.2}};
  maps.push_back(circle);

  // Table I S walk (see table1_s_obstacles.yaml): boxes beside both bends.
  SyntheticMap s = room;
  s.name = "room_s_obstacles";
  s.description = "room with a box outside each bend of the S walk";
  s.boxes = {{0.7, 0.9, 0.5, 1.2}, {-3.8, 3.1, 0.5, 1.2}};
  maps.push_back(s);

  // Fig. 5: straight walk along y = 0 with a box just right of the path.
  SyntheticMap straight = room;
  straight.name = "room_straight_obstacle";
  straight.description = "room with a 0.8 m box right of the straight walk (top edge 0.35 m below the path)";
  straight.boxes = {{1.5, -0.75, 0.8, 0.8}};
  maps.push_back(straight);

  // Fig. 6: U walk around a box inside the U.
  SyntheticMap u = room;
  u.name = "room_u_obstacle";
  u.description = "room with a 1.6 x 0.6 m box inside the U walk";
  u.boxes = {{0.4, 0.0, 1.6, 0.6}};
  maps.push_back(u);

  // Fig. 7: S walk with a box in the second bend.
  SyntheticMap s2 = room;
  s2.name = "room_s_obstacle";
  s2.description = "room with a box outside the second bend of the S walk";
  s2.boxes = {{-3.8, 3.1, 0.5, 1.2}};
  maps.push_back(s2);

  // Fig. 8: an L-shaped corridor 2.4 m wide: east along y = 0, then south along x = 0.
  SyntheticMap l;
  l.name = "l_corridor";
  l.description =
      "L-shaped corridor, 2.4 m wide: x in [-7, 1.2] at |y| <= 1.2, then |x| <= 1.2 down to y = -8";
  l.origin_x = -8.0, l.origin_y = -9.0, l.width = 10.0, l.height = 11.0;
  l.base_occupied = true;
  l.wall = 0.0;
  l.boxes = {{-2.9, 0.0, 8.2, 2.4, false}, {0.0, -3.4, 2.4, 9.2, false}};
  maps.push_back(l);
  return maps;
}

OccupancyGrid rasterize(const SyntheticMap& m) {
  GridInfo info;
  info.resolution = m.resolution;
  info.width = static_cast<int>(std::lround(m.width / m.resolution));
  info.height = static_cast<int>(std::lround(m.height / m.resolution));
  info.origin = Pose2D{m.origin_x, m.origin_y, 0.0};
  std::vector<CellState> cells(static_cast<std::size_t>(info.width) * info.height,
                               m.base_occupied ? CellState::Occupied : CellState::Free);
  auto at = [&](int cx, int cy) -> CellState& {
    return cells[static_cast<std::size_t>(cy) * info.width + cx];
  };
  for (int cy = 0; cy < info.height; ++cy) {
    for (int cx = 0; cx < info.width; ++cx) {
      const double x = m.origin_x + (cx + 0.5) * m.resolution, y = m.origin_y + (cy + 0.5) * m.resolution;
      if (m.wall > 0 && (x - m.origin_x < m.wall || y - m.origin_y < m.wall ||
                         m.origin_x + m.width - x < m.wall || m.origin_y + m.height - y < m.wall))
        at(cx, cy) = CellState::Occupied;
      for (const MapBox& b : m.boxes)
        if (std::abs(x - b.cx) <= b.w / 2 && std::abs(y - b.cy) <= b.h / 2)
          at(cx, cy) = b.occupied ? CellState::Occupied : CellState::Free;
    }
  }
  return OccupancyGrid(info, std::move(cells));
}

std::vector<std::filesystem::path> writeSuiteMaps(const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  std::vector<std::filesystem::path> out;
  for (const SyntheticMap& m : suiteMaps()) {
    const auto yaml = dir / (m.name + ".yaml");
    io::saveMapServerMap(rasterize(m), yaml);
    out.push_back(yaml);
  }
  return out;
}

}  // namespace followahead::sim
