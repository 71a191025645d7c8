#include <stdexcept>

#include "json_fields.hpp"
#include "pneumo/model/errors.hpp"
#include "pneumo/model/json_io.hpp"

namespace pneumo::model {
namespace {

// {"hold_s": d} or {"move_to_m": y, "duration_s": d}.
Segment SegmentFromJson(const detail::JsonObject& o) {
  const bool hold = o.Has("hold_s");
  const bool move = o.Has("move_to_m") || o.Has("duration_s");
  if (hold == move) {
    o.FailHere(R"(expected {"hold_s": d} or {"move_to_m": y, "duration_s": d})");
  }
  if (hold) return {Segment::Kind::kHold, o.Positive("hold_s"), 0.0};
  const double to_m = o.Number("move_to_m");
  return {Segment::Kind::kMove, o.Positive("duration_s"), to_m};
}

}  // namespace

Trajectory TrajectoryFromJson(const nlohmann::json& j, const std::string& name) {
  const detail::JsonObject root(j, name, "");
  root.ExpectSchema("pneumo.trajectory/1");
  const double initial_m = root.Number("initial_position_m");
  const std::size_t count = root.Array("segments").size();
  std::vector<Segment> segments;
  segments.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    segments.push_back(SegmentFromJson(root.Element("segments", i)));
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
