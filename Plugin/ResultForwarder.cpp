#include "ResultForwarder.h"

#include "OrthancApi.h"

namespace disc
{
  namespace
  {
    bool Lists(const std::string& uri, const std::string& name)
    {
      Json::Value names;
      if (!RestGetJsonIfExists(names, uri) || !names.isArray())
      {
        return false;  // e.g. no DICOMweb plugin
      }
      for (const Json::Value& entry : names)
      {
        if (entry.isString() && entry.asString() == name)
        {
          return true;
        }
      }
      return false;
    }
  }

  Json::Value SubmitForward(const std::string& peer, const UploadedResults& stored)
  {
    Json::Value result(Json::objectValue);
    result["To"] = peer;
    Json::Value resources(Json::arrayValue);
    resources.append(stored.registrationSeries);
    resources.append(stored.correctedSeries);
    if (stored.structureSetSeries)
    {
      resources.append(*stored.structureSetSeries);
    }
    result["Resources"] = resources;
    result["Submitted"] = false;
    try
    {
      std::string uri;
      if (Lists("/modalities", peer))
      {
        result["Via"] = "modality";
        uri = "/modalities/" + peer + "/store";
      }
      else if (Lists("/dicom-web/servers", peer))
      {
        result["Via"] = "dicom-web";
        uri = "/dicom-web/servers/" + peer + "/stow";
      }
      else
      {
        result["Error"] = "Orthanc knows no DICOM modality or DICOMweb server named \"" + peer + "\"";
        return result;
      }
      Json::Value body(Json::objectValue);
      body["Resources"] = resources;
      body["Asynchronous"] = true;  // a job of Orthanc's own: the DISC job does not wait for it
      const Json::Value job = RestPostJson(uri, WriteJson(body, false));
      if (!job.isObject() || !job["ID"].isString())
      {
        result["Error"] = "Orthanc answered no transfer job";
        return result;
      }
      result["Job"] = job["ID"];
      result["Submitted"] = true;
    }
    catch (const std::exception& e)
    {
      result["Error"] = e.what();
    }
    return result;
  }
}
