#include "RunContext.h"

#include "Exception.h"

#include <algorithm>

namespace disc
{
  namespace
  {
    struct StageInfo
    {
      Stage stage;
      const char* name;
      const char* description;
      double weight;  // typical share of a job's time on a GPU node, for progress only
    };

    const StageInfo kStages[] = {
      {Stage::Download, "download", "downloading the series", 0.06},
      {Stage::Decode, "decode", "reading the series", 0.04},
      {Stage::Rigid, "rigid", "rigid alignment", 0.13},
      {Stage::Resample, "resample", "resampling the CT", 0.04},
      {Stage::Deformable, "deformable", "deformable registration", 0.60},
      {Stage::Propagation, "propagation", "propagating the structures", 0.05},
      {Stage::Encode, "encode", "writing the results", 0.04},
      {Stage::Upload, "upload", "storing the results", 0.04},
    };

    const StageInfo& Info(Stage stage)
    {
      return kStages[static_cast<int>(stage)];
    }
  }

  const std::vector<Stage>& AllStages()
  {
    static const std::vector<Stage> stages = [] {
      std::vector<Stage> list;
      for (const StageInfo& info : kStages)
      {
        list.push_back(info.stage);
      }
      return list;
    }();
    return stages;
  }

  const char* ToString(Stage stage)
  {
    return Info(stage).name;
  }

  const char* Describe(Stage stage)
  {
    return Info(stage).description;
  }

  RunContext::RunContext(LogSink log, ProgressSink progress, const std::atomic<bool>* cancel) :
    log_(std::move(log)),
    progress_(std::move(progress)),
    cancel_(cancel)
  {
  }

  void RunContext::Log(LogLevel level, const std::string& message) const
  {
    if (log_)
    {
      log_(level, message);
    }
  }

  void RunContext::Report(Stage stage, double fraction, int level, int iteration) const
  {
    if (progress_)
    {
      progress_({stage, std::clamp(fraction, 0.0, 1.0), level, iteration});
    }
  }

  bool RunContext::IsCancelled() const
  {
    return cancel_ != nullptr && cancel_->load();
  }

  void RunContext::CheckCancel() const
  {
    if (IsCancelled())
    {
      throw Exception(ErrorKind::Cancelled, "registration cancelled");
    }
  }

  ProgressPlan::ProgressPlan(std::vector<Stage> stages) :
    stages_(std::move(stages))
  {
    for (Stage s : stages_)
    {
      total_ += Info(s).weight;
    }
  }

  double ProgressPlan::Overall(const Progress& progress) const
  {
    double before = 0;
    for (Stage s : stages_)
    {
      if (s == progress.stage)
      {
        return std::clamp((before + Info(s).weight * progress.fraction) / total_, 0.0, 1.0);
      }
      before += Info(s).weight;
    }
    return 0;  // a stage outside the plan (none in the product's callers) moves nothing
  }

  void StageSeconds::Add(Stage stage, double seconds)
  {
    for (auto& entry : entries)
    {
      if (entry.first == stage)
      {
        entry.second += seconds;
        return;
      }
    }
    entries.emplace_back(stage, seconds);
  }

  double StageSeconds::Of(Stage stage) const
  {
    for (const auto& entry : entries)
    {
      if (entry.first == stage)
      {
        return entry.second;
      }
    }
    return 0;
  }
}
