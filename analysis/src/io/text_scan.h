// SPDX-License-Identifier: GPL-2.0-only
// Scanning helpers of the dump reader (internal to io/): blanks, tokens and numbers
// parsed from a buffer with std::from_chars (no iostreams, no locale).
#pragma once
#include <charconv>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace bga::scan {

inline bool is_space(char c)
{
  return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
}

inline std::string_view trim(std::string_view s)
{
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

inline std::vector<std::string_view> split_ws(std::string_view s)
{
  std::vector<std::string_view> out;
  size_t i = 0, n = s.size();
  while (i < n) {
    while (i < n && is_space(s[i])) ++i;
    size_t j = i;
    while (j < n && !is_space(s[j])) ++j;
    if (j > i) out.push_back(s.substr(i, j - i));
    i = j;
  }
  return out;
}

// At most maxlen characters of s for an error message, non-printable ones as '?'.
inline std::string printable(std::string_view s, size_t maxlen = 60)
{
  std::string out;
  for (char c : s.substr(0, maxlen)) out += (c >= 32 && c < 127) ? c : '?';
  if (s.size() > maxlen) out += "...";
  return out;
}

// Parses a double at p (an optional '+' first); returns the pointer past it or nullptr.
inline const char *parse_double(const char *p, const char *e, double &v)
{
  if (p < e && *p == '+') ++p;
  auto r = std::from_chars(p, e, v);
  if (r.ec == std::errc::result_out_of_range) {
    // denormal/overflow: fall back to strtod semantics (inf / 0) on a copy
    std::string tmp(p, static_cast<size_t>(r.ptr - p));
    v = std::strtod(tmp.c_str(), nullptr);
    return r.ptr;
  }
  if (r.ec != std::errc()) return nullptr;
  return r.ptr;
}

// The whole of s (blanks around it allowed, an optional '+') as an int64.
inline bool parse_int64(std::string_view s, int64_t &v)
{
  s = trim(s);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size() && !s.empty();
}

inline bool ends_with(const std::string &s, const char *suf)
{
  size_t n = std::char_traits<char>::length(suf);
  return s.size() >= n && s.compare(s.size() - n, n, suf) == 0;
}

}    // namespace bga::scan
