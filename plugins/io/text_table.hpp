// Plain-text tables of recorded data sets (EuRoC/ASL CSV files, TUM lists and trajectories, IMU
// logs), shared by the recorded-data sources of this plugin: rows read one at a time, comment and
// blank lines skipped, fields split, timestamps parsed exactly, and every complaint naming
// file:line.
#pragma once

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <visionpipe/visionpipe.hpp>

namespace visionpipe::io {

// Reads a table row by row. A row's fields are split at commas, or at runs of spaces and tabs when
// the row has no comma (TUM's lists), and trimmed. Lines that are empty or start with '#' (after
// blanks) are skipped, as are the first `header_lines` lines of the file whatever they hold.
class TextTableReader {
 public:
  // Throws naming `file` when it does not exist or cannot be read.
  explicit TextTableReader(std::filesystem::path file, int header_lines = 0);

  // The next data row, false at the end of the file. The fields stay valid until the next call.
  bool next(std::vector<std::string_view>& fields);
  const std::filesystem::path& file() const { return file_; }
  int line() const { return line_; }  // 1-based number of the row last read
  // "file:line" of the row last read.
  std::string where() const;
  [[noreturn]] void fail(const std::string& message) const;

 private:
  std::filesystem::path file_;
  std::ifstream in_;
  int header_lines_ = 0;
  int line_ = 0;
  std::string text_;
};

// Units a table writes its timestamps in, as the power of ten of nanoseconds per unit.
enum class TimeUnit : int { kNanoseconds = 0, kMicroseconds = 3, kMilliseconds = 6, kSeconds = 9 };

// "ns", "us", "ms", "s", the `timestamp_unit` parameter's choices.
std::vector<std::string> time_unit_names();
TimeUnit time_unit(const std::string& name);

// A decimal number of `unit` ("1403715273.262143", "1403715273262142976", "1.4e9") as whole
// nanoseconds, exactly (digits below a nanosecond are rounded to the nearest): a double has only
// about 0.2 us of resolution at today's epoch seconds. nullopt when the text is no number or the
// value does not fit in 64 bits of nanoseconds.
std::optional<std::int64_t> parse_timestamp_ns(std::string_view text, TimeUnit unit);

// A finite decimal number, nullopt otherwise (words, "nan", "inf", trailing characters).
std::optional<double> parse_finite_double(std::string_view text);

// The timestamp of a row of `table`, read from field `column`; fails naming file:line.
std::int64_t timestamp_field(const TextTableReader& table, const std::vector<std::string_view>& fields,
                             size_t column, TimeUnit unit, std::string_view what);
// A finite number from field `column`; fails naming file:line and `what`.
double number_field(const TextTableReader& table, const std::vector<std::string_view>& fields, size_t column,
                    std::string_view what);

// Timestamps of one table must strictly increase: replay order is time order, and two rows at one
// time would be two packets on one port in one call.
class IncreasingTimestamps {
 public:
  // Fails naming file:line of both rows when `timestamp_ns` is not after the previous row's.
  void check(const TextTableReader& table, std::int64_t timestamp_ns);

 private:
  std::optional<std::int64_t> previous_ns_;
  int previous_line_ = 0;
};

// `nanoseconds` as readable seconds for messages: "1403715273.262142976 s".
std::string format_timestamp(std::int64_t nanoseconds);

// One row of a list of timestamped files (EuRoC's cam*/data.csv, TUM's rgb.txt): where it was
// listed, for messages.
struct TimedFile {
  std::int64_t timestamp_ns = 0;
  std::filesystem::path path;  // the file, resolved against the list's folder
  int line = 0;                // line of the list
};

// Where a list of timestamped files keeps its fields. The defaults are EuRoC's cam*/data.csv and
// TUM's rgb.txt: exactly two fields, "timestamp, file name".
struct TimedFileListFormat {
  TimeUnit unit = TimeUnit::kNanoseconds;
  size_t timestamp_column = 0;
  size_t file_column = 1;
  int header_lines = 0;         // lines skipped at the top whatever they hold ('#' lines always are)
  bool extra_columns = false;  // rows may hold further fields (ignored); else exactly the two
};

// Every row of a list "timestamp, file name" (comma or blank separated) laid out as `format` says,
// timestamps strictly increasing, file names resolved against `folder`. Files are not checked here.
std::vector<TimedFile> read_timed_file_list(const std::filesystem::path& list, const TimedFileListFormat& format,
                                            const std::filesystem::path& folder);
inline std::vector<TimedFile> read_timed_file_list(const std::filesystem::path& list, TimeUnit unit,
                                                   const std::filesystem::path& folder) {
  return read_timed_file_list(list, TimedFileListFormat{.unit = unit}, folder);
}

// The `start` / `limit` parameters of a source (limit 0 = all) applied to `rows`; fails when start
// skips every row ("start = 5 skips all 3 <what>").
template <class Row>
std::vector<Row> select_rows(std::vector<Row> rows, int start, int limit, const std::string& what) {
  const auto first = static_cast<size_t>(start);
  if (first >= rows.size()) VP_THROW("start = " << start << " skips all " << rows.size() << " " << what);
  const size_t end = limit > 0 ? std::min(rows.size(), first + static_cast<size_t>(limit)) : rows.size();
  rows.erase(rows.begin() + static_cast<std::ptrdiff_t>(end), rows.end());
  rows.erase(rows.begin(), rows.begin() + static_cast<std::ptrdiff_t>(first));
  return rows;
}

// Fails naming the list's file:line when a listed file does not exist.
void check_listed_file_exists(const std::filesystem::path& list, const TimedFile& row);

}  // namespace visionpipe::io
