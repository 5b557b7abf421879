#include "ResultForwarder.h"

#include "OrthancApi.h"

#include <chrono>
#include <thread>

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

    // The final state of an Orthanc job: empty on success, else the reason.
    std::string WaitForJob(const std::string& id, const std::atomic<bool>& cancel, double timeoutSeconds)
    {
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeoutSeconds);
      for (;;)
      {
        const Json::Value job = RestGetJson("/jobs/" + id);
        const std::string state = job["State"].asString();
        if (state == "Success")
        {
          return "";
        }
        if (state == "Failure")
        {
          return "the transfer failed: " + job["ErrorDescription"].asString() +
                 (job["ErrorDetails"].asString().empty() ? "" : " (" + job["ErrorDetails"].asString() + ")");
        }
        if (cancel.load())
        {
          return "cancelled while job " + id + " was " + state;
        }
        if (std::chrono::steady_clock::now() > deadline)
        {
          return "job " + id + " was still " + state + " after " + std::to_string(static_cast<int>(timeoutSeconds)) +
                 " s (is Orthanc's ConcurrentJobs at least 2?)";
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
      }
    }
  }

  Json::Value ForwardResults(const std::string& peer, const UploadedResults& stored,
                             const std::atomic<bool>& cancel, double timeoutSeconds)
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
    result["Success"] = false;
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
      body["Asynchronous"] = true;  // a job we can wait for without holding Orthanc's REST thread
      const Json::Value job = RestPostJson(uri, WriteJson(body, false));
      result["Job"] = job["ID"];
      const std::string error = WaitForJob(job["ID"].asString(), cancel, timeoutSeconds);
      if (error.empty())
      {
        result["Success"] = true;
      }
      else
      {
        result["Error"] = error;
      }
    }
    catch (const std::exception& e)
    {
      result["Error"] = e.what();
    }
    return result;
  }
}
