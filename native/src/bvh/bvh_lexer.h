#pragma once

// Private to the BVH reader: a whitespace tokenizer over one contiguous buffer that knows the line it
// is on, and the number parsing both the hierarchy and the motion rows share.

#include <string>
#include <string_view>

namespace walktune::bvh::detail {

// Parses one number that must fill all of `token`. Accepts what strtod accepts in the C locale for
// decimal numbers (exponents, a leading '.', a leading '+'), but not hex. Returns false for anything
// unparsable or out of range; non-finite values (nan, inf) parse and are left for the caller to judge,
// so that it can say "non-finite" rather than "unparsable".
bool ParseDoubleToken(std::string_view token, double* out);

// Parses a number that starts at `p` and ends at a separator (space, tab, CR, LF) or `end`. Returns the
// pointer just past it, or nullptr when the text there is not a whole number.
const char* ParseDoubleAt(const char* p, const char* end, double* out);

// Shows a token in a message: quoted, shortened when long, with bytes outside printable ASCII
// escaped as \xNN, so that a message stays one readable line whatever the input holds.
std::string Quote(std::string_view token);

// Case-insensitive ASCII comparison for keywords.
bool EqualsNoCase(std::string_view a, std::string_view b);

// Splits BVH text into tokens. '{' and '}' are tokens of their own even when glued to a word, so that
// "End Site{" reads as it would with a space.
class Lexer {
 public:
  Lexer(std::string_view text, const std::string& source);

  // Next token, or an empty view at the end of the text. Throws walktune::Error on binary data.
  std::string_view Next();

  // The token Next() would return, without consuming it.
  std::string_view Peek();

  // 1-based line of the token Next() returned last; at the end of the text, still that of the last
  // token.
  int line() const { return token_line_; }

  // Skips the rest of the current line; returns false when it held anything but whitespace.
  bool SkipRestOfLine();

  // Position after the current line, where line-oriented parsing (the motion rows) continues.
  const char* position() const { return p_; }
  const char* end() const { return end_; }
  int current_line() const { return line_; }

  [[noreturn]] void Fail(int line, const std::string& message) const;

 private:
  const char* p_;
  const char* end_;
  int line_ = 1;
  int token_line_ = 1;
  const std::string& source_;
};

}  // namespace walktune::bvh::detail
