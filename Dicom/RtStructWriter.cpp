#include "RtStructWriter.h"

#include "DicomDataset.h"
#include "Exception.h"

#include <cmath>

namespace disc
{
  namespace
  {
    // The slice whose plane holds the contour, or -1 when it is off the grid's slices.
    int SliceOf(const PlanarContour& contour, const Geometry& grid)
    {
      double sum = 0;
      std::vector<double> ks;
      for (const auto& point : contour.points)
      {
        ks.push_back(grid.PointToIndex(point)[2]);
        sum += ks.back();
      }
      const int k = static_cast<int>(std::lround(sum / static_cast<double>(ks.size())));
      if (k < 0 || k >= grid.size[2])
      {
        return -1;
      }
      for (double value : ks)
      {
        if (std::abs(value - k) > 0.25)
        {
          return -1;
        }
      }
      return k;
    }

    std::string ContourData(const PlanarContour& contour)
    {
      std::string text;
      char value[32];
      for (const auto& point : contour.points)
      {
        for (int a = 0; a < 3; a++)
        {
          // Micrometre precision; at most 16 characters for any patient coordinate.
          std::snprintf(value, sizeof(value), "%.3f", point[a]);
          if (!text.empty())
          {
            text += '\\';
          }
          text += value;
        }
      }
      return text;
    }
  }

  DicomInstance WriteRtStruct(const std::vector<Structure>& structures, const SeriesInfo& imageSeries,
                              const Geometry& imageGrid, const RtStructOptions& options)
  {
    if (imageSeries.sopInstanceUids.size() != static_cast<size_t>(imageGrid.size[2]))
    {
      throw Exception(ErrorKind::BadInput, "the image grid has " + std::to_string(imageGrid.size[2]) +
                                               " slices but the image series " +
                                               std::to_string(imageSeries.sopInstanceUids.size()));
    }
    if (imageSeries.frameOfReferenceUid.empty() || imageSeries.study.studyInstanceUid.empty() ||
        imageSeries.seriesInstanceUid.empty())
    {
      throw Exception(ErrorKind::BadInput, "the image series lacks its frame of reference, study or series UID");
    }
    if (structures.empty())
    {
      // The ROI sequences are Type 1 with at least one item: no valid RTSTRUCT holds no ROI.
      throw Exception(ErrorKind::BadInput, "no structures to write in an RTSTRUCT");
    }
    if (options.label.empty() || options.label.size() > 16)
    {
      throw Exception(ErrorKind::BadParameter, "the Structure Set Label must have 1 to 16 characters");
    }
    if (options.approvalStatus != "UNAPPROVED" && options.approvalStatus != "APPROVED" &&
        options.approvalStatus != "REJECTED")
    {
      throw Exception(ErrorKind::BadParameter, "unknown approval status '" + options.approvalStatus + "'");
    }
    if (!options.observations.empty() && options.observations.size() != structures.size())
    {
      throw Exception(ErrorKind::BadParameter, "observation texts must be given for every structure or none");
    }
    for (const auto& observation : options.observations)
    {
      if (observation.label.size() > 16)
      {
        throw Exception(ErrorKind::BadParameter, "an ROI Observation Label has more than 16 characters");
      }
    }

    DcmFileFormat file;
    DcmDataset& data = *file.getDataset();
    const std::string sopInstanceUid = NewUid();
    const std::string date = DicomDate();
    const std::string time = DicomTime();
    PutSopCommon(data, UID_RTStructureSetStorage, sopInstanceUid, imageSeries.study.characterSet);
    PutPatientStudy(data, imageSeries.study);

    // RT Series and General Equipment.
    PutString(data, DCM_Modality, "RTSTRUCT");
    PutString(data, DCM_SeriesInstanceUID, options.seriesInstanceUid.empty() ? NewUid() : options.seriesInstanceUid);
    PutString(data, DCM_SeriesNumber, std::to_string(options.seriesNumber));
    PutString(data, DCM_SeriesDate, date);
    PutString(data, DCM_SeriesTime, time);
    PutString(data, DCM_SeriesDescription, options.seriesDescription);
    PutString(data, DCM_OperatorsName, "");
    PutString(data, DCM_Manufacturer, options.manufacturer);
    // Frame of Reference module (usage U since PS3.3 2014c, for one referenced frame as here).
    PutString(data, DCM_FrameOfReferenceUID, imageSeries.frameOfReferenceUid);
    PutString(data, DCM_PositionReferenceIndicator, "");

    // Structure Set.
    PutString(data, DCM_StructureSetLabel, options.label);
    PutString(data, DCM_StructureSetName, options.name);
    PutString(data, DCM_StructureSetDescription, options.description);
    PutString(data, DCM_InstanceNumber, "1");
    PutString(data, DCM_StructureSetDate, date);
    PutString(data, DCM_StructureSetTime, time);
    DcmItem& frame = AppendItem(data, DCM_ReferencedFrameOfReferenceSequence);
    PutString(frame, DCM_FrameOfReferenceUID, imageSeries.frameOfReferenceUid);
    DcmItem& study = AppendItem(frame, DCM_RTReferencedStudySequence);
    // PS3.3 C.8.8.5: the study is referenced with the (retired) Detached Study Management class.
    PutString(study, DCM_ReferencedSOPClassUID, UID_RETIRED_DetachedStudyManagementSOPClass);
    PutString(study, DCM_ReferencedSOPInstanceUID, imageSeries.study.studyInstanceUid);
    DcmItem& series = AppendItem(study, DCM_RTReferencedSeriesSequence);
    PutString(series, DCM_SeriesInstanceUID, imageSeries.seriesInstanceUid);
    for (const auto& reference : imageSeries.InstanceReferences())
    {
      AppendReference(series, DCM_ContourImageSequence, reference);
    }
    if (!options.predecessorSopInstanceUid.empty())
    {
      AppendReference(data, DCM_PredecessorStructureSetSequence,
                      {UID_RTStructureSetStorage, options.predecessorSopInstanceUid});
    }

    // Approval: who reviewed it, when (type 2C: only for a reviewed set).
    PutString(data, DCM_ApprovalStatus, options.approvalStatus);
    if (options.approvalStatus != "UNAPPROVED")
    {
      PutString(data, DCM_ReviewDate, date);
      PutString(data, DCM_ReviewTime, time);
      PutString(data, DCM_ReviewerName, "");
    }

    for (size_t s = 0; s < structures.size(); s++)
    {
      const Structure& structure = structures[s];
      const std::string number = std::to_string(structure.number);
      DcmItem& roi = AppendItem(data, DCM_StructureSetROISequence);
      PutString(roi, DCM_ROINumber, number);
      PutString(roi, DCM_ReferencedFrameOfReferenceUID, imageSeries.frameOfReferenceUid);
      PutString(roi, DCM_ROIName, structure.name);
      PutString(roi, DCM_ROIGenerationAlgorithm, structure.generationAlgorithm);

      // ROI Contour.
      DcmItem& roiContour = AppendItem(data, DCM_ROIContourSequence);
      PutString(roiContour, DCM_ROIDisplayColor,
                std::to_string(structure.color[0]) + "\\" + std::to_string(structure.color[1]) + "\\" +
                    std::to_string(structure.color[2]));
      int contourNumber = 1;
      for (const auto& contour : structure.contours)
      {
        if (contour.points.size() < 3)
        {
          continue;
        }
        DcmItem& item = AppendItem(roiContour, DCM_ContourSequence);
        const int k = SliceOf(contour, imageGrid);
        if (k >= 0)
        {
          AppendReference(item, DCM_ContourImageSequence, {imageSeries.sopClassUid, imageSeries.sopInstanceUids[k]});
        }
        PutString(item, DCM_ContourNumber, std::to_string(contourNumber++));
        PutString(item, DCM_ContourGeometricType, "CLOSED_PLANAR");
        PutString(item, DCM_NumberOfContourPoints, std::to_string(contour.points.size()));
        PutString(item, DCM_ContourData, ContourData(contour));
      }
      PutString(roiContour, DCM_ReferencedROINumber, number);

      // RT ROI Observations.
      DcmItem& observation = AppendItem(data, DCM_RTROIObservationsSequence);
      PutString(observation, DCM_ObservationNumber, number);
      PutString(observation, DCM_ReferencedROINumber, number);
      if (!options.observations.empty())
      {
        PutString(observation, DCM_ROIObservationLabel, options.observations[s].label);
        PutString(observation, DCM_ROIObservationDescription, options.observations[s].description);
      }
      PutString(observation, DCM_RTROIInterpretedType, structure.interpretedType);
      PutString(observation, DCM_ROIInterpreter, "");
    }
    return {sopInstanceUid, EncodeDicom(file)};
  }

  RoiObservationText PropagationObservation(const std::string& sourceRoiName, double shareKept)
  {
    // Below this share a cut is reported (a voxel or two lost at the border is not news).
    const double kWholeShare = 0.995;
    const int percent = static_cast<int>(std::floor(100 * shareKept));
    RoiObservationText text;
    if (shareKept >= kWholeShare)
    {
      text.label = "PROPAGATED";
      text.description = "Propagated by DISC from ROI '" + sourceRoiName +
                         "'; lies within the CBCT's reconstructed field of view. Unapproved: review before use.";
    }
    else
    {
      text.label = "CLIPPED " + std::to_string(percent) + "%";
      text.description = "Propagated by DISC from ROI '" + sourceRoiName + "'; only " + std::to_string(percent) +
                         "% of its propagated volume lies within the CBCT's reconstructed field of view, the rest "
                         "was cut off. Unapproved: review before use.";
    }
    return text;
  }

  std::string PropagatedSetDescription(const std::string& sourceLabel, const SeriesInfo& imageSeries)
  {
    return "Propagated by DISC deformable image registration from structure set '" + sourceLabel +
           "' onto series '" + imageSeries.seriesDescription + "' (" + std::to_string(imageSeries.seriesNumber) +
           "), clipped to its field of view. UNAPPROVED: review before clinical use.";
  }
}
