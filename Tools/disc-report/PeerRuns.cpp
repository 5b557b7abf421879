#include "PeerRuns.h"

#include "Exception.h"
#include "ItkImageIo.h"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

namespace disc
{
  namespace
  {
    namespace fs = std::filesystem;

    std::string Quoted(const fs::path& path)
    {
      std::string out = "'";
      for (char c : path.string())
      {
        out += c == '\'' ? std::string("'\\''") : std::string(1, c);
      }
      return out + "'";
    }

    std::string Tail(const fs::path& file, size_t characters)
    {
      std::ifstream in(file);
      std::stringstream s;
      s << in.rdbuf();
      const std::string text = s.str();
      return text.size() > characters ? text.substr(text.size() - characters) : text;
    }

    // A fresh folder for one run, removed when the run ends.
    class WorkFolder
    {
    public:
      explicit WorkFolder(const std::string& peer)
      {
        static std::atomic<int> counter{0};
        path_ = fs::temp_directory_path() /
                ("disc-report-" + peer + "-" + std::to_string(getpid()) + "-" + std::to_string(counter++));
        fs::remove_all(path_);
        fs::create_directories(path_);
      }
      ~WorkFolder()
      {
        std::error_code ignored;
        fs::remove_all(path_, ignored);
      }
      const fs::path& Path() const { return path_; }

    private:
      fs::path path_;
    };

    // Runs `command` under `timeout`, stdout and stderr into `logFile`; throws with the log's end.
    void Run(const std::string& command, const fs::path& logFile, int timeoutSeconds)
    {
      const std::string line = "timeout " + std::to_string(timeoutSeconds) + " " + command + " > " + Quoted(logFile) + " 2>&1";
      const int status = std::system(line.c_str());
      if (status != 0)
      {
        throw Exception(ErrorKind::Internal, "`" + command + "` failed (status " + std::to_string(status) +
                                                 (WEXITSTATUS(status) == 124 ? ", timed out" : "") + "): ..." +
                                                 Tail(logFile, 600));
      }
    }

    int Threads(const PeerSettings& settings)
    {
      return settings.threads > 0 ? settings.threads : std::max(1u, std::thread::hardware_concurrency());
    }

    // The peer's field, checked to lie on the CBCT grid (its header is written with fewer digits).
    DisplacementField ReadPeerField(const fs::path& file, const Geometry& cbctGrid)
    {
      DisplacementField field = ReadField(file.string());
      if (!field.geometry.SameGridAs(cbctGrid, 1e-3))
      {
        throw Exception(ErrorKind::Internal, "the field in " + file.string() + " is not on the CBCT grid");
      }
      field.geometry = cbctGrid;
      return field;
    }

    fs::path FindFile(const fs::path& folder, const std::string& stem)
    {
      for (const auto& entry : fs::directory_iterator(folder))
      {
        if (entry.path().stem() == stem && entry.path().extension() != ".raw")
        {
          return entry.path();
        }
      }
      throw Exception(ErrorKind::Internal, "no " + stem + ".* in " + folder.string());
    }

    // elastix maps fixed (CBCT) points to moving (CT) points: transformix -def all writes
    // T(x) - x in LPS mm on the fixed grid, the engine's pull convention already.
    DisplacementField Elastix(const fs::path& work, const PeerSettings& settings, const Geometry& cbctGrid)
    {
      const fs::path folder(settings.parameterFolder);
      Run("elastix -f " + Quoted(work / "cbct.mha") + " -m " + Quoted(work / "ct.mha") + " -fMask " +
            Quoted(work / "fov.mha") + " -p " + Quoted(folder / "elastix-rigid.txt") + " -p " +
            Quoted(folder / "elastix-bspline.txt") + " -threads " + std::to_string(Threads(settings)) + " -out " +
            Quoted(work),
          work / "elastix-run.log", settings.timeoutSeconds);
      const fs::path field = work / "field";
      fs::create_directories(field);
      Run("transformix -def all -tp " + Quoted(work / "TransformParameters.1.txt") + " -threads " +
            std::to_string(Threads(settings)) + " -out " + Quoted(field),
          work / "transformix-run.log", settings.timeoutSeconds);
      return ReadPeerField(FindFile(field, "deformationField"), cbctGrid);
    }

    // plastimatch's vf_out is on the fixed (CBCT) grid, vectors from the fixed voxel to its
    // moving (CT) point, LPS mm: the pull convention; it composes the rigid stages in.
    DisplacementField Plastimatch(const fs::path& work, const PeerSettings& settings, const Geometry& cbctGrid)
    {
      const fs::path stages = fs::path(settings.parameterFolder) / "plastimatch-demons.txt";
      std::ifstream in(stages);
      if (!in)
      {
        throw Exception(ErrorKind::BadInput, "cannot read " + stages.string());
      }
      std::stringstream text;
      text << in.rdbuf();
      const fs::path command = work / "register.txt";
      std::ofstream out(command);
      out << "[GLOBAL]\nfixed=" << (work / "cbct.mha").string() << "\nmoving=" << (work / "ct.mha").string()
          << "\nfixed_roi=" << (work / "fov.mha").string() << "\nvf_out=" << (work / "field.mha").string() << "\n\n"
          << text.str();
      out.close();
      const std::string threads = std::to_string(Threads(settings));
      Run("env OMP_NUM_THREADS=" + threads + " ITK_GLOBAL_DEFAULT_NUMBER_OF_THREADS=" + threads +
            " plastimatch register " + Quoted(command),
          work / "plastimatch-run.log", settings.timeoutSeconds);
      return ReadPeerField(work / "field.mha", cbctGrid);
    }
  }

  std::string DefaultPeerParameterFolder()
  {
    return DISC_PEER_PARAMETER_FOLDER;
  }

  PeerOutcome RunPeer(const std::string& name, const Image& ct, const Image& cbct, const Mask& fov,
                      const PeerSettings& settings, const LogSink& log)
  {
    PeerOutcome outcome;
    outcome.name = name;
    const auto start = std::chrono::steady_clock::now();
    try
    {
      WorkFolder work(name);
      WriteImage(ct, (work.Path() / "ct.mha").string());
      WriteImage(cbct, (work.Path() / "cbct.mha").string());
      WriteMask(fov, (work.Path() / "fov.mha").string());
      const auto registration = std::chrono::steady_clock::now();
      if (name == "elastix")
      {
        outcome.field = Elastix(work.Path(), settings, cbct.geometry);
      }
      else if (name == "plastimatch")
      {
        outcome.field = Plastimatch(work.Path(), settings, cbct.geometry);
      }
      else
      {
        throw Exception(ErrorKind::BadParameter, "unknown peer " + name);
      }
      outcome.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - registration).count();
      outcome.ok = true;
    }
    catch (const std::exception& e)
    {
      outcome.failure = e.what();
      outcome.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      log(LogLevel::Warning, name + " failed: " + outcome.failure);
    }
    return outcome;
  }
}
