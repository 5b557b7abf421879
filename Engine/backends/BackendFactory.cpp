#include "BackendFactory.h"

#include "../Exception.h"

#if defined(DISC_HAS_CUDA)
#  include "cuda/CudaBackend.h"
#endif

namespace disc
{
  bool CudaAvailable(std::string& reason)
  {
#if defined(DISC_HAS_CUDA)
    return CudaDeviceUsable(reason);
#else
    reason = "this build has no CUDA back end";
    return false;
#endif
  }

  std::unique_ptr<IBackend> CreateBackend(DeviceChoice choice, const LogSink& log)
  {
    auto say = [&](LogLevel level, const std::string& message) {
      if (log)
      {
        log(level, message);
      }
    };
    if (choice == DeviceChoice::Cpu)
    {
      say(LogLevel::Info, "DISC back end: CPU (requested)");
      return CreateCpuBackend();
    }

    std::string reason;
    if (!CudaAvailable(reason))
    {
      if (choice == DeviceChoice::Cuda)
      {
        throw Exception(ErrorKind::Device, "CUDA back end requested but unusable: " + reason);
      }
      say(LogLevel::Info, "DISC back end: CPU (" + reason + ")");
      return CreateCpuBackend();
    }
#if defined(DISC_HAS_CUDA)
    try
    {
      auto backend = CreateCudaBackend(log);
      say(LogLevel::Info, "DISC back end: CUDA");
      return backend;
    }
    catch (const Exception& e)
    {
      if (choice == DeviceChoice::Cuda || e.GetKind() != ErrorKind::Device)
      {
        throw;
      }
      say(LogLevel::Warning, std::string("DISC back end: CPU, CUDA failed: ") + e.what());
      return CreateCpuBackend();
    }
#else
    return CreateCpuBackend();
#endif
  }

  BackendInPreparation::BackendInPreparation(DeviceChoice choice) :
    relay_(std::make_shared<Relay>())
  {
    std::shared_ptr<Relay> relay = relay_;
    const LogSink sink = [relay](LogLevel level, const std::string& message) {
      std::lock_guard<std::mutex> lock(relay->mutex);
      if (!relay->passingOn)
      {
        relay->kept.emplace_back(level, message);
      }
      else if (relay->target)
      {
        relay->target(level, message);
      }
    };
    creation_ = std::async(std::launch::async, [choice, sink]() { return CreateBackend(choice, sink); });
  }

  std::unique_ptr<IBackend> BackendInPreparation::Take(const LogSink& log)
  {
    std::unique_ptr<IBackend> backend = creation_.get();
    std::lock_guard<std::mutex> lock(relay_->mutex);
    relay_->target = log;
    relay_->passingOn = true;
    for (const auto& [level, message] : relay_->kept)
    {
      if (log)
      {
        log(level, message);
      }
    }
    relay_->kept.clear();
    return backend;
  }
}
