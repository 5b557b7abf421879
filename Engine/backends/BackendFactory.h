#pragma once
// Chooses the back end: CUDA when asked for or, with Auto, when a usable device is present;
// otherwise the CPU. The reason for the choice goes to the log.
#include "../Log.h"
#include "IBackend.h"

#include <future>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

namespace disc
{
  // True when this build has CUDA and a device can be used; otherwise why not.
  bool CudaAvailable(std::string& reason);

  // Throws Exception(Device) when Cuda is asked for and cannot be used.
  std::unique_ptr<IBackend> CreateBackend(DeviceChoice choice, const LogSink& log);

  // CreateBackend on a thread of its own, started early: creating CUDA's context takes a few
  // tenths of a second, which the stages before the deformable one can hide. What the back end
  // logs before it is taken is kept and passed on, in order, by Take; later lines go straight
  // to Take's sink.
  class BackendInPreparation
  {
  public:
    explicit BackendInPreparation(DeviceChoice choice);
    BackendInPreparation(const BackendInPreparation&) = delete;
    BackendInPreparation& operator=(const BackendInPreparation&) = delete;

    // Waits for the back end; rethrows what its creation threw. Once only.
    std::unique_ptr<IBackend> Take(const LogSink& log);

  private:
    struct Relay
    {
      std::mutex mutex;
      LogSink target;
      bool passingOn = false;
      std::vector<std::pair<LogLevel, std::string>> kept;
    };
    std::shared_ptr<Relay> relay_;
    std::future<std::unique_ptr<IBackend>> creation_;
  };
}
