#include "CasePeers.h"

#include "FieldOfView.h"
#include "PeerRuns.h"
#include "Resample.h"

namespace disc
{
  void RunPeersOnCase(const ReportOptions& options, const SyntheticCase& c, const std::string& tag, const LogSink& log,
                      std::vector<MethodRun>& runs, std::vector<MethodResult>& results,
                      std::vector<std::string>& failures)
  {
    if (options.peers.names.empty())
    {
      return;
    }
    // The field of view the pipeline itself finds, so every method sees the same CBCT voxels.
    const Mask fov = EstimateCbctFieldOfView(c.cbct, options.params.cbctPaddingValue);
    for (const std::string& peer : options.peers.names)
    {
      log(LogLevel::Info, tag + ": registering with " + peer);
      PeerOutcome p = RunPeer(peer, c.ct, c.cbct, fov, options.peers, log);
      if (!p.ok)
      {
        failures.push_back(peer + ": " + p.failure);
        continue;
      }
      MethodRun run;
      run.name = peer;
      run.seconds = p.seconds;
      run.deformableSeconds = NAN;
      run.backend = "subprocess";
      runs.push_back(run);
      MethodResult m;
      m.name = peer;
      m.deformedCt = WarpImage(c.ct, p.field, static_cast<float>(options.caseOptions.paddingValue), options.threads);
      m.field = std::move(p.field);
      results.push_back(std::move(m));
    }
  }
}
