#include "AutoTrigger.h"

#include "SeriesClassifier.h"

namespace disc
{
  AutoTrigger::AutoTrigger(IDicomStore& store, const Configuration& config, ResultRegistry& registry,
                           AutomationEvents& events, Submitter submit, Logger log) :
    store_(store),
    config_(config),
    registry_(registry),
    events_(events),
    submit_(std::move(submit)),
    log_(std::move(log))
  {
  }

  AutoTrigger::~AutoTrigger()
  {
    Stop();
  }

  void AutoTrigger::Start()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!worker_.joinable())
    {
      stopping_ = false;
      worker_ = std::thread(&AutoTrigger::Run, this);
    }
  }

  void AutoTrigger::Stop()
  {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
      queue_.clear();
    }
    wake_.notify_all();
    if (worker_.joinable())
    {
      worker_.join();
    }
  }

  void AutoTrigger::Enqueue(const std::string& seriesId)
  {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      queue_.push_back(seriesId);
    }
    wake_.notify_one();
  }

  void AutoTrigger::Run()
  {
    for (;;)
    {
      std::string seriesId;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
        if (stopping_)
        {
          return;
        }
        seriesId = queue_.front();
        queue_.pop_front();
      }
      Process(seriesId);
    }
  }

  std::string AutoTrigger::Process(const std::string& seriesId)
  {
    try
    {
      bool skipped = false;
      const std::string decision = Decide(seriesId, skipped);
      if (skipped)
      {
        events_.Record("skipped", seriesId, decision);
      }
      log_(skipped ? LogLevel::Warning : LogLevel::Info, "automatic registration: " + decision);
      return decision;
    }
    catch (const std::exception& e)
    {
      const std::string reason = std::string("series ") + seriesId + " not submitted: " + e.what();
      events_.Record("failed", seriesId, reason);
      log_(LogLevel::Warning, "automatic registration: " + reason);
      return reason;
    }
  }

  std::string AutoTrigger::Decide(const std::string& seriesId, bool& skipped)
  {
    skipped = true;
    StoredSeries cbct;
    if (!store_.LookupSeries(cbct, seriesId))
    {
      return "series " + seriesId + " is gone";
    }
    const OutputPredicate recorded = [this](const StoredSeries& s) { return registry_.IsOutput(s); };
    // A corrected CBCT keeps its source's manufacturer: one that another DISC server forwarded
    // is known by its derived image type and our description.
    const bool forwardedOutput = cbct.imageType.find("DERIVED") != std::string::npos &&
                                 cbct.seriesDescription.rfind(config_.outputs.correctedCbct, 0) == 0;
    if (IsOwnOutput(cbct, recorded) || forwardedOutput)
    {
      skipped = false;  // not a candidate: our own result
      return "series " + seriesId + " is a DISC output: ignored";
    }
    if (!IsCbct(cbct, config_.cbct))
    {
      return "series " + seriesId + " (" + cbct.modality + ", \"" + cbct.seriesDescription + "\") is not a CBCT";
    }

    const std::vector<StoredSeries> series = store_.ListPatientSeries(cbct.patientId);
    const std::vector<StoredStructureSet> structureSets = store_.ListPatientStructureSets(cbct.patientId);
    const PlanningCtChoice choice = ChoosePlanningCt(cbct, series, structureSets, config_, recorded);
    if (choice.ct == nullptr)
    {
      return "CBCT " + seriesId + ": no planning CT of patient \"" + cbct.dicomPatientId + "\" found";
    }

    const std::string pair = choice.ct->id + "/" + cbct.id;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (registry_.HasPair(choice.ct->id, cbct.id) || !triedPairs_.insert(pair).second)
      {
        return "CBCT " + seriesId + " is already registered to CT " + choice.ct->id;
      }
    }

    RegistrationRequest request;
    request.ct = *choice.ct;
    request.cbct = cbct;
    if (choice.structureSet != nullptr)
    {
      request.structureSet = *choice.structureSet;
    }
    request.parameters = config_.parameters;
    request.priority = config_.jobPriority;
    CheckRegistrationPair(request.ct, request.cbct);
    submit_(request);
    skipped = false;
    return "CBCT " + seriesId + ": registration to CT " + choice.ct->id + " submitted" +
           (choice.structureSet != nullptr ? " with RTSTRUCT " + choice.structureSet->instanceId : " without structures");
  }
}
