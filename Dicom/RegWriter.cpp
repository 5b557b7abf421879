#include "RegWriter.h"

#include "DicomDataset.h"
#include "Exception.h"

#include <cmath>

namespace disc
{
  namespace
  {
    bool IsRigid(const Mat3& m)
    {
      for (int a = 0; a < 3; a++)
      {
        for (int b = 0; b < 3; b++)
        {
          double dot = 0;
          for (int r = 0; r < 3; r++)
          {
            dot += m[r][a] * m[r][b];
          }
          if (std::abs(dot - (a == b ? 1.0 : 0.0)) > 1e-6)
          {
            return false;
          }
        }
      }
      const double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                         m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                         m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
      return det > 0;
    }

    void PutMatrix(DcmItem& item, const DcmTagKey& sequence, const RigidTransform& transform)
    {
      DcmItem& registration = AppendItem(item, sequence);
      std::vector<double> values;
      for (int r = 0; r < 3; r++)
      {
        for (int c = 0; c < 3; c++)
        {
          values.push_back(transform.matrix[r][c]);
        }
        values.push_back(transform.translation[r]);
      }
      values.insert(values.end(), {0, 0, 0, 1});
      PutDecimals(registration, DCM_FrameOfReferenceTransformationMatrix, values);
      PutString(registration, DCM_FrameOfReferenceTransformationMatrixType,
                IsRigid(transform.matrix) ? "RIGID" : "AFFINE");
    }

    void PutImages(DcmItem& item, const SeriesInfo& series)
    {
      for (const auto& reference : series.InstanceReferences())
      {
        AppendReference(item, DCM_ReferencedImageSequence, reference);
      }
    }

    void PutSeriesReference(DcmItem& item, const SeriesInfo& series)
    {
      DcmItem& entry = AppendItem(item, DCM_ReferencedSeriesSequence);
      PutString(entry, DCM_SeriesInstanceUID, series.seriesInstanceUid);
      for (const auto& reference : series.InstanceReferences())
      {
        AppendReference(entry, DCM_ReferencedInstanceSequence, reference);
      }
    }

    void CheckSeries(const SeriesInfo& series, const char* what)
    {
      if (series.frameOfReferenceUid.empty() || series.seriesInstanceUid.empty() ||
          series.study.studyInstanceUid.empty() || series.sopInstanceUids.empty() || series.sopClassUid.empty())
      {
        throw Exception(ErrorKind::BadInput, std::string("the ") + what +
                                                 " series lacks its frame of reference, series, study or instance UIDs");
      }
    }
  }

  DicomInstance WriteDeformableRegistration(const DeformableRegistrationInput& input)
  {
    CheckSeries(input.fixed, "CBCT");
    CheckSeries(input.moving, "CT");
    if (input.contentLabel.empty() || input.contentLabel.size() > 16)
    {
      throw Exception(ErrorKind::BadParameter, "the Content Label must have 1 to 16 characters");
    }
    if (input.field == nullptr)
    {
      throw Exception(ErrorKind::BadInput, "no deformation field to write");
    }
    const DisplacementField& field = *input.field;
    const Geometry& g = field.geometry;
    g.Validate("deformation grid");
    if (static_cast<size_t>(g.size[2]) != input.fixed.sopInstanceUids.size())
    {
      throw Exception(ErrorKind::BadInput, "the deformation grid has " + std::to_string(g.size[2]) +
                                               " slices but the CBCT series " +
                                               std::to_string(input.fixed.sopInstanceUids.size()));
    }
    for (const auto& component : field.axis)
    {
      if (component.size() != g.VoxelCount())
      {
        throw Exception(ErrorKind::BadInput, "the deformation field has fewer vectors than its grid");
      }
    }

    if (!(input.gridSpacingMm >= 0) || !std::isfinite(input.gridSpacingMm))
    {
      throw Exception(ErrorKind::BadParameter, "the vector grid spacing must be 0 (the CBCT grid) or a positive number of mm");
    }
    const DisplacementField vectorGrid = ResampleField(field, CoarseVectorGrid(g, input.gridSpacingMm));
    const Geometry& v = vectorGrid.geometry;
    const int n[3] = {v.size[0], v.size[1], v.size[2]};

    // DICOM's grid runs along row, column and row x column. A left-handed grid (k along -normal)
    // is written from its last slice, so that file slice k is slice n - 1 - k here.
    const Mat3& d = v.direction;
    const Vec3 normal{{d[1][0] * d[2][1] - d[2][0] * d[1][1], d[2][0] * d[0][1] - d[0][0] * d[2][1],
                       d[0][0] * d[1][1] - d[1][0] * d[0][1]}};
    const bool flipped = normal[0] * d[0][2] + normal[1] * d[1][2] + normal[2] * d[2][2] < 0;
    const Vec3 start = v.IndexToPoint({{0, 0, flipped ? static_cast<double>(n[2] - 1) : 0.0}});

    // D(x) = L u(x): the engine's offset turned by the pre-deformation matrix' linear part.
    const Mat3& l = input.cbctToCt.matrix;
    std::vector<Float32> vectors(3 * static_cast<size_t>(n[0]) * n[1] * n[2]);
    size_t target = 0;
    for (int k = 0; k < n[2]; k++)
    {
      const int sourceK = flipped ? n[2] - 1 - k : k;
      for (int j = 0; j < n[1]; j++)
      {
        for (int i = 0; i < n[0]; i++, target++)
        {
          const Vec3 u = vectorGrid.LpsAt(v.Index(i, j, sourceK));
          for (int r = 0; r < 3; r++)
          {
            vectors[3 * target + r] = static_cast<Float32>(l[r][0] * u[0] + l[r][1] * u[1] + l[r][2] * u[2]);
          }
        }
      }
    }

    DcmFileFormat file;
    DcmDataset& data = *file.getDataset();
    const std::string sopInstanceUid = NewUid();
    const std::string date = DicomDate();
    const std::string time = DicomTime();
    PutSopCommon(data, UID_DeformableSpatialRegistrationStorage, sopInstanceUid,
                 input.fixed.study.characterSet);
    PutPatientStudy(data, input.fixed.study);

    // General Series, Spatial Registration Series, Frame of Reference (the registered frame).
    PutString(data, DCM_Modality, "REG");
    PutString(data, DCM_SeriesInstanceUID, input.seriesInstanceUid.empty() ? NewUid() : input.seriesInstanceUid);
    PutString(data, DCM_SeriesNumber, std::to_string(input.seriesNumber));
    PutString(data, DCM_SeriesDate, date);
    PutString(data, DCM_SeriesTime, time);
    PutString(data, DCM_SeriesDescription, input.seriesDescription);
    PutString(data, DCM_Laterality, "");
    PutString(data, DCM_FrameOfReferenceUID, input.fixed.frameOfReferenceUid);
    PutString(data, DCM_PositionReferenceIndicator, "");

    // General and Enhanced General Equipment.
    PutString(data, DCM_Manufacturer, input.manufacturer);
    PutString(data, DCM_ManufacturerModelName, input.modelName);
    PutString(data, DCM_DeviceSerialNumber, input.deviceSerialNumber);
    PutString(data, DCM_SoftwareVersions, input.softwareVersions);

    // Deformable Spatial Registration, with the Content Identification macro.
    PutString(data, DCM_ContentDate, date);
    PutString(data, DCM_ContentTime, time);
    PutString(data, DCM_InstanceNumber, "1");
    PutString(data, DCM_ContentLabel, input.contentLabel);
    PutString(data, DCM_ContentDescription, input.contentDescription);
    PutString(data, DCM_ContentCreatorName, "");

    // The registered frame itself (identity), naming the CBCT images, unless the CT's item
    // already stands for that frame of reference UID.
    if (input.fixed.frameOfReferenceUid != input.moving.frameOfReferenceUid)
    {
      DcmItem& identity = AppendItem(data, DCM_DeformableRegistrationSequence);
      PutString(identity, DCM_SourceFrameOfReferenceUID, input.fixed.frameOfReferenceUid);
      PutImages(identity, input.fixed);
      AppendCode(identity, DCM_RegistrationTypeCodeSequence, "125021", "DCM", "Frame of Reference Identity");
    }

    // The CT (source) sampled into the CBCT frame: x_CT = M_pre x + D(x).
    DcmItem& deformable = AppendItem(data, DCM_DeformableRegistrationSequence);
    PutString(deformable, DCM_SourceFrameOfReferenceUID, input.moving.frameOfReferenceUid);
    PutImages(deformable, input.moving);
    if (!input.comment.empty())
    {
      PutString(deformable, DCM_FrameOfReferenceTransformationComment, input.comment);
    }
    AppendCode(deformable, DCM_RegistrationTypeCodeSequence, "125024", "DCM", "Image Content-based Alignment");
    PutMatrix(deformable, DCM_PreDeformationMatrixRegistrationSequence, input.cbctToCt);
    DcmItem& grid = AppendItem(deformable, DCM_DeformableRegistrationGridSequence);
    PutDecimals(grid, DCM_ImageOrientationPatient, {d[0][0], d[1][0], d[2][0], d[0][1], d[1][1], d[2][1]});
    PutDecimals(grid, DCM_ImagePositionPatient, {start[0], start[1], start[2]});
    const Uint32 dimensions[3] = {static_cast<Uint32>(n[0]), static_cast<Uint32>(n[1]), static_cast<Uint32>(n[2])};
    const Float64 resolution[3] = {v.spacing[0], v.spacing[1], v.spacing[2]};
    if (grid.putAndInsertUint32Array(DCM_GridDimensions, dimensions, 3).bad() ||
        grid.putAndInsertFloat64Array(DCM_GridResolution, resolution, 3).bad() ||
        grid.putAndInsertFloat32Array(DCM_VectorGridData, vectors.data(),
                                      static_cast<unsigned long>(vectors.size())).bad())
    {
      throw Exception(ErrorKind::Internal, "DCMTK failed to store the deformation grid");
    }

    // Common Instance Reference: the CBCT series (same study), the CT series (its own study, or
    // the same one).
    PutSeriesReference(data, input.fixed);
    if (input.moving.study.studyInstanceUid == input.fixed.study.studyInstanceUid)
    {
      if (input.moving.seriesInstanceUid != input.fixed.seriesInstanceUid)
      {
        PutSeriesReference(data, input.moving);
      }
    }
    else
    {
      DcmItem& study = AppendItem(data, DCM_StudiesContainingOtherReferencedInstancesSequence);
      PutString(study, DCM_StudyInstanceUID, input.moving.study.studyInstanceUid);
      PutSeriesReference(study, input.moving);
    }
    return {sopInstanceUid, EncodeDicom(file)};
  }
}
