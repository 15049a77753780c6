#include "core/csv.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace bionic {
namespace {

std::string Trim(const std::string& s) {
  const size_t begin = s.find_first_not_of(" \t\r");
  if (begin == std::string::npos) return "";
  const size_t end = s.find_last_not_of(" \t\r");
  return s.substr(begin, end - begin + 1);
}

// Splits one record; quoted fields may contain commas and doubled quotes.
StatusOr<std::vector<std::string>> SplitRecord(const std::string& line, const std::string& where) {
  std::vector<std::string> fields;
  std::string field;
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.push_back(Trim(field));
      field.clear();
    } else {
      field += c;
    }
  }
  if (quoted) return Status::InvalidArgument(where + ": unterminated quoted field");
  fields.push_back(Trim(field));
  return fields;
}

}  // namespace

StatusOr<size_t> CsvTable::Column(const std::string& name) const {
  for (size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return i;
  }
  std::string names;
  for (const std::string& h : header) names += (names.empty() ? "" : ", ") + h;
  return Status::NotFound(source + ": no column '" + name + "' (columns: " + names + ")");
}

StatusOr<std::vector<double>> CsvTable::Numbers(const std::string& name) const {
  StatusOr<size_t> column = Column(name);
  if (!column.ok()) return column.status();
  std::vector<double> values;
  values.reserve(rows.size());
  for (size_t r = 0; r < rows.size(); ++r) {
    const std::string& cell = rows[r][*column];
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(cell.c_str(), &end);
    if (cell.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(v)) {
      return Status::InvalidArgument(source + " line " + std::to_string(line_numbers[r]) +
                                     ": column '" + name + "' has '" + cell +
                                     "', not a finite number");
    }
    values.push_back(v);
  }
  return values;
}

StatusOr<CsvTable> ParseCsv(const std::string& text, const std::string& source) {
  CsvTable table;
  table.source = source;
  std::istringstream in(text);
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (Trim(line).empty()) continue;
    const std::string where = source + " line " + std::to_string(line_number);
    StatusOr<std::vector<std::string>> fields = SplitRecord(line, where);
    if (!fields.ok()) return fields.status();
    if (table.header.empty()) {
      table.header = *fields;
      continue;
    }
    if (fields->size() != table.header.size()) {
      return Status::InvalidArgument(where + ": " + std::to_string(fields->size()) +
                                     " fields, the header has " +
                                     std::to_string(table.header.size()));
    }
    table.rows.push_back(std::move(fields).value());
    table.line_numbers.push_back(line_number);
  }
  if (table.header.empty()) return Status::InvalidArgument(source + ": empty file, no header");
  return table;
}

StatusOr<CsvTable> ReadCsvFile(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) return Status::NotFound("cannot open " + path);
  std::ostringstream content;
  content << file.rdbuf();
  return ParseCsv(content.str(), path);
}

}  // namespace bionic
