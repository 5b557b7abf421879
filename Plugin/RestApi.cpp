#include "RestApi.h"

#include "DiscPlugin.h"
#include "HttpStatus.h"
#include "InputLimits.h"
#include "RegistrationJob.h"
#include "backends/BackendFactory.h"

#include <algorithm>


namespace disc
{
  namespace
  {
    Json::Value JobReference(const std::string& jobId)
    {
      Json::Value answer(Json::objectValue);
      answer["ID"] = jobId;
      answer["Path"] = "/jobs/" + jobId;
      return answer;
    }

    // Waits for a submitted job at most `seconds` and answers its content, or its failure with
    // the status its error kind maps to; a job still running is answered 202 Accepted with the
    // job to poll, so that no HTTP thread is held longer (the job goes on). When Orthanc stops
    // meanwhile, 503 at once: the registration resumes at the next start, under a new job.
    void AnswerWhenFinished(OrthancPluginRestOutput* output, const DiscPlugin::Submitted& job,
                            const RegistrationRequest& request, int seconds)
    {
      const SynchronousWaits::Waiter waiter(GetPlugin().GetSynchronousWaits(), job.outcome);
      const bool ended = job.outcome->WaitFor(seconds);
      if (!ended && job.outcome->Interrupted())
      {
        Json::Value answer = JobReference(job.jobId);
        answer["State"] = "Interrupted";
        answer["HttpStatus"] = 503;
        answer["Message"] = "Orthanc is stopping: the registration resumes when it starts again; poll "
                            "/disc/registrations?cbct=" + request.cbct.id;
        AnswerJson(output, answer, 503);
        return;
      }
      if (!ended)
      {
        Json::Value answer = JobReference(job.jobId);
        answer["State"] = "Running";
        answer["Message"] = "The job is still running after the " + std::to_string(seconds) +
                            " s of DISC.SynchronousTimeout; poll its Path";
        AnswerJson(output, answer, 202);
        return;
      }
      if (job.outcome->Succeeded())
      {
        AnswerJson(output, job.outcome->Content());
        return;
      }
      AnswerError(output, HttpStatusOf(job.outcome->Kind()), "Job " + job.jobId + " failed: " + job.outcome->Message());
    }

    // ?patient= takes an Orthanc identifier or a DICOM PatientID (LO: at most 64 characters,
    // no control characters or backslash); ?cbct= an Orthanc identifier. Empty: no filter.
    void CheckListingFilters(const std::string& patient, const std::string& cbct)
    {
      const bool patientIdValue = patient.size() <= 64 && std::all_of(patient.begin(), patient.end(), [](char c) {
        return static_cast<unsigned char>(c) >= 0x20 && c != '\\' && c != 0x7f;
      });
      if (!patientIdValue)  // an Orthanc identifier is such a value too
      {
        throw Exception(ErrorKind::BadRequest, "?patient= must be an Orthanc identifier or a DICOM PatientID (at most 64 "
                                               "characters, no control characters or backslash), not \"" +
                                                 Excerpt(patient) + "\"");
      }
      if (!cbct.empty())
      {
        RequireOrthancId(cbct, "?cbct=");
      }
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
    const DiscPlugin::Submitted job = plugin.Submit(registration, false, registration.force);
    if (!job.isNew && !job.outcome)  // the same content was registered: its record answers
    {
      Json::Value answer = job.registration;
      answer["Existing"] = true;
      AnswerJson(request.output, answer);
      return;
    }
    if (registration.synchronous)
    {
      AnswerWhenFinished(request.output, job, registration, plugin.GetConfiguration().synchronousTimeoutSeconds);
      return;
    }
    Json::Value answer = JobReference(job.jobId);
    if (!job.isNew)
    {
      answer["Existing"] = true;  // the job already registering the same content
    }
    AnswerJson(request.output, answer);
  }

  void GetRegistrations(const RestRequest& request)
  {
    const std::string patient = request.GetArgument("patient");
    const std::string cbct = request.GetArgument("cbct");
    CheckListingFilters(patient, cbct);
    AnswerJson(request.output, GetPlugin().GetRegistry().List(patient, cbct));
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
    // Skipped and failed automatic registrations and deliveries, newest first (AutomationEvents.h).
    status["Events"] = plugin.GetEvents().ToJson();
    AnswerJson(request.output, status);
  }

  void GetSeriesRegistrations(const RestRequest& request)
  {
    const std::string id = request.Group(0);
    Json::Value series;
    // An identifier of another form names no series (and is never spliced into a REST path).
    if (!IsOrthancId(id) || !RestGetJsonIfExists(series, "/series/" + id))
    {
      throw Exception(ErrorKind::NotFound, "Unknown series: " + Excerpt(id));
    }
    AnswerJson(request.output, GetPlugin().GetRegistry().ForSeries(id));
  }
}
