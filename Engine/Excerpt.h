#pragma once
// Input quoted in an error message: a caller's text can be a megabyte or hold control bytes,
// and a message echoes it into logs, job contents and pages.
#include <cstddef>
#include <string>

namespace disc
{
  constexpr size_t kMaxQuotedCharacters = 100;

  // `text` for a message: at most kMaxQuotedCharacters characters, bytes outside printable
  // ASCII (and '"', '\\') written as \xNN, and "... (N bytes)" when cut.
  std::string Excerpt(const std::string& text);
}
