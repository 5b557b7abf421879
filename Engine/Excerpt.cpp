#include "Excerpt.h"

#include <cstdio>

namespace disc
{
  std::string Excerpt(const std::string& text)
  {
    std::string out;
    size_t shown = 0;
    for (; shown < text.size() && shown < kMaxQuotedCharacters; shown++)
    {
      const unsigned char c = static_cast<unsigned char>(text[shown]);
      if (c < 0x20 || c >= 0x7f || c == '"' || c == '\\')
      {
        char escaped[8];
        std::snprintf(escaped, sizeof(escaped), "\\x%02x", c);
        out += escaped;
      }
      else
      {
        out += static_cast<char>(c);
      }
    }
    if (shown < text.size())
    {
      out += "... (" + std::to_string(text.size()) + " bytes)";
    }
    return out;
  }
}
