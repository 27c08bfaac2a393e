#pragma once

#include <stdexcept>
#include <string>

namespace walktune {

// The one exception type the core throws for bad input. It carries where the problem is (a file and a
// 1-based line, either may be empty/0) and a message in words a user can act on. what() gives
// "file:line: message" (or the parts that are known), which is the one-line form the CLI prints.
class Error : public std::runtime_error {
 public:
  Error(std::string file, int line, std::string message);
  explicit Error(std::string message) : Error("", 0, std::move(message)) {}

  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& message() const { return message_; }

 private:
  static std::string Format(const std::string& file, int line, const std::string& message);
  std::string file_;
  int line_;
  std::string message_;
};

}  // namespace walktune
