#include "CaseWriting.h"

#include "ImageSeriesWriter.h"
#include "RegWriter.h"
#include "RtStructWriter.h"

namespace disc
{
  namespace
  {
    // Series numbers of the outputs, high enough to sort after the clinical series.
    const int kRegistrationSeriesNumber = 9001;
    const int kCorrectedSeriesNumber = 9002;
    const int kStructureSetSeriesNumber = 9003;
  }

  DicomOutputs WriteDicomCase(const DicomCase& input, const CaseResult& result, Mode mode,
                              const OutputDescriptions& descriptions, const std::string& softwareVersions)
  {
    DicomOutputs output;
    const CtSeries& ct = input.ct;
    const CtSeries& cbct = input.cbct;

    ImageSeriesOptions corrected;
    corrected.study = cbct.info.study;
    corrected.frameOfReferenceUid = cbct.info.frameOfReferenceUid;
    corrected.seriesNumber = kCorrectedSeriesNumber;
    corrected.seriesDescription = descriptions.correctedCbct;
    corrected.derived = true;
    corrected.derivationDescription = std::string("DISC intensity correction (") + ToString(mode) +
                                      ") of the CBCT against the deformed planning CT";
    corrected.sourceImages = cbct.info.InstanceReferences();
    WrittenSeries correctedSeries = WriteImageSeries(result.registration.correctedFixed, corrected);
    output.correctedSeriesUid = correctedSeries.info.seriesInstanceUid;
    output.correctedCbct = std::move(correctedSeries.instances);

    DeformableRegistrationInput reg;
    reg.fixed = cbct.info;
    reg.moving = ct.info;
    reg.cbctToCt = result.rigid.transform;
    reg.field = &result.registration.field;
    reg.seriesNumber = kRegistrationSeriesNumber;
    reg.seriesDescription = descriptions.registration;
    reg.softwareVersions = softwareVersions;
    output.registration = WriteDeformableRegistration(reg);

    if (input.structureSet)
    {
      RtStructOptions options;
      options.seriesNumber = kStructureSetSeriesNumber;
      options.seriesDescription = descriptions.structureSet;
      output.structureSet = WriteRtStruct(result.structures, cbct.info, cbct.image.geometry, options);
    }
    return output;
  }
}
