// disc-report: the experiment as a report (see --help).
#include "CaseFiles.h"
#include "CaseRun.h"
#include "Exception.h"
#include "ReportOptions.h"
#include "ReportWriter.h"

#include <filesystem>
#include <iostream>
#include <memory>

namespace fs = std::filesystem;

int main(int argc, char** argv)
{
  using namespace disc;
  try
  {
    ReportOptions options = ParseReportOptions(argc, argv);
    if (options.help)
    {
      std::cout << kReportUsage;
      return 0;
    }
    if (fs::exists(options.out))
    {
      throw Exception(ErrorKind::BadParameter, "--out " + options.out + " exists; choose a new folder");
    }
    // Built in a staging folder and renamed when complete: no half-written report.
    const fs::path staging = fs::path(options.out).concat(".partial");
    fs::remove_all(staging);
    fs::create_directories(staging);
    LogSink log = [](LogLevel level, const std::string& message) {
      std::cerr << (level == LogLevel::Info ? "" : level == LogLevel::Warning ? "warning: " : "error: ") << message << "\n";
    };
    std::vector<CaseOutcome> cases;
    for (uint64_t seed : options.seeds)
    {
      cases.push_back(RunCase(options, seed, staging.string(), log));
    }
    for (const std::string& folder : options.caseFolders)
    {
      log(LogLevel::Info, "reading the case " + folder);
      const SyntheticCase c = ReadCaseFiles(folder);
      CaseOutcome outcome = RunCase(options, c, fs::path(folder).filename().string(), staging.string(), log);
      outcome.source = "case folder " + folder + " (disc-simulate; case.json tells its anatomy)";
      cases.push_back(std::move(outcome));
    }
    std::unique_ptr<RealCaseOutcome> real;
    if (!options.realCase.empty())
    {
#ifdef DISC_REPORT_REAL_CASE
      real = std::make_unique<RealCaseOutcome>(RunRealCase(options, options.realCase, staging.string(), log));
#else
      throw Exception(ErrorKind::BadParameter, "--real needs the DICOM layer (configure with DISC_WITH_PLUGIN)");
#endif
    }
    bool met = WriteReport(options, cases, real.get(), staging.string());
    fs::rename(staging, options.out);
    std::cerr << "report written to " << (fs::path(options.out) / "report.md").string() << "; targets "
              << (met ? "met" : "NOT all met") << "\n";
    return 0;
  }
  catch (const std::exception& e)
  {
    std::cerr << "disc-report: " << e.what() << "\n";
    return 1;
  }
}
