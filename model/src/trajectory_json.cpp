#include <cmath>
#include <stdexcept>
#include <string>
#include <string_view>

#include "csv_table.hpp"  // detail::FormatDouble
#include "json_fields.hpp"
#include "pneumo/model/errors.hpp"
#include "pneumo/model/json_io.hpp"
#include "pneumo/model/limits.hpp"

namespace pneumo::model {
namespace {

// {"hold_s": d} or {"move_to_m": y, "duration_s": d}.
Segment SegmentFromJson(const detail::JsonObject& o) {
  const bool hold = o.Has("hold_s");
  const bool move = o.Has("move_to_m") || o.Has("duration_s");
  if (hold == move) {
    o.FailHere(R"(expected {"hold_s": d} or {"move_to_m": y, "duration_s": d})");
  }
  constexpr const char* kDurationWhy = "a segment lasts 1 ms to an hour";
  constexpr const char* kPositionWhy = "within half the longest stroke, 10 m";
  if (hold) {
    (void)o.Positive("hold_s");
    return {Segment::Kind::kHold,
            o.Within("hold_s", limits::kMinSegmentS, limits::kMaxTrajectoryS, kDurationWhy), 0.0};
  }
  const double to_m = o.Within("move_to_m", -limits::kMaxStrokeM / 2, limits::kMaxStrokeM / 2, kPositionWhy);
  (void)o.Positive("duration_s");
  return {Segment::Kind::kMove,
          o.Within("duration_s", limits::kMinSegmentS, limits::kMaxTrajectoryS, kDurationWhy),
          to_m};
}

}  // namespace

Trajectory TrajectoryFromJson(const nlohmann::json& j, const std::string& name) {
  const detail::JsonObject root(j, name, "");
  root.ExpectSchema("pneumo.trajectory/1");
  const double initial_m = root.Within("initial_position_m", -limits::kMaxStrokeM / 2,
                                        limits::kMaxStrokeM / 2, "within half the longest stroke, 10 m");
  const std::size_t count = root.Array("segments").size();
  if (count > limits::kMaxSegments) {
    root.Fail("segments", "at most " + std::to_string(limits::kMaxSegments) + " segments, found " +
                              std::to_string(count));
  }
  std::vector<Segment> segments;
  segments.reserve(count);
  double total_s = 0.0;
  for (std::size_t i = 0; i < count; ++i) {
    segments.push_back(SegmentFromJson(root.Element("segments", i)));
    total_s += segments.back().duration_s;
    if (total_s > limits::kMaxTrajectoryS) {
      root.Fail("segments/" + std::to_string(i),
                "the trajectory lasts " + detail::NumberText(total_s) +
                    " s up to here, more than an hour (3600 s): a simulation of it would not end");
    }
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
