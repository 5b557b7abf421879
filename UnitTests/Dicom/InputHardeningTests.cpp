// The series reader and ReadDicomCase against hostile or misused input (#12): pixel data that
// does not fill Rows x Columns is refused before the volume is allocated, a DISC output is
// recognised from its own DICOM, volumes apart in one frame are refused; and a bounded
// random-mutation fuzz test (fixed seed and iteration count) of the reader.
#include "CaseReading.h"
#include "DicomDataset.h"
#include "DicomTestSupport.h"
#include "Exception.h"
#include "ImageSeriesWriter.h"
#include "SeriesReader.h"
#include "SyntheticStudy.h"

#include <gtest/gtest.h>

#include <random>

namespace disc
{
  namespace
  {
    std::vector<std::string> Bytes(const std::vector<DicomInstance>& instances)
    {
      std::vector<std::string> bytes;
      for (const auto& instance : instances)
      {
        bytes.push_back(instance.bytes);
      }
      return bytes;
    }

    std::vector<std::string> Ramp(int nx, int ny, int nz)
    {
      ImageSeriesOptions options;
      options.study = TestPatient();
      return Bytes(WriteImageSeries(MakeRampImage(nx, ny, nz), options).instances);
    }

    template <typename Read>
    std::string Rejection(Read read)
    {
      try
      {
        read();
      }
      catch (const Exception& e)
      {
        EXPECT_EQ(ErrorKind::BadInput, e.GetKind()) << e.what();
        return e.what();
      }
      return "";
    }

    std::vector<std::string> Edited(std::vector<std::string> files, const std::function<void(DcmDataset&)>& edit)
    {
      for (std::string& file : files)
      {
        file = EditInstance(file, edit);
      }
      return files;
    }
  }

  TEST(SeriesReaderHardening, PixelDataShorterThanTheHeaderSaysIsRefused)
  {
    // 4096 x 4096 x 64 floats would be 4 GiB: the length is checked before the volume exists.
    const auto files = Edited(Ramp(6, 5, 64), [](DcmDataset& data) {
      data.putAndInsertUint16(DCM_Rows, 4096);
      data.putAndInsertUint16(DCM_Columns, 4096);
    });
    const std::string message = Rejection([&] { ReadCtSeries(files); });
    EXPECT_NE(std::string::npos, message.find("Pixel Data holds 30 values where Rows x Columns (4096 x 4096)")) << message;
  }

  TEST(SeriesReaderHardening, SlicesLargerThanAnyCtAreRefusedFromTheHeader)
  {
    const auto files = Edited(Ramp(6, 5, 2), [](DcmDataset& data) { data.putAndInsertUint16(DCM_Rows, 60000); });
    EXPECT_NE(std::string::npos, Rejection([&] { ReadCtSeries(files); }).find("at most 4096 per side"));
  }

  TEST(SeriesReaderHardening, RescaleMustBeUsable)
  {
    const auto files = Edited(Ramp(6, 5, 2), [](DcmDataset& data) { data.putAndInsertString(DCM_RescaleSlope, "0"); });
    EXPECT_NE(std::string::npos, Rejection([&] { ReadCtSeries(files); }).find("Rescale"));
  }

  TEST(CaseReadingHardening, DiscOutputsAreRecognisedFromTheirOwnDicom)
  {
    const SyntheticStudy study = MakeSyntheticStudy();
    const auto ct = Bytes(study.ct.instances);
    const auto cbct = Bytes(study.cbct.instances);
    // Renamed and made ORIGINAL by another system: its Contributing Equipment still tells.
    const auto processed = Edited(cbct, [](DcmDataset& data) {
      DcmItem* item = nullptr;
      data.findOrCreateSequenceItem(DCM_ContributingEquipmentSequence, item, -2);
      item->putAndInsertString(DCM_Manufacturer, kDiscManufacturer);
    });
    const std::string asCbct = Rejection([&] { ReadDicomCase(ct, processed, std::nullopt); });
    EXPECT_NE(std::string::npos, asCbct.find("The CBCT series is a DISC output")) << asCbct;
    const std::string asCt = Rejection([&] { ReadDicomCase(processed, cbct, std::nullopt); });
    EXPECT_NE(std::string::npos, asCt.find("The CT series is a DISC output")) << asCt;

    const auto derived = Edited(cbct, [](DcmDataset& data) {
      data.putAndInsertString(DCM_Manufacturer, kDiscManufacturer);
      data.putAndInsertString(DCM_ImageType, "DERIVED\\SECONDARY\\AXIAL");
    });
    EXPECT_NE(std::string::npos, Rejection([&] { ReadDicomCase(ct, derived, std::nullopt); }).find("DISC output"));
    // Our Manufacturer on an ORIGINAL image is a synthetic test image, not an output.
    const auto synthetic = Edited(cbct, [](DcmDataset& data) { data.putAndInsertString(DCM_Manufacturer, kDiscManufacturer); });
    EXPECT_EQ("", Rejection([&] { ReadDicomCase(ct, synthetic, std::nullopt); }));
  }

  TEST(CaseReadingHardening, VolumesApartInOneFrameAreRefusedButNotInTheirOwnFrames)
  {
    const SyntheticStudy study = MakeSyntheticStudy();
    const auto ct = Bytes(study.ct.instances);
    auto shift = [](const std::string& frame) {
      return [frame](DcmDataset& data) {
        const std::vector<double> p = GetDecimals(data, DCM_ImagePositionPatient);
        PutDecimals(data, DCM_ImagePositionPatient, {p[0] + 2000, p[1], p[2]});
        if (!frame.empty())
        {
          data.putAndInsertString(DCM_FrameOfReferenceUID, frame.c_str());
        }
      };
    };
    const auto sameFrame = Edited(Bytes(study.cbct.instances), shift(""));
    const std::string message = Rejection([&] { ReadDicomCase(ct, sameFrame, std::nullopt); });
    EXPECT_NE(std::string::npos, message.find("share their frame of reference but their volumes are")) << message;
    const auto ownFrame = Edited(Bytes(study.cbct.instances), shift("1.2.826.0.1.3680043.2.1143.99"));
    EXPECT_EQ("", Rejection([&] { ReadDicomCase(ct, ownFrame, std::nullopt); }));
  }

  // Random mutations of a valid series: the reader returns a consistent volume or refuses with
  // disc::Exception; no other exception, no crash, no allocation beyond the data. Fixed seed and
  // count, so that a failure is reproduced by running the test again.
  TEST(SeriesReaderFuzz, MutatedSeriesAreReadOrRefused)
  {
    const std::vector<std::string> valid = Ramp(6, 5, 3);
    std::mt19937 random(20240612);
    const int kIterations = 3000;
    int accepted = 0;
    int refused = 0;
    for (int iteration = 0; iteration < kIterations; iteration++)
    {
      std::vector<std::string> files = valid;
      std::string& file = files[random() % files.size()];
      const int edits = 1 + static_cast<int>(random() % 8);
      for (int e = 0; e < edits && !file.empty(); e++)
      {
        // Mostly in the header (the first ~600 bytes: meta information, lengths, geometry).
        const size_t span = std::min<size_t>(file.size(), random() % 4 ? 600 : file.size());
        const size_t at = random() % span;
        switch (random() % 5)
        {
          case 0:
            file[at] = static_cast<char>(random());
            break;
          case 1:
            file[at] = static_cast<char>(file[at] ^ (1 << (random() % 8)));
            break;
          case 2:
            file.erase(at, 1 + random() % 16);
            break;
          case 3:
            file.insert(at, std::string(1 + random() % 8, static_cast<char>(random())));
            break;
          default:
            file.resize(at);  // truncated
        }
      }
      try
      {
        const CtSeries series = ReadCtSeries(files);
        ASSERT_EQ(series.image.geometry.VoxelCount(), series.image.voxels.size()) << "iteration " << iteration;
        accepted++;
      }
      catch (const Exception&)
      {
        refused++;
      }
      catch (const std::exception& e)
      {
        FAIL() << "iteration " << iteration << ": " << typeid(e).name() << ": " << e.what();
      }
    }
    EXPECT_EQ(kIterations, accepted + refused);
    EXPECT_GT(refused, 0);
  }
}
