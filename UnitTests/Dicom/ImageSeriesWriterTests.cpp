// The CT series writer: attributes as asked (derived image type, source references, descriptions),
// a rescale that keeps wide value ranges, and objects that dciodvfy accepts; a series derived from
// a clinical one keeps what still describes the image and no more dciodvfy warnings than it.
#include "DicomDataset.h"
#include "DicomTestSupport.h"
#include "Exception.h"
#include "ImageSeriesWriter.h"
#include "SeriesReader.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>

namespace disc
{
  TEST(ImageSeriesWriter, WritesADerivedSeriesWithItsSources)
  {
    const Image image = MakeRampImage(6, 5, 4);
    ImageSeriesOptions source;
    source.study = TestPatient();
    const WrittenSeries cbct = WriteImageSeries(image, source);

    ImageSeriesOptions options;
    options.study = cbct.info.study;
    options.frameOfReferenceUid = cbct.info.frameOfReferenceUid;
    options.derived = true;
    options.sourceImages = cbct.info.InstanceReferences();
    options.derivationDescription = "DISC intensity correction";
    options.seriesDescription = "CBCT corrected (DISC)";
    options.manufacturer = "DISC-Orthanc";
    options.seriesNumber = 901;
    const WrittenSeries corrected = WriteImageSeries(image, options);

    ASSERT_EQ(4u, corrected.instances.size());
    EXPECT_EQ(cbct.info.study.studyInstanceUid, corrected.info.study.studyInstanceUid);
    EXPECT_EQ(cbct.info.frameOfReferenceUid, corrected.info.frameOfReferenceUid);
    EXPECT_NE(cbct.info.seriesInstanceUid, corrected.info.seriesInstanceUid);
    for (int k = 0; k < 4; k++)
    {
      auto file = Parse(corrected.instances[k].bytes);
      DcmDataset& data = *file->getDataset();
      EXPECT_EQ("DERIVED\\SECONDARY\\AXIAL", GetString(data, DCM_ImageType));
      EXPECT_EQ("DISC intensity correction", GetString(data, DCM_DerivationDescription));
      EXPECT_EQ("CBCT corrected (DISC)", GetString(data, DCM_SeriesDescription));
      EXPECT_EQ("901", GetString(data, DCM_SeriesNumber));
      EXPECT_EQ(corrected.instances[k].sopInstanceUid, GetString(data, DCM_SOPInstanceUID));
      const std::vector<InstanceReference> references = GetReferences(data, DCM_SourceImageSequence);
      ASSERT_EQ(1u, references.size());
      EXPECT_EQ(cbct.info.sopInstanceUids[k], references[0].sopInstanceUid);
      EXPECT_EQ(std::string(UID_CTImageStorage), references[0].sopClassUid);
    }
    ExpectValidDicom(corrected.instances[0].bytes, "derived-ct");
    ExpectValidDicom(cbct.instances[0].bytes, "original-ct");
  }

  TEST(ImageSeriesWriter, RescalesRangesBeyondSixteenBits)
  {
    Image image = MakeRampImage(5, 4, 3);
    image.At(0, 0, 0) = -50000.0f;
    image.At(4, 3, 2) = 90000.5f;
    ImageSeriesOptions options;
    options.study = TestPatient();
    const WrittenSeries written = WriteImageSeries(image, options);
    auto file = Parse(written.instances[0].bytes);
    const double slope = std::stod(GetString(*file->getDataset(), DCM_RescaleSlope));
    EXPECT_GT(slope, 1.0);
    EXPECT_LT(slope, 3.0);

    std::vector<std::string> bytes;
    for (const auto& instance : written.instances)
    {
      bytes.push_back(instance.bytes);
    }
    const CtSeries back = ReadCtSeries(bytes);
    for (size_t i = 0; i < image.voxels.size(); i++)
    {
      ASSERT_NEAR(image.voxels[i], back.image.voxels[i], 0.5 * slope + 1e-3) << "voxel " << i;
    }
  }

  namespace
  {
    // What a scanner writes and WriteImageSeries does not: acquisition, position, equipment,
    // pixel statistics and a private block.
    std::string ClinicalSlice(const std::string& bytes)
    {
      return EditInstance(bytes, [](DcmDataset& data) {
        PutString(data, DCM_PatientPosition, "HFS");
        PutString(data, DCM_KVP, "125");
        PutString(data, DCM_AcquisitionDate, "20240201");
        PutString(data, DCM_AcquisitionTime, "081500");
        PutString(data, DCM_BodyPartExamined, "PANCREAS");
        data.findAndDeleteElement(DCM_Laterality);  // unpaired body part: absent
        PutString(data, DCM_StationName, "TRUEBEAM1");
        PutString(data, DCM_Manufacturer, "Varian Medical Systems");
        PutString(data, DCM_ManufacturerModelName, "On-Board Imager");
        PutString(data, DCM_ImageType, "ORIGINAL\\PRIMARY\\AXIAL\\CBCT");
        PutUint16(data, DCM_SmallestImagePixelValue, 0);
        PutUint16(data, DCM_LargestImagePixelValue, 4000);
        data.putAndInsertString(DcmTag(0x0029, 0x0010, EVR_LO), "VARIAN PRIVATE");
        data.putAndInsertString(DcmTag(0x0029, 0x1001, EVR_LO), "reconstruction detail");
      });
    }

    size_t CountWarnings(const VerifierReport& report)
    {
      std::istringstream lines(report.output);
      size_t warnings = 0;
      for (std::string line; std::getline(lines, line);)
      {
        warnings += line.rfind("Warning", 0) == 0;
      }
      return warnings;
    }
  }

  TEST(ImageSeriesWriter, DerivedSeriesKeepsWhatStillDescribesTheImage)
  {
    const Image image = MakeRampImage(6, 5, 4);
    ImageSeriesOptions written;
    written.study = TestPatient();
    written.seriesNumber = 7;
    written.seriesDescription = "CBCT fx3";
    const WrittenSeries plain = WriteImageSeries(image, written);
    std::vector<std::string> files;
    for (const auto& instance : plain.instances)
    {
      files.push_back(ClinicalSlice(instance.bytes));
    }
    const CtSeries source = ReadCtSeries(files);
    std::reverse(files.begin(), files.end());  // any order: slices are found by their UID

    Image corrected = image;
    for (float& v : corrected.voxels)
    {
      v = 2 * v - 300;
    }
    DerivedSeriesOptions options;
    options.seriesNumber = DerivedSeriesNumber(92000, source.info.seriesNumber);
    options.seriesDescription = DerivedSeriesDescription("DISC corrected CBCT", source.info);
    options.derivationDescription = "DISC intensity correction";
    options.softwareVersions = "9.9";
    const WrittenSeries derived = WriteDerivedImageSeries(corrected, source.info, files, options);

    ASSERT_EQ(4u, derived.instances.size());
    EXPECT_EQ("DISC corrected CBCT of CBCT fx3 (series 7)", derived.info.seriesDescription);
    EXPECT_EQ("DERIVED\\SECONDARY\\AXIAL\\CBCT", derived.info.imageType);
    for (int k = 0; k < 4; k++)
    {
      auto file = Parse(derived.instances[k].bytes);
      DcmDataset& data = *file->getDataset();
      auto original = Parse(files[3 - k]);
      DcmDataset& from = *original->getDataset();
      ASSERT_EQ(source.info.sopInstanceUids[k], GetString(from, DCM_SOPInstanceUID));
      for (const DcmTagKey& kept : {DCM_PatientPosition, DCM_KVP, DCM_AcquisitionDate, DCM_AcquisitionTime,
                                    DCM_BodyPartExamined, DCM_StationName, DCM_Manufacturer, DCM_ManufacturerModelName,
                                    DCM_PatientID, DCM_StudyInstanceUID, DCM_FrameOfReferenceUID, DCM_InstanceNumber,
                                    DCM_ImagePositionPatient, DCM_ImageOrientationPatient, DCM_PixelSpacing})
      {
        EXPECT_EQ(GetString(from, kept), GetString(data, kept)) << DcmTag(kept).getTagName();
        EXPECT_FALSE(GetString(data, kept).empty()) << DcmTag(kept).getTagName();
      }
      EXPECT_EQ("92007", GetString(data, DCM_SeriesNumber));
      EXPECT_EQ(derived.info.seriesInstanceUid, GetString(data, DCM_SeriesInstanceUID));
      EXPECT_NE(GetString(from, DCM_SeriesInstanceUID), GetString(data, DCM_SeriesInstanceUID));
      EXPECT_EQ(derived.instances[k].sopInstanceUid, GetString(data, DCM_SOPInstanceUID));
      EXPECT_EQ(derived.instances[k].sopInstanceUid, GetString(*file->getMetaInfo(), DCM_MediaStorageSOPInstanceUID));
      EXPECT_EQ("DISC intensity correction", GetString(data, DCM_DerivationDescription));
      const std::vector<InstanceReference> references = GetReferences(data, DCM_SourceImageSequence);
      ASSERT_EQ(1u, references.size());
      EXPECT_EQ(source.info.sopInstanceUids[k], references[0].sopInstanceUid);
      DcmItem* equipment = nullptr;
      ASSERT_TRUE(data.findAndGetSequenceItem(DCM_ContributingEquipmentSequence, equipment, 0).good());
      EXPECT_EQ("DISC-Orthanc", GetString(*equipment, DCM_Manufacturer));
      EXPECT_EQ("9.9", GetString(*equipment, DCM_SoftwareVersions));
      // What the old pixels described is gone.
      EXPECT_FALSE(data.tagExists(DCM_SmallestImagePixelValue));
      EXPECT_FALSE(data.tagExists(DCM_LargestImagePixelValue));
      EXPECT_FALSE(data.tagExists(DcmTagKey(0x0029, 0x1001)));
    }
    std::vector<std::string> back;
    for (const auto& instance : derived.instances)
    {
      back.push_back(instance.bytes);
    }
    const CtSeries read = ReadCtSeries(back);
    EXPECT_TRUE(read.image.geometry.SameGridAs(image.geometry, 1e-6));
    for (size_t i = 0; i < corrected.voxels.size(); i++)
    {
      ASSERT_NEAR(corrected.voxels[i], read.image.voxels[i], 0.5) << "voxel " << i;
    }

    const VerifierReport sourceReport = RunDciodvfy(files[0], "clinical-cbct");
    const VerifierReport derivedReport = RunDciodvfy(derived.instances[3].bytes, "derived-cbct");
    if (!sourceReport.ran)
    {
      GTEST_SKIP() << "dciodvfy is not installed";
    }
    EXPECT_TRUE(derivedReport.errors.empty()) << derivedReport.output;
    EXPECT_LE(CountWarnings(derivedReport), CountWarnings(sourceReport)) << derivedReport.output << "\n---\n"
                                                                          << sourceReport.output;
  }

  TEST(ImageSeriesWriter, DerivedNumbersAndDescriptionsFollowTheSource)
  {
    EXPECT_EQ(92007, DerivedSeriesNumber(92000, 7));
    EXPECT_EQ(92007, DerivedSeriesNumber(92000, 3007));
    EXPECT_EQ(92000, DerivedSeriesNumber(92000, 0));
    EXPECT_NE(DerivedSeriesNumber(92000, 7), DerivedSeriesNumber(92000, 8));
    SeriesInfo source;
    source.seriesNumber = 12;
    EXPECT_EQ("DISC REG (series 12)", DerivedSeriesDescription("DISC REG", source));
    source.seriesDescription = std::string(80, 'x');
    const std::string description = DerivedSeriesDescription("DISC corrected CBCT", source);
    EXPECT_EQ(64u, description.size());
    EXPECT_EQ(0u, description.find("DISC corrected CBCT of xxx"));
    EXPECT_NE(std::string::npos, description.find("(series 12)"));
  }

  TEST(ImageSeriesWriter, DerivedSeriesNeedsEverySourceSlice)
  {
    const Image image = MakeRampImage(4, 4, 3);
    ImageSeriesOptions written;
    written.study = TestPatient();
    const WrittenSeries plain = WriteImageSeries(image, written);
    std::vector<std::string> files = {plain.instances[0].bytes, plain.instances[2].bytes};
    EXPECT_THROW(WriteDerivedImageSeries(image, plain.info, files, DerivedSeriesOptions()), Exception);
    files.push_back(plain.instances[1].bytes);
    EXPECT_THROW(WriteDerivedImageSeries(MakeRampImage(4, 4, 2), plain.info, files, DerivedSeriesOptions()), Exception);
    EXPECT_EQ(3u, WriteDerivedImageSeries(image, plain.info, files, DerivedSeriesOptions()).instances.size());
  }
}
