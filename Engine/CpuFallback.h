#pragma once
// A registration that survives a failing GPU: with DeviceChoice::Auto, a device failure during
// the run (out of GPU memory for this grid, a kernel fault, a lost device) is logged and the
// registration runs again on the CPU. With an explicit choice the failure is the caller's.
#include "Registration.h"

namespace disc
{
  RegistrationResult RegisterWithCpuFallback(const RegistrationParams& params, IBackend& backend,
                                             const RegistrationInputs& inputs, const RunContext& context);
}
