#pragma once
// JSON text as a Json::Value for tests; a parse error fails the calling test.
#include <gtest/gtest.h>
#include <json/reader.h>

#include <memory>
#include <string>

namespace disc
{
  inline Json::Value JsonText(const std::string& text)
  {
    Json::CharReaderBuilder builder;
    std::unique_ptr<Json::CharReader> reader(builder.newCharReader());
    Json::Value value;
    std::string errors;
    EXPECT_TRUE(reader->parse(text.data(), text.data() + text.size(), &value, &errors)) << errors;
    return value;
  }
}
