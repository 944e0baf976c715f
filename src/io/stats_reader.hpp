#pragma once
// stats.csv read back (the columns are documented in io/stats_writer.hpp): the table of a run,
// column by column, for plots and comparisons of runs.

#include <span>
#include <string>
#include <vector>

namespace mixsph {

class StatsTable {
 public:
  // Reads a stats.csv; throws InputError naming the file (and line) if it is missing or
  // malformed. A value that does not parse as a number (e.g. "nan") reads as NaN.
  static StatsTable read(const std::string& path);
  // Parses the text of a stats.csv; `source` names it in messages.
  static StatsTable parse(const std::string& text, const std::string& source);

  const std::vector<std::string>& names() const { return names_; }
  std::size_t rows() const { return rows_; }
  bool has(const std::string& name) const;
  // The values of a column, one per row; throws InputError naming the file and the column.
  std::span<const double> column(const std::string& name) const;
  // Where the column sits, 0-based from the left; throws InputError like column().
  std::size_t index(const std::string& name) const;
  // Phases recorded: the number of volume_rel_error_k columns.
  std::size_t phaseCount() const;
  const std::string& source() const { return source_; }

 private:
  std::string source_;
  std::vector<std::string> names_;
  std::vector<std::vector<double>> columns_;
  std::size_t rows_ = 0;
};

}  // namespace mixsph
