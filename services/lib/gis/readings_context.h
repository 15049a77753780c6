// What a reading means outside the system: the session's name, the variable and its unit, and
// each person's name. Every export (CSV, GeoJSON, GeoPackage) carries them in every row, so a
// table opened alone in a spreadsheet or QGIS says what it holds.
#pragma once

#include <map>
#include <string>

namespace bionic::gis {

struct ReadingsContext {
  std::string session_name, variable, unit;
  std::map<std::string, std::string> person;  // agent id → display name

  // The person's name, empty when the agent has none.
  std::string PersonOf(const std::string& agent_id) const {
    auto found = person.find(agent_id);
    return found == person.end() ? "" : found->second;
  }
};

}  // namespace bionic::gis
