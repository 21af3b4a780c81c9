#include "core/table.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/limits.h"

namespace hevcal {
namespace {

std::string Num(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

std::string Index(std::string_view pointer, size_t i) {
  std::string s(pointer);
  s += '/';
  s += std::to_string(i);
  return s;
}

Status CheckFinite(std::string_view pointer, std::span<const double> values) {
  for (size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) return Status::FieldError(Index(pointer, i), "not finite");
  }
  return Status::Ok();
}

Status CheckRows(std::string_view pointer, const std::vector<std::vector<double>>& rows,
                 const Axis& x, const Axis& y) {
  if (rows.size() != static_cast<size_t>(x.size())) {
    return Status::FieldError(pointer, "has " + std::to_string(rows.size()) + " rows, " + x.name() +
                                           " has " + std::to_string(x.size()) + " breakpoints");
  }
  for (size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].size() != static_cast<size_t>(y.size())) {
      return Status::FieldError(Index(pointer, i), "has " + std::to_string(rows[i].size()) +
                                                       " values, " + y.name() + " has " +
                                                       std::to_string(y.size()) + " breakpoints");
    }
    HEVCAL_RETURN_IF_ERROR(CheckFinite(Index(pointer, i), rows[i]));
  }
  return Status::Ok();
}

}  // namespace

Result<Axis> Axis::Create(std::string_view pointer, std::vector<double> points) {
  if (points.empty()) return Status::FieldError(pointer, "needs at least one breakpoint");
  HEVCAL_RETURN_IF_ERROR(CheckLimit(pointer, &Limits::axis_points, static_cast<double>(points.size())));
  HEVCAL_RETURN_IF_ERROR(CheckFinite(pointer, points));
  for (size_t i = 1; i < points.size(); ++i) {
    if (!(points[i] > points[i - 1])) {
      return Status::FieldError(pointer,
                                "breakpoints must strictly increase at index " + std::to_string(i));
    }
  }
  Axis a;
  a.name_ = std::string(pointer);
  a.points_ = std::move(points);
  if (a.points_.size() >= 2) {
    const double step = (a.points_.back() - a.points_.front()) / static_cast<double>(a.points_.size() - 1);
    bool uniform = true;
    for (size_t i = 1; i < a.points_.size() && uniform; ++i) {
      const double expected = a.points_.front() + step * static_cast<double>(i);
      uniform = std::abs(a.points_[i] - expected) <= 1e-9 * std::max(1.0, std::abs(step));
    }
    a.uniform_ = uniform;
    a.inv_step_ = 1.0 / step;
  }
  return a;
}

Axis::Cell Axis::Locate(double x) const {
  const int n = size();
  if (n == 1 || !(x > points_.front())) return {0, n == 1 ? 0 : 1, 0.0};  // also catches NaN
  if (x >= points_.back()) return {n - 2, n - 1, 1.0};
  int lo;
  if (uniform_) {
    lo = static_cast<int>((x - points_.front()) * inv_step_);
    lo = std::clamp(lo, 0, n - 2);
    // Guard against rounding putting x just outside [p[lo], p[lo+1]].
    if (x < points_[static_cast<size_t>(lo)] && lo > 0) --lo;
    if (x > points_[static_cast<size_t>(lo) + 1] && lo < n - 2) ++lo;
  } else {
    const auto it = std::upper_bound(points_.begin(), points_.end(), x);
    lo = static_cast<int>(it - points_.begin()) - 1;
  }
  const double p0 = points_[static_cast<size_t>(lo)];
  const double p1 = points_[static_cast<size_t>(lo) + 1];
  return {lo, lo + 1, std::clamp((x - p0) / (p1 - p0), 0.0, 1.0)};
}

Result<Table1D> Table1D::Create(std::string_view pointer, Axis x, std::vector<double> values) {
  if (values.size() != static_cast<size_t>(x.size())) {
    return Status::FieldError(pointer, "has " + std::to_string(values.size()) + " values, " + x.name() +
                                           " has " + std::to_string(x.size()) + " breakpoints");
  }
  HEVCAL_RETURN_IF_ERROR(CheckFinite(pointer, values));
  Table1D t;
  t.x_ = std::move(x);
  t.values_ = std::move(values);
  return t;
}

double Table1D::Min() const { return *std::min_element(values_.begin(), values_.end()); }
double Table1D::Max() const { return *std::max_element(values_.begin(), values_.end()); }

Result<Table2D> Table2D::Create(std::string_view pointer, Axis x, Axis y,
                                const std::vector<std::vector<double>>& rows) {
  HEVCAL_RETURN_IF_ERROR(
      CheckLimit(pointer, &Limits::table_cells, static_cast<double>(x.size()) * static_cast<double>(y.size())));
  HEVCAL_RETURN_IF_ERROR(CheckRows(pointer, rows, x, y));
  Table2D t;
  t.ny_ = static_cast<size_t>(y.size());
  t.values_.reserve(rows.size() * t.ny_);
  for (const auto& r : rows) t.values_.insert(t.values_.end(), r.begin(), r.end());
  t.x_ = std::move(x);
  t.y_ = std::move(y);
  return t;
}

std::vector<std::vector<double>> Table2D::Rows() const {
  std::vector<std::vector<double>> rows(static_cast<size_t>(x_.size()));
  for (size_t i = 0; i < rows.size(); ++i) {
    rows[i].assign(values_.begin() + static_cast<std::ptrdiff_t>(i * ny_),
                   values_.begin() + static_cast<std::ptrdiff_t>((i + 1) * ny_));
  }
  return rows;
}

double Table2D::Min() const { return *std::min_element(values_.begin(), values_.end()); }
double Table2D::Max() const { return *std::max_element(values_.begin(), values_.end()); }

Result<Table3D> Table3D::Create(std::string_view pointer, Axis x, Axis y, Axis z,
                                const std::vector<std::vector<std::vector<double>>>& values) {
  if (values.size() != static_cast<size_t>(x.size())) {
    return Status::FieldError(pointer, "has " + std::to_string(values.size()) + " layers, " + x.name() +
                                           " has " + std::to_string(x.size()) + " breakpoints");
  }
  Table3D t;
  t.ny_ = static_cast<size_t>(y.size());
  t.nz_ = static_cast<size_t>(z.size());
  for (size_t i = 0; i < values.size(); ++i) {
    HEVCAL_RETURN_IF_ERROR(CheckRows(Index(pointer, i), values[i], y, z));
    for (const auto& r : values[i]) t.values_.insert(t.values_.end(), r.begin(), r.end());
  }
  t.x_ = std::move(x);
  t.y_ = std::move(y);
  t.z_ = std::move(z);
  return t;
}

double Table3D::Eval(double x, double y, double z) const {
  const Axis::Cell cx = x_.Locate(x);
  const Axis::Cell cy = y_.Locate(y);
  const Axis::Cell cz = z_.Locate(z);
  auto plane = [&](int i) {
    auto row = [&](int j) {
      const double a = At(i, j, cz.lo);
      return a + cz.frac * (At(i, j, cz.hi) - a);
    };
    const double a = row(cy.lo);
    return a + cy.frac * (row(cy.hi) - a);
  };
  const double a = plane(cx.lo);
  return a + cx.frac * (plane(cx.hi) - a);
}

Status CheckScalar(std::string_view pointer, double v, double lo, double hi, bool lo_inclusive,
                   bool hi_inclusive) {
  if (!std::isfinite(v)) return Status::FieldError(pointer, "not finite");
  const bool above = lo_inclusive ? v >= lo : v > lo;
  const bool below = hi_inclusive ? v <= hi : v < hi;
  if (above && below) return Status::Ok();
  std::string range =
      std::string(lo_inclusive ? "[" : "(") + Num(lo) + ", " + Num(hi) + (hi_inclusive ? "]" : ")");
  return Status::FieldError(pointer, Num(v) + " is outside " + range);
}

Status CheckPositive(std::string_view pointer, double v) {
  if (!std::isfinite(v)) return Status::FieldError(pointer, "not finite");
  if (!(v > 0)) return Status::FieldError(pointer, "must be > 0");
  return Status::Ok();
}

Status CheckRange(std::string_view pointer, std::span<const double> values, double lo, double hi,
                  bool lo_inclusive, bool hi_inclusive) {
  for (size_t i = 0; i < values.size(); ++i) {
    HEVCAL_RETURN_IF_ERROR(CheckScalar(Index(pointer, i), values[i], lo, hi, lo_inclusive, hi_inclusive));
  }
  return Status::Ok();
}

Status CheckRange2D(std::string_view pointer, const std::vector<std::vector<double>>& rows, double lo,
                    double hi, bool lo_inclusive, bool hi_inclusive) {
  for (size_t i = 0; i < rows.size(); ++i) {
    HEVCAL_RETURN_IF_ERROR(CheckRange(Index(pointer, i), rows[i], lo, hi, lo_inclusive, hi_inclusive));
  }
  return Status::Ok();
}

}  // namespace hevcal
