#include "RegReader.h"

#include "DicomDataset.h"
#include "Exception.h"

#include <cmath>

namespace disc
{
  namespace
  {
    const std::string kWhat = "registration object";

    Mat4 Identity4()
    {
      Mat4 m{};
      for (int i = 0; i < 4; i++)
      {
        m[i][i] = 1;
      }
      return m;
    }

    // The matrix of a Pre/Post Deformation Matrix Registration Sequence; identity when absent.
    Mat4 ReadMatrix(DcmItem& item, const DcmTagKey& sequence)
    {
      DcmItem* registration = nullptr;
      if (item.findAndGetSequenceItem(sequence, registration, 0).bad() || registration == nullptr)
      {
        return Identity4();
      }
      const std::vector<double> values =
          RequireDecimals(*registration, DCM_FrameOfReferenceTransformationMatrix, 16, kWhat);
      Mat4 m{};
      for (int r = 0; r < 4; r++)
      {
        for (int c = 0; c < 4; c++)
        {
          m[r][c] = values[4 * r + c];
        }
      }
      if (std::abs(m[3][0]) + std::abs(m[3][1]) + std::abs(m[3][2]) > 1e-9 || std::abs(m[3][3] - 1) > 1e-9)
      {
        throw Exception(ErrorKind::BadInput, kWhat + ": a transformation matrix is not affine");
      }
      return m;
    }

    Mat3 Linear(const Mat4& m)
    {
      Mat3 l{};
      for (int r = 0; r < 3; r++)
      {
        for (int c = 0; c < 3; c++)
        {
          l[r][c] = m[r][c];
        }
      }
      return l;
    }

  }

  RigidTransform DeformableRegistrationContents::RegisteredToSource() const
  {
    RigidTransform transform;
    for (int r = 0; r < 3; r++)
    {
      for (int c = 0; c < 3; c++)
      {
        double sum = 0;
        for (int m = 0; m < 3; m++)
        {
          sum += postDeformation[r][m] * preDeformation[m][c];
        }
        transform.matrix[r][c] = sum;
      }
      double t = postDeformation[r][3];
      for (int m = 0; m < 3; m++)
      {
        t += postDeformation[r][m] * preDeformation[m][3];
      }
      transform.translation[r] = t;
    }
    return transform;
  }

  DisplacementField DeformableRegistrationContents::EngineField() const
  {
    DisplacementField field(grid);
    const std::optional<Mat3> inverted = Inverse(Linear(preDeformation));
    if (!inverted)
    {
      throw Exception(ErrorKind::BadInput, kWhat + ": the pre-deformation matrix is singular");
    }
    const Mat3& inverse = *inverted;
    for (size_t p = 0; p < grid.VoxelCount(); p++)
    {
      Vec3 u{};
      for (int r = 0; r < 3; r++)
      {
        u[r] = inverse[r][0] * vectors[3 * p] + inverse[r][1] * vectors[3 * p + 1] + inverse[r][2] * vectors[3 * p + 2];
      }
      const Vec3 axes = grid.LpsToAxes(u);
      for (int a = 0; a < 3; a++)
      {
        field.axis[a][p] = static_cast<float>(axes[a]);
      }
    }
    return field;
  }

  DeformableRegistrationContents ReadDeformableRegistration(const std::string& bytes)
  {
    std::unique_ptr<DcmFileFormat> file = ParseDicom(bytes, kWhat);
    DcmDataset& data = *file->getDataset();
    if (GetString(data, DCM_SOPClassUID) != UID_DeformableSpatialRegistrationStorage)
    {
      throw Exception(ErrorKind::BadInput, "not a Deformable Spatial Registration object (SOP class " +
                                               GetString(data, DCM_SOPClassUID) + ")");
    }
    DeformableRegistrationContents contents;
    contents.study = GetPatientStudy(data);
    contents.sopInstanceUid = GetString(data, DCM_SOPInstanceUID);
    contents.seriesInstanceUid = GetString(data, DCM_SeriesInstanceUID);
    contents.registeredFrameOfReferenceUid = GetString(data, DCM_FrameOfReferenceUID);

    bool foundGrid = false;
    for (signed long i = 0;; i++)
    {
      DcmItem* item = nullptr;
      if (data.findAndGetSequenceItem(DCM_DeformableRegistrationSequence, item, i).bad() || item == nullptr)
      {
        break;
      }
      DcmItem* gridItem = nullptr;
      const bool hasGrid = item->findAndGetSequenceItem(DCM_DeformableRegistrationGridSequence, gridItem, 0).good() &&
                           gridItem != nullptr;
      if (!hasGrid)
      {
        if (GetString(*item, DCM_SourceFrameOfReferenceUID) == contents.registeredFrameOfReferenceUid &&
            contents.registeredImages.empty())
        {
          contents.registeredImages = GetReferences(*item, DCM_ReferencedImageSequence);
        }
        continue;
      }
      if (foundGrid)
      {
        throw Exception(ErrorKind::BadInput, kWhat + " holds several deformation grids");
      }
      foundGrid = true;
      contents.sourceFrameOfReferenceUid = GetString(*item, DCM_SourceFrameOfReferenceUID);
      contents.sourceImages = GetReferences(*item, DCM_ReferencedImageSequence);
      contents.preDeformation = ReadMatrix(*item, DCM_PreDeformationMatrixRegistrationSequence);
      contents.postDeformation = ReadMatrix(*item, DCM_PostDeformationMatrixRegistrationSequence);

      const std::vector<double> orientation = RequireDecimals(*gridItem, DCM_ImageOrientationPatient, 6, kWhat);
      const std::vector<double> position = RequireDecimals(*gridItem, DCM_ImagePositionPatient, 3, kWhat);
      const Uint32* dimensions = nullptr;
      const Float64* resolution = nullptr;
      const Float32* vectors = nullptr;
      unsigned long dimensionCount = 0, resolutionCount = 0, vectorCount = 0;
      if (gridItem->findAndGetUint32Array(DCM_GridDimensions, dimensions, &dimensionCount).bad() ||
          dimensionCount != 3 ||
          gridItem->findAndGetFloat64Array(DCM_GridResolution, resolution, &resolutionCount).bad() ||
          resolutionCount != 3 ||
          gridItem->findAndGetFloat32Array(DCM_VectorGridData, vectors, &vectorCount).bad())
      {
        throw Exception(ErrorKind::BadInput, kWhat + ": Grid Dimensions, Grid Resolution or Vector Grid Data missing");
      }
      Geometry& g = contents.grid;
      const Vec3 row{{orientation[0], orientation[1], orientation[2]}};
      const Vec3 column{{orientation[3], orientation[4], orientation[5]}};
      const Vec3 normal{{row[1] * column[2] - row[2] * column[1], row[2] * column[0] - row[0] * column[2],
                         row[0] * column[1] - row[1] * column[0]}};
      for (int a = 0; a < 3; a++)
      {
        g.size[a] = static_cast<int>(dimensions[a]);
        g.spacing[a] = resolution[a];
        g.origin[a] = position[a];
        g.direction[a] = {{row[a], column[a], normal[a]}};
      }
      g.Validate("deformation grid");
      if (vectorCount != 3 * g.VoxelCount())
      {
        throw Exception(ErrorKind::BadInput, kWhat + ": Vector Grid Data holds " + std::to_string(vectorCount) +
                                                 " values, the grid needs " + std::to_string(3 * g.VoxelCount()));
      }
      contents.vectors.assign(vectors, vectors + vectorCount);
    }
    if (!foundGrid)
    {
      throw Exception(ErrorKind::BadInput, kWhat + " has no deformation grid");
    }
    return contents;
  }
}
