#pragma once
// Delivery of a registration's committed outputs to the peer named by "ForwardTo": an Orthanc
// modality (C-STORE through /modalities/{name}/store) or a DICOMweb server (STOW-RS through the
// DICOMweb plugin's /dicom-web/servers/{name}/stow), whichever Orthanc knows by that name.
// Called only once the outputs are committed (visible): a job cancelled or failed before its
// commit never sends anything. The transfer is submitted as an Orthanc job of its own
// ("Asynchronous") and not waited for, so that the DISC job ends at its commit and its failure
// can never undo one; the transfer's own state is in /jobs/{Job}.
#include "ResultUploader.h"

#include <json/value.h>

#include <string>

namespace disc
{
  // Never throws: the answer is the job content's "Forward" object, {"To", "Via" ("modality" or
  // "dicom-web", absent when the peer is unknown), "Resources" (the Orthanc series to send),
  // "Submitted" (true when Orthanc accepted the transfer), "Job" (Orthanc's transfer job, to
  // poll), and "Error" when it was not submitted}.
  Json::Value SubmitForward(const std::string& peer, const UploadedResults& stored);
}
