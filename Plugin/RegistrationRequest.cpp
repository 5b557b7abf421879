#include "RegistrationRequest.h"

#include "Exception.h"
#include "InputLimits.h"

#include <json/reader.h>

#include <algorithm>
#include <cstdlib>
#include <memory>
#include <set>

namespace disc
{
  namespace
  {
    // No key of the request is longer (the parameter reader names unknown keys whole).
    constexpr size_t kMaxKeyLength = 64;

    void CheckKeyLengths(const Json::Value& value)
    {
      if (value.isObject())
      {
        for (const std::string& key : value.getMemberNames())
        {
          if (key.size() > kMaxKeyLength)
          {
            throw Exception(ErrorKind::BadRequest, "Unknown key \"" + Excerpt(key) + "\" (keys have at most " +
                                                     std::to_string(kMaxKeyLength) + " characters)");
          }
          CheckKeyLengths(value[key]);
        }
      }
      else if (value.isArray())
      {
        for (const Json::Value& item : value)
        {
          CheckKeyLengths(item);
        }
      }
    }

    Json::Value ParseBody(const std::string& body)
    {
      CheckJsonBounds(body);
      Json::CharReaderBuilder builder;
      builder["strictRoot"] = true;
      builder["rejectDupKeys"] = true;
      builder["failIfExtra"] = true;
      builder["stackLimit"] = kMaxJsonDepth + 1;  // a second guard behind CheckJsonBounds
      std::unique_ptr<Json::CharReader> reader(builder.newCharReader());
      Json::Value root;
      std::string errors;
      if (!reader->parse(body.data(), body.data() + body.size(), &root, &errors))
      {
        std::replace(errors.begin(), errors.end(), '\n', ' ');  // jsoncpp's lines, as one
        throw Exception(ErrorKind::BadRequest, "The body is not valid JSON: " + Excerpt(errors));
      }
      if (!root.isObject())
      {
        throw Exception(ErrorKind::BadRequest, "The body must be a JSON object");
      }
      CheckKeyLengths(root);
      return root;
    }

    std::string RequiredString(const Json::Value& root, const char* key)
    {
      if (!root.isMember(key))
      {
        throw Exception(ErrorKind::BadRequest, std::string("Missing \"") + key + "\" (an Orthanc series identifier)");
      }
      if (!root[key].isString() || root[key].asString().empty())
      {
        throw Exception(ErrorKind::BadRequest, std::string("\"") + key + "\" must be a non-empty string");
      }
      const std::string id = root[key].asString();
      RequireOrthancId(id, std::string("\"") + key + "\"");
      return id;
    }

    StoredSeries LookupCtSeries(IDicomStore& store, const std::string& id, const char* role,
                                const Configuration& config)
    {
      StoredSeries info;
      if (!store.LookupSeries(info, id))
      {
        throw Exception(ErrorKind::BadRequest, std::string("Unknown ") + role + " series: " + id);
      }
      if (info.modality != "CT")
      {
        throw Exception(ErrorKind::BadRequest, std::string("The ") + role + " series " + id + " is not a CT (modality \"" +
                        Excerpt(info.modality) + "\")");
      }
      const std::string output = DiscOutputEvidence(info, config.outputs);
      if (!output.empty())
      {
        throw Exception(ErrorKind::BadRequest, std::string("The ") + role + " series " + id + " is a DISC output (" +
                                                 output + "): outputs are never registered again");
      }
      return info;
    }

    // The roles as the CBCT rules see them; "Force": true is the caller's word against the rules.
    void CheckRoles(const StoredSeries& ct, const StoredSeries& cbct, const CbctRules& rules)
    {
      const std::string ctEvidence = CbctEvidence(ct, rules);
      if (!ctEvidence.empty())
      {
        throw Exception(ErrorKind::BadRequest, "The CT series " + ct.id + " looks like a CBCT (DISC.CbctRules match its " +
                                                 ctEvidence + "): are CT and CBCT swapped? "
                                                 "\"Force\": true registers it as given");
      }
      if (!IsCbct(cbct, rules))
      {
        throw Exception(ErrorKind::BadRequest, "The CBCT series " + cbct.id + " is not recognised as a CBCT (no rule of "
                                                 "DISC.CbctRules matches its SeriesDescription \"" +
                                                 Excerpt(cbct.seriesDescription) + "\", Manufacturer \"" +
                                                 Excerpt(cbct.manufacturer) + "\", StationName \"" +
                                                 Excerpt(cbct.stationName) + "\" or ImageType \"" +
                                                 Excerpt(cbct.imageType) + "\"): are CT and CBCT swapped? "
                                                 "\"Force\": true registers it as given");
      }
    }
  }

  void CheckRegistrationPair(const StoredSeries& ct, const StoredSeries& cbct)
  {
    if (ct.id == cbct.id)
    {
      throw Exception(ErrorKind::BadRequest, "CT and CBCT are the same series: " + ct.id);
    }
    if (ct.patientId != cbct.patientId)
    {
      throw Exception(ErrorKind::BadRequest, "CT and CBCT belong to different patients (\"" + Excerpt(ct.dicomPatientId) + "\" and \"" +
                      Excerpt(cbct.dicomPatientId) + "\")");
    }
    if (ct.instances.empty() || cbct.instances.empty())
    {
      throw Exception(ErrorKind::BadRequest, "A series without instances cannot be registered");
    }
  }

  RegistrationRequest ParseRegistrationRequest(const std::string& body, IDicomStore& store,
                                               const Configuration& config)
  {
    const Json::Value root = ParseBody(body);
    static const std::set<std::string> known = {"CT", "CBCT", "RTSTRUCT", "Parameters", "Synchronous", "Priority", "Force"};
    for (const std::string& key : root.getMemberNames())
    {
      if (known.count(key) == 0)
      {
        throw Exception(ErrorKind::BadRequest, "Unknown key \"" + Excerpt(key) +
                                                 "\" (expected CT, CBCT, RTSTRUCT, Parameters, Synchronous, Priority, Force)");
      }
    }

    RegistrationRequest request;
    request.priority = config.jobPriority;
    if (root.isMember("Synchronous"))
    {
      if (!root["Synchronous"].isBool())
      {
        throw Exception(ErrorKind::BadRequest, "\"Synchronous\" must be true or false");
      }
      request.synchronous = root["Synchronous"].asBool();
    }
    if (root.isMember("Force"))
    {
      if (!root["Force"].isBool())
      {
        throw Exception(ErrorKind::BadRequest, "\"Force\" must be true or false");
      }
      request.force = root["Force"].asBool();
    }
    if (root.isMember("Priority"))
    {
      if (!root["Priority"].isInt() || std::abs(root["Priority"].asInt()) > 1000)
      {
        throw Exception(ErrorKind::BadRequest, "\"Priority\" must be an integer in [-1000, 1000]");
      }
      request.priority = root["Priority"].asInt();
    }

    request.parameters = config.parameters;
    if (root.isMember("Parameters"))
    {
      ApplyParametersJson(request.parameters, root["Parameters"], "Parameters", true);
    }

    request.ct = LookupCtSeries(store, RequiredString(root, "CT"), "CT", config);
    request.cbct = LookupCtSeries(store, RequiredString(root, "CBCT"), "CBCT", config);
    CheckRegistrationPair(request.ct, request.cbct);
    if (!request.force)
    {
      CheckRoles(request.ct, request.cbct, config.cbct);
    }

    if (!root.isMember("RTSTRUCT"))
    {
      const std::vector<StoredStructureSet> all = store.ListPatientStructureSets(request.ct.patientId);
      const StoredStructureSet* chosen = FindStructureSetFor(request.ct, all);
      if (chosen == nullptr)
      {
        throw Exception(ErrorKind::BadRequest, "Missing RTSTRUCT: no RTSTRUCT references the CT series " + request.ct.id +
                        "; give \"RTSTRUCT\": <instance id>, or \"RTSTRUCT\": null to register without structures");
      }
      request.structureSet = *chosen;
    }
    else if (!root["RTSTRUCT"].isNull())
    {
      if (!root["RTSTRUCT"].isString())
      {
        throw Exception(ErrorKind::BadRequest, "\"RTSTRUCT\" must be an instance identifier or null");
      }
      const std::string id = root["RTSTRUCT"].asString();
      RequireOrthancId(id, "\"RTSTRUCT\"");
      StoredStructureSet rt;
      if (!store.LookupStructureSet(rt, id))
      {
        throw Exception(ErrorKind::BadRequest, "Missing RTSTRUCT: no RTSTRUCT instance " + id);
      }
      if (rt.patientId != request.ct.patientId)
      {
        throw Exception(ErrorKind::BadRequest, "The RTSTRUCT " + id + " belongs to another patient than the CT");
      }
      const auto& refs = rt.referencedSeriesUids;
      if (std::find(refs.begin(), refs.end(), request.ct.seriesInstanceUid) == refs.end())
      {
        throw Exception(ErrorKind::BadRequest, "The RTSTRUCT " + id + " does not reference the CT series " + request.ct.id);
      }
      request.structureSet = rt;
    }
    return request;
  }
}
