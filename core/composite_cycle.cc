#include "core/composite_cycle.h"

#include <cmath>
#include <limits>
#include <map>

namespace hevcal {

CompositeCycle EecComposite(int passes) {
  constexpr double kToEnd = std::numeric_limits<double>::infinity();
  CompositeCycle c;
  c.name = passes == 1 ? "eec" : "eec" + std::to_string(passes);
  c.passes = passes;
  c.segments = {
      {"udds_505", 0.29, {{"udds", 0.0, 505.0}}},
      {"hwfet", 0.12, {{"hwfet", 0.0, kToEnd}}},
      {"us06_city", 0.14, {{"us06", 0.0, 130.0}, {"us06", 495.0, kToEnd}}},
      {"us06_highway", 0.45, {{"us06", 130.0, 495.0}}},
  };
  return c;
}

std::optional<CompositeCycle> BuiltInComposite(std::string_view name) {
  if (name == "eec") return EecComposite(1);
  if (name == "eec2") return EecComposite(2);
  return std::nullopt;
}

Status ValidateComposite(const CompositeCycle& c) {
  if (c.passes < 1 || c.passes > 100) return Status::FieldError("/passes", "must be from 1 to 100");
  if (c.segments.empty()) return Status::FieldError("/segments", "needs at least one segment");
  double total = 0;
  for (size_t i = 0; i < c.segments.size(); ++i) {
    const CompositeSegment& s = c.segments[i];
    const std::string at = "/segments/" + std::to_string(i);
    if (!(s.weight >= 0) || !std::isfinite(s.weight)) return Status::FieldError(at + "/weight", "must be >= 0");
    total += s.weight;
    if (s.pieces.empty()) return Status::FieldError(at + "/pieces", "needs at least one piece");
    for (size_t k = 0; k < s.pieces.size(); ++k) {
      const CyclePiece& p = s.pieces[k];
      if (!(p.end_s > p.start_s) || !(p.start_s >= 0)) {
        return Status::FieldError(at + "/pieces/" + std::to_string(k), "needs 0 <= start_s < end_s");
      }
    }
  }
  if (std::abs(total - 1.0) > 1e-6) return Status::FieldError("/segments", "weights must sum to 1");
  return Status::Ok();
}

Result<ResolvedComposite> ResolveComposite(const CompositeCycle& c, const CycleLookup& lookup) {
  HEVCAL_RETURN_IF_ERROR(ValidateComposite(c));
  std::map<std::string, DriveCycle> cache;
  ResolvedComposite r;
  for (const CompositeSegment& s : c.segments) {
    r.segment_names.push_back(s.name);
    r.weights.push_back(s.weight);
  }
  bool first = true;
  for (int pass = 0; pass < c.passes; ++pass) {
    for (size_t si = 0; si < c.segments.size(); ++si) {
      for (const CyclePiece& p : c.segments[si].pieces) {
        auto it = cache.find(p.cycle);
        if (it == cache.end()) {
          auto cyc = lookup(p.cycle);
          if (!cyc.ok()) return cyc.status().WithContext("composite '" + c.name + "' needs cycle '" + p.cycle + "'");
          it = cache.emplace(p.cycle, std::move(cyc).value()).first;
        }
        const DriveCycle& src = it->second;
        const double start = p.start_s + src.time_s().front();
        const double end = std::isinf(p.end_s) ? src.time_s().back() : p.end_s + src.time_s().front();
        if (end > src.time_s().back() + 1e-9) {
          return Status::InvalidArgument("composite '" + c.name + "': cycle '" + p.cycle + "' ends at " +
                                         FormatNumber(src.duration_s()) + " s, before the piece's end " +
                                         FormatNumber(p.end_s) + " s");
        }
        HEVCAL_ASSIGN_OR_RETURN(DriveCycle piece, src.Slice(start, end, p.cycle));
        const double offset = first ? 0.0 : r.cycle.time_s().back();
        r.spans.push_back({offset, offset + piece.duration_s(), static_cast<int>(si)});
        r.cycle = first ? std::move(piece) : r.cycle.Concat(piece, c.name);
        first = false;
      }
    }
  }
  HEVCAL_ASSIGN_OR_RETURN(r.cycle, DriveCycle::Create(c.name, r.cycle.time_s(), r.cycle.speed_mps()));
  return r;
}

ReadyCycle PlainReadyCycle(DriveCycle cycle) {
  ReadyCycle ready;
  ready.name = cycle.name();
  ready.cycle = std::move(cycle);
  return ready;
}

ReadyCycle CompositeReadyCycle(std::string name, ResolvedComposite laid_out) {
  ReadyCycle ready;
  ready.name = std::move(name);
  ready.cycle = std::move(laid_out.cycle);
  ready.segments = std::move(laid_out.spans);
  ready.segment_names = std::move(laid_out.segment_names);
  ready.weights = std::move(laid_out.weights);
  return ready;
}

}  // namespace hevcal
