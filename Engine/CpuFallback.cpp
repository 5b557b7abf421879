#include "CpuFallback.h"

#include "Exception.h"

namespace disc
{
  RegistrationResult RegisterWithCpuFallback(const RegistrationParams& params, IBackend& backend,
                                             const RegistrationInputs& inputs,
                                             const LogSink& log, const RegistrationSetup& setup)
  {
    try
    {
      DeformableRegistration registration(params, backend);
      setup(registration);
      return registration.Run(inputs);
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
    const std::unique_ptr<IBackend> cpu = CreateCpuBackend();
    DeformableRegistration registration(params, *cpu);
    setup(registration);
    return registration.Run(inputs);
  }
}
