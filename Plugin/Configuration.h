#pragma once
// The "DISC" section of orthanc.json, read once at start-up into a plain struct. This is the
// only place that fills disc::RegistrationParams (from the configuration and from the
// "Parameters" overrides of a REST request). Every problem throws Exception(BadParameter)
// naming the offending key, so a bad configuration stops Orthanc with a message a person can
// act on.
#include "CaseWriting.h"
#include "Params.h"
#include "ParamsJson.h"
#include "RegGrid.h"

#include <json/value.h>

#include <regex>
#include <string>

namespace disc
{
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

  struct Configuration
  {
    bool enabled = true;               // false: the plugin loads but registers nothing
    bool automaticProcessing = true;   // register each arriving CBCT against its planning CT
    int concurrentJobs = 1;
    int jobPriority = 0;
    // A synchronous POST /disc/register waits at most this long, then answers 202 with the job
    // to poll: a waiting request holds one of Orthanc's few HTTP threads and delays its stop.
    int synchronousTimeoutSeconds = 60;
    CbctRules cbct;
    PlanningCtRules planningCt;
    OutputDescriptions outputs;
    double regGridSpacingMm = kDefaultVectorGridSpacingMm;  // REG vector grid spacing; 0: the CBCT grid
    std::string forwardTo;  // Orthanc modality or DICOMweb server receiving the outputs; empty: none
    RegistrationParams parameters;  // defaults of every job; Device is the top-level "Device"
    // Several Orthanc servers on one index (ClaimRules.h): this server's name in the claims,
    // unique among the servers and stable across restarts (empty: DefaultNodeId), and how long
    // a claim holds without renewal before another node takes the registration over.
    std::string nodeId;
    int leaseSeconds = 60;
  };

  // "<host name>:<HttpPort>": unique among servers on different hosts or ports (Orthanc's
  // "Name" is a label, "MyOrthanc" on every server left at the default).
  std::string DefaultNodeId(const std::string& hostName, int httpPort);

  // The default rules recognise Varian OBI and Elekta XVI exports.
  Configuration DefaultConfiguration();

  // `section` is the value of "DISC". Unknown keys, wrong types and out-of-range values throw.
  Configuration ParseConfiguration(const Json::Value& section);

  Pattern MakePattern(const std::string& source, const std::string& where);
}
