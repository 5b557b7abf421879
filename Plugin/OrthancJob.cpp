#include "OrthancJob.h"

#include <algorithm>

namespace disc
{
  OrthancJob::OrthancJob(std::string type) :
    type_(std::move(type))
  {
  }

  std::string OrthancJob::Submit(std::unique_ptr<OrthancJob> job, int priority)
  {
    OrthancPluginContext* context = GetOrthancContext();
    OrthancPluginJob* handle = OrthancPluginCreateJob(
      context, job.get(), CallbackFinalize, job->type_.c_str(), CallbackGetProgress, CallbackGetContent,
      CallbackGetSerialized, CallbackStep, CallbackStop, CallbackReset);
    if (handle == nullptr)
    {
      throw Exception(ErrorKind::Server, "Cannot create the job");
    }
    job.release();  // from here Orthanc's finalize callback deletes it

    OrthancString id(OrthancPluginSubmitJob(context, handle, priority));
    if (id.IsNull())
    {
      // Not freed here: the jobs registry may already own the handle.
      throw Exception(ErrorKind::Server, "Cannot submit the job");
    }
    return id.ToString();
  }

  void OrthancJob::UpdateProgress(float progress)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    progress_ = std::clamp(progress, 0.0f, 1.0f);
  }

  void OrthancJob::UpdateContent(const Json::Value& content)
  {
    const std::string text = WriteJson(content, false);
    std::lock_guard<std::mutex> lock(mutex_);
    content_ = text;
  }

  void OrthancJob::CallbackFinalize(void* job)
  {
    delete static_cast<OrthancJob*>(job);
  }

  float OrthancJob::CallbackGetProgress(void* job)
  {
    OrthancJob& self = *static_cast<OrthancJob*>(job);
    std::lock_guard<std::mutex> lock(self.mutex_);
    return self.progress_;
  }

  const char* OrthancJob::CallbackGetContent(void* job)
  {
    OrthancJob& self = *static_cast<OrthancJob*>(job);
    std::lock_guard<std::mutex> lock(self.mutex_);
    self.contentGiven_ = self.content_;
    return self.contentGiven_.c_str();
  }

  const char* OrthancJob::CallbackGetSerialized(void* /*job*/)
  {
    return nullptr;  // not kept across restarts: a registration is cheap to ask for again
  }

  OrthancPluginJobStepStatus OrthancJob::CallbackStep(void* job)
  {
    try
    {
      return static_cast<OrthancJob*>(job)->Step();
    }
    catch (const std::exception& e)
    {
      LogError(std::string("job step failed: ") + e.what());
    }
    catch (...)
    {
      LogError("job step failed with an unknown exception");
    }
    return OrthancPluginJobStepStatus_Failure;
  }

  OrthancPluginErrorCode OrthancJob::CallbackStop(void* job, OrthancPluginJobStopReason reason)
  {
    try
    {
      static_cast<OrthancJob*>(job)->Stop(reason);
      return OrthancPluginErrorCode_Success;
    }
    catch (...)
    {
      return OrthancPluginErrorCode_Plugin;
    }
  }

  OrthancPluginErrorCode OrthancJob::CallbackReset(void* job)
  {
    try
    {
      static_cast<OrthancJob*>(job)->Reset();
      return OrthancPluginErrorCode_Success;
    }
    catch (...)
    {
      return OrthancPluginErrorCode_Plugin;
    }
  }
}
