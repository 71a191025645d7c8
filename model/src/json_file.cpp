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
  } catch (const nlohmann::json::out_of_range& e) {
    // 406: a number too large for a double ("number overflow parsing '1e400'"). The library
    // gives no position; the token is in its message, so find it in the text for the line.
    const std::string what = e.what();
    const auto open = what.find('\'');
    const auto close = open == std::string::npos ? open : what.find('\'', open + 1);
    const std::string token =
        close == std::string::npos ? std::string() : what.substr(open + 1, close - open - 1);
    const auto at = token.empty() ? std::string::npos : text.find(token);
    const auto line = at == std::string::npos
                          ? 0
                          : 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n');
    throw FormatError(Location(path, static_cast<int>(line), "") + ": the number " +
                      (token.empty() ? std::string("in this file") : token) +
                      " is out of the range of a double (magnitude above 1.8e308)");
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
