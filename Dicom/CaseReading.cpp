#include "CaseReading.h"

#include "Exception.h"

#include <algorithm>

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
  }

  DicomCase ReadDicomCase(const std::vector<std::string>& ctFiles, const std::vector<std::string>& cbctFiles,
                          const std::optional<std::string>& structureSetFile)
  {
    DicomCase input;
    input.ct = Named("CT series", [&] { return ReadCtSeries(ctFiles); });
    input.cbct = Named("CBCT series", [&] { return ReadCtSeries(cbctFiles); });
    RefuseDiscOutput(input.ct.info, "CT series");
    RefuseDiscOutput(input.cbct.info, "CBCT series");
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
