#include "SeriesReader.h"

#include "DicomDataset.h"
#include "DicomFiles.h"
#include "Exception.h"

#include <dcmtk/dcmdata/dcrledrg.h>
#include <dcmtk/dcmjpeg/djdecode.h>
#include <dcmtk/dcmjpls/djdecode.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <mutex>

namespace disc
{
  namespace
  {
    // A slice's pixels as decoded by DCMTK (pointers into its dataset), checked.
    struct PixelEncoding
    {
      long allocated = 0;
      long stored = 0;
      bool isSigned = false;
      double slope = 1;
      double intercept = 0;
      const Uint16* words = nullptr;  // Bits Allocated 16
      const Uint8* bytes = nullptr;   // Bits Allocated 8
    };

    // No CT or CBCT slice is larger; beyond it, a header alone would size the volume.
    constexpr long kMaxSliceSide = 4096;

    struct Slice
    {
      std::string label;  // names the instance in errors
      std::unique_ptr<DcmFileFormat> file;
      std::string sopInstanceUid;
      Vec3 position{};
      Vec3 row{};
      Vec3 column{};
      long rows = 0;
      long columns = 0;
      double rowSpacing = 0;     // Pixel Spacing[0]: between rows
      double columnSpacing = 0;  // Pixel Spacing[1]: between columns
      double distance = 0;       // position along the slice normal
      PixelEncoding pixels;
    };

    Vec3 Cross(const Vec3& a, const Vec3& b)
    {
      return {{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}};
    }

    double Dot(const Vec3& a, const Vec3& b)
    {
      return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    }

    std::string Mm(double value)
    {
      char text[32];
      std::snprintf(text, sizeof(text), "%.2f mm", value);
      return text;
    }

    void RegisterDecoders()
    {
      static std::once_flag once;
      std::call_once(once, []() {
        DcmRLEDecoderRegistration::registerCodecs();
        DJDecoderRegistration::registerCodecs();
        DJLSDecoderRegistration::registerCodecs();
      });
    }

    Slice ParseSlice(std::unique_ptr<DcmFileFormat> file, const std::string& label)
    {
      Slice slice;
      slice.label = label;
      slice.file = std::move(file);
      DcmDataset& data = *slice.file->getDataset();
      slice.sopInstanceUid = GetString(data, DCM_SOPInstanceUID);
      if (!slice.sopInstanceUid.empty())
      {
        slice.label = label + " (" + slice.sopInstanceUid + ")";
      }
      const std::string modality = GetString(data, DCM_Modality);
      if (modality != "CT")
      {
        throw Exception(ErrorKind::BadInput, slice.label + " has modality '" + modality +
                                                 "': only CT series (planning CT or CBCT) can be read");
      }
      const std::string frames = GetString(data, DCM_NumberOfFrames);
      if (!frames.empty() && std::atol(frames.c_str()) > 1)
      {
        throw Exception(ErrorKind::BadInput, slice.label + " is a multi-frame instance (" + frames +
                                                 " frames): only single-frame CT slices are handled");
      }
      const std::vector<double> position = RequireDecimals(data, DCM_ImagePositionPatient, 3, slice.label);
      const std::vector<double> cosines = RequireDecimals(data, DCM_ImageOrientationPatient, 6, slice.label);
      const std::vector<double> spacing = RequireDecimals(data, DCM_PixelSpacing, 2, slice.label);
      slice.position = {{position[0], position[1], position[2]}};
      slice.row = {{cosines[0], cosines[1], cosines[2]}};
      slice.column = {{cosines[3], cosines[4], cosines[5]}};
      const double rowNorm = std::sqrt(Dot(slice.row, slice.row));
      const double columnNorm = std::sqrt(Dot(slice.column, slice.column));
      if (std::abs(rowNorm - 1) > 1e-3 || std::abs(columnNorm - 1) > 1e-3 ||
          std::abs(Dot(slice.row, slice.column)) > 1e-3)
      {
        throw Exception(ErrorKind::BadInput, slice.label + ": Image Orientation (Patient) is not two orthogonal unit vectors");
      }
      // Exactly orthonormal cosines (files carry rounded ones): column made orthogonal to row.
      for (int a = 0; a < 3; a++)
      {
        slice.row[a] /= rowNorm;
      }
      const double along = Dot(slice.column, slice.row);
      for (int a = 0; a < 3; a++)
      {
        slice.column[a] -= along * slice.row[a];
      }
      const double length = std::sqrt(Dot(slice.column, slice.column));
      for (int a = 0; a < 3; a++)
      {
        slice.column[a] /= length;
      }
      slice.rowSpacing = spacing[0];
      slice.columnSpacing = spacing[1];
      if (!(spacing[0] > 0) || !(spacing[1] > 0))
      {
        throw Exception(ErrorKind::BadInput, slice.label + ": Pixel Spacing is not positive");
      }
      slice.rows = RequireInteger(data, DCM_Rows, slice.label);
      slice.columns = RequireInteger(data, DCM_Columns, slice.label);
      if (slice.rows <= 0 || slice.columns <= 0)
      {
        throw Exception(ErrorKind::BadInput, slice.label + " has no pixels");
      }
      if (slice.rows > kMaxSliceSide || slice.columns > kMaxSliceSide)
      {
        throw Exception(ErrorKind::BadInput, slice.label + " has " + std::to_string(slice.columns) + " x " +
                                                 std::to_string(slice.rows) + " pixels; at most " +
                                                 std::to_string(kMaxSliceSide) + " per side are read");
      }
      return slice;
    }

    void CheckSameGrid(const Slice& first, const Slice& other)
    {
      if (other.rows != first.rows || other.columns != first.columns)
      {
        throw Exception(ErrorKind::BadInput,
                        "mixed slice sizes: " + first.label + " is " + std::to_string(first.columns) + "x" +
                            std::to_string(first.rows) + " but " + other.label + " is " +
                            std::to_string(other.columns) + "x" + std::to_string(other.rows));
      }
      for (int a = 0; a < 3; a++)
      {
        if (std::abs(other.row[a] - first.row[a]) > 1e-4 || std::abs(other.column[a] - first.column[a]) > 1e-4)
        {
          throw Exception(ErrorKind::BadInput, "mixed orientations: " + other.label +
                                                   " has another Image Orientation (Patient) than " + first.label);
        }
      }
      if (std::abs(other.rowSpacing - first.rowSpacing) > 1e-4 * first.rowSpacing ||
          std::abs(other.columnSpacing - first.columnSpacing) > 1e-4 * first.columnSpacing)
      {
        throw Exception(ErrorKind::BadInput,
                        "mixed pixel spacings: " + other.label + " differs from " + first.label);
      }
    }

    // Sorts along the normal and returns the slice spacing; rejects what is not one regular stack.
    double SortAndCheckStack(std::vector<Slice>& slices, const Vec3& normal)
    {
      for (auto& slice : slices)
      {
        slice.distance = Dot(slice.position, normal);
      }
      std::sort(slices.begin(), slices.end(),
                [](const Slice& a, const Slice& b) { return a.distance < b.distance; });
      const Slice& first = slices.front();
      for (const auto& slice : slices)
      {
        // Gantry tilt (or a sheared stack): the offset between positions leaves the normal.
        const double along = slice.distance - first.distance;
        double perpendicular = 0;
        for (int a = 0; a < 3; a++)
        {
          const double off = slice.position[a] - first.position[a] - along * normal[a];
          perpendicular += off * off;
        }
        perpendicular = std::sqrt(perpendicular);
        if (perpendicular > 0.05 + 1e-3 * along)
        {
          const double degrees = std::atan2(perpendicular, along) * 180.0 / M_PI;
          char angle[32];
          std::snprintf(angle, sizeof(angle), "%.2f", degrees);
          throw Exception(ErrorKind::BadInput,
                          "gantry tilt or sheared stack: slice positions are not along the slice normal (" +
                              slice.label + " is " + Mm(perpendicular) + " off it, " + angle +
                              " degrees); tilted acquisitions must be resampled first");
        }
      }
      if (slices.size() == 1)
      {
        const std::string thickness = GetString(*first.file->getDataset(), DCM_SliceThickness);
        const double value = std::atof(thickness.c_str());
        return value > 0 ? value : 1.0;
      }
      std::vector<double> gaps;
      for (size_t k = 1; k < slices.size(); k++)
      {
        const double gap = slices[k].distance - slices[k - 1].distance;
        if (gap < 0.01)
        {
          throw Exception(ErrorKind::BadInput, "duplicate slice position " + Mm(slices[k].distance) + ": " +
                                                   slices[k - 1].label + " and " + slices[k].label);
        }
        gaps.push_back(gap);
      }
      std::vector<double> sorted = gaps;
      std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
      const double median = sorted[sorted.size() / 2];
      for (size_t k = 0; k < gaps.size(); k++)
      {
        if (std::abs(gaps[k] - median) > std::max(0.01, 0.01 * median))
        {
          const std::string where = "between " + slices[k].label + " at " + Mm(slices[k].distance) +
                                    " and " + slices[k + 1].label + " at " + Mm(slices[k + 1].distance);
          if (gaps[k] > 1.5 * median)
          {
            throw Exception(ErrorKind::BadInput, "missing slice(s): a gap of " + Mm(gaps[k]) + " " + where +
                                                     " where the spacing is " + Mm(median));
          }
          throw Exception(ErrorKind::BadInput, "non-uniform slice spacing: " + Mm(gaps[k]) + " " + where +
                                                   " where the spacing is " + Mm(median));
        }
      }
      return (slices.back().distance - first.distance) / static_cast<double>(slices.size() - 1);
    }

    // Decodes the pixel data of a slice (compressed transfer syntaxes included) and checks its
    // encoding and length, so that the volume is allocated only for pixels that are there.
    void PreparePixels(Slice& slice)
    {
      DcmDataset& data = *slice.file->getDataset();
      if (data.chooseRepresentation(EXS_LittleEndianExplicit, nullptr).bad() ||
          !data.canWriteXfer(EXS_LittleEndianExplicit))
      {
        throw Exception(ErrorKind::BadInput, slice.label + ": its pixel data encoding (transfer syntax " +
                                                 GetString(*slice.file->getMetaInfo(), DCM_TransferSyntaxUID) +
                                                 ") cannot be decoded");
      }
      const long samples = RequireInteger(data, DCM_SamplesPerPixel, slice.label);
      const std::string photometric = GetString(data, DCM_PhotometricInterpretation);
      if (samples != 1 || (photometric != "MONOCHROME2" && photometric != "MONOCHROME1"))
      {
        throw Exception(ErrorKind::BadInput, slice.label + " is not a grey-scale image (" + photometric + ")");
      }
      PixelEncoding& pixels = slice.pixels;
      pixels.allocated = RequireInteger(data, DCM_BitsAllocated, slice.label);
      pixels.stored = RequireInteger(data, DCM_BitsStored, slice.label);
      const long highBit = RequireInteger(data, DCM_HighBit, slice.label);
      pixels.isSigned = RequireInteger(data, DCM_PixelRepresentation, slice.label) == 1;
      if ((pixels.allocated != 8 && pixels.allocated != 16) || pixels.stored < 1 ||
          pixels.stored > pixels.allocated || highBit != pixels.stored - 1)
      {
        throw Exception(ErrorKind::BadInput, slice.label + ": unsupported pixel encoding (Bits Allocated " +
                                                 std::to_string(pixels.allocated) + ", Bits Stored " +
                                                 std::to_string(pixels.stored) + ", High Bit " +
                                                 std::to_string(highBit) + ")");
      }
      const std::vector<double> slopes = GetDecimals(data, DCM_RescaleSlope);
      const std::vector<double> intercepts = GetDecimals(data, DCM_RescaleIntercept);
      pixels.slope = slopes.empty() ? 1.0 : slopes[0];
      pixels.intercept = intercepts.empty() ? 0.0 : intercepts[0];
      if (!std::isfinite(pixels.slope) || !std::isfinite(pixels.intercept) || pixels.slope == 0)
      {
        throw Exception(ErrorKind::BadInput, slice.label + ": Rescale Slope / Intercept are not finite numbers "
                                                           "with a non-zero slope");
      }

      unsigned long available = 0;
      const OFCondition found = pixels.allocated == 16
                                    ? data.findAndGetUint16Array(DCM_PixelData, pixels.words, &available)
                                    : data.findAndGetUint8Array(DCM_PixelData, pixels.bytes, &available);
      if (found.bad() || (pixels.words == nullptr && pixels.bytes == nullptr))
      {
        throw Exception(ErrorKind::BadInput, slice.label + " has no readable Pixel Data");
      }
      const unsigned long long needed =
        static_cast<unsigned long long>(slice.rows) * static_cast<unsigned long long>(slice.columns);
      if (available < needed)
      {
        throw Exception(ErrorKind::BadInput, slice.label + ": Pixel Data holds " + std::to_string(available) +
                                                 " values where Rows x Columns (" + std::to_string(slice.rows) + " x " +
                                                 std::to_string(slice.columns) + ") at " +
                                                 std::to_string(pixels.allocated) + " bits need " +
                                                 std::to_string(needed));
      }
    }

    // Converts the prepared pixels of a slice into plane `k` of the image, in modality units.
    void ConvertPixels(Slice& slice, Image& image, int k)
    {
      const PixelEncoding& pixels = slice.pixels;
      const size_t count = static_cast<size_t>(slice.rows) * static_cast<size_t>(slice.columns);
      const uint32_t mask = (1u << pixels.stored) - 1u;
      const uint32_t sign = 1u << (pixels.stored - 1);
      float* plane = image.voxels.data() + static_cast<size_t>(k) * count;
      for (size_t i = 0; i < count; i++)
      {
        const uint32_t raw = (pixels.words != nullptr ? pixels.words[i] : pixels.bytes[i]) & mask;
        const long value = (pixels.isSigned && (raw & sign)) ? static_cast<long>(raw) - (static_cast<long>(mask) + 1)
                                                             : static_cast<long>(raw);
        plane[i] = static_cast<float>(pixels.slope * static_cast<double>(value) + pixels.intercept);
      }
      // The decoded pixels are no longer needed; release them as we go.
      slice.pixels.words = nullptr;
      slice.pixels.bytes = nullptr;
      slice.file->getDataset()->findAndDeleteElement(DCM_PixelData);
    }

    SeriesInfo DescribeSeries(const std::vector<Slice>& slices)
    {
      DcmDataset& first = *slices.front().file->getDataset();
      SeriesInfo info;
      info.study = GetPatientStudy(first);
      info.seriesInstanceUid = GetString(first, DCM_SeriesInstanceUID);
      info.frameOfReferenceUid = GetString(first, DCM_FrameOfReferenceUID);
      info.modality = GetString(first, DCM_Modality);
      info.seriesDescription = GetString(first, DCM_SeriesDescription);
      info.manufacturer = GetString(first, DCM_Manufacturer);
      info.stationName = GetString(first, DCM_StationName);
      info.imageType = GetString(first, DCM_ImageType);
      info.seriesNumber = std::atoi(GetString(first, DCM_SeriesNumber).c_str());
      info.sopClassUid = GetString(first, DCM_SOPClassUID);
      info.derivationDescription = GetString(first, DCM_DerivationDescription);
      DcmSequenceOfItems* equipment = nullptr;
      if (first.findAndGetSequence(DCM_ContributingEquipmentSequence, equipment).good() && equipment != nullptr)
      {
        for (unsigned long i = 0; i < equipment->card(); i++)
        {
          info.contributingManufacturers.push_back(GetString(*equipment->getItem(i), DCM_Manufacturer));
        }
      }
      for (const auto& slice : slices)
      {
        info.sopInstanceUids.push_back(slice.sopInstanceUid);
      }
      return info;
    }

    CtSeries Assemble(std::vector<Slice>& slices)
    {
      if (slices.empty())
      {
        throw Exception(ErrorKind::BadInput, "the series has no instances");
      }
      const Slice& first = slices.front();
      DcmDataset& firstData = *first.file->getDataset();
      const std::string series = GetString(firstData, DCM_SeriesInstanceUID);
      const std::string frame = GetString(firstData, DCM_FrameOfReferenceUID);
      const std::string sopClass = GetString(firstData, DCM_SOPClassUID);
      for (const auto& slice : slices)
      {
        DcmDataset& data = *slice.file->getDataset();
        if (GetString(data, DCM_SeriesInstanceUID) != series)
        {
          throw Exception(ErrorKind::BadInput, "the instances belong to several series: " + first.label +
                                                   " and " + slice.label);
        }
        if (GetString(data, DCM_FrameOfReferenceUID) != frame)
        {
          throw Exception(ErrorKind::BadInput, "mixed frames of reference: " + first.label + " and " + slice.label);
        }
        if (GetString(data, DCM_SOPClassUID) != sopClass)
        {
          throw Exception(ErrorKind::BadInput, "mixed SOP classes: " + first.label + " and " + slice.label);
        }
        CheckSameGrid(first, slice);
      }
      const Vec3 normal = Cross(first.row, first.column);
      const double sliceSpacing = SortAndCheckStack(slices, normal);

      Geometry geometry;
      geometry.size = {{static_cast<int>(first.columns), static_cast<int>(first.rows), static_cast<int>(slices.size())}};
      geometry.spacing = {{slices.front().columnSpacing, slices.front().rowSpacing, sliceSpacing}};
      geometry.origin = slices.front().position;
      for (int r = 0; r < 3; r++)
      {
        geometry.direction[r] = {{slices.front().row[r], slices.front().column[r], normal[r]}};
      }
      geometry.Validate("CT series");

      RegisterDecoders();
      for (Slice& slice : slices)
      {
        PreparePixels(slice);
      }
      CtSeries result;
      result.info = DescribeSeries(slices);
      result.image = Image(geometry);  // sized only now that every slice has its pixels
      for (size_t k = 0; k < slices.size(); k++)
      {
        ConvertPixels(slices[k], result.image, static_cast<int>(k));
      }
      return result;
    }
  }

  CtSeries ReadCtSeries(const std::vector<std::string>& instanceBytes)
  {
    std::vector<Slice> slices;
    for (size_t i = 0; i < instanceBytes.size(); i++)
    {
      const std::string label = "instance #" + std::to_string(i + 1);
      slices.push_back(ParseSlice(ParseDicom(instanceBytes[i], label), label));
    }
    return Assemble(slices);
  }

  CtSeries ReadCtSeriesFiles(const std::vector<std::string>& paths)
  {
    std::vector<Slice> slices;
    for (const auto& path : paths)
    {
      slices.push_back(ParseSlice(ParseDicom(ReadFileBytes(path), path), path));
    }
    return Assemble(slices);
  }

  CtSeries ReadCtSeriesDirectory(const std::string& directory)
  {
    const std::vector<std::string> paths = ListDicomFiles(directory);
    std::vector<Slice> slices;
    for (const auto& path : paths)
    {
      std::unique_ptr<DcmFileFormat> file = ParseDicom(ReadFileBytes(path), path);
      // Objects without pixels (RTSTRUCT, REG, ...) often share the folder: they are not slices.
      if (file->getDataset()->tagExists(DCM_PixelData))
      {
        slices.push_back(ParseSlice(std::move(file), path));
      }
    }
    if (slices.empty())
    {
      throw Exception(ErrorKind::BadInput, directory + " holds no DICOM images");
    }
    return Assemble(slices);
  }
}
