#include "RegistrationRequest.h"

#include "Exception.h"

#include <json/reader.h>

#include <algorithm>
#include <memory>
#include <set>

namespace disc
{
  namespace
  {
    Json::Value ParseBody(const std::string& body)
    {
      Json::CharReaderBuilder builder;
      builder["strictRoot"] = true;
      builder["rejectDupKeys"] = true;
      std::unique_ptr<Json::CharReader> reader(builder.newCharReader());
      Json::Value root;
      std::string errors;
      if (!reader->parse(body.data(), body.data() + body.size(), &root, &errors))
      {
        throw Exception(ErrorKind::BadRequest, "The body is not valid JSON: " + errors);
      }
      if (!root.isObject())
      {
        throw Exception(ErrorKind::BadRequest, "The body must be a JSON object");
      }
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
      return root[key].asString();
    }

    StoredSeries LookupCtSeries(IDicomStore& store, const std::string& id, const char* role)
    {
      StoredSeries info;
      if (!store.LookupSeries(info, id))
      {
        throw Exception(ErrorKind::BadRequest, std::string("Unknown ") + role + " series: " + id);
      }
      if (info.modality != "CT")
      {
        throw Exception(ErrorKind::BadRequest, std::string("The ") + role + " series " + id + " is not a CT (modality \"" +
                        info.modality + "\")");
      }
      return info;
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
      throw Exception(ErrorKind::BadRequest, "CT and CBCT belong to different patients (\"" + ct.dicomPatientId + "\" and \"" +
                      cbct.dicomPatientId + "\")");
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
    static const std::set<std::string> known = {"CT", "CBCT", "RTSTRUCT", "Parameters", "Synchronous", "Priority"};
    for (const std::string& key : root.getMemberNames())
    {
      if (known.count(key) == 0)
      {
        throw Exception(ErrorKind::BadRequest, "Unknown key \"" + key + "\" (expected CT, CBCT, RTSTRUCT, Parameters, Synchronous, Priority)");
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
    if (root.isMember("Priority"))
    {
      if (!root["Priority"].isInt())
      {
        throw Exception(ErrorKind::BadRequest, "\"Priority\" must be an integer");
      }
      request.priority = root["Priority"].asInt();
    }

    request.parameters = config.parameters;
    if (root.isMember("Parameters"))
    {
      ApplyParametersJson(request.parameters, root["Parameters"], "Parameters", true);
    }

    request.ct = LookupCtSeries(store, RequiredString(root, "CT"), "CT");
    request.cbct = LookupCtSeries(store, RequiredString(root, "CBCT"), "CBCT");
    CheckRegistrationPair(request.ct, request.cbct);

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
