#include "walktune/error.h"

namespace walktune {

Error::Error(std::string file, int line, std::string message)
    : std::runtime_error(Format(file, line, message)),
      file_(std::move(file)),
      line_(line),
      message_(std::move(message)) {}

std::string Error::Format(const std::string& file, int line, const std::string& message) {
  std::string out;
  if (!file.empty()) out += file;
  if (line > 0) out += (out.empty() ? "line " : ":") + std::to_string(line);
  if (!out.empty()) out += ": ";
  return out + message;
}

}  // namespace walktune
