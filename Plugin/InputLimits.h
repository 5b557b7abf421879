#pragma once
// Limits on what a REST caller sends, checked before anything is parsed or looked up: a body
// nested deeply enough crashes jsoncpp's recursive parser (and Orthanc with it), a megabyte
// echoed into an error message floods logs and pages, and an "identifier" with '?', '/' or a
// NUL byte would be spliced into Orthanc REST paths.
#include "Excerpt.h"

#include <cstddef>
#include <string>

namespace disc
{
  constexpr size_t kMaxBodyBytes = 64 * 1024;  // a registration request is well under 2 KB
  constexpr int kMaxJsonDepth = 16;            // the deepest valid request nests 4 levels

  // Throws Exception(BadRequest) when `body` is longer than `maxBytes` or nests arrays and
  // objects deeper than `maxDepth`. A linear scan that skips strings; it does not validate
  // the JSON (the parser does that once the body is known to be small and shallow).
  void CheckJsonBounds(const std::string& body, size_t maxBytes = kMaxBodyBytes, int maxDepth = kMaxJsonDepth);

  // Orthanc's identifiers of patients, studies, series and instances: a SHA-1 written as five
  // groups of eight lowercase hexadecimal digits joined by '-' (44 characters).
  bool IsOrthancId(const std::string& text);

  // Throws Exception(BadRequest) "<what> must be an Orthanc identifier ..., not \"<excerpt>\"".
  void RequireOrthancId(const std::string& text, const std::string& what);
}
