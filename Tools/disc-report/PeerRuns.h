#pragma once
// Other registration programs on the same case, for comparison: Debian's elastix (rigid, then
// B-spline, Mattes MI) and plastimatch (rigid, then ITK demons with histogram matching). Each
// runs as a subprocess on MetaImage files in a temporary folder, with its own rigid stage and
// the parameter files kept in TestBed/peers/; its field is read back in the engine's convention
// (CBCT grid, pull, LPS mm, into the original CT).
#include "Log.h"
#include "Volume.h"

#include <string>
#include <vector>

namespace disc
{
  struct PeerSettings
  {
    std::vector<std::string> names{"elastix", "plastimatch"};  // the peers to run, in order
    std::string parameterFolder;  // elastix-rigid.txt, elastix-bspline.txt, plastimatch-demons.txt
    int threads = 0;              // 0 = all hardware threads
    int timeoutSeconds = 900;     // a peer running longer is stopped and reported as failed
  };

  struct PeerOutcome
  {
    std::string name;
    bool ok = false;
    std::string failure;      // why not, when !ok (the subprocess' log stays in the message)
    double seconds = 0;       // the subprocesses' wall time, rigid stage included
    DisplacementField field;  // CBCT grid, pull, LPS mm along the CBCT's axes, into `ct`
  };

  // "elastix" or "plastimatch". `fov`: the CBCT's field of view (the fixed-image mask).
  PeerOutcome RunPeer(const std::string& name, const Image& ct, const Image& cbct, const Mask& fov,
                      const PeerSettings& settings, const LogSink& log);

  // The folder of the peers' parameter files in the source tree (a build-time constant).
  std::string DefaultPeerParameterFolder();
}
