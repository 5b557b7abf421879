// RTSTRUCT writer and reader: ROI identity and contours survive the round trip, contours reference
// the slice they lie on, the referenced frame/study/series are filled, dciodvfy accepts the object.
#include "ContourExtraction.h"
#include "DicomDataset.h"
#include "DicomTestSupport.h"
#include "Exception.h"
#include "ImageSeriesWriter.h"
#include "RtStructReader.h"
#include "RtStructWriter.h"

#include <gtest/gtest.h>

namespace disc
{
  namespace
  {
    PlanarContour Square(const Geometry& grid, int k, double i0, double j0, double i1, double j1)
    {
      PlanarContour contour;
      for (const auto& corner : {std::array<double, 2>{{i0, j0}}, {{i1, j0}}, {{i1, j1}}, {{i0, j1}}})
      {
        contour.points.push_back(grid.IndexToPoint({{corner[0], corner[1], static_cast<double>(k)}}));
      }
      return contour;
    }

    std::vector<Structure> TestStructures(const Geometry& grid)
    {
      Structure body;
      body.number = 3;
      body.name = "External";
      body.color = {{0, 128, 255}};
      body.interpretedType = "EXTERNAL";
      body.generationAlgorithm = "MANUAL";
      body.contours.push_back(Square(grid, 2, 1.5, 1.5, 12.5, 10.5));
      body.contours.push_back(Square(grid, 2, 4.5, 4.5, 6.5, 6.5));  // a hole
      Structure gland;
      gland.number = 7;
      gland.name = "Parotid_L";
      gland.color = {{255, 255, 0}};
      gland.interpretedType = "ORGAN";
      gland.contours.push_back(Square(grid, 1, 8.25, 2.5, 11.75, 6.5));
      gland.contours.push_back(Square(grid, 3, 8.5, 2.5, 11.5, 6.5));
      Structure empty;
      empty.number = 9;
      empty.name = "Not drawn";
      return {body, gland, empty};
    }
  }

  TEST(RtStruct, RoundTripKeepsRoisContoursAndReferences)
  {
    const Image image = MakeRampImage(14, 12, 5, true);
    ImageSeriesOptions options;
    options.study = TestPatient();
    const WrittenSeries ct = WriteImageSeries(image, options);
    const std::vector<Structure> structures = TestStructures(image.geometry);
    RtStructOptions rtOptions;
    const DicomInstance rtstruct = WriteRtStruct(structures, ct.info, image.geometry, rtOptions);

    const StructureSet set = ReadRtStruct(rtstruct.bytes);
    EXPECT_EQ("DISC PROPAGATED", set.label);
    EXPECT_EQ(ct.info.frameOfReferenceUid, set.frameOfReferenceUid);
    EXPECT_EQ(ct.info.seriesInstanceUid, set.referencedSeriesInstanceUid);
    EXPECT_EQ(ct.info.study.studyInstanceUid, set.study.studyInstanceUid);
    ASSERT_EQ(ct.info.sopInstanceUids.size(), set.referencedImages.size());
    ASSERT_EQ(structures.size(), set.structures.size());
    for (size_t s = 0; s < structures.size(); s++)
    {
      const Structure& written = structures[s];
      const Structure& read = set.structures[s];
      EXPECT_EQ(written.number, read.number);
      EXPECT_EQ(written.name, read.name);
      EXPECT_EQ(written.color, read.color);
      EXPECT_EQ(written.interpretedType, read.interpretedType);
      EXPECT_EQ(written.generationAlgorithm, read.generationAlgorithm);
      ASSERT_EQ(written.contours.size(), read.contours.size());
      for (size_t c = 0; c < written.contours.size(); c++)
      {
        ASSERT_EQ(written.contours[c].points.size(), read.contours[c].points.size());
        for (size_t p = 0; p < written.contours[c].points.size(); p++)
        {
          for (int a = 0; a < 3; a++)
          {
            EXPECT_NEAR(written.contours[c].points[p][a], read.contours[c].points[p][a], 5e-4);
          }
        }
      }
    }

    // Each contour names the slice it lies on.
    auto file = Parse(rtstruct.bytes);
    DcmItem* roiContour = nullptr;
    ASSERT_TRUE(file->getDataset()->findAndGetSequenceItem(DCM_ROIContourSequence, roiContour, 1).good());
    const int expectedSlices[2] = {1, 3};
    for (int c = 0; c < 2; c++)
    {
      DcmItem* contour = nullptr;
      ASSERT_TRUE(roiContour->findAndGetSequenceItem(DCM_ContourSequence, contour, c).good());
      const std::vector<InstanceReference> images = GetReferences(*contour, DCM_ContourImageSequence);
      ASSERT_EQ(1u, images.size());
      EXPECT_EQ(ct.info.sopInstanceUids[expectedSlices[c]], images[0].sopInstanceUid);
      EXPECT_EQ("CLOSED_PLANAR", GetString(*contour, DCM_ContourGeometricType));
      EXPECT_EQ("4", GetString(*contour, DCM_NumberOfContourPoints));
    }
    ExpectValidDicom(rtstruct.bytes, "rtstruct");
  }

  TEST(RtStruct, WritesContoursExtractedFromALabelMap)
  {
    const Image image = MakeRampImage(16, 16, 4);
    Mask labels(image.geometry, 0);
    for (int k = 1; k < 3; k++)
    {
      for (int j = 3; j < 12; j++)
      {
        for (int i = 4; i < 10; i++)
        {
          labels.At(i, j, k) = 2;
        }
      }
    }
    ImageSeriesOptions options;
    options.study = TestPatient();
    const WrittenSeries ct = WriteImageSeries(image, options);
    Structure tumour;
    tumour.number = 1;
    tumour.name = "GTV";
    tumour.interpretedType = "GTV";
    tumour.contours = ExtractContours(labels, 2);
    ASSERT_EQ(2u, tumour.contours.size());
    RtStructOptions rtOptions;
    rtOptions.label = "PHANTOM";
    const DicomInstance rtstruct = WriteRtStruct({tumour}, ct.info, image.geometry, rtOptions);
    const StructureSet set = ReadRtStruct(rtstruct.bytes);
    ASSERT_EQ(1u, set.structures.size());
    EXPECT_EQ(2u, set.structures[0].contours.size());
    ExpectValidDicom(rtstruct.bytes, "rtstruct-from-labels");
  }

  TEST(RtStruct, ReaderKeepsOnlyClosedPlanarContours)
  {
    const Image image = MakeRampImage(14, 12, 5);
    ImageSeriesOptions options;
    options.study = TestPatient();
    const WrittenSeries ct = WriteImageSeries(image, options);
    std::vector<Structure> structures = TestStructures(image.geometry);
    const DicomInstance written = WriteRtStruct(structures, ct.info, image.geometry, RtStructOptions());
    // Body: first contour becomes a point, second an XOR polygon; the gland's first an open line.
    const std::string edited = EditInstance(written.bytes, [](DcmDataset& data) {
      DcmItem* body = nullptr;
      DcmItem* gland = nullptr;
      data.findAndGetSequenceItem(DCM_ROIContourSequence, body, 0);
      data.findAndGetSequenceItem(DCM_ROIContourSequence, gland, 1);
      DcmItem* contour = nullptr;
      body->findAndGetSequenceItem(DCM_ContourSequence, contour, 0);
      contour->putAndInsertString(DCM_ContourGeometricType, "POINT");
      body->findAndGetSequenceItem(DCM_ContourSequence, contour, 1);
      contour->putAndInsertString(DCM_ContourGeometricType, "CLOSEDPLANAR_XOR");
      gland->findAndGetSequenceItem(DCM_ContourSequence, contour, 0);
      contour->putAndInsertString(DCM_ContourGeometricType, "OPEN_PLANAR");
    });
    const StructureSet set = ReadRtStruct(edited);
    ASSERT_EQ(1u, set.structures[0].contours.size());
    EXPECT_EQ(structures[0].contours[1].points.size(), set.structures[0].contours[0].points.size());
    ASSERT_EQ(1u, set.structures[1].contours.size());
    EXPECT_NEAR(structures[1].contours[1].points[0][0], set.structures[1].contours[0].points[0][0], 1e-3);
  }

  TEST(RtStruct, RejectsWhatCannotBeAValidStructureSet)
  {
    ImageSeriesOptions options;
    options.study = TestPatient();
    const WrittenSeries ct = WriteImageSeries(MakeRampImage(4, 4, 2), options);
    EXPECT_THROW(ReadRtStruct(ct.instances[0].bytes), Exception);
    EXPECT_THROW(WriteRtStruct({}, ct.info, MakeRampImage(4, 4, 2).geometry, RtStructOptions()), Exception);
  }

  TEST(RtStruct, APropagatedSetIsUnapprovedNamesItsSourceAndFlagsClippedRois)
  {
    const Image image = MakeRampImage(14, 12, 5, true);
    ImageSeriesOptions imageOptions;
    imageOptions.study = TestPatient();
    imageOptions.seriesDescription = "CBCT fx2";
    imageOptions.seriesNumber = 5;
    const WrittenSeries cbct = WriteImageSeries(image, imageOptions);
    const std::vector<Structure> structures = TestStructures(image.geometry);
    RtStructOptions options;
    options.predecessorSopInstanceUid = "1.2.3.4.5";
    options.description = PropagatedSetDescription("PLAN", cbct.info);
    options.observations = {PropagationObservation("External", 1.0), PropagationObservation("Parotid_L", 0.623),
                            PropagationObservation("Not drawn", 1.0)};
    const DicomInstance rtstruct = WriteRtStruct(structures, cbct.info, image.geometry, options);

    auto file = Parse(rtstruct.bytes);
    DcmDataset& data = *file->getDataset();
    EXPECT_EQ("UNAPPROVED", GetString(data, DCM_ApprovalStatus));
    EXPECT_FALSE(data.tagExists(DCM_ReviewDate));
    EXPECT_EQ("DISC PROPAGATED", GetString(data, DCM_StructureSetLabel));
    const std::string description = GetString(data, DCM_StructureSetDescription);
    EXPECT_NE(std::string::npos, description.find("'PLAN'"));
    EXPECT_NE(std::string::npos, description.find("CBCT fx2"));
    EXPECT_NE(std::string::npos, description.find("UNAPPROVED"));
    const std::vector<InstanceReference> predecessor = GetReferences(data, DCM_PredecessorStructureSetSequence);
    ASSERT_EQ(1u, predecessor.size());
    EXPECT_EQ("1.2.3.4.5", predecessor[0].sopInstanceUid);
    EXPECT_EQ(std::string(UID_RTStructureSetStorage), predecessor[0].sopClassUid);
    DcmItem* observation = nullptr;
    ASSERT_TRUE(data.findAndGetSequenceItem(DCM_RTROIObservationsSequence, observation, 0).good());
    EXPECT_EQ("PROPAGATED", GetString(*observation, DCM_ROIObservationLabel));
    ASSERT_TRUE(data.findAndGetSequenceItem(DCM_RTROIObservationsSequence, observation, 1).good());
    EXPECT_EQ("CLIPPED 62%", GetString(*observation, DCM_ROIObservationLabel));
    EXPECT_NE(std::string::npos, GetString(*observation, DCM_ROIObservationDescription).find("Parotid_L"));
    EXPECT_NE(std::string::npos, GetString(*observation, DCM_ROIObservationDescription).find("62%"));
    // ROI names stay as planned, so that a reviewer and a planning system find them.
    EXPECT_EQ("Parotid_L", ReadRtStruct(rtstruct.bytes).structures[1].name);
    ExpectValidDicom(rtstruct.bytes, "rtstruct-propagated");

    options.approvalStatus = "APPROVED";
    auto approved = Parse(WriteRtStruct(structures, cbct.info, image.geometry, options).bytes);
    EXPECT_TRUE(approved->getDataset()->tagExists(DCM_ReviewDate));
    options.approvalStatus = "MAYBE";
    EXPECT_THROW(WriteRtStruct(structures, cbct.info, image.geometry, options), Exception);
    options.approvalStatus = "UNAPPROVED";
    options.observations.pop_back();
    EXPECT_THROW(WriteRtStruct(structures, cbct.info, image.geometry, options), Exception);
  }
}
