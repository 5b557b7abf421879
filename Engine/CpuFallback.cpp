#include "CpuFallback.h"

#include "Exception.h"

namespace disc
{
  RegistrationResult RegisterWithCpuFallback(const RegistrationParams& params, IBackend& backend,
                                             const RegistrationInputs& inputs,
                                             const LogSink& log, const RegistrationSetup& setup)
  {
    auto registerOn = [&](IBackend& on) {
      DeformableRegistration registration(params, on);
      setup(registration);
      return registration.Run(inputs);
    };
    try
    {
      return registerOn(backend);
    }
    catch (const Exception& e)
    {
      if (params.device != DeviceChoice::Auto || e.GetKind() != ErrorKind::Device ||
          backend.Name() == "cpu")
      {
        throw;
      }
      if (log)
      {
        log(LogLevel::Warning, std::string("the ") + backend.Name() +
                                 " back end failed (" + e.what() + "); registering on the CPU");
      }
    }
    return registerOn(*CreateCpuBackend());
  }
}
