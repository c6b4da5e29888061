#include "text_table.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <system_error>

namespace visionpipe::io {
namespace {

namespace fs = std::filesystem;

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

}  // namespace

TextTableReader::TextTableReader(fs::path file, int header_lines)
    : file_(std::move(file)), header_lines_(header_lines) {
  std::error_code ec;
  if (!fs::is_regular_file(file_, ec)) VP_THROW("'" << file_.string() << "' does not exist or is not a file");
  in_.open(file_, std::ios::binary);
  if (!in_) VP_THROW("cannot open '" << file_.string() << "' for reading");
}

bool TextTableReader::next(std::vector<std::string_view>& fields) {
  fields.clear();
  while (std::getline(in_, text_)) {
    ++line_;
    if (line_ <= header_lines_) continue;
    const std::string_view row = trim(text_);
    if (row.empty() || row.front() == '#') continue;
    if (row.find(',') != std::string_view::npos) {
      size_t begin = 0;
      while (true) {
        const size_t comma = row.find(',', begin);
        fields.push_back(trim(row.substr(begin, comma == std::string_view::npos ? std::string_view::npos : comma - begin)));
        if (comma == std::string_view::npos) break;
        begin = comma + 1;
      }
    } else {
      size_t begin = 0;
      while (begin < row.size()) {
        const size_t end = row.find_first_of(" \t", begin);
        fields.push_back(row.substr(begin, end == std::string_view::npos ? std::string_view::npos : end - begin));
        if (end == std::string_view::npos) break;
        begin = row.find_first_not_of(" \t", end);
      }
    }
    return true;
  }
  if (in_.bad()) fail("read error");
  return false;
}

std::string TextTableReader::where() const { return file_.string() + ":" + std::to_string(line_); }

void TextTableReader::fail(const std::string& message) const { VP_THROW(where() << ": " << message); }

std::vector<std::string> time_unit_names() { return {"ns", "us", "ms", "s"}; }

TimeUnit time_unit(const std::string& name) {
  if (name == "s") return TimeUnit::kSeconds;
  if (name == "ms") return TimeUnit::kMilliseconds;
  if (name == "us") return TimeUnit::kMicroseconds;
  if (name == "ns") return TimeUnit::kNanoseconds;
  VP_THROW("unknown time unit '" << name << "' (units: ns, us, ms, s)");
}

std::optional<std::int64_t> parse_timestamp_ns(std::string_view text, TimeUnit unit) {
  // sign, digits [. digits] [e|E [sign] digits]; the digits are kept as one integer and the
  // decimal point moved by the exponent and the unit, so nothing passes through a double.
  size_t i = 0;
  bool negative = false;
  if (i < text.size() && (text[i] == '+' || text[i] == '-')) negative = text[i++] == '-';
  std::string digits;
  int fraction_digits = 0;
  int digit_count = 0;
  bool seen_point = false;
  for (; i < text.size(); ++i) {
    const char c = text[i];
    if (c >= '0' && c <= '9') {
      ++digit_count;
      if (!(digits.empty() && c == '0')) digits.push_back(c);  // leading zeros carry nothing
      if (seen_point) ++fraction_digits;
    } else if (c == '.' && !seen_point) {
      seen_point = true;
    } else {
      break;
    }
  }
  if (digit_count == 0) return std::nullopt;
  long exponent = 0;
  if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
    ++i;
    const auto [end, ec] = std::from_chars(text.data() + i + (i < text.size() && text[i] == '+' ? 1 : 0),
                                           text.data() + text.size(), exponent);
    if (ec != std::errc() || exponent < -1000 || exponent > 1000) return std::nullopt;
    i = static_cast<size_t>(end - text.data());
  }
  if (i != text.size()) return std::nullopt;
  // value = digits * 10^shift nanoseconds
  const long shift = exponent + static_cast<long>(unit) - fraction_digits;
  if (digits.empty()) return 0;
  const long kept = static_cast<long>(digits.size()) + std::min(shift, 0L);
  if (kept > 19) return std::nullopt;  // beyond int64 before any scaling up
  std::uint64_t value = 0;  // below 10^19 + 1 < 2^64 from here on
  for (long k = 0; k < kept; ++k) value = value * 10 + static_cast<std::uint64_t>(digits[static_cast<size_t>(k)] - '0');
  if (shift < 0 && kept >= 0 && kept < static_cast<long>(digits.size()) && digits[static_cast<size_t>(kept)] >= '5')
    ++value;  // round half away from zero on the first dropped digit
  constexpr auto kMax = static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max());
  for (long k = 0; k < shift; ++k) {
    if (value > kMax / 10) return std::nullopt;
    value *= 10;
  }
  if (value > kMax) return std::nullopt;
  const auto magnitude = static_cast<std::int64_t>(value);
  return negative ? -magnitude : magnitude;
}

std::optional<double> parse_finite_double(std::string_view text) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  double value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::int64_t timestamp_field(const TextTableReader& table, const std::vector<std::string_view>& fields, size_t column,
                             TimeUnit unit, std::string_view what) {
  if (column >= fields.size())
    table.fail("the row has " + std::to_string(fields.size()) + " field(s), the " + std::string(what) +
               " is in column " + std::to_string(column) + " (counted from 0)");
  const auto t = parse_timestamp_ns(fields[column], unit);
  if (!t)
    table.fail(std::string(what) + " '" + std::string(fields[column]) + "' (column " + std::to_string(column) +
               ") is not a number of " + std::string(time_unit_names()[static_cast<size_t>(unit) / 3]) +
               " that fits in 64-bit nanoseconds");
  return *t;
}

double number_field(const TextTableReader& table, const std::vector<std::string_view>& fields, size_t column,
                    std::string_view what) {
  if (column >= fields.size())
    table.fail("the row has " + std::to_string(fields.size()) + " field(s), " + std::string(what) + " is column " +
               std::to_string(column) + " (counted from 0)");
  const auto v = parse_finite_double(fields[column]);
  if (!v)
    table.fail(std::string(what) + " '" + std::string(fields[column]) + "' (column " + std::to_string(column) +
               ") is not a finite number");
  return *v;
}

void IncreasingTimestamps::check(const TextTableReader& table, std::int64_t timestamp_ns) {
  if (previous_ns_ && timestamp_ns <= *previous_ns_)
    table.fail("timestamp " + format_timestamp(timestamp_ns) + (timestamp_ns == *previous_ns_ ? " repeats" : " is before") +
               " that of line " + std::to_string(previous_line_) + " (" + format_timestamp(*previous_ns_) +
               "); timestamps must strictly increase");
  previous_ns_ = timestamp_ns;
  previous_line_ = table.line();
}

std::string format_timestamp(std::int64_t nanoseconds) {
  const bool negative = nanoseconds < 0;
  const unsigned long long magnitude =
      negative ? 0ULL - static_cast<unsigned long long>(nanoseconds) : static_cast<unsigned long long>(nanoseconds);
  char text[48];
  std::snprintf(text, sizeof text, "%s%llu.%09llu s", negative ? "-" : "", magnitude / 1'000'000'000ULL,
                magnitude % 1'000'000'000ULL);
  return text;
}

std::vector<TimedFile> read_timed_file_list(const fs::path& list, const TimedFileListFormat& format,
                                            const fs::path& folder) {
  TextTableReader table(list, format.header_lines);
  IncreasingTimestamps increasing;
  std::vector<TimedFile> rows;
  std::vector<std::string_view> fields;
  const size_t needed = std::max(format.timestamp_column, format.file_column) + 1;
  while (table.next(fields)) {
    if (!format.extra_columns && fields.size() != needed)
      table.fail("expected " + std::to_string(needed) + " fields (timestamp, file name), got " +
                 std::to_string(fields.size()));
    TimedFile row;
    row.timestamp_ns = timestamp_field(table, fields, format.timestamp_column, format.unit, "timestamp");
    increasing.check(table, row.timestamp_ns);
    if (format.file_column >= fields.size())
      table.fail("the row has " + std::to_string(fields.size()) + " field(s), the file name is in column " +
                 std::to_string(format.file_column) + " (counted from 0)");
    const std::string_view name = fields[format.file_column];
    if (name.empty()) table.fail("the file name is empty");
    row.path = folder / fs::path(std::string(name));
    row.line = table.line();
    rows.push_back(std::move(row));
  }
  return rows;
}

void check_listed_file_exists(const fs::path& list, const TimedFile& row) {
  std::error_code ec;
  if (!fs::is_regular_file(row.path, ec))
    VP_THROW(list.string() << ":" << row.line << ": the listed file '" << row.path.string() << "' does not exist");
}

}  // namespace visionpipe::io
