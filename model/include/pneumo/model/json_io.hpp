// JSON formats of formats.md: `pneumo.model/1`, `pneumo.box/1`, `pneumo.gains/1`, and pneumo's
// own `pneumo.trajectory/1`. Errors are FormatError "FILE: /json/path: what was expected".
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "pneumo/model/box.hpp"
#include "pneumo/model/gains.hpp"
#include "pneumo/model/params.hpp"
#include "pneumo/model/trajectory.hpp"

namespace pneumo::model {

// `name` is the file name used in messages, `pointer` the JSON path of `j` inside that file
// (empty at the top level), so an embedded model reports "/model/geometry/area_P_m2".
Model ModelFromJson(const nlohmann::json& j, const std::string& name,
                    const std::string& pointer = "");
nlohmann::json ToJson(const Model& model);

UncertaintyBox BoxFromJson(const nlohmann::json& j, const std::string& name,
                           const std::string& pointer = "");
nlohmann::json ToJson(const UncertaintyBox& box);

// The controller object of a gains file (its law, gains, sample time and input limit).
ControllerSettings ControllerFromJson(const nlohmann::json& j, const std::string& name,
                                      const std::string& pointer);
nlohmann::json ToJson(const ControllerSettings& controller);

// Also reads a certificate or validation block that is present (CertificateFromJson,
// ValidationFromJson), so a malformed one fails at load; both are kept verbatim in Gains.
Gains GainsFromJson(const nlohmann::json& j, const std::string& name);
nlohmann::json ToJson(const Gains& gains);

Trajectory TrajectoryFromJson(const nlohmann::json& j, const std::string& name);
nlohmann::json ToJson(const Trajectory& trajectory);

// The deepest nesting a pneumo file may have (the deepest pneumo writes is about 6).
inline constexpr int kMaxJsonDepth = 64;

// Parses a file into JSON; FormatError with the line and column on a syntax error, naming the
// JSON path of a key that appears twice in one object or of nesting deeper than kMaxJsonDepth.
nlohmann::json ReadJsonFile(const std::string& path);
// The same on text already in memory; `name` is used in messages.
nlohmann::json ParseJson(const std::string& text, const std::string& name);

Model ReadModel(const std::string& path);
UncertaintyBox ReadBox(const std::string& path);
Gains ReadGains(const std::string& path);
Trajectory ReadTrajectory(const std::string& path);

// Atomic writes (temporary file, then rename), pretty-printed.
void WriteJsonFile(const std::string& path, const nlohmann::json& j);
void WriteModel(const std::string& path, const Model& model);
void WriteBox(const std::string& path, const UncertaintyBox& box);
void WriteGains(const std::string& path, const Gains& gains);
void WriteTrajectory(const std::string& path, const Trajectory& trajectory);

}  // namespace pneumo::model
