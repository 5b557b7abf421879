#include "CpuFallback.h"

#include "Exception.h"

namespace disc
{
  RegistrationResult RegisterWithCpuFallback(const RegistrationParams& params, IBackend& backend,
                                             const RegistrationInputs& inputs, const RunContext& context)
  {
    try
    {
      return DeformableRegistration(params, backend).Run(inputs, context);
    }
    catch (const Exception& e)
    {
      if (params.device != DeviceChoice::Auto || e.GetKind() != ErrorKind::Device || backend.Name() == "cpu")
      {
        throw;
      }
      context.Log(LogLevel::Warning, std::string("the ") + backend.Name() + " back end failed (" + e.what() +
                                       "); registering on the CPU");
    }
    return DeformableRegistration(params, *CreateCpuBackend()).Run(inputs, context);
  }
}
