#include "followahead/occupancy_grid.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>

namespace followahead {
namespace {

// Largest grid we accept: 2^30 cells (a 32768 x 32768 map) keeps every index in int and the clearance map
// under 4 GiB.
constexpr long long kMaxCells = 1LL << 30;

// Clamps a continuous cell coordinate to an int that is still recognisably outside the grid.
int toCellIndex(double u) {
  if (!(u == u)) {
    return INT_MIN / 2;  // NaN: outside
  }
  const double f = std::floor(u);
  if (f < static_cast<double>(INT_MIN / 2)) {
    return INT_MIN / 2;
  }
  if (f > static_cast<double>(INT_MAX / 2)) {
    return INT_MAX / 2;
  }
  return static_cast<int>(f);
}

}  // namespace

OccupancyGrid::OccupancyGrid(GridInfo info, std::vector<CellState> cells, GridOptions options)
    : info_(info), options_(options), cells_(std::move(cells)) {
  if (!(std::isfinite(info_.resolution) && info_.resolution > 0.0)) {
    throw std::invalid_argument("OccupancyGrid: resolution must be a positive finite number, got " +
                                std::to_string(info_.resolution));
  }
  if (info_.width <= 0 || info_.height <= 0 ||
      static_cast<long long>(info_.width) * static_cast<long long>(info_.height) > kMaxCells) {
    throw std::invalid_argument(
        "OccupancyGrid: width and height must be positive and width*height <= 2^30, got " +
        std::to_string(info_.width) + " x " + std::to_string(info_.height));
  }
  if (!(std::isfinite(info_.origin.x) && std::isfinite(info_.origin.y) &&
        std::isfinite(info_.origin.theta))) {
    throw std::invalid_argument("OccupancyGrid: origin must be finite");
  }
  const std::size_t n = static_cast<std::size_t>(info_.width) * static_cast<std::size_t>(info_.height);
  if (cells_.size() != n) {
    throw std::invalid_argument("OccupancyGrid: " + std::to_string(cells_.size()) + " cells given for a " +
                                std::to_string(info_.width) + " x " + std::to_string(info_.height) + " grid");
  }
  for (CellState s : cells_) {
    if (s != CellState::Free && s != CellState::Occupied && s != CellState::Unknown) {
      throw std::invalid_argument("OccupancyGrid: a cell holds an invalid CellState value");
    }
  }
  cos_origin_ = std::cos(info_.origin.theta);
  sin_origin_ = std::sin(info_.origin.theta);

  // Blocking cells are 0, everything else 255, inside a one-cell blocking frame so that leaving the map
  // counts as hitting an obstacle. distanceTransform (exact Euclidean with DIST_MASK_PRECISE) then gives, for
  // each cell centre, the distance in cells to the nearest blocking cell centre.
  const int w = info_.width;
  const int h = info_.height;
  cv::Mat free_mask(h + 2, w + 2, CV_8U, cv::Scalar(0));
  for (int cy = 0; cy < h; ++cy) {
    auto* row = free_mask.ptr<std::uint8_t>(cy + 1);
    const CellState* src = cells_.data() + static_cast<std::size_t>(cy) * static_cast<std::size_t>(w);
    for (int cx = 0; cx < w; ++cx) {
      const bool blocking =
          src[cx] == CellState::Occupied || (src[cx] == CellState::Unknown && options_.unknown_is_obstacle);
      row[cx + 1] = blocking ? 0 : 255;
    }
  }
  cv::Mat centre_distance;
  cv::distanceTransform(free_mask, centre_distance, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);

  // Conservative clearance for any point of the cell. With d the centre-to-centre distance (cells) to the
  // nearest blocking cell, a query point lies within half a diagonal of its cell centre and the obstacle's
  // square extends half a diagonal around its own centre, so the true distance from any point of this cell to
  // any point of a blocking square is at least d - sqrt(2) cells (tight for diagonal neighbours). Cells whose
  // bound is <= 0 (blocking cells and their 8 neighbours) get clearance 0: never clear.
  clearance_.create(h, w, CV_32F);
  const float res = static_cast<float>(info_.resolution);
  const float margin = static_cast<float>(std::sqrt(2.0));
  for (int cy = 0; cy < h; ++cy) {
    const float* d = centre_distance.ptr<float>(cy + 1) + 1;
    float* out = clearance_.ptr<float>(cy);
    for (int cx = 0; cx < w; ++cx) {
      out[cx] = std::max(0.0f, d[cx] - margin) * res;
    }
  }
}

OccupancyGrid OccupancyGrid::fromOccupancyValues(GridInfo info, const std::vector<std::int8_t>& data,
                                                 double occupied_thresh, double free_thresh,
                                                 GridOptions options) {
  if (!(free_thresh >= 0.0 && free_thresh <= occupied_thresh && occupied_thresh <= 1.0)) {
    throw std::invalid_argument(
        "OccupancyGrid::fromOccupancyValues: need 0 <= free_thresh <= occupied_thresh <= 1");
  }
  std::vector<CellState> cells(data.size());
  const double occ = occupied_thresh * 100.0;
  const double fre = free_thresh * 100.0;
  for (std::size_t i = 0; i < data.size(); ++i) {
    const int v = data[i];
    if (v > 100) {
      throw std::invalid_argument("OccupancyGrid::fromOccupancyValues: value " + std::to_string(v) +
                                  " at index " + std::to_string(i) + " is not -1 or 0..100");
    }
    if (v < 0) {
      cells[i] = CellState::Unknown;  // -1 by the message definition; other negatives treated alike
    } else if (v > occ) {
      cells[i] = CellState::Occupied;
    } else if (v < fre) {
      cells[i] = CellState::Free;
    } else {
      cells[i] = CellState::Unknown;
    }
  }
  return OccupancyGrid(info, std::move(cells), options);
}

Eigen::Vector2i OccupancyGrid::worldToCell(double x, double y) const {
  const double dx = x - info_.origin.x;
  const double dy = y - info_.origin.y;
  const double lx = cos_origin_ * dx + sin_origin_ * dy;
  const double ly = -sin_origin_ * dx + cos_origin_ * dy;
  return {toCellIndex(lx / info_.resolution), toCellIndex(ly / info_.resolution)};
}

Eigen::Vector2d OccupancyGrid::cellCenter(int cx, int cy) const {
  const double lx = (cx + 0.5) * info_.resolution;
  const double ly = (cy + 0.5) * info_.resolution;
  return {info_.origin.x + cos_origin_ * lx - sin_origin_ * ly,
          info_.origin.y + sin_origin_ * lx + cos_origin_ * ly};
}

CellState OccupancyGrid::cell(int cx, int cy) const {
  if (!inside(cx, cy)) {
    return CellState::Unknown;
  }
  return cells_[static_cast<std::size_t>(cy) * static_cast<std::size_t>(info_.width) +
                static_cast<std::size_t>(cx)];
}

double OccupancyGrid::clearance(double x, double y) const {
  const Eigen::Vector2i c = worldToCell(x, y);
  if (!inside(c.x(), c.y())) {
    return 0.0;
  }
  return clearance_.at<float>(c.y(), c.x());
}

double OccupancyGrid::exactClearance(double x, double y, double limit) const {
  const double lower = clearance(x, y);
  const Eigen::Vector2i c = worldToCell(x, y);
  if (!inside(c.x(), c.y())) {
    return 0.0;
  }
  // The true distance lies in [lower, lower + clearanceError()]; beyond `limit` the caller does not care.
  const double reach = std::min(limit, lower + clearanceError());
  if (!(lower < limit) || !std::isfinite(reach)) {
    return lower;
  }
  // Grid-frame coordinates in cells; the blocking frame around the map counts like the map's own blocking
  // cells.
  const double dx = x - info_.origin.x, dy = y - info_.origin.y;
  const double u = (cos_origin_ * dx + sin_origin_ * dy) / info_.resolution;
  const double v = (-sin_origin_ * dx + cos_origin_ * dy) / info_.resolution;
  const double reach_cells = reach / info_.resolution;
  const int x0 = static_cast<int>(std::floor(u - reach_cells)) - 1,
            x1 = static_cast<int>(std::floor(u + reach_cells)) + 1;
  const int y0 = static_cast<int>(std::floor(v - reach_cells)) - 1,
            y1 = static_cast<int>(std::floor(v + reach_cells)) + 1;
  double best = reach_cells * reach_cells;
  bool found = false;
  for (int cy = y0; cy <= y1; ++cy) {
    for (int cx = x0; cx <= x1; ++cx) {
      bool blocking = !inside(cx, cy);
      if (!blocking) {
        const CellState s = cells_[static_cast<std::size_t>(cy) * static_cast<std::size_t>(info_.width) +
                                   static_cast<std::size_t>(cx)];
        blocking = s == CellState::Occupied || (s == CellState::Unknown && options_.unknown_is_obstacle);
      }
      if (!blocking) {
        continue;
      }
      // Distance from (u, v) to the square [cx, cx + 1] x [cy, cy + 1].
      const double ex = std::max({cx - u, 0.0, u - (cx + 1)});
      const double ey = std::max({cy - v, 0.0, v - (cy + 1)});
      const double d2 = ex * ex + ey * ey;
      if (d2 < best) {
        best = d2;
        found = true;
      }
    }
  }
  return found ? std::sqrt(best) * info_.resolution : std::max(reach, lower);
}

double OccupancyGrid::clearanceError() const { return 1.5 * std::sqrt(2.0) * info_.resolution; }

bool OccupancyGrid::lineOfSight(const Pose2D& robot, const Pose2D& person, const SightConfig& sight) const {
  // Work in continuous cell coordinates of the grid frame (u along the grid's x, v along its y, 1 = one
  // cell), so rotated origins need nothing special.
  const auto toGrid = [this](double x, double y) {
    const double dx = x - info_.origin.x;
    const double dy = y - info_.origin.y;
    return Eigen::Vector2d((cos_origin_ * dx + sin_origin_ * dy) / info_.resolution,
                           (-sin_origin_ * dx + cos_origin_ * dy) / info_.resolution);
  };
  const Eigen::Vector2d a = toGrid(robot.x, robot.y);
  const Eigen::Vector2d b = toGrid(person.x, person.y);
  const auto insideContinuous = [this](const Eigen::Vector2d& p) {
    return p.x() >= 0.0 && p.y() >= 0.0 && p.x() < info_.width && p.y() < info_.height;  // false for NaN
  };
  // The grid is convex, so with both ends inside, so is the whole segment.
  if (!insideContinuous(a) || !insideContinuous(b)) {
    return false;
  }
  const double person_radius_cells = std::max(0.0, sight.person_radius) / info_.resolution;
  const auto occludes = [&](int cx, int cy) {
    if (!inside(cx, cy)) {
      return false;
    }
    const CellState s = cell(cx, cy);
    if (!(s == CellState::Occupied || (s == CellState::Unknown && options_.unknown_occludes))) {
      return false;
    }
    // Cells of the person's own footprint (their centre within person_radius) are the person, not a wall.
    const double ddx = cx + 0.5 - b.x();
    const double ddy = cy + 0.5 - b.y();
    return ddx * ddx + ddy * ddy > person_radius_cells * person_radius_cells;
  };

  // Exact grid traversal (every cell the segment touches, 4-connected): at each step move to the neighbour
  // whose boundary the segment crosses first. Where it crosses a cell corner exactly, both side neighbours
  // are checked, so a diagonal wall one cell thick blocks.
  int cx = std::min(static_cast<int>(std::floor(a.x())), info_.width - 1);
  int cy = std::min(static_cast<int>(std::floor(a.y())), info_.height - 1);
  const int ex = std::min(static_cast<int>(std::floor(b.x())), info_.width - 1);
  const int ey = std::min(static_cast<int>(std::floor(b.y())), info_.height - 1);
  const double du = b.x() - a.x();
  const double dv = b.y() - a.y();
  constexpr double inf = std::numeric_limits<double>::infinity();
  const int sx = du > 0.0 ? 1 : -1;
  const int sy = dv > 0.0 ? 1 : -1;
  const double t_delta_x = du != 0.0 ? 1.0 / std::abs(du) : inf;
  const double t_delta_y = dv != 0.0 ? 1.0 / std::abs(dv) : inf;
  double t_max_x = du > 0.0 ? (cx + 1 - a.x()) * t_delta_x : du < 0.0 ? (a.x() - cx) * t_delta_x : inf;
  double t_max_y = dv > 0.0 ? (cy + 1 - a.y()) * t_delta_y : dv < 0.0 ? (a.y() - cy) * t_delta_y : inf;
  constexpr double kTie = 1e-9;
  // Each step moves at least one cell closer in x or y, so this many steps always reach the end cell.
  const long max_steps = static_cast<long>(std::abs(ex - cx)) + static_cast<long>(std::abs(ey - cy)) + 1;
  for (long step = 0; step <= max_steps; ++step) {
    if (occludes(cx, cy)) {
      return false;
    }
    if ((cx == ex && cy == ey) || (t_max_x > 1.0 && t_max_y > 1.0)) {
      break;
    }
    if (std::abs(t_max_x - t_max_y) <= kTie) {
      if (occludes(cx + sx, cy) || occludes(cx, cy + sy)) {
        return false;
      }
      cx += sx;
      cy += sy;
      t_max_x += t_delta_x;
      t_max_y += t_delta_y;
    } else if (t_max_x < t_max_y) {
      cx += sx;
      t_max_x += t_delta_x;
    } else {
      cy += sy;
      t_max_y += t_delta_y;
    }
  }
  return true;
}

WorldBounds OccupancyGrid::bounds() const {
  const double w = info_.width * info_.resolution;
  const double h = info_.height * info_.resolution;
  const double corners[4][2] = {{0.0, 0.0}, {w, 0.0}, {0.0, h}, {w, h}};
  WorldBounds b{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (const auto& c : corners) {
    const double x = info_.origin.x + cos_origin_ * c[0] - sin_origin_ * c[1];
    const double y = info_.origin.y + sin_origin_ * c[0] + cos_origin_ * c[1];
    b.min_x = std::min(b.min_x, x);
    b.min_y = std::min(b.min_y, y);
    b.max_x = std::max(b.max_x, x);
    b.max_y = std::max(b.max_y, y);
  }
  return b;
}

std::size_t OccupancyGrid::memoryBytes() const {
  return sizeof(*this) + cells_.capacity() * sizeof(CellState) + clearance_.total() * clearance_.elemSize();
}

std::size_t OccupancyGrid::count(CellState state) const {
  return static_cast<std::size_t>(std::count(cells_.begin(), cells_.end(), state));
}

}  // namespace followahead
