#include <algorithm>
#include <cctype>

#include "pneumo/model/atomic_file.hpp"
#include "pneumo/model/errors.hpp"
#include "pneumo/model/json_io.hpp"

namespace pneumo::model {

nlohmann::json ReadJsonFile(const std::string& path) {
  const std::string text = ReadWholeFile(path);
  if (std::all_of(text.begin(), text.end(), [](unsigned char c) { return std::isspace(c); })) {
    throw FormatError(path + ": empty file, expected a JSON document");
  }
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // e.byte counts from 1; locate it as a line for editors.
    const std::size_t end = std::min<std::size_t>(e.byte == 0 ? 0 : e.byte - 1, text.size());
    const auto line =
        1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(end), '\n');
    throw FormatError(Location(path, static_cast<int>(line), "") + ": invalid JSON (byte " +
                      std::to_string(e.byte) + "): " + e.what());
  }
}

void WriteJsonFile(const std::string& path, const nlohmann::json& j) {
  WriteFileAtomically(path, j.dump(2) + "\n");
}

Model ReadModel(const std::string& path) { return ModelFromJson(ReadJsonFile(path), path); }
UncertaintyBox ReadBox(const std::string& path) { return BoxFromJson(ReadJsonFile(path), path); }
Gains ReadGains(const std::string& path) { return GainsFromJson(ReadJsonFile(path), path); }
Trajectory ReadTrajectory(const std::string& path) {
  return TrajectoryFromJson(ReadJsonFile(path), path);
}

void WriteModel(const std::string& path, const Model& model) { WriteJsonFile(path, ToJson(model)); }
void WriteBox(const std::string& path, const UncertaintyBox& box) {
  WriteJsonFile(path, ToJson(box));
}
void WriteGains(const std::string& path, const Gains& gains) { WriteJsonFile(path, ToJson(gains)); }
void WriteTrajectory(const std::string& path, const Trajectory& trajectory) {
  WriteJsonFile(path, ToJson(trajectory));
}

}  // namespace pneumo::model
