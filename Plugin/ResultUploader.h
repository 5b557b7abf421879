#pragma once
// Stores a registration's outputs in Orthanc through POST /instances, all or nothing: when one
// upload fails, the instances already stored by this call are deleted again (they are new
// objects of ours; source instances are never touched).
#include "CaseWriting.h"

#include <optional>
#include <string>

namespace disc
{
  struct UploadedResults
  {
    std::string registrationInstance;
    std::string registrationSeries;
    std::string correctedSeries;
    std::optional<std::string> structureSetInstance;
    std::optional<std::string> structureSetSeries;
  };

  // Throws Exception(Server) naming the object that could not be stored (after the rollback).
  UploadedResults UploadResults(const DicomOutputs& output);
}
