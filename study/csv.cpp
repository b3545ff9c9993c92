#include "study/csv.hpp"

#include "core/number_text.hpp"

#include <charconv>
#include <cmath>

namespace deconflict::csv {

std::string field(std::string_view text) {
  if (text.find_first_of(",\"") == std::string_view::npos) return std::string(text);
  std::string quoted = "\"";
  for (const char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  quoted += '"';
  return quoted;
}

std::string number(double value) { return format_number(value); }

std::string number(long long value) { return std::to_string(value); }

std::string number(const std::optional<double>& value) { return value ? number(*value) : std::string(); }

std::string join(const std::vector<std::string>& fields) {
  std::string row;
  for (std::size_t k = 0; k < fields.size(); ++k) {
    if (k > 0) row += ',';
    row += fields[k];
  }
  return row;
}

std::optional<std::vector<std::string>> split(std::string_view row) {
  std::vector<std::string> fields(1);
  std::size_t k = 0;
  while (k < row.size()) {
    std::string& current = fields.back();
    if (row[k] == '"' && current.empty()) {
      ++k;
      bool closed = false;
      while (k < row.size()) {
        if (row[k] == '"') {
          if (k + 1 < row.size() && row[k + 1] == '"') {
            current += '"';
            k += 2;
            continue;
          }
          closed = true;
          ++k;
          break;
        }
        current += row[k++];
      }
      if (!closed || (k < row.size() && row[k] != ',')) return std::nullopt;
      if (k < row.size()) {  // the comma after the closing quote
        fields.emplace_back();
        ++k;
      }
      continue;
    }
    if (row[k] == ',') {
      fields.emplace_back();
    } else if (row[k] == '"') {
      return std::nullopt;  // a quote inside an unquoted field
    } else {
      current += row[k];
    }
    ++k;
  }
  return fields;
}

bool scan(std::string_view row, std::vector<std::string_view>& fields) {
  fields.clear();
  std::size_t k = 0;
  while (true) {
    const std::size_t begin = k;
    if (k < row.size() && row[k] == '"') {
      ++k;
      while (true) {
        if (k >= row.size()) return false;  // unterminated
        if (row[k] == '"') {
          if (k + 1 < row.size() && row[k + 1] == '"') {
            k += 2;
            continue;
          }
          ++k;
          break;
        }
        ++k;
      }
      if (k < row.size() && row[k] != ',') return false;
    } else {
      while (k < row.size() && row[k] != ',') {
        if (row[k] == '"') return false;
        ++k;
      }
    }
    fields.push_back(row.substr(begin, k - begin));
    if (k >= row.size()) return true;
    ++k;  // the comma
  }
}

std::optional<double> to_double(std::string_view text) {
  if (text.empty()) return std::nullopt;
  double value = 0.0;
  const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
  if (result.ec != std::errc() || result.ptr != text.data() + text.size()) return std::nullopt;
  return value;
}

std::optional<long long> to_integer(std::string_view text) {
  if (text.empty()) return std::nullopt;
  long long value = 0;
  const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
  if (result.ec != std::errc() || result.ptr != text.data() + text.size()) return std::nullopt;
  return value;
}

}  // namespace deconflict::csv
