#pragma once
// Line and token reading over text in memory, for the mesh file parsers (mesh_readers.hpp).
// Every read consumes input, so loops driven by counts read from a file end with the file.
// Throws std::runtime_error("line N: ...") on a missing or malformed number.
#include <charconv>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>

namespace anisometric::detail {

class TextScanner {
 public:
  explicit TextScanner(std::string_view text) : text_(text) {}

  bool at_end() const { return pos_ >= text_.size(); }
  std::size_t line_number() const { return line_; }
  std::size_t remaining() const { return text_.size() - pos_; }

  // The next line without its end of line and surrounding blanks; false at the end.
  bool next_line(std::string_view& line) {
    if (at_end()) return false;
    const std::size_t end = text_.find('\n', pos_);
    const std::size_t stop = end == std::string_view::npos ? text_.size() : end;
    line = trim(text_.substr(pos_, stop - pos_));
    pos_ = stop == text_.size() ? stop : stop + 1;
    ++line_;
    return true;
  }
  std::string_view line(const char* what) {
    std::string_view l;
    if (!next_line(l)) fail(std::string("the file ends before ") + what);
    return l;
  }
  // The next non-blank token across lines (medit files put counts on their own lines).
  std::string_view token(const char* what) {
    for (;;) {
      while (pos_ < text_.size() && is_blank(text_[pos_])) {
        if (text_[pos_] == '\n') ++line_;
        ++pos_;
      }
      if (at_end()) fail(std::string("the file ends before ") + what);
      if (text_[pos_] != '#') break;
      while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;  // medit comment
    }
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !is_blank(text_[pos_])) ++pos_;
    return text_.substr(start, pos_ - start);
  }

  [[noreturn]] void fail(const std::string& why) const {
    throw std::runtime_error("line " + std::to_string(line_) + ": " + why);
  }

  static bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f'; }
  static std::string_view trim(std::string_view s) {
    while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
    while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
    return s;
  }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t line_ = 0;
};

// Splits a line into blank-separated fields, one at a time.
class Fields {
 public:
  Fields(std::string_view line, const TextScanner& where) : rest_(line), where_(where) {}
  bool empty() { skip(); return rest_.empty(); }
  std::string_view next(const char* what) {
    skip();
    if (rest_.empty()) where_.fail(std::string("missing ") + what);
    std::size_t n = 0;
    while (n < rest_.size() && !TextScanner::is_blank(rest_[n])) ++n;
    const std::string_view f = rest_.substr(0, n);
    rest_.remove_prefix(n);
    return f;
  }
  std::string_view rest() { skip(); return rest_; }

 private:
  void skip() { while (!rest_.empty() && TextScanner::is_blank(rest_.front())) rest_.remove_prefix(1); }
  std::string_view rest_;
  const TextScanner& where_;
};

inline double to_double(std::string_view s, const TextScanner& where, const char* what) {
  double v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size())
    where.fail(std::string(what) + " '" + std::string(s.substr(0, 40)) + "' is not a number");
  return v;
}

// An integer in [lo, hi]; anything else (sign, overflow, text) is an error naming `what`.
inline std::int64_t to_int(std::string_view s, const TextScanner& where, const char* what, std::int64_t lo,
                           std::int64_t hi) {
  std::int64_t v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() || v < lo || v > hi)
    where.fail(std::string(what) + " '" + std::string(s.substr(0, 40)) + "' is not an integer in [" +
               std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return v;
}

}  // namespace anisometric::detail
