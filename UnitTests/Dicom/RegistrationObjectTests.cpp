// The Deformable Spatial Registration: frames, references, the pre-deformation matrix and the grid
// as written; the field read back is the engine's field and maps points as the engine does.
#include "DicomDataset.h"
#include "DicomTestSupport.h"
#include "Exception.h"
#include "ImageSeriesWriter.h"
#include "RegGrid.h"
#include "RegReader.h"
#include "RegWriter.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

namespace disc
{
  namespace
  {
    RigidTransform TestRigid()
    {
      const double a = 5 * M_PI / 180;
      RigidTransform rigid;
      rigid.matrix = {{{{std::cos(a), -std::sin(a), 0}}, {{std::sin(a), std::cos(a), 0}}, {{0, 0, 1}}}};
      rigid.translation = {{3.0, -2.0, 15.0}};
      return rigid;
    }

    DisplacementField TestField(const Geometry& grid)
    {
      DisplacementField field(grid);
      for (int k = 0; k < grid.size[2]; k++)
      {
        for (int j = 0; j < grid.size[1]; j++)
        {
          for (int i = 0; i < grid.size[0]; i++)
          {
            const size_t index = grid.Index(i, j, k);
            field.axis[0][index] = static_cast<float>(2.0 * std::sin(0.5 * i + 0.2 * k));
            field.axis[1][index] = static_cast<float>(-1.5 * std::cos(0.3 * j));
            field.axis[2][index] = static_cast<float>(0.25 * (i - j) + 0.1 * k);
          }
        }
      }
      return field;
    }

    struct Pair
    {
      WrittenSeries ct;
      WrittenSeries cbct;
    };

    Pair TestPair()
    {
      Pair pair;
      ImageSeriesOptions ct;
      ct.study = TestPatient();
      pair.ct = WriteImageSeries(MakeRampImage(6, 5, 4), ct);
      ImageSeriesOptions cbct;
      cbct.study = TestPatient();  // another study of the same patient, another frame
      pair.cbct = WriteImageSeries(MakeRampImage(5, 4, 3, true), cbct);
      return pair;
    }

    Vec3 Apply(const RigidTransform& r, const Vec3& p)
    {
      Vec3 out{};
      for (int a = 0; a < 3; a++)
      {
        out[a] = r.matrix[a][0] * p[0] + r.matrix[a][1] * p[1] + r.matrix[a][2] * p[2] + r.translation[a];
      }
      return out;
    }
  }

  TEST(RegistrationObject, RoundTripKeepsFramesReferencesMatrixAndField)
  {
    const Pair pair = TestPair();
    const Geometry grid = MakeRampImage(5, 4, 3, true).geometry;
    const DisplacementField field = TestField(grid);
    DeformableRegistrationInput input;
    input.fixed = pair.cbct.info;
    input.moving = pair.ct.info;
    input.cbctToCt = TestRigid();
    input.field = &field;
    input.gridSpacingMm = 0;
    const DicomInstance reg = WriteDeformableRegistration(input);

    const DeformableRegistrationContents back = ReadDeformableRegistration(reg.bytes);
    EXPECT_EQ(reg.sopInstanceUid, back.sopInstanceUid);
    EXPECT_EQ(pair.cbct.info.study.studyInstanceUid, back.study.studyInstanceUid);
    EXPECT_EQ(pair.cbct.info.frameOfReferenceUid, back.registeredFrameOfReferenceUid);
    EXPECT_EQ(pair.ct.info.frameOfReferenceUid, back.sourceFrameOfReferenceUid);
    ASSERT_EQ(pair.cbct.info.sopInstanceUids.size(), back.registeredImages.size());
    ASSERT_EQ(pair.ct.info.sopInstanceUids.size(), back.sourceImages.size());
    for (size_t k = 0; k < back.sourceImages.size(); k++)
    {
      EXPECT_EQ(pair.ct.info.sopInstanceUids[k], back.sourceImages[k].sopInstanceUid);
    }
    for (size_t k = 0; k < back.registeredImages.size(); k++)
    {
      EXPECT_EQ(pair.cbct.info.sopInstanceUids[k], back.registeredImages[k].sopInstanceUid);
    }

    const RigidTransform written = TestRigid();
    for (int r = 0; r < 4; r++)
    {
      for (int c = 0; c < 4; c++)
      {
        const double expected = r == 3 ? (c == 3 ? 1.0 : 0.0) : (c == 3 ? written.translation[r] : written.matrix[r][c]);
        EXPECT_NEAR(expected, back.preDeformation[r][c], 1e-12) << r << "," << c;
        EXPECT_EQ(r == c ? 1.0 : 0.0, back.postDeformation[r][c]);
      }
    }
    EXPECT_TRUE(back.grid.SameGridAs(grid, 1e-9));

    // The stored vectors are L u(x) in LPS, and PS3.3 C.20.3.1.1 applied to a grid point gives the
    // engine's CT point R(x + u(x)).
    const RigidTransform rigid = TestRigid();
    for (size_t p = 0; p < grid.VoxelCount(); p++)
    {
      const int i = static_cast<int>(p % grid.size[0]);
      const int j = static_cast<int>((p / grid.size[0]) % grid.size[1]);
      const int k = static_cast<int>(p / (static_cast<size_t>(grid.size[0]) * grid.size[1]));
      const Vec3 x = grid.IndexToPoint({{double(i), double(j), double(k)}});
      const Vec3 u = field.LpsAt(p);
      const Vec3 engine = Apply(rigid, {{x[0] + u[0], x[1] + u[1], x[2] + u[2]}});
      for (int a = 0; a < 3; a++)
      {
        double dicom = back.preDeformation[a][3] + back.vectors[3 * p + a];
        for (int c = 0; c < 3; c++)
        {
          dicom += back.preDeformation[a][c] * x[c];
        }
        ASSERT_NEAR(engine[a], dicom, 1e-4) << "grid point " << p;
      }
    }

    const DisplacementField engineField = back.EngineField();
    EXPECT_TRUE(engineField.geometry.SameGridAs(grid, 1e-9));
    for (int a = 0; a < 3; a++)
    {
      for (size_t p = 0; p < grid.VoxelCount(); p++)
      {
        ASSERT_NEAR(field.axis[a][p], engineField.axis[a][p], 1e-5) << "axis " << a << " point " << p;
      }
    }
    const RigidTransform mapping = back.RegisteredToSource();
    for (int r = 0; r < 3; r++)
    {
      EXPECT_NEAR(rigid.translation[r], mapping.translation[r], 1e-12);
      for (int c = 0; c < 3; c++)
      {
        EXPECT_NEAR(rigid.matrix[r][c], mapping.matrix[r][c], 1e-12);
      }
    }
  }

  TEST(RegistrationObject, CoarserAndLeftHandedGridsSampleTheSameField)
  {
    const Pair pair = TestPair();
    Geometry leftHanded = MakeRampImage(5, 4, 3, true).geometry;
    for (int r = 0; r < 3; r++)
    {
      leftHanded.direction[r][2] = -leftHanded.direction[r][2];
    }
    for (const auto& grid : {MakeRampImage(5, 4, 3, true).geometry, leftHanded})
    {
      // 0: the CBCT grid; 2 mm: coarser in-plane (0.9 and 1.1 mm voxels), the slices (2.5 mm) kept.
      for (double spacing : {0.0, 2.0})
      {
        const DisplacementField field = TestField(grid);
        DeformableRegistrationInput input;
        input.fixed = pair.cbct.info;
        input.moving = pair.ct.info;
        input.cbctToCt = TestRigid();
        input.field = &field;
        input.gridSpacingMm = spacing;
        const DeformableRegistrationContents back = ReadDeformableRegistration(WriteDeformableRegistration(input).bytes);
        const DisplacementField read = back.EngineField();
        ASSERT_EQ(spacing == 0 ? 5 : 3, read.geometry.size[0]);
        ASSERT_EQ(spacing == 0 ? 4 : 3, read.geometry.size[1]);
        ASSERT_EQ(3, read.geometry.size[2]);
        // The grid spans the CBCT's first and last voxel centres, and every node carries the
        // field interpolated there.
        const Vec3 first = grid.PointToIndex(read.geometry.IndexToPoint({{0, 0, 0}}));
        const Vec3 last = grid.PointToIndex(read.geometry.IndexToPoint(
          {{read.geometry.size[0] - 1.0, read.geometry.size[1] - 1.0, read.geometry.size[2] - 1.0}}));
        for (int a = 0; a < 3; a++)
        {
          EXPECT_NEAR(std::min(first[a], last[a]), 0.0, 1e-6);
          EXPECT_NEAR(std::max(first[a], last[a]), grid.size[a] - 1.0, 1e-6);
          EXPECT_LE(read.geometry.spacing[a], std::max(spacing, grid.spacing[a]) + 1e-9);
        }
        for (int k = 0; k < read.geometry.size[2]; k++)
        {
          for (int j = 0; j < read.geometry.size[1]; j++)
          {
            for (int i = 0; i < read.geometry.size[0]; i++)
            {
              const Vec3 index = grid.PointToIndex(read.geometry.IndexToPoint({{double(i), double(j), double(k)}}));
              const Vec3 expected = SampleField(field, index);
              const Vec3 actual = read.LpsAt(read.geometry.Index(i, j, k));
              for (int a = 0; a < 3; a++)
              {
                ASSERT_NEAR(expected[a], actual[a], 1e-5) << "spacing " << spacing << " node " << i << "," << j << "," << k;
              }
            }
          }
        }
      }
    }
  }

  TEST(RegistrationObject, CoarseGridOfALinearFieldIsExact)
  {
    // Trilinear interpolation reproduces a linear field: the coarse grid loses nothing of it,
    // while a wavy field loses more the coarser the grid.
    Geometry grid = MakeRampImage(40, 30, 12).geometry;
    DisplacementField linear(grid);
    DisplacementField wavy(grid);
    for (size_t p = 0; p < grid.VoxelCount(); p++)
    {
      const double i = static_cast<double>(p % grid.size[0]);
      const double j = static_cast<double>((p / grid.size[0]) % grid.size[1]);
      linear.axis[0][p] = static_cast<float>(0.1 * i - 0.05 * j);
      linear.axis[2][p] = static_cast<float>(0.02 * j + 1);
      wavy.axis[1][p] = static_cast<float>(std::sin(i / 2.5));
    }
    EXPECT_LT(MeasureInterpolationError(linear, ResampleField(linear, CoarseVectorGrid(grid, 5))).max, 1e-5);
    const InterpolationError fine = MeasureInterpolationError(wavy, ResampleField(wavy, CoarseVectorGrid(grid, 2)));
    const InterpolationError coarse = MeasureInterpolationError(wavy, ResampleField(wavy, CoarseVectorGrid(grid, 5)));
    EXPECT_GT(fine.mean, 0);
    EXPECT_GT(coarse.mean, 2 * fine.mean);
    EXPECT_LE(coarse.p95, coarse.max);
    EXPECT_LE(coarse.mean, coarse.p95);
    EXPECT_EQ(grid.VoxelCount(), coarse.voxels);
  }

  TEST(RegistrationObject, OneItemPerSourceFrameWhenCtAndCbctShareTheirFrame)
  {
    Pair pair = TestPair();
    pair.cbct.info.frameOfReferenceUid = pair.ct.info.frameOfReferenceUid;
    const DisplacementField field = TestField(MakeRampImage(5, 4, 3, true).geometry);
    for (bool shared : {false, true})
    {
      DeformableRegistrationInput input;
      input.fixed = pair.cbct.info;
      if (!shared)
      {
        input.fixed.frameOfReferenceUid = TestPair().cbct.info.frameOfReferenceUid;
      }
      input.moving = pair.ct.info;
      input.cbctToCt = TestRigid();
      input.field = &field;
      const DicomInstance reg = WriteDeformableRegistration(input);
      auto file = Parse(reg.bytes);
      DcmSequenceOfItems* items = nullptr;
      ASSERT_TRUE(file->getDataset()->findAndGetSequence(DCM_DeformableRegistrationSequence, items).good());
      ASSERT_EQ(shared ? 1u : 2u, items->card());
      std::set<std::string> frames;
      for (unsigned long n = 0; n < items->card(); n++)
      {
        frames.insert(GetString(*items->getItem(n), DCM_SourceFrameOfReferenceUID));
      }
      EXPECT_EQ(items->card(), frames.size()) << "one item per Source Frame of Reference UID";
      // The item of the CT names the CT images and carries the grid.
      DcmItem* ctItem = items->getItem(items->card() - 1);
      EXPECT_EQ(pair.ct.info.frameOfReferenceUid, GetString(*ctItem, DCM_SourceFrameOfReferenceUID));
      EXPECT_EQ(pair.ct.info.sopInstanceUids.size(), GetReferences(*ctItem, DCM_ReferencedImageSequence).size());
      DcmItem* gridItem = nullptr;
      EXPECT_TRUE(ctItem->findAndGetSequenceItem(DCM_DeformableRegistrationGridSequence, gridItem, 0).good());
      ExpectValidDicom(reg.bytes, shared ? "reg-shared-frame" : "reg-two-frames");
    }
  }

  TEST(RegistrationObject, HasTheMandatoryModulesAndCommonInstanceReferences)
  {
    const Pair pair = TestPair();
    const DisplacementField field = TestField(MakeRampImage(5, 4, 3, true).geometry);
    DeformableRegistrationInput input;
    input.fixed = pair.cbct.info;
    input.moving = pair.ct.info;
    input.cbctToCt = TestRigid();
    input.field = &field;
    const DicomInstance reg = WriteDeformableRegistration(input);

    auto file = Parse(reg.bytes);
    DcmDataset& data = *file->getDataset();
    EXPECT_EQ(std::string(UID_DeformableSpatialRegistrationStorage), GetString(data, DCM_SOPClassUID));
    EXPECT_EQ("REG", GetString(data, DCM_Modality));
    EXPECT_EQ("DISC-TEST-001", GetString(data, DCM_PatientID));
    DcmItem* series = nullptr;
    ASSERT_TRUE(data.findAndGetSequenceItem(DCM_ReferencedSeriesSequence, series, 0).good());
    EXPECT_EQ(pair.cbct.info.seriesInstanceUid, GetString(*series, DCM_SeriesInstanceUID));
    DcmItem* otherStudy = nullptr;
    ASSERT_TRUE(data.findAndGetSequenceItem(DCM_StudiesContainingOtherReferencedInstancesSequence, otherStudy, 0).good());
    EXPECT_EQ(pair.ct.info.study.studyInstanceUid, GetString(*otherStudy, DCM_StudyInstanceUID));
    DcmItem* item = nullptr;
    ASSERT_TRUE(data.findAndGetSequenceItem(DCM_DeformableRegistrationSequence, item, 1).good());
    DcmItem* code = nullptr;
    ASSERT_TRUE(item->findAndGetSequenceItem(DCM_RegistrationTypeCodeSequence, code, 0).good());
    EXPECT_EQ("125024", GetString(*code, DCM_CodeValue));
    DcmItem* matrix = nullptr;
    ASSERT_TRUE(item->findAndGetSequenceItem(DCM_PreDeformationMatrixRegistrationSequence, matrix, 0).good());
    EXPECT_EQ("RIGID", GetString(*matrix, DCM_FrameOfReferenceTransformationMatrixType));
    ExpectValidDicom(reg.bytes, "deformable-registration");
  }

  TEST(RegistrationObject, RejectsAFieldThatDoesNotFitTheCbct)
  {
    const Pair pair = TestPair();
    DeformableRegistrationInput input;
    input.fixed = pair.cbct.info;
    input.moving = pair.ct.info;
    EXPECT_THROW(WriteDeformableRegistration(input), Exception);
    const DisplacementField wrong(MakeRampImage(5, 4, 7).geometry);
    input.field = &wrong;
    EXPECT_THROW(WriteDeformableRegistration(input), Exception);
    const DisplacementField right(MakeRampImage(5, 4, 3, true).geometry);
    input.field = &right;
    input.gridSpacingMm = -1;
    EXPECT_THROW(WriteDeformableRegistration(input), Exception);
    input.gridSpacingMm = NAN;
    EXPECT_THROW(WriteDeformableRegistration(input), Exception);
  }
}
