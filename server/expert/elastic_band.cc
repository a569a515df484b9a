#include "server/expert/elastic_band.h"

#include <ceres/ceres.h>
#include <ceres/cubic_interpolation.h>

#include <algorithm>
#include <cmath>

namespace gnbench {
namespace {

struct SmoothnessResidual {
  template <typename T>
  bool operator()(const T* a, const T* b, const T* c, T* r) const {
    r[0] = T(weight) * (a[0] - T(2) * b[0] + c[0]);
    r[1] = T(weight) * (a[1] - T(2) * b[1] + c[1]);
    return true;
  }
  double weight;
};

struct AnchorResidual {
  template <typename T>
  bool operator()(const T* p, T* r) const {
    r[0] = T(weight) * (p[0] - T(x));
    r[1] = T(weight) * (p[1] - T(y));
    return true;
  }
  double x, y, weight;
};

struct ClearanceResidual {
  template <typename T>
  bool operator()(const T* p, T* r) const {
    // Grid coordinates of the clearance map: row down, col right.
    const T col = (p[0] - T(origin_x)) / T(res);
    const T row = T(rows - 1) - (p[1] - T(origin_y)) / T(res);
    T c;
    interp->Evaluate(row, col, &c);
    r[0] = c < T(safe) ? T(weight) * (T(safe) - c) : T(0);
    return true;
  }
  const ceres::BiCubicInterpolator<ceres::Grid2D<float, 1>>* interp;
  double origin_x, origin_y, res;
  int rows;
  double safe, weight;
};

}  // namespace

std::vector<Eigen::Vector2d> SmoothPath(const Area& area,
                                        const std::vector<Eigen::Vector2d>& points,
                                        const ElasticBandOptions& o) {
  if (points.size() < 3) return points;
  // Resample densely so the band can bend.
  std::vector<Eigen::Vector2d> band{points[0]};
  for (size_t i = 1; i < points.size(); ++i) {
    const Eigen::Vector2d d = points[i] - points[i - 1];
    const int n = std::max(1, static_cast<int>(std::ceil(d.norm() / o.spacing)));
    for (int k = 1; k <= n; ++k) band.push_back(points[i - 1] + d * (static_cast<double>(k) / n));
  }
  const ceres::Grid2D<float, 1> grid(area.clearance.data.data(), 0, area.rows, 0, area.cols);
  const ceres::BiCubicInterpolator<ceres::Grid2D<float, 1>> interp(grid);
  std::vector<Eigen::Vector2d> orig = band;
  ceres::Problem problem;
  for (size_t i = 0; i < band.size(); ++i) {
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<AnchorResidual, 2, 2>(
                                 new AnchorResidual{orig[i].x(), orig[i].y(), o.anchor_weight}),
                             nullptr, band[i].data());
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<ClearanceResidual, 1, 2>(new ClearanceResidual{
            &interp, area.meta.origin_x, area.meta.origin_y, area.resolution(), area.rows,
            o.safe_clearance, o.clearance_weight}),
        nullptr, band[i].data());
    if (i > 0 && i + 1 < band.size()) {
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<SmoothnessResidual, 2, 2, 2, 2>(
                                   new SmoothnessResidual{o.smoothness_weight}),
                               nullptr, band[i - 1].data(), band[i].data(), band[i + 1].data());
    }
  }
  problem.SetParameterBlockConstant(band.front().data());
  problem.SetParameterBlockConstant(band.back().data());
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  options.max_num_iterations = o.max_iterations;
  options.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  return band;
}

}  // namespace gnbench
