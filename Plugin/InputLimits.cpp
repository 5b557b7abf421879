#include "InputLimits.h"

#include "Exception.h"

namespace disc
{
  void CheckJsonBounds(const std::string& body, size_t maxBytes, int maxDepth)
  {
    if (body.size() > maxBytes)
    {
      throw Exception(ErrorKind::BadRequest, "The body has " + std::to_string(body.size()) + " bytes; at most " +
                                               std::to_string(maxBytes) + " are accepted");
    }
    int depth = 0;
    bool inString = false;
    for (size_t i = 0; i < body.size(); i++)
    {
      const char c = body[i];
      if (inString)
      {
        if (c == '\\')
        {
          i++;  // the escaped character cannot end the string
        }
        else if (c == '"')
        {
          inString = false;
        }
      }
      else if (c == '"')
      {
        inString = true;
      }
      else if (c == '[' || c == '{')
      {
        if (++depth > maxDepth)
        {
          throw Exception(ErrorKind::BadRequest, "The body nests arrays and objects more than " +
                                                   std::to_string(maxDepth) + " levels deep");
        }
      }
      else if (c == ']' || c == '}')
      {
        depth--;
      }
    }
  }

  bool IsOrthancId(const std::string& text)
  {
    if (text.size() != 44)
    {
      return false;
    }
    for (size_t i = 0; i < text.size(); i++)
    {
      const char c = text[i];
      const bool separator = i % 9 == 8;
      if (separator ? c != '-' : !((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f')))
      {
        return false;
      }
    }
    return true;
  }

  void RequireOrthancId(const std::string& text, const std::string& what)
  {
    if (!IsOrthancId(text))
    {
      throw Exception(ErrorKind::BadRequest, what + " must be an Orthanc identifier (five groups of 8 lowercase "
                                                    "hexadecimal digits joined by '-'), not \"" + Excerpt(text) + "\"");
    }
  }
}
