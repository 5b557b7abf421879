#pragma once
// A registration that survives a failing GPU: with DeviceChoice::Auto, a device failure during
// the run (out of GPU memory for this grid, a kernel fault, a lost device) is logged and the
// registration runs again on the CPU. With an explicit choice the failure is the caller's.
#include "Registration.h"

#include <functional>

namespace disc
{
  // Sets the log sink, progress callback and cancel flag of a registration about to run.
  using RegistrationSetup = std::function<void(DeformableRegistration&)>;

  RegistrationResult RegisterWithCpuFallback(const RegistrationParams& params, IBackend& backend,
                                             const RegistrationInputs& inputs,
                                             const LogSink& log, const RegistrationSetup& setup);
}
