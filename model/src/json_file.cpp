#include <algorithm>
#include <cctype>
#include <string>
#include <vector>

#include "pneumo/model/atomic_file.hpp"
#include "pneumo/model/errors.hpp"
#include "pneumo/model/json_io.hpp"

namespace pneumo::model {

nlohmann::json ReadJsonFile(const std::string& path) { return ParseJson(ReadWholeFile(path), path); }

nlohmann::json ParseJson(const std::string& text, const std::string& path) {
  if (std::all_of(text.begin(), text.end(), [](unsigned char c) { return std::isspace(c); })) {
    throw FormatError(path + ": empty file, expected a JSON document");
  }
  // While parsing: no nesting deeper than kMaxJsonDepth (a hostile file 200 000 deep would
  // overflow the stack when the value is destroyed) and no key twice in one object (the last
  // would silently win: "alpha_m": -1, "alpha_m": 20).
  struct Scope {
    std::string pointer;
    std::vector<std::string> keys;
  };
  std::vector<Scope> scopes;
  std::string last_key;
  const auto check = [&](int depth, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
    using Event = nlohmann::json::parse_event_t;
    if ((event == Event::object_start || event == Event::array_start) && depth >= kMaxJsonDepth)
      throw FormatError(path + ": JSON nested deeper than " + std::to_string(kMaxJsonDepth) +
                        " levels (at " + (scopes.empty() ? std::string("/") : scopes.back().pointer) + ")");
    if (event == Event::object_start) {
      const std::string parent = scopes.empty() ? "" : scopes.back().pointer;
      scopes.push_back({scopes.empty() ? "" : parent + "/" + last_key, {}});
    } else if (event == Event::object_end && !scopes.empty()) {
      scopes.pop_back();
    } else if (event == Event::key && !scopes.empty()) {
      last_key = parsed.get<std::string>();
      auto& keys = scopes.back().keys;
      if (std::find(keys.begin(), keys.end(), last_key) != keys.end())
        throw FormatError(path + ": " + scopes.back().pointer + "/" + last_key +
                          ": the key appears twice in its object (which one is meant?)");
      keys.push_back(last_key);
    }
    return true;
  };
  try {
    return nlohmann::json::parse(text, check);
  } catch (const nlohmann::json::parse_error& e) {
    // e.byte counts from 1; locate it as a line for editors.
    const std::size_t end = std::min<std::size_t>(e.byte == 0 ? 0 : e.byte - 1, text.size());
    const auto line =
        1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(end), '\n');
    throw FormatError(Location(path, static_cast<int>(line), "") + ": invalid JSON (byte " +
                      std::to_string(e.byte) + "): " + e.what());
  } catch (const nlohmann::json::out_of_range& e) {
    // A number beyond a double (1e999): "[json.exception.out_of_range.406] number overflow
    // parsing '1e999'", said without the library's prefix.
    std::string what = e.what();
    if (const auto end = what.find("] "); what.starts_with("[json.") && end != std::string::npos)
      what.erase(0, end + 2);
    throw FormatError(path + ": invalid JSON: " + what + " (beyond the range of a double)");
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
