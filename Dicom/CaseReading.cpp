#include "CaseReading.h"

#include "Exception.h"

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
  }

  DicomCase ReadDicomCase(const std::vector<std::string>& ctFiles, const std::vector<std::string>& cbctFiles,
                          const std::optional<std::string>& structureSetFile)
  {
    DicomCase input;
    input.ct = Named("CT series", [&] { return ReadCtSeries(ctFiles); });
    input.cbct = Named("CBCT series", [&] { return ReadCtSeries(cbctFiles); });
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
