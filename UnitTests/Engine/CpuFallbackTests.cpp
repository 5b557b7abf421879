// RegisterWithCpuFallback: a back end that fails like an out-of-memory GPU is replaced by the
// CPU in Auto mode only, with a warning; other failures and explicit choices are thrown.
#include "CpuFallback.h"
#include "Exception.h"
#include "SyntheticPair.h"
#include "backends/cpu/CpuBackend.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

using namespace disc;
using namespace disc::test;

namespace
{
  // The CPU back end posing as a GPU that refuses the inputs, as CUDA does when short of memory.
  class FailingDevice : public CpuBackend
  {
  public:
    explicit FailingDevice(ErrorKind kind) :
      CpuBackend(1),
      kind_(kind)
    {
    }

    std::string Name() const override
    {
      return "cuda";
    }

    void SetInputs(const Image&, const Image&, const Mask&) override
    {
      throw Exception(kind_, "not enough GPU memory (simulated)");
    }

  private:
    ErrorKind kind_;
  };

  struct Outcome
  {
    RegistrationResult result;
    std::vector<std::string> warnings;
    int progressReports = 0;
  };

  Outcome RegisterOnFailingDevice(DeviceChoice device, ErrorKind failure)
  {
    PairOptions options;
    options.size = {{24, 24, 12}};
    static const SyntheticPair pair = MakeSyntheticPair(options);
    RegistrationParams params;
    params.device = device;
    params.maxIterationsPerLevel = 5;
    FailingDevice backend(failure);
    Outcome outcome;
    const RunContext context(
      [&](LogLevel level, const std::string& message) {
        if (level == LogLevel::Warning)
        {
          outcome.warnings.push_back(message);
        }
      },
      [&](const Progress&) { outcome.progressReports++; }, nullptr);
    outcome.result = RegisterWithCpuFallback(params, backend, {&pair.cbct, &pair.ct, &pair.valid}, context);
    return outcome;
  }
}

TEST(CpuFallback, AutoReplacesAFailingDeviceByTheCpuAndSaysWhy)
{
  const Outcome outcome = RegisterOnFailingDevice(DeviceChoice::Auto, ErrorKind::Device);
  EXPECT_EQ(outcome.result.backend, "cpu");
  EXPECT_GT(outcome.progressReports, 0);  // the rerun reports to the caller's context too
  ASSERT_EQ(outcome.warnings.size(), 1u);
  EXPECT_NE(outcome.warnings[0].find("not enough GPU memory"), std::string::npos);
  EXPECT_EQ(outcome.result.iterationsPerLevel.size(), 2u);
}

TEST(CpuFallback, AnExplicitDeviceOrAnotherKindOfFailureIsThrown)
{
  for (const auto& [device, failure] :
       {std::pair{DeviceChoice::Cuda, ErrorKind::Device},
        std::pair{DeviceChoice::Auto, ErrorKind::BadInput},
        std::pair{DeviceChoice::Auto, ErrorKind::Cancelled}})
  {
    try
    {
      RegisterOnFailingDevice(device, failure);
      FAIL() << "no exception";
    }
    catch (const Exception& e)
    {
      EXPECT_EQ(e.GetKind(), failure);
    }
  }
}
