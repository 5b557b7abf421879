#include "RegistrationRequest.h"

#include "Exception.h"
#include "FakeStore.h"
#include "InputLimits.h"

#include <gtest/gtest.h>

#include <cctype>
#include <cstdio>

namespace disc
{
  namespace
  {
    // An Orthanc-form identifier spelling `name` in hexadecimal (names of up to 20 characters).
    std::string Id(const std::string& name)
    {
      std::string hex;
      for (unsigned char c : name)
      {
        char two[3];
        std::snprintf(two, sizeof(two), "%02x", c);
        hex += two;
      }
      hex = std::string(40 - hex.size(), '0') + hex;
      std::string id;
      for (size_t group = 0; group < 5; group++)
      {
        id += (group ? "-" : "") + hex.substr(8 * group, 8);
      }
      return id;
    }

    // `text` with every "$name" replaced by Id(name) (names: letters, digits and '-').
    std::string WithIds(const std::string& text)
    {
      std::string out;
      for (size_t i = 0; i < text.size(); i++)
      {
        if (text[i] != '$')
        {
          out += text[i];
          continue;
        }
        size_t end = i + 1;
        while (end < text.size() && (std::isalnum(static_cast<unsigned char>(text[end])) || text[end] == '-'))
        {
          end++;
        }
        out += Id(text.substr(i + 1, end - i - 1));
        i = end - 1;
      }
      return out;
    }

    class RegistrationRequestTest : public ::testing::Test
    {
    protected:
      void SetUp() override
      {
        config_ = DefaultConfiguration();
        config_.parameters.maxIterationsPerLevel = 77;
        store_.AddSeries(Id("ct"), "p1", "CT", "Planning");
        store_.AddSeries(Id("cbct"), "p1", "CT", "CBCT", "Varian Medical Systems");
        store_.AddSeries(Id("mr"), "p1", "MR", "T2");
        store_.AddSeries(Id("cbct-p2"), "p2", "CT", "CBCT", "Varian Medical Systems");
        store_.AddSeries(Id("ct-bare"), "p1", "CT", "Planning, no structures");
        store_.AddSeries(Id("cbct-plain"), "p1", "CT", "Pelvis kV", "Acme");  // no CBCT rule matches
        StoredSeries& corrected = store_.AddSeries(Id("corrected"), "p1", "CT", "DISC corrected CBCT of CBCT (series 2)",
                                                   "Varian Medical Systems");
        corrected.imageType = "DERIVED\\SECONDARY\\AXIAL";
        // Renamed and made ORIGINAL by another system: only the equipment tells / only the mark.
        StoredSeries& renamed =
          store_.AddSeries(Id("renamed"), "p1", "CT", "CBCT fx1 renamed", "Varian Medical Systems");
        renamed.contributingManufacturers = {"Varian Medical Systems", "DISC-Orthanc"};
        StoredSeries& marked = store_.AddSeries(Id("marked"), "p1", "CT", "CBCT fx1 renamed", "Varian Medical Systems");
        marked.hasOutputMark = true;
        store_.AddStructureSet(Id("rt"), "p1", "1.2.3." + Id("ct"));
        store_.AddStructureSet(Id("rt-other-ct"), "p1", "1.2.3.ct-bare-not");
        store_.AddStructureSet(Id("rt-p2"), "p2", "1.2.3." + Id("ct"));
      }

      RegistrationRequest Parse(const std::string& body)
      {
        return ParseRegistrationRequest(WithIds(body), store_, config_);
      }

      // The message of the Exception `body` (with "$name" identifiers) throws ("" when accepted).
      std::string ErrorOf(const std::string& body)
      {
        try
        {
          ParseRegistrationRequest(WithIds(body), store_, config_);
        }
        catch (const Exception& e)
        {
          EXPECT_TRUE(e.GetKind() == ErrorKind::BadRequest || e.GetKind() == ErrorKind::BadParameter) << e.what();
          return e.what();
        }
        return "";
      }

      FakeStore store_;
      Configuration config_;
    };
  }

  TEST_F(RegistrationRequestTest, MinimalRequestUsesConfiguredParametersAndTheCtsRtstruct)
  {
    const RegistrationRequest r = Parse(R"({"CT": "$ct", "CBCT": "$cbct"})");
    EXPECT_EQ(Id("ct"), r.ct.id);
    EXPECT_EQ(Id("cbct"), r.cbct.id);
    ASSERT_TRUE(r.structureSet.has_value());
    EXPECT_EQ(Id("rt"), r.structureSet->instanceId);
    EXPECT_FALSE(r.force);
    EXPECT_EQ(77, r.parameters.maxIterationsPerLevel);
    EXPECT_FALSE(r.synchronous);
    EXPECT_EQ(0, r.priority);
  }

  TEST_F(RegistrationRequestTest, OptionsAndOverrides)
  {
    const RegistrationRequest r = Parse(
      R"({"CT": "$ct", "CBCT": "$cbct", "RTSTRUCT": null, "Synchronous": true, "Priority": 7,
          "Parameters": {"MaxIterationsPerLevel": 5, "Device": "cpu", "Rigid": {"Enabled": false}}})");
    EXPECT_FALSE(r.structureSet.has_value());
    EXPECT_TRUE(r.synchronous);
    EXPECT_EQ(7, r.priority);
    EXPECT_EQ(5, r.parameters.maxIterationsPerLevel);
    EXPECT_EQ(DeviceChoice::Cpu, r.parameters.device);
    EXPECT_FALSE(r.parameters.rigid.enabled);
  }

  TEST_F(RegistrationRequestTest, MalformedBodies)
  {
    EXPECT_NE(std::string::npos, ErrorOf("{\"CT\": ").find("not valid JSON"));
    EXPECT_NE(std::string::npos, ErrorOf("").find("not valid JSON"));
    EXPECT_NE(std::string::npos, ErrorOf("[1, 2]").find("JSON object"));
    EXPECT_NE(std::string::npos, ErrorOf(R"({"CBCT": "$cbct"})").find("Missing \"CT\""));
    EXPECT_NE(std::string::npos, ErrorOf(R"({"CT": 3, "CBCT": "$cbct"})").find("\"CT\" must be"));
    EXPECT_NE(std::string::npos, ErrorOf(R"({"CT": "$ct", "CBCT": "$cbct", "Cbct": "x"})").find("Unknown key \"Cbct\""));
    EXPECT_NE(std::string::npos, ErrorOf(R"({"CT": "$ct", "CBCT": "$cbct", "Synchronous": "yes"})").find("Synchronous"));
    EXPECT_NE(std::string::npos, ErrorOf(R"({"CT": "$ct", "CBCT": "$cbct", "Priority": 1.5})").find("Priority"));
  }

  TEST_F(RegistrationRequestTest, BadParametersNameTheKey)
  {
    EXPECT_EQ("Parameters.Iterations: unknown key",
              ErrorOf(R"({"CT": "$ct", "CBCT": "$cbct", "Parameters": {"Iterations": 3}})"));
    EXPECT_NE(std::string::npos,
              ErrorOf(R"({"CT": "$ct", "CBCT": "$cbct", "Parameters": {"Levels": 0}})").find("Parameters.Levels"));
  }

  TEST_F(RegistrationRequestTest, ResourcesAreChecked)
  {
    EXPECT_EQ("Unknown CT series: " + Id("nope"), ErrorOf(R"({"CT": "$nope", "CBCT": "$cbct"})"));
    EXPECT_EQ("Unknown CBCT series: " + Id("nope"), ErrorOf(R"({"CT": "$ct", "CBCT": "$nope"})"));
    EXPECT_NE(std::string::npos, ErrorOf(R"({"CT": "$mr", "CBCT": "$cbct"})").find("is not a CT (modality \"MR\")"));
    EXPECT_NE(std::string::npos, ErrorOf(R"({"CT": "$ct", "CBCT": "$cbct-p2"})").find("different patients"));
    EXPECT_NE(std::string::npos, ErrorOf(R"({"CT": "$ct", "CBCT": "$ct"})").find("same series"));
  }

  TEST_F(RegistrationRequestTest, RtstructIsChecked)
  {
    EXPECT_NE(std::string::npos, ErrorOf(R"({"CT": "$ct-bare", "CBCT": "$cbct"})").find("Missing RTSTRUCT"));
    EXPECT_NE(std::string::npos, ErrorOf(R"({"CT": "$ct", "CBCT": "$cbct", "RTSTRUCT": "$gone"})").find("Missing RTSTRUCT"));
    EXPECT_NE(std::string::npos,
              ErrorOf(R"({"CT": "$ct", "CBCT": "$cbct", "RTSTRUCT": "$rt-other-ct"})").find("does not reference the CT"));
    EXPECT_NE(std::string::npos, ErrorOf(R"({"CT": "$ct", "CBCT": "$cbct", "RTSTRUCT": "$rt-p2"})").find("another patient"));
    EXPECT_NE(std::string::npos, ErrorOf(R"({"CT": "$ct", "CBCT": "$cbct", "RTSTRUCT": 4})").find("\"RTSTRUCT\" must be"));
    EXPECT_EQ("", ErrorOf(R"({"CT": "$ct", "CBCT": "$cbct", "RTSTRUCT": "$rt"})"));
    EXPECT_EQ("", ErrorOf(R"({"CT": "$ct-bare", "CBCT": "$cbct", "RTSTRUCT": null})"));
  }

  TEST_F(RegistrationRequestTest, IdentifiersMustHaveOrthancsForm)
  {
    EXPECT_NE(std::string::npos, ErrorOf(R"({"CT": "ct", "CBCT": "$cbct"})").find("\"CT\" must be an Orthanc identifier"));
    const std::string withQuery = ErrorOf(R"({"CT": "$ct", "CBCT": "$cbct?expand"})");
    EXPECT_NE(std::string::npos, withQuery.find("\"CBCT\" must be an Orthanc identifier")) << withQuery;
    const std::string withNul = ErrorOf(R"({"CT": "$ct\u0000", "CBCT": "$cbct"})");
    EXPECT_NE(std::string::npos, withNul.find("\\x00")) << withNul;
    EXPECT_NE(std::string::npos, ErrorOf(R"({"CT": "$ct", "CBCT": "$cbct", "RTSTRUCT": "../rt"})").find("\"RTSTRUCT\" must be"));
    const std::string upper = WithIds("$ct");
    std::string shouted = upper;
    for (char& c : shouted)
    {
      c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    }
    EXPECT_TRUE(IsOrthancId(upper));
    EXPECT_FALSE(IsOrthancId(Id("ct-bare").substr(1) + "0-"));
    EXPECT_FALSE(IsOrthancId(shouted.replace(0, 1, "A")));
  }

  TEST_F(RegistrationRequestTest, RolesFollowTheCbctRulesUnlessForced)
  {
    const std::string swapped = ErrorOf(R"({"CT": "$cbct", "CBCT": "$ct"})");
    EXPECT_NE(std::string::npos, swapped.find("looks like a CBCT")) << swapped;
    EXPECT_NE(std::string::npos, swapped.find("SeriesDescription \"CBCT\"")) << swapped;
    const std::string notCbct = ErrorOf(R"({"CT": "$ct", "CBCT": "$cbct-plain", "RTSTRUCT": null})");
    EXPECT_NE(std::string::npos, notCbct.find("not recognised as a CBCT")) << notCbct;
    EXPECT_EQ("", ErrorOf(R"({"CT": "$ct", "CBCT": "$cbct-plain", "RTSTRUCT": null, "Force": true})"));
    EXPECT_TRUE(Parse(R"({"CT": "$ct", "CBCT": "$cbct-plain", "RTSTRUCT": null, "Force": true})").force);
    EXPECT_NE(std::string::npos, ErrorOf(R"({"CT": "$ct", "CBCT": "$cbct", "Force": 1})").find("\"Force\" must be"));
  }

  TEST_F(RegistrationRequestTest, DiscOutputsAreRefusedEvenWhenForced)
  {
    const std::string asCbct = ErrorOf(R"({"CT": "$ct", "CBCT": "$corrected", "Force": true})");
    EXPECT_NE(std::string::npos, asCbct.find("is a DISC output")) << asCbct;
    const std::string asCt = ErrorOf(R"({"CT": "$corrected", "CBCT": "$cbct", "RTSTRUCT": null, "Force": true})");
    EXPECT_NE(std::string::npos, asCt.find("The CT series")) << asCt;
    EXPECT_NE(std::string::npos, asCt.find("is a DISC output")) << asCt;
  }

  TEST_F(RegistrationRequestTest, RenamedDiscOutputsAreRefusedByTheirEquipmentOrMark)
  {
    const std::string renamed = ErrorOf(R"({"CT": "$ct", "CBCT": "$renamed", "Force": true})");
    EXPECT_NE(std::string::npos, renamed.find("is a DISC output (Contributing Equipment")) << renamed;
    const std::string marked = ErrorOf(R"({"CT": "$marked", "CBCT": "$cbct", "RTSTRUCT": null, "Force": true})");
    EXPECT_NE(std::string::npos, marked.find("is a DISC output (the plugin's output mark")) << marked;
  }

  TEST_F(RegistrationRequestTest, SizeDepthAndEchoesAreBounded)
  {
    const std::string deep = "{\"CT\": " + std::string(200, '[') + std::string(200, ']') + "}";
    EXPECT_NE(std::string::npos, ErrorOf(deep).find("levels deep"));
    const std::string unclosed = "{\"CT\":" + std::string(100000, '[');
    EXPECT_NE(std::string::npos, ErrorOf(unclosed).find("at most 65536"));
    // Brackets inside strings are text, not nesting.
    const std::string bracketsInAString = "{\"CT\": \"" + std::string(40, '[') + "\", \"CBCT\": \"$cbct\"}";
    EXPECT_NE(std::string::npos, ErrorOf(bracketsInAString).find("\"CT\" must be an Orthanc identifier"));

    const std::string longKey(5000, 'k');
    for (const std::string& body : {"{\"CT\": \"$ct\", \"CBCT\": \"$cbct\", \"" + longKey + "\": 1}",
                                    "{\"CT\": \"$ct\", \"CBCT\": \"$cbct\", \"Parameters\": {\"" + longKey + "\": 1}}",
                                    "{\"CT\": \"" + longKey + "\", \"CBCT\": \"$cbct\"}"})
    {
      const std::string error = ErrorOf(body);
      EXPECT_LT(error.size(), 400u) << error;
      EXPECT_NE(std::string::npos, error.find("(5000 bytes)")) << error;
    }
    EXPECT_NE(std::string::npos, ErrorOf(R"({"CT": "$ct", "CBCT": "$cbct", "Priority": 100000})").find("[-1000, 1000]"));
  }

  TEST(InputLimits, ExcerptShowsAtMostAHundredCharactersEscaped)
  {
    EXPECT_EQ("abc", Excerpt("abc"));
    EXPECT_EQ("a\\x00b\\x22\\x0a", Excerpt(std::string("a\0b\"\n", 5)));
    const std::string cut = Excerpt(std::string(1000000, 'x'));
    EXPECT_EQ(std::string(100, 'x') + "... (1000000 bytes)", cut);
  }

  TEST(InputLimits, DepthCountsOnlyStructure)
  {
    EXPECT_NO_THROW(CheckJsonBounds("[[[\"]]]]]]\\\"[[[[\"]]]", 100, 3));
    EXPECT_THROW(CheckJsonBounds("[[[[]]]]", 100, 3), Exception);
    EXPECT_THROW(CheckJsonBounds(std::string(101, ' '), 100, 3), Exception);
  }
}
