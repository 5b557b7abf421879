// Bounded random-mutation fuzz test of the request parser (libFuzzer needs clang, absent here):
// mutated bodies of a valid request are parsed against an in-memory store; each is accepted or
// refused with a 400 kind and a short message, never another exception or a crash. Fixed seed
// and iteration count, so that a failure is reproduced by running the test again.
#include "Exception.h"
#include "FakeStore.h"
#include "RegistrationRequest.h"

#include <gtest/gtest.h>

#include <random>

namespace disc
{
  TEST(RequestFuzz, MutatedBodiesAreParsedOrRefusedBriefly)
  {
    const std::string ct = "00000000-00000000-00000000-00000000-00000001";
    const std::string cbct = "00000000-00000000-00000000-00000000-00000002";
    const std::string rt = "00000000-00000000-00000000-00000000-00000003";
    FakeStore store;
    store.AddSeries(ct, "p1", "CT", "Planning");
    store.AddSeries(cbct, "p1", "CT", "CBCT", "Varian Medical Systems");
    store.AddStructureSet(rt, "p1", "1.2.3." + ct);
    const Configuration config = DefaultConfiguration();
    const std::string valid = "{\"CT\": \"" + ct + "\", \"CBCT\": \"" + cbct + "\", \"RTSTRUCT\": \"" + rt +
                              "\", \"Synchronous\": false, \"Priority\": 3, \"Force\": false, \"Parameters\": "
                              "{\"Levels\": 2, \"PatchRadius\": [1, 1, 1], \"Rigid\": {\"Enabled\": true}, "
                              "\"HU0\": null, \"Plausibility\": {\"MinimumOverlap\": 0.5}}}";
    ASSERT_NO_THROW(ParseRegistrationRequest(valid, store, config));

    // JSON's own characters are likelier than others: they reach the parser's deeper paths.
    const std::string alphabet = "{}[]\":,\\0123456789.eE+-truefalsnl ";
    std::mt19937 random(1207);
    const int kIterations = 20000;
    int accepted = 0;
    for (int iteration = 0; iteration < kIterations; iteration++)
    {
      std::string body = valid;
      const int edits = 1 + static_cast<int>(random() % 6);
      for (int e = 0; e < edits; e++)
      {
        const size_t at = body.empty() ? 0 : random() % body.size();
        const char c = random() % 3 ? alphabet[random() % alphabet.size()] : static_cast<char>(random());
        switch (random() % 5)
        {
          case 0:
            if (!body.empty()) body[at] = c;
            break;
          case 1:
            body.insert(at, 1, c);
            break;
          case 2:
            body.erase(at, 1 + random() % 4);
            break;
          case 3:
            body.insert(at, std::string(1 + random() % 40, random() % 2 ? '[' : '{'));  // nesting
            break;
          default:
            body.insert(at, body.substr(at, random() % 64));  // repetition
        }
      }
      try
      {
        ParseRegistrationRequest(body, store, config);
        accepted++;
      }
      catch (const Exception& e)
      {
        ASSERT_TRUE(e.GetKind() == ErrorKind::BadRequest || e.GetKind() == ErrorKind::BadParameter)
          << "iteration " << iteration << ": " << e.what();
        ASSERT_LT(std::string(e.what()).size(), 600u) << "iteration " << iteration << ": " << e.what();
      }
      catch (const std::exception& e)
      {
        FAIL() << "iteration " << iteration << ": " << e.what() << "\nbody: " << body;
      }
    }
    EXPECT_GT(accepted, 0);
    EXPECT_LT(accepted, kIterations);
  }
}
