#pragma once
// POST /disc/register: parsing and checking the body against what Orthanc holds. Every
// problem throws Exception(BadRequest) with a message naming it; the REST layer answers 400.
#include "Configuration.h"
#include "DicomStore.h"
#include "SeriesClassifier.h"

#include <optional>
#include <string>

namespace disc
{
  // A registration to run, checked: both series exist, are CT, belong to the same patient; the
  // RTSTRUCT (if any) exists, belongs to the patient and references the CT.
  struct RegistrationRequest
  {
    StoredSeries ct;
    StoredSeries cbct;
    std::optional<StoredStructureSet> structureSet;  // none: register without structures
    RegistrationParams parameters;
    bool synchronous = false;
    int priority = 0;
  };

  // Throws Exception(BadRequest) for malformed JSON and every check above. "RTSTRUCT" absent: the newest
  // RTSTRUCT referencing the CT, and a 400 if there is none; "RTSTRUCT": null registers without
  // structures.
  RegistrationRequest ParseRegistrationRequest(const std::string& body, IDicomStore& store,
                                               const Configuration& config);

  // The same checks for a pair chosen by the automatic trigger (structure set already chosen).
  void CheckRegistrationPair(const StoredSeries& ct, const StoredSeries& cbct);
}
