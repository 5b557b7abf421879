#include "CaseWriting.h"

#include "ImageSeriesWriter.h"
#include "RegWriter.h"

namespace disc
{
  namespace
  {
    // Series numbers of the outputs: these bases plus the CBCT's series number modulo 1000
    // (DerivedSeriesNumber), so each fraction's outputs differ and sort after the clinical series.
    const int kRegistrationSeriesBase = 91000;
    const int kCorrectedSeriesBase = 92000;
    const int kStructureSetSeriesBase = 93000;
  }

  DicomOutputs WriteDicomCase(const DicomCase& input, const std::vector<std::string>& cbctFiles,
                              const CaseResult& result, Mode mode, const OutputOptions& options)
  {
    DicomOutputs output;
    const CtSeries& ct = input.ct;
    const CtSeries& cbct = input.cbct;
    const OutputDescriptions& descriptions = options.descriptions;

    DerivedSeriesOptions corrected;
    corrected.seriesNumber = DerivedSeriesNumber(kCorrectedSeriesBase, cbct.info.seriesNumber);
    corrected.seriesDescription = DerivedSeriesDescription(descriptions.correctedCbct, cbct.info);
    corrected.derivationDescription = std::string("DISC intensity correction (") + ToString(mode) +
                                      ") of the CBCT against the deformed planning CT";
    corrected.softwareVersions = options.softwareVersions;
    WrittenSeries correctedSeries =
      WriteDerivedImageSeries(result.registration.correctedFixed, cbct.info, cbctFiles, corrected);
    output.correctedSeriesUid = correctedSeries.info.seriesInstanceUid;
    output.correctedCbct = std::move(correctedSeries.instances);

    DeformableRegistrationInput reg;
    reg.fixed = cbct.info;
    reg.moving = ct.info;
    reg.cbctToCt = result.rigid.transform;
    reg.field = &result.registration.field;
    reg.gridSpacingMm = options.regGridSpacingMm;
    reg.seriesNumber = DerivedSeriesNumber(kRegistrationSeriesBase, cbct.info.seriesNumber);
    reg.seriesDescription = DerivedSeriesDescription(descriptions.registration, cbct.info);
    reg.softwareVersions = options.softwareVersions;
    output.registration = WriteDeformableRegistration(reg);

    if (input.structureSet)
    {
      RtStructOptions rt;
      for (size_t n = 0; n < input.structureSet->structures.size() && n < result.propagation.size(); n++)
      {
        rt.observations.push_back(
          PropagationObservation(input.structureSet->structures[n].name, result.propagation[n].ShareKept()));
      }
      rt.seriesNumber = DerivedSeriesNumber(kStructureSetSeriesBase, cbct.info.seriesNumber);
      rt.seriesDescription = DerivedSeriesDescription(descriptions.structureSet, cbct.info);
      rt.description = PropagatedSetDescription(input.structureSet->label, cbct.info);
      rt.predecessorSopInstanceUid = input.structureSet->sopInstanceUid;
      output.structureSet = WriteRtStruct(result.structures, cbct.info, cbct.image.geometry, rt);
      output.structureObservations = rt.observations;
    }
    return output;
  }
}
