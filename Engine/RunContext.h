#pragma once
// What a run carries from its caller down to every stage: where log lines go, where progress
// goes (as a stage and a fraction of that stage), and the flag that cancels it. One object,
// passed by reference, instead of a setter per stage; an empty context logs and reports nothing.
#include "Log.h"

#include <atomic>
#include <functional>
#include <string>
#include <vector>

namespace disc
{
  // The stages of one registration job, in the order they run; a run may skip some.
  enum class Stage
  {
    Download,     // the series leave the PACS (plugin only)
    Decode,       // DICOM or image files become volumes
    Rigid,
    Resample,     // the CT onto the CBCT grid, the valid mask
    Deformable,
    Propagation,  // the CT's structures onto the CBCT
    Encode,       // the outputs become DICOM or image files
    Upload        // the outputs enter the PACS (plugin only)
  };

  const std::vector<Stage>& AllStages();  // in the order they run
  const char* ToString(Stage stage);  // "download", "decode", "rigid", ...
  const char* Describe(Stage stage);  // "downloading the series", ... (job content, CLI)

  struct Progress
  {
    Stage stage = Stage::Decode;
    double fraction = 0;  // 0..1 of the stage
    int level = 0;        // rigid: 0 = coarsest; deformable: pyramid level, 0 = full resolution
    int iteration = 0;
  };

  using ProgressSink = std::function<void(const Progress&)>;

  class RunContext
  {
  public:
    RunContext() = default;
    RunContext(LogSink log, ProgressSink progress, const std::atomic<bool>* cancel);

    void Log(LogLevel level, const std::string& message) const;
    void Report(Stage stage, double fraction, int level = 0, int iteration = 0) const;

    bool IsCancelled() const;
    // Throws Exception(Cancelled) once the flag is raised.
    void CheckCancel() const;

    const LogSink& GetLogSink() const
    {
      return log_;
    }

  private:
    LogSink log_;
    ProgressSink progress_;
    const std::atomic<bool>* cancel_ = nullptr;
  };

  // The whole run's progress from a stage's: each stage weighs its typical share of a job's
  // time, and only the stages a run has count (the CLI neither downloads nor uploads).
  class ProgressPlan
  {
  public:
    explicit ProgressPlan(std::vector<Stage> stages);
    double Overall(const Progress& progress) const;

  private:
    std::vector<Stage> stages_;
    double total_ = 0;
  };

  // Seconds spent in each stage of a run, in the order they ran.
  struct StageSeconds
  {
    std::vector<std::pair<Stage, double>> entries;

    void Add(Stage stage, double seconds);
    double Of(Stage stage) const;  // 0 when the stage did not run
  };
}
