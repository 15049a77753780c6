// Reading numeric columns from CSV files (RFC 4180: commas, optional double quotes, a header
// row). Errors name the file, the line and the column.
#pragma once

#include <string>
#include <vector>

#include "core/status.h"

namespace bionic {

struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<int> line_numbers;  // 1-based source line of each row
  std::string source;             // file name, for messages

  // Index of a header column, or NotFound naming the columns that exist.
  StatusOr<size_t> Column(const std::string& name) const;
  // The column parsed as finite doubles; an empty, non-numeric, NaN or infinite cell is an
  // error naming its line.
  StatusOr<std::vector<double>> Numbers(const std::string& name) const;
};

StatusOr<CsvTable> ParseCsv(const std::string& text, const std::string& source);
StatusOr<CsvTable> ReadCsvFile(const std::string& path);

}  // namespace bionic
