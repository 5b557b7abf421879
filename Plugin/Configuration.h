#pragma once
// The "DISC" section of orthanc.json, read once at start-up into a plain struct. This is the
// only place that fills disc::RegistrationParams (from the configuration and from the
// "Parameters" overrides of a REST request). Every problem throws ConfigurationError naming
// the offending key, so a bad configuration stops Orthanc with a message a person can act on.
#include "Params.h"
#include "ParamsJson.h"
#include "RegGrid.h"

#include <json/value.h>

#include <regex>
#include <stdexcept>
#include <string>

namespace disc
{
  class ConfigurationError : public std::runtime_error
  {
  public:
    explicit ConfigurationError(const std::string& message) :
      std::runtime_error(message)
    {
    }
  };

  // A case-insensitive regular expression together with the text it was built from.
  struct Pattern
  {
    std::string source;  // empty: the rule is off
    std::regex regex;

    bool Matches(const std::string& text) const;
  };

  // A CT series is taken for a CBCT when any non-empty pattern matches its attribute.
  struct CbctRules
  {
    Pattern seriesDescription;
    Pattern manufacturer;
    Pattern stationName;
    Pattern imageType;  // matched against the backslash-joined values, e.g. "ORIGINAL\PRIMARY\AXIAL"
  };

  struct PlanningCtRules
  {
    Pattern seriesDescription;       // a planning CT must match it (empty: any CT)
    bool preferStructureSetReference = true;  // prefer CTs referenced by an RTSTRUCT
  };

  struct OutputDescriptions
  {
    std::string registration = "DISC deformable registration";
    std::string correctedCbct = "DISC corrected CBCT";
    std::string structureSet = "DISC propagated structures";
  };

  struct Configuration
  {
    bool enabled = true;               // false: the plugin loads but registers nothing
    bool automaticProcessing = true;   // register each arriving CBCT against its planning CT
    int concurrentJobs = 1;
    int jobPriority = 0;
    CbctRules cbct;
    PlanningCtRules planningCt;
    OutputDescriptions outputs;
    double regGridSpacingMm = kDefaultVectorGridSpacingMm;  // REG vector grid spacing; 0: the CBCT grid
    std::string forwardTo;  // Orthanc modality or DICOMweb server receiving the outputs; empty: none
    RegistrationParams parameters;  // defaults of every job; Device is the top-level "Device"
  };

  // The default rules recognise Varian OBI and Elekta XVI exports.
  Configuration DefaultConfiguration();

  // `section` is the value of "DISC". Unknown keys, wrong types and out-of-range values throw.
  Configuration ParseConfiguration(const Json::Value& section);

  // Applies the keys of `overrides` (the object form of "Parameters") to `params`, then
  // validates the result. `where` prefixes error messages ("DISC.Parameters", "Parameters").
  // With `allowDevice` the key "Device" is accepted too (REST requests).
  void ApplyParameters(RegistrationParams& params, const Json::Value& overrides,
                       const std::string& where, bool allowDevice);

  Pattern MakePattern(const std::string& source, const std::string& where);
}
