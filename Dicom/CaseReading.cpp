#include "CaseReading.h"

#include "Exception.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

namespace disc
{
  namespace
  {
    template <typename Read>
    auto Named(const std::string& what, Read read)
    {
      try
      {
        return read();
      }
      catch (const Exception& e)
      {
        throw Exception(e.GetKind(), "The " + what + " cannot be used: " + e.what());
      }
    }

    // A series the plugin wrote says so in its own attributes (which survive a restart, a
    // lost registry and forwarding): our Contributing Equipment, or our Manufacturer on a
    // derived image (synthetic test images carry our Manufacturer as ORIGINAL images).
    // Registering it again would register a result to its own source.
    void RefuseDiscOutput(const SeriesInfo& info, const std::string& what)
    {
      const auto& equipment = info.contributingManufacturers;
      const bool derived = info.imageType.rfind("DERIVED", 0) == 0;
      const bool ours = (derived && info.manufacturer == kDiscManufacturer) ||
                        std::find(equipment.begin(), equipment.end(), kDiscManufacturer) != equipment.end();
      if (ours)
      {
        throw Exception(ErrorKind::BadInput, "The " + what + " is a DISC output (" + kDiscManufacturer +
                                               (info.derivationDescription.empty() ? std::string()
                                                                                   : ": " + info.derivationDescription) +
                                               "): outputs are never registered again");
      }
    }

    // The LPS box holding every voxel centre of the grid.
    std::array<std::array<double, 2>, 3> Extent(const Geometry& g)
    {
      std::array<std::array<double, 2>, 3> box;
      for (auto& axis : box)
      {
        axis = {{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()}};
      }
      for (int corner = 0; corner < 8; corner++)
      {
        const Vec3 index{{(corner & 1) ? g.size[0] - 1.0 : 0.0, (corner & 2) ? g.size[1] - 1.0 : 0.0,
                          (corner & 4) ? g.size[2] - 1.0 : 0.0}};
        const Vec3 p = g.IndexToPoint(index);
        for (int a = 0; a < 3; a++)
        {
          box[a] = {{std::min(box[a][0], p[a]), std::max(box[a][1], p[a])}};
        }
      }
      return box;
    }

    // In one frame of reference the positions are the patient's: volumes without a point in
    // common image different anatomy (or carry wrong positions), whatever the pixels look like.
    // (Series in different frames are aligned by the rigid stage, which may start from their
    // centres.)
    void RefuseDisjointVolumesInOneFrame(const CtSeries& ct, const CtSeries& cbct)
    {
      const std::string& frame = ct.info.frameOfReferenceUid;
      if (frame.empty() || frame != cbct.info.frameOfReferenceUid)
      {
        return;
      }
      const auto a = Extent(ct.image.geometry);
      const auto b = Extent(cbct.image.geometry);
      double squared = 0;
      for (int axis = 0; axis < 3; axis++)
      {
        const double gap = std::max(a[axis][0] - b[axis][1], b[axis][0] - a[axis][1]);
        squared += gap > 0 ? gap * gap : 0;
      }
      if (squared > 0)
      {
        std::ostringstream line;
        line << "CT and CBCT share their frame of reference but their volumes are " << std::fixed
             << std::setprecision(1) << std::sqrt(squared)
             << " mm apart: they cannot show the same anatomy (a wrong series, or wrong positions)";
        throw Exception(ErrorKind::BadInput, line.str());
      }
    }
  }

  DicomCase ReadDicomCase(const std::vector<std::string>& ctFiles, const std::vector<std::string>& cbctFiles,
                          const std::optional<std::string>& structureSetFile)
  {
    DicomCase input;
    input.ct = Named("CT series", [&] { return ReadCtSeries(ctFiles); });
    input.cbct = Named("CBCT series", [&] { return ReadCtSeries(cbctFiles); });
    RefuseDiscOutput(input.ct.info, "CT series");
    RefuseDiscOutput(input.cbct.info, "CBCT series");
    RefuseDisjointVolumesInOneFrame(input.ct, input.cbct);
    if (structureSetFile)
    {
      input.structureSet = Named("RTSTRUCT", [&] { return ReadRtStruct(*structureSetFile); });
      const std::string& frame = input.structureSet->frameOfReferenceUid;
      if (!frame.empty() && frame != input.ct.info.frameOfReferenceUid)
      {
        throw Exception(ErrorKind::BadInput, "The RTSTRUCT is not in the CT's frame of reference");
      }
    }
    return input;
  }
}
