#include "bvh_lexer.h"

#include <charconv>
#include <cstdio>
#include <system_error>

#include "walktune/error.h"

namespace walktune::bvh::detail {
namespace {

inline bool IsSeparator(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

// Bytes below 0x20 other than the usual whitespace, and DEL, never occur in BVH text; seeing one means
// the file is binary (or corrupt), and saying so beats a confusing "unexpected token" later.
inline bool IsControl(unsigned char c) {
  return (c < 0x20 && c != '\t' && c != '\r' && c != '\n') || c == 0x7f;
}

}  // namespace

const char* ParseDoubleAt(const char* p, const char* end, double* out) {
  // from_chars rejects a leading '+', which some exporters write; accept it only before a digit or
  // '.', so that "+-1" stays an error.
  if (p < end && *p == '+' && p + 1 < end && ((p[1] >= '0' && p[1] <= '9') || p[1] == '.')) ++p;
  const std::from_chars_result r = std::from_chars(p, end, *out, std::chars_format::general);
  if (r.ec != std::errc()) return nullptr;
  if (r.ptr != end && !IsSeparator(*r.ptr)) return nullptr;
  return r.ptr;
}

bool ParseDoubleToken(std::string_view token, double* out) {
  if (token.empty()) return false;
  const char* end = token.data() + token.size();
  return ParseDoubleAt(token.data(), end, out) == end;
}

std::string Quote(std::string_view token) {
  constexpr size_t kMaxShown = 40;
  std::string out = "'";
  for (size_t i = 0; i < token.size() && i < kMaxShown; ++i) {
    const unsigned char c = static_cast<unsigned char>(token[i]);
    if (c < 0x20 || c >= 0x7f || c == '\'' || c == '\\') {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    } else {
      out += static_cast<char>(c);
    }
  }
  if (token.size() > kMaxShown) out += "...";
  return out + "'";
}

bool EqualsNoCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    char x = a[i], y = b[i];
    if (x >= 'A' && x <= 'Z') x = char(x - 'A' + 'a');
    if (y >= 'A' && y <= 'Z') y = char(y - 'A' + 'a');
    if (x != y) return false;
  }
  return true;
}

Lexer::Lexer(std::string_view text, const std::string& source)
    : p_(text.data()), end_(text.data() + text.size()), source_(source) {
  // A UTF-8 byte order mark is harmless text metadata some Windows editors add.
  if (text.size() >= 3 && static_cast<unsigned char>(text[0]) == 0xef &&
      static_cast<unsigned char>(text[1]) == 0xbb && static_cast<unsigned char>(text[2]) == 0xbf)
    p_ += 3;
  // Binary files usually say so in their first bytes (a NUL, an ESC, a format's magic); looking there
  // once gives "binary data" instead of a puzzling complaint about the first token.
  constexpr size_t kSniffBytes = 4096;
  int line = 1;
  for (const char* q = p_; q < end_ && q < p_ + kSniffBytes; ++q) {
    if (*q == '\n') ++line;
    if (IsControl(static_cast<unsigned char>(*q))) {
      char buf[96];
      std::snprintf(buf, sizeof buf, "binary data (byte 0x%02x): this is not a BVH text file",
                    static_cast<unsigned char>(*q));
      Fail(line, buf);
    }
  }
}

void Lexer::Fail(int line, const std::string& message) const { throw Error(source_, line, message); }

std::string_view Lexer::Next() {
  while (p_ < end_ && IsSeparator(*p_)) {
    if (*p_ == '\n') ++line_;
    ++p_;
  }
  // At the end of the text the line stays that of the last token, so "file ends early" points at
  // the last line that holds anything rather than at a line past the end.
  if (p_ == end_) return {};
  token_line_ = line_;
  if (IsControl(static_cast<unsigned char>(*p_))) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "binary data (byte 0x%02x): this is not a BVH text file",
                  static_cast<unsigned char>(*p_));
    Fail(line_, buf);
  }
  const char* start = p_;
  if (*p_ == '{' || *p_ == '}') {
    ++p_;
    return {start, 1};
  }
  while (p_ < end_ && !IsSeparator(*p_) && *p_ != '{' && *p_ != '}') {
    if (IsControl(static_cast<unsigned char>(*p_))) break;
    ++p_;
  }
  return {start, size_t(p_ - start)};
}

std::string_view Lexer::Peek() {
  const char* p = p_;
  const int line = line_;
  const int token_line = token_line_;
  const std::string_view token = Next();
  p_ = p;
  line_ = line;
  token_line_ = token_line;
  return token;
}

bool Lexer::SkipRestOfLine() {
  bool blank = true;
  while (p_ < end_ && *p_ != '\n') {
    if (!IsSeparator(*p_)) blank = false;
    ++p_;
  }
  if (p_ < end_) {
    ++p_;
    ++line_;
  }
  return blank;
}

}  // namespace walktune::bvh::detail
