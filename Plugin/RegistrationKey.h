#pragma once
// What makes two registrations the same: the CT, the CBCT, the RTSTRUCT (or none), the engine
// parameters that change the result, and the number of CBCT instances (a series that grew is
// a new registration). Orthanc's identifiers are themselves hashes of the DICOM UIDs, so the
// key names content, not an upload. The "base" leaves the instance count out: entries of one
// base are the same registration of successive states of a series (the newer supersedes).
#include "RegistrationRequest.h"

#include <json/value.h>

#include <string>

namespace disc
{
  struct RegistrationKey
  {
    std::string base;  // hex digest of CT, CBCT, RTSTRUCT and parameters
    std::string text;  // base + "-" + CBCT instance count

    bool operator==(const RegistrationKey& other) const
    {
      return text == other.text;
    }
  };

  // `parameters` is ParametersToJson(...); its "Device" is left out (the CPU and CUDA back ends
  // compute the same registration).
  RegistrationKey MakeRegistrationKey(const std::string& ctSeriesId, const std::string& cbctSeriesId,
                                      const std::string& structureSetId, const Json::Value& parameters,
                                      size_t cbctInstances);

  // The key of a checked request (its CBCT's instance count as listed by Orthanc).
  RegistrationKey KeyOfRequest(const RegistrationRequest& request);
}
