#pragma once
// RegistrationParams as JSON, with the keys of the parameter table (ParamTable.h): one
// vocabulary for orthanc.json's "DISC.Parameters", a REST request's "Parameters", the job
// content and the CLI's summary. Nullable numbers left unset (derived) are null.
#include "Params.h"

#include <json/value.h>

#include <string>

namespace disc
{
  Json::Value ParametersToJson(const RegistrationParams& params);

  // Applies the keys of `object` to `params`, then validates the result. `where` prefixes
  // every message ("DISC.Parameters", "Parameters") so that it names the key as the user wrote
  // it. Device is accepted only with `allowDevice` (REST; orthanc.json has a top-level key).
  // Throws Exception(BadParameter): not an object, unknown key, wrong type, out of range.
  void ApplyParametersJson(RegistrationParams& params, const Json::Value& object, const std::string& where,
                           bool allowDevice);
}
