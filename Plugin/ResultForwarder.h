#pragma once
// Delivery of a registration's outputs, once stored, to the peer named by "ForwardTo": an Orthanc
// modality (C-STORE through /modalities/{name}/store) or a DICOMweb server (STOW-RS through the
// DICOMweb plugin's /dicom-web/servers/{name}/stow), whichever Orthanc knows by that name.
// Orthanc runs the transfer as a job of its own; it needs a free worker besides the one running
// the DISC job, so Orthanc's "ConcurrentJobs" must be at least 2 (its default).
#include "ResultUploader.h"

#include <json/value.h>

#include <atomic>
#include <string>

namespace disc
{
  // Never throws: the answer is the job content's "Forward" object, {"To", "Via" ("modality" or
  // "dicom-web", absent when the peer is unknown), "Resources" (the Orthanc series sent),
  // "Job" (Orthanc's transfer job), "Success", and "Error" when it failed}. Waits for the
  // transfer at most `timeoutSeconds`; a raised `cancel` stops the wait.
  Json::Value ForwardResults(const std::string& peer, const UploadedResults& stored,
                             const std::atomic<bool>& cancel, double timeoutSeconds = 600);
}
