#include <cmath>
#include <stdexcept>
#include <string>
#include <string_view>

#include "csv_table.hpp"  // detail::FormatDouble
#include "json_fields.hpp"
#include "pneumo/model/errors.hpp"
#include "pneumo/model/json_io.hpp"

namespace pneumo::model {
namespace {

// What a servo trajectory can mean. Simulations and the runtime count duration / sample time
// samples and differentiate the moves three times (D / T^3): a segment of 5e-324 s makes the
// reference infinite, 1e300 s a sample count no integer holds.
constexpr double kMinSegment_s = 1e-3, kMaxSegment_s = 3600.0, kMaxTotal_s = 86400.0;
constexpr double kMaxPosition_m = 10.0;  // beyond any cylinder's stroke (the model's is checked later)

double Duration(const detail::JsonObject& o, std::string_view key) {
  const double d = o.Positive(key);
  if (d < kMinSegment_s || d > kMaxSegment_s)
    o.Fail(key, "a segment lasts between 1 ms and 1 h, found " + detail::FormatDouble(d) + " s");
  return d;
}

double Position(const detail::JsonObject& o, std::string_view key) {
  const double y = o.Number(key);
  if (std::abs(y) > kMaxPosition_m) o.Fail(key, "expected a position within +-10 m");
  return y;
}

// {"hold_s": d} or {"move_to_m": y, "duration_s": d}.
Segment SegmentFromJson(const detail::JsonObject& o) {
  const bool hold = o.Has("hold_s");
  const bool move = o.Has("move_to_m") || o.Has("duration_s");
  if (hold == move) {
    o.FailHere(R"(expected {"hold_s": d} or {"move_to_m": y, "duration_s": d})");
  }
  if (hold) return {Segment::Kind::kHold, Duration(o, "hold_s"), 0.0};
  const double to_m = Position(o, "move_to_m");
  return {Segment::Kind::kMove, Duration(o, "duration_s"), to_m};
}

}  // namespace

Trajectory TrajectoryFromJson(const nlohmann::json& j, const std::string& name) {
  const detail::JsonObject root(j, name, "");
  root.ExpectSchema("pneumo.trajectory/1");
  const double initial_m = Position(root, "initial_position_m");
  const std::size_t count = root.Array("segments").size();
  std::vector<Segment> segments;
  segments.reserve(count);
  double total_s = 0.0;
  for (std::size_t i = 0; i < count; ++i) {
    segments.push_back(SegmentFromJson(root.Element("segments", i)));
    total_s += segments.back().duration_s;
  }
  if (total_s > kMaxTotal_s) {
    detail::ThrowJsonError(name, "/segments",
                           "the segments last " + detail::FormatDouble(total_s) +
                               " s in all, more than a day (86400 s)");
  }
  try {
    return Trajectory(initial_m, std::move(segments));
  } catch (const std::invalid_argument& e) {
    detail::ThrowJsonError(name, "/segments", e.what());
  }
}

nlohmann::json ToJson(const Trajectory& trajectory) {
  nlohmann::json segments = nlohmann::json::array();
  for (const Segment& s : trajectory.segments()) {
    if (s.kind == Segment::Kind::kHold) {
      segments.push_back({{"hold_s", s.duration_s}});
    } else {
      segments.push_back({{"move_to_m", s.to_m}, {"duration_s", s.duration_s}});
    }
  }
  return {{"schema", "pneumo.trajectory/1"},
          {"initial_position_m", trajectory.initial_position_m()},
          {"segments", segments}};
}

}  // namespace pneumo::model
