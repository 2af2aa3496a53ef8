#include "sim/loop/exploration.h"

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <cmath>
#include <deque>
#include <iomanip>
#include <sstream>

#include <octomap/OcTree.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/util/stopwatch.h"
#include "sim/base/errors.h"

namespace saa::sim {
namespace {

using RowMat3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

// The depth camera's pose in W (OpenCV frame C) from MuJoCo's camera frame, which looks along -z with y up.
Eigen::Isometry3d CameraPose(const mjData* d, int cam) {
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.linear() = Eigen::Map<const RowMat3>(d->cam_xmat + 9 * cam) * Eigen::Vector3d(1, -1, -1).asDiagonal();
  X_WC.translation() = Eigen::Vector3d(d->cam_xpos + 3 * cam);
  return X_WC;
}

// The explorer's parameters, its SAA guard flying the scenario's evasive bandwidth.
explore::ExploreParams GuardedParams(const Scenario& sc) {
  explore::ExploreParams p = sc.explore.params;
  p.guard_bandwidth_radps = sc.saa.evasive_bandwidth_radps;
  return p;
}

// Grid pixel of a world point in an image with kPx pixels per cell, north up.
constexpr int kPx = 6;
cv::Point ToPixel(const planning::Grid2D& g, const Eigen::Vector2d& p_W) {
  const Eigen::Vector2d c = (p_W - g.origin_W) / g.resolution_m * kPx;
  return {static_cast<int>(std::lround(c.x())), static_cast<int>(std::lround(g.rows * kPx - c.y()))};
}

std::string EncodePng(const cv::Mat& img) {
  std::vector<uchar> buf;
  cv::imencode(".png", img, buf);
  return std::string(buf.begin(), buf.end());
}

// The map's .bt bytes. Debian's liboctomap is built with its debug output on, so
// writing a map prints " done." to stderr; that is kept out of the run's output.
std::string QuietSerialize(const mapping::OctoMap& map) {
  std::fflush(stderr);
  const int saved = ::dup(2);
  const int null = ::open("/dev/null", O_WRONLY);
  if (null >= 0) {
    ::dup2(null, 2);
    ::close(null);
  }
  struct Restore {
    int fd;
    ~Restore() {
      std::fflush(stderr);
      if (fd >= 0) {
        ::dup2(fd, 2);
        ::close(fd);
      }
    }
  } restore{saved};
  return map.Serialize();
}

// The flight's record: path length, replans by trigger, each replan, stuck events.
void RecordFlight(const explore::Explorer& ex, const std::vector<Eigen::Vector3d>& flown_W, nlohmann::json* e) {
  double length = 0;
  for (size_t i = 1; i < flown_W.size(); ++i) length += (flown_W[i] - flown_W[i - 1]).norm();
  (*e)["path_length_m"] = length;
  nlohmann::json triggers;
  for (int k = 0; k < static_cast<int>(explore::Trigger::kCount); ++k) {
    triggers[explore::TriggerName(static_cast<explore::Trigger>(k))] = ex.trigger_counts()[k];
  }
  (*e)["replans"] = triggers;
  (*e)["replans_total"] = static_cast<int>(ex.plans().size());
  nlohmann::json plans = nlohmann::json::array();
  for (const explore::PlanEvent& p : ex.plans()) {
    nlohmann::json row = {{"t_s", p.t}, {"trigger", explore::TriggerName(p.trigger)}, {"found", p.found},
                          {"p", {p.p_W.x(), p.p_W.y()}}};
    if (p.found) row["goal"] = {p.goal_W.x(), p.goal_W.y()};
    plans.push_back(row);
  }
  (*e)["plans"] = plans;
  (*e)["stuck_events"] = ex.stuck_events();
  (*e)["exploration_complete"] = ex.complete();
}

// The fine map's occupied leaves against the ground truth (ground plane included):
// a leaf is right when a surface comes within its half-diagonal of its centre.
// Recall is over the ground-truth-occupied leaves the map has observed at all: a
// leaf it knows whose centre lies that close to a surface should be occupied.
void ScoreMap(const octomap::OcTree& tree, const GroundTruth& truth, const mjData* d, nlohmann::json* e) {
  const double ground_z = 0;  // the worlds' ground plane is z = 0
  long occ = 0, occ_right = 0, truth_known = 0, truth_occ = 0;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    const Eigen::Vector3d p(it.getX(), it.getY(), it.getZ());
    const double reach = it.getSize() * std::sqrt(3.0) / 2;
    const double dist = std::min(truth.PointDistance(d, p), std::abs(p.z() - ground_z));
    const bool occupied = tree.isNodeOccupied(*it);
    if (it.getDepth() < tree.getTreeDepth() && !occupied) continue;  // large pruned free space: no surface voxel
    if (occupied) {
      ++occ;
      occ_right += dist <= reach;
    }
    if (dist <= reach) {
      ++truth_known;
      truth_occ += occupied;
    }
  }
  (*e)["map_precision"] = occ ? static_cast<double>(occ_right) / occ : 0.0;
  (*e)["map_recall"] = truth_known ? static_cast<double>(truth_occ) / truth_known : 0.0;
  (*e)["map_occupied_leaves"] = occ;
  (*e)["map_resolution_m"] = tree.getResolution();
}

// The pictures' colours (BGR): the grid's cells, the path, and the replan markers by
// trigger (explore::Trigger's order: start, goal reached, path invalid, stuck, goal
// seen, after an avoid).
const cv::Vec3b kUnknownCell(150, 150, 150), kFreeCell(255, 255, 255), kOccupiedCell(20, 20, 20);
const cv::Vec3b kNoLeaf(40, 40, 40);
const cv::Scalar kPath(200, 80, 0), kGoal(0, 160, 0), kStart(0, 0, 255), kInk(30, 30, 30);
const cv::Scalar kTriggerColour[] = {{0, 160, 0}, {0, 160, 0}, {0, 0, 230}, {0, 140, 255}, {160, 0, 160}, {230, 0, 0}};
constexpr double kTopHeightM = 8;  // the height colour map's top [m]: the town's roofs and trees
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

// The 2D grid: unknown grey, free white, occupied black; the flown path blue, goals
// green circles, replans as crosses coloured by trigger, the start a red dot.
cv::Mat3b GridImage(const explore::Explorer& ex, const std::vector<Eigen::Vector3d>& flown_W) {
  const planning::Grid2D& g = ex.grid();
  cv::Mat3b img(g.rows * kPx, g.cols * kPx, kUnknownCell);
  for (int r = 0; r < g.rows; ++r) {
    for (int c = 0; c < g.cols; ++c) {
      const int8_t v = g.at({r, c});
      const cv::Vec3b col =
          v == planning::Grid2D::kUnknown ? kUnknownCell : v >= planning::Grid2D::kOccupied ? kOccupiedCell : kFreeCell;
      cv::rectangle(img, cv::Rect(c * kPx, (g.rows - 1 - r) * kPx, kPx, kPx), col, cv::FILLED);
    }
  }
  std::vector<cv::Point> pts;
  for (const auto& p : flown_W) pts.push_back(ToPixel(g, p.head<2>()));
  if (pts.size() > 1) cv::polylines(img, pts, false, kPath, 2, cv::LINE_AA);
  for (const explore::PlanEvent& p : ex.plans()) {
    cv::drawMarker(img, ToPixel(g, p.p_W.head<2>()), kTriggerColour[static_cast<int>(p.trigger)],
                   cv::MARKER_TILTED_CROSS, 10, 2);
    if (p.found) cv::circle(img, ToPixel(g, p.goal_W.head<2>()), 5, kGoal, 2, cv::LINE_AA);
  }
  if (!pts.empty()) cv::circle(img, pts.front(), 6, kStart, cv::FILLED);
  return img;
}

// Top view of the 3D map: each column's highest occupied leaf, coloured by its height
// (0 to kTopHeightM, viridis), dark grey where no leaf is occupied.
cv::Mat3b HeightImage(const planning::Grid2D& g, const octomap::OcTree& tree) {
  cv::Mat1f top(g.rows * kPx, g.cols * kPx, -1.0f);
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const double h = it.getSize() / 2;
    const cv::Point a = ToPixel(g, Eigen::Vector2d(it.getX() - h, it.getY() + h));
    const cv::Point b = ToPixel(g, Eigen::Vector2d(it.getX() + h, it.getY() - h));
    const float z = static_cast<float>(it.getZ() + h);
    for (int y = std::max(a.y, 0); y < std::min(b.y, top.rows); ++y) {
      for (int x = std::max(a.x, 0); x < std::min(b.x, top.cols); ++x) top(y, x) = std::max(top(y, x), z);
    }
  }
  cv::Mat1b z8;
  top.convertTo(z8, CV_8U, 255.0 / kTopHeightM);
  cv::Mat3b colour;
  cv::applyColorMap(z8, colour, cv::COLORMAP_VIRIDIS);
  colour.setTo(kNoLeaf, top < 0);
  return colour;
}

// Text at p: align 0 left of p, 1 centred on it, 2 right of it; p.y the baseline.
void Put(cv::Mat3b& img, const std::string& text, cv::Point p, double scale, int align = 0) {
  int base = 0;
  const cv::Size s = cv::getTextSize(text, kFont, scale, 1, &base);
  cv::putText(img, text, {p.x - align * s.width / 2, p.y}, kFont, scale, kInk, 1, cv::LINE_AA);
}

std::string Metres(double v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%g", std::abs(v) < 1e-9 ? 0.0 : v);
  return buf;
}

// A tick spacing of 1, 2 or 5 times a power of ten giving at most 8 ticks over extent [m].
double TickStep(double extent) {
  const double raw = extent / 8, p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * p >= raw) return m * p;
  }
  return 10 * p;
}

// map framed as a figure: the title above, axes in metres (world x to the right, y
// up, ticks and grid-aligned labels), and key (the colour legend) to the right.
cv::Mat3b Figure(const cv::Mat3b& map, const planning::Grid2D& g, const std::string& title, const cv::Mat3b& key) {
  const int left = 58, top = 40, bottom = 46, gap = 16;
  const int w = left + map.cols + gap + key.cols + 10, h = top + std::max(map.rows, key.rows) + bottom;
  cv::Mat3b fig(h, w, cv::Vec3b(255, 255, 255));
  map.copyTo(fig(cv::Rect(left, top, map.cols, map.rows)));
  key.copyTo(fig(cv::Rect(left + map.cols + gap, top, key.cols, key.rows)));
  cv::rectangle(fig, cv::Rect(left - 1, top - 1, map.cols + 2, map.rows + 2), kInk, 1);
  Put(fig, title, {left + map.cols / 2, 24}, 0.55, 1);
  const double x0 = g.origin_W.x(), y0 = g.origin_W.y();
  const double x1 = x0 + g.cols * g.resolution_m, y1 = y0 + g.rows * g.resolution_m;
  const double px_per_m = kPx / g.resolution_m;
  const double step = TickStep(std::max(x1 - x0, y1 - y0));
  for (double x = std::ceil(x0 / step) * step; x <= x1 + 1e-9; x += step) {
    const int u = left + static_cast<int>(std::lround((x - x0) * px_per_m));
    cv::line(fig, {u, top + map.rows}, {u, top + map.rows + 5}, kInk, 1);
    Put(fig, Metres(x), {u, top + map.rows + 19}, 0.4, 1);
  }
  for (double y = std::ceil(y0 / step) * step; y <= y1 + 1e-9; y += step) {
    const int v = top + map.rows - static_cast<int>(std::lround((y - y0) * px_per_m));
    cv::line(fig, {left - 5, v}, {left, v}, kInk, 1);
    Put(fig, Metres(y), {left - 8, v + 5}, 0.4, 2);
  }
  Put(fig, "x [m] (world)", {left + map.cols / 2, top + map.rows + 38}, 0.45, 1);
  cv::Mat3b label(20, 110, cv::Vec3b(255, 255, 255));  // the y axis's label, turned to read upwards
  Put(label, "y [m] (world)", {55, 15}, 0.45, 1);
  cv::rotate(label, label, cv::ROTATE_90_COUNTERCLOCKWISE);
  label.copyTo(fig(cv::Rect(2, top + map.rows / 2 - label.rows / 2, label.cols, label.rows)));
  return fig;
}

// The grid's legend: cell colours, path, start, goals and the replan markers by trigger.
cv::Mat3b GridKey() {
  cv::Mat3b key(20 * 13 + 10, 190, cv::Vec3b(255, 255, 255));
  int y = 14;
  auto row = [&](const std::string& text) {
    Put(key, text, {30, y + 4}, 0.4);
    y += 20;
  };
  for (const auto& [col, text] : {std::pair{kUnknownCell, "unknown"}, {kFreeCell, "free"}, {kOccupiedCell, "occupied"}}) {
    cv::rectangle(key, cv::Rect(4, y - 6, 18, 12), col, cv::FILLED);
    cv::rectangle(key, cv::Rect(4, y - 6, 18, 12), kInk, 1);
    row(text);
  }
  cv::line(key, {4, y}, {22, y}, kPath, 2, cv::LINE_AA);
  row("flown path");
  cv::circle(key, {13, y}, 6, kStart, cv::FILLED);
  row("start");
  cv::circle(key, {13, y}, 5, kGoal, 2, cv::LINE_AA);
  row("goal chosen");
  Put(key, "replans (x), by trigger:", {4, y + 4}, 0.4);
  y += 20;
  for (int k = 0; k < static_cast<int>(explore::Trigger::kCount); ++k) {
    cv::drawMarker(key, {13, y}, kTriggerColour[k], cv::MARKER_TILTED_CROSS, 10, 2);
    row(explore::TriggerName(static_cast<explore::Trigger>(k)));
  }
  return key;
}

// The height colour bar: 0 to kTopHeightM in metres, and the colour of no leaf.
cv::Mat3b HeightKey() {
  const int bar_h = 240;
  cv::Mat3b key(bar_h + 70, 150, cv::Vec3b(255, 255, 255));
  cv::Mat1b ramp(bar_h, 1);
  for (int i = 0; i < bar_h; ++i) ramp(i, 0) = static_cast<uchar>(std::lround(255.0 * (bar_h - 1 - i) / (bar_h - 1)));
  cv::Mat3b bar;
  cv::applyColorMap(ramp, bar, cv::COLORMAP_VIRIDIS);
  cv::resize(bar, bar, {18, bar_h}, 0, 0, cv::INTER_NEAREST);
  Put(key, "top of the highest", {4, 12}, 0.4);
  Put(key, "occupied leaf [m]", {4, 28}, 0.4);
  const int y0 = 40;
  bar.copyTo(key(cv::Rect(4, y0, bar.cols, bar.rows)));
  cv::rectangle(key, cv::Rect(3, y0 - 1, bar.cols + 2, bar_h + 2), kInk, 1);
  for (int m = 0; m <= kTopHeightM; m += 2) {
    const int v = y0 + bar_h - 1 - static_cast<int>(std::lround((bar_h - 1) * m / kTopHeightM));
    cv::line(key, {22, v}, {27, v}, kInk, 1);
    Put(key, std::to_string(m) + (m == kTopHeightM ? "+" : ""), {31, v + 5}, 0.4);
  }
  cv::rectangle(key, cv::Rect(4, y0 + bar_h + 12, 18, 12), kNoLeaf, cv::FILLED);
  Put(key, "no occupied leaf", {28, y0 + bar_h + 22}, 0.4);
  return key;
}

}  // namespace

ExplorationTruth BindExploration(const mjModel* m, mjData* d, const Scenario& sc, const GroundTruth& truth) {
  ExplorationTruth t;
  const std::string& name = sc.explore.depth_camera;
  t.cam_id = mj_name2id(m, mjOBJ_CAMERA, name.c_str());
  if (t.cam_id < 0) {
    throw InputError(sc.path + ": explore.depth_camera: the model has no camera '" + name +
                     "'; expected the vehicle's depth camera (models/m100.xml has 'depth_front')");
  }
  // A cell is free when no obstacle comes within its half-diagonal of its centre at
  // flight height; it counts when 8-connected through free cells to the start.
  mj_forward(m, d);
  const planning::Grid2D g = explore::MakeGrid(sc.explore.params);
  const double z = sc.explore.params.flight_height_m;
  const double half_diag = g.resolution_m * std::sqrt(0.5);
  std::vector<uint8_t> free(g.cells.size(), 0);
  for (int r = 0; r < g.rows; ++r) {
    for (int c = 0; c < g.cols; ++c) {
      const Eigen::Vector2d p = g.CellCenter({r, c});
      free[g.Index({r, c})] = truth.PointDistance(d, Eigen::Vector3d(p.x(), p.y(), z)) > half_diag;
    }
  }
  const auto start = g.WorldToCell(sc.start.p_W.head<2>());
  if (!start) throw InputError(sc.path + ": start.position: outside the exploration map (explore.map_min/map_max)");
  if (!free[g.Index(*start)]) throw InputError(sc.path + ": start.position: inside an obstacle at flight height");
  t.reachable.assign(g.cells.size(), 0);
  t.reachable[g.Index(*start)] = 1;
  std::deque<planning::Cell> open{*start};
  while (!open.empty()) {
    const planning::Cell c = open.front();
    open.pop_front();
    ++t.count;
    for (int dr = -1; dr <= 1; ++dr) {
      for (int dc = -1; dc <= 1; ++dc) {
        const planning::Cell n{c.row + dr, c.col + dc};
        if (!g.Contains(n) || !free[g.Index(n)] || t.reachable[g.Index(n)]) continue;
        t.reachable[g.Index(n)] = 1;
        open.push_back(n);
      }
    }
  }
  return t;
}

Exploration::Exploration(const mjModel* m, const Scenario& sc, const GroundTruth& truth, const ExplorationTruth& bound)
    : m_(m), sc_(sc), truth_(truth), bound_(bound), explorer_(GuardedParams(sc), sc.start.p_W, sc.start.yaw) {
  camera_ = geometry::CameraFromFovy(m->vis.global.offwidth, m->vis.global.offheight, m->cam_fovy[bound.cam_id]);
  explored_csv_ = "t,explored_fraction\n";
}

Exploration::~Exploration() = default;

void Exploration::Frame(mjData* d, Renderer* renderer, const Eigen::Vector3d& p_W, const Eigen::Vector3d& v_W) {
  if (renderer == nullptr) {
    if (!own_renderer_) own_renderer_ = std::make_unique<Renderer>(m_);
    renderer = own_renderer_.get();
  }
  const Stopwatch t0;
  renderer->UpdateScene(d);
  const RenderedView view = renderer->RenderCamera(bound_.cam_id, false, true);
  render_ms_ += t0.ms();
  ++frames_;
  explorer_.Integrate(view.depth_m, camera_, CameraPose(d, bound_.cam_id));
  explorer_.Plan(d->time, p_W, v_W);
  std::ostringstream row;
  row << std::setprecision(6) << d->time << ',' << ExploredFraction() << '\n';
  explored_csv_ += row.str();
}

double Exploration::ExploredFraction() const {
  const planning::Grid2D& g = explorer_.grid();
  int known = 0;
  for (size_t i = 0; i < g.cells.size(); ++i) known += bound_.reachable[i] && g.cells[i] != planning::Grid2D::kUnknown;
  return static_cast<double>(known) / bound_.count;
}

void Exploration::Finish(const mjData* d, const std::vector<Eigen::Vector3d>& flown_W, nlohmann::json* j,
                         std::vector<std::pair<std::string, std::string>>* files) const {
  const explore::Explorer& ex = explorer_;
  nlohmann::json e;
  e["explored_fraction"] = ExploredFraction();
  e["reachable_free_cells"] = bound_.count;
  e["min_explored_fraction"] = sc_.pass.min_explored_fraction ? nlohmann::json(*sc_.pass.min_explored_fraction)
                                                               : nlohmann::json(nullptr);
  RecordFlight(ex, flown_W, &e);
  ScoreMap(ex.map3d().tree(), truth_, d, &e);
  e["depth_frames"] = frames_;
  e["timing_ms"] = {{"depth_render", frames_ ? render_ms_ / frames_ : 0.0},
                    {"mapping", frames_ ? ex.mapping_ms() / frames_ : 0.0},
                    {"planning", frames_ ? ex.planning_ms() / frames_ : 0.0}};
  (*j)["exploration"] = e;
  for (const char* k : {"explored_fraction", "map_precision", "map_recall"}) (*j)[k] = e[k];

  const planning::Grid2D& g = ex.grid();
  char height[64];
  std::snprintf(height, sizeof height, "%.3g m", sc_.explore.params.flight_height_m);
  files->emplace_back("map2d.png", EncodePng(Figure(GridImage(ex, flown_W), g,
                                                    sc_.name + ": final 2D planning grid at " + height, GridKey())));
  files->emplace_back("map3d_top.png",
                      EncodePng(Figure(HeightImage(g, ex.map3d().tree()), g,
                                       sc_.name + ": final 3D OctoMap from above (occupied leaves)", HeightKey())));
  files->emplace_back("explored.csv", explored_csv_);
  files->emplace_back("map.bt", QuietSerialize(ex.map3d()));
}

}  // namespace saa::sim
