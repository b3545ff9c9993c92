#include "core/limits.hpp"

namespace deconflict::limits {

std::string name_problem(const std::string& text) {
  if (text.size() > kNameLength)
    return "must be at most " + std::to_string(kNameLength) + " bytes, got " + std::to_string(text.size());
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte < 0x20 || byte == 0x7f) return "must not hold control characters (byte " + std::to_string(byte) + ")";
  }
  return {};
}

}  // namespace deconflict::limits
