// The back end created on a thread of its own while the rigid stage runs: what it logged reaches
// the taker's sink in order, and a failure to create it is thrown where it is taken.
#include "Exception.h"
#include "backends/BackendFactory.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace disc
{
  TEST(BackendInPreparation, PassesOnWhatCreationLoggedWhenTaken)
  {
    BackendInPreparation preparing(DeviceChoice::Cpu);
    std::vector<std::string> lines;
    const std::unique_ptr<IBackend> backend =
      preparing.Take([&](LogLevel, const std::string& message) { lines.push_back(message); });
    ASSERT_NE(backend, nullptr);
    EXPECT_EQ(backend->Name(), "cpu");
    EXPECT_EQ(lines, std::vector<std::string>({"DISC back end: CPU (requested)"}));
  }

  TEST(BackendInPreparation, AnUnusableCudaIsThrownWhereTheBackEndIsTaken)
  {
    std::string reason;
    if (CudaAvailable(reason))
    {
      GTEST_SKIP() << "this machine has a usable CUDA device";
    }
    BackendInPreparation preparing(DeviceChoice::Cuda);
    try
    {
      preparing.Take(nullptr);
      FAIL() << "no exception";
    }
    catch (const Exception& e)
    {
      EXPECT_EQ(e.GetKind(), ErrorKind::Device);
      EXPECT_NE(std::string(e.what()).find(reason), std::string::npos) << e.what();
    }
  }
}
