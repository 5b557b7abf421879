#include "RestApi.h"

#include "DiscPlugin.h"
#include "HttpStatus.h"
#include "RegistrationJob.h"
#include "backends/BackendFactory.h"


namespace disc
{
  namespace
  {
    // Waits for a submitted job the way Orthanc's own synchronous routes do, and answers its
    // content, or its failure with the status its error kind maps to.
    void AnswerWhenFinished(OrthancPluginRestOutput* output, const DiscPlugin::Submitted& job)
    {
      job.outcome->Wait();
      if (job.outcome->Succeeded())
      {
        AnswerJson(output, job.outcome->Content());
        return;
      }
      AnswerError(output, HttpStatusOf(job.outcome->Kind()), "Job " + job.jobId + " failed: " + job.outcome->Message());
    }

    Json::Value QueueStatus()
    {
      Json::Value queue(Json::objectValue);
      int pending = 0;
      Json::Value jobs;
      if (RestGetJsonIfExists(jobs, "/jobs?expand") && jobs.isArray())
      {
        for (const Json::Value& job : jobs)
        {
          pending += job["Type"].asString() == "DISC" && job["State"].asString() == "Pending";
        }
      }
      queue["Pending"] = pending;                                // in Orthanc's queue
      queue["WaitingForSlot"] = RegistrationJob::WaitingCount();  // started, waiting for ConcurrentJobs
      queue["Running"] = RegistrationJob::RunningCount();
      return queue;
    }
  }

  void PostRegister(const RestRequest& request)
  {
    DiscPlugin& plugin = GetPlugin();
    const RegistrationRequest registration =
      ParseRegistrationRequest(request.Body(), plugin.GetStore(), plugin.GetConfiguration());
    const DiscPlugin::Submitted job = plugin.Submit(registration, false);
    if (registration.synchronous)
    {
      AnswerWhenFinished(request.output, job);
      return;
    }
    Json::Value answer(Json::objectValue);
    answer["ID"] = job.jobId;
    answer["Path"] = "/jobs/" + job.jobId;
    AnswerJson(request.output, answer);
  }

  void GetRegistrations(const RestRequest& request)
  {
    AnswerJson(request.output, GetPlugin().GetRegistry().List(request.GetArgument("patient"),
                                                              request.GetArgument("cbct")));
  }

  void GetStatus(const RestRequest& request)
  {
    const DiscPlugin& plugin = GetPlugin();
    const Configuration& config = plugin.GetConfiguration();
    std::string reason;
    const bool cuda = CudaAvailable(reason);

    Json::Value status(Json::objectValue);
    status["Version"] = DISC_PLUGIN_VERSION;
    Json::Value& device = status["Device"];
    device["Configured"] = ToString(config.parameters.device);
    device["CudaAvailable"] = cuda;
    device["Reason"] = reason;
    switch (config.parameters.device)
    {
      case DeviceChoice::Cpu:
        device["Effective"] = "cpu";
        break;
      case DeviceChoice::Cuda:
        device["Effective"] = cuda ? "cuda" : "unavailable";  // such jobs fail with the reason
        break;
      default:
        device["Effective"] = cuda ? "cuda" : "cpu";
    }
    status["AutomaticProcessing"] = config.automaticProcessing;
    status["ConcurrentJobs"] = config.concurrentJobs;
    status["Queue"] = QueueStatus();
    status["Registrations"] = static_cast<Json::UInt64>(GetPlugin().GetRegistry().Size());
    AnswerJson(request.output, status);
  }

  void GetSeriesRegistrations(const RestRequest& request)
  {
    const std::string id = request.Group(0);
    Json::Value series;
    if (!RestGetJsonIfExists(series, "/series/" + id))
    {
      throw Exception(ErrorKind::NotFound, "Unknown series: " + id);
    }
    AnswerJson(request.output, GetPlugin().GetRegistry().ForSeries(id));
  }
}
