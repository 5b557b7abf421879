#pragma once
// Small conversions shared by the JSON the CLI and the plugin write.
#include <json/value.h>

#include <cmath>

namespace disc
{
  // A number, or null where it is NaN ("derived", "not applicable") or infinite.
  inline Json::Value FiniteOrNull(double value)
  {
    return std::isfinite(value) ? Json::Value(value) : Json::Value(Json::nullValue);
  }

  // A JSON array of integers (any container of int).
  template <typename Ints>
  Json::Value IntArray(const Ints& values)
  {
    Json::Value array(Json::arrayValue);
    for (int v : values)
    {
      array.append(v);
    }
    return array;
  }
}
