#include "ImageSeriesWriter.h"

#include "DicomDataset.h"
#include "Exception.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>

namespace disc
{
  namespace
  {
    struct Rescale
    {
      double slope = 1;
      double intercept = 0;
    };

    // One slope/intercept for the series such that every value fits a signed 16-bit integer.
    Rescale ChooseRescale(const Image& image)
    {
      double low = std::numeric_limits<double>::infinity();
      double high = -low;
      for (float v : image.voxels)
      {
        if (!std::isfinite(v))
        {
          throw Exception(ErrorKind::BadInput, "the image to write holds a non-finite value");
        }
        low = std::min(low, static_cast<double>(v));
        high = std::max(high, static_cast<double>(v));
      }
      Rescale rescale;
      if (low >= -32768.0 && high <= 32767.0)
      {
        return rescale;
      }
      rescale.slope = (high - low) / 65535.0 * (1 + 1e-9);
      rescale.intercept = low + 32768.0 * rescale.slope;
      return rescale;
    }

    // Image Pixel module (signed 16 bits) with the series' rescale and a window; `buffer` holds
    // one slice.
    void PutPixels(DcmDataset& data, const Geometry& g, const float* values, const Rescale& rescale,
                   double windowCenter, double windowWidth, std::vector<Uint16>& buffer)
    {
      const size_t plane = static_cast<size_t>(g.size[0]) * static_cast<size_t>(g.size[1]);
      buffer.resize(plane);
      PutUint16(data, DCM_SamplesPerPixel, 1);
      PutString(data, DCM_PhotometricInterpretation, "MONOCHROME2");
      PutUint16(data, DCM_Rows, static_cast<Uint16>(g.size[1]));
      PutUint16(data, DCM_Columns, static_cast<Uint16>(g.size[0]));
      PutUint16(data, DCM_BitsAllocated, 16);
      PutUint16(data, DCM_BitsStored, 16);
      PutUint16(data, DCM_HighBit, 15);
      PutUint16(data, DCM_PixelRepresentation, 1);
      PutDecimals(data, DCM_RescaleIntercept, {rescale.intercept});
      PutDecimals(data, DCM_RescaleSlope, {rescale.slope});
      PutString(data, DCM_RescaleType, "HU");
      PutDecimals(data, DCM_WindowCenter, {windowCenter});
      PutDecimals(data, DCM_WindowWidth, {windowWidth});
      for (size_t i = 0; i < plane; i++)
      {
        const double stored = std::round((values[i] - rescale.intercept) / rescale.slope);
        const double clamped = std::min(32767.0, std::max(-32768.0, stored));
        buffer[i] = static_cast<Uint16>(static_cast<int16_t>(clamped));
      }
      if (data.putAndInsertUint16Array(DCM_PixelData, buffer.data(), static_cast<unsigned long>(plane)).bad())
      {
        throw Exception(ErrorKind::Internal, "DCMTK failed to store the pixel data");
      }
    }

    void CheckImage(const Image& image)
    {
      const Geometry& g = image.geometry;
      g.Validate("image to write");
      if (image.voxels.size() != g.VoxelCount())
      {
        throw Exception(ErrorKind::BadInput, "the image to write has fewer voxels than its geometry");
      }
      if (g.size[0] > 65535 || g.size[1] > 65535)
      {
        throw Exception(ErrorKind::BadInput, "the slices to write are larger than DICOM allows");
      }
    }

    void PutSourceImage(DcmItem& data, const InstanceReference& source)
    {
      DcmItem& item = AppendItem(data, DCM_SourceImageSequence);
      PutString(item, DCM_ReferencedSOPClassUID, source.sopClassUid);
      PutString(item, DCM_ReferencedSOPInstanceUID, source.sopInstanceUid);
      AppendCode(item, DCM_PurposeOfReferenceCodeSequence, "121322", "DCM",
                 "Source image for image processing operation");
    }

    // Attributes computed from the source's stored pixels, which the new pixels make false.
    const DcmTagKey kPixelDerived[] = {
      DCM_SmallestImagePixelValue, DCM_LargestImagePixelValue, DCM_SmallestPixelValueInSeries,
      DCM_LargestPixelValueInSeries, DCM_PixelPaddingValue, DCM_PixelPaddingRangeLimit,
      DCM_ModalityLUTSequence, DCM_VOILUTSequence, DCM_WindowCenterWidthExplanation,
      DCM_IconImageSequence, DCM_PlanarConfiguration, DCM_PixelDataProviderURL,
      // Replaced: the derivation is ours, from the source slice.
      DCM_SourceImageSequence, DCM_DerivationCodeSequence};

    // Image Type with its first two values made DERIVED\SECONDARY, the others kept.
    std::string DerivedImageType(const std::string& source)
    {
      size_t start = 0;
      for (int value = 0; value < 2 && start != std::string::npos; value++)
      {
        const size_t separator = source.find('\\', start);
        start = separator == std::string::npos ? std::string::npos : separator + 1;
      }
      return start == std::string::npos ? "DERIVED\\SECONDARY" : "DERIVED\\SECONDARY\\" + source.substr(start);
    }

    std::vector<double> Column(const Geometry& g, int c)
    {
      return {g.direction[0][c], g.direction[1][c], g.direction[2][c]};
    }
  }

  WrittenSeries WriteImageSeries(const Image& image, const ImageSeriesOptions& options)
  {
    CheckImage(image);
    const Geometry& g = image.geometry;
    if (!options.sourceImages.empty() && options.sourceImages.size() != static_cast<size_t>(g.size[2]))
    {
      throw Exception(ErrorKind::BadParameter, "sourceImages must hold one reference per slice (" +
                                                   std::to_string(g.size[2]) + "), not " +
                                                   std::to_string(options.sourceImages.size()));
    }
    const Rescale rescale = ChooseRescale(image);

    WrittenSeries written;
    SeriesInfo& info = written.info;
    info.study = options.study;
    if (info.study.studyInstanceUid.empty())
    {
      info.study.studyInstanceUid = NewUid();
    }
    info.seriesInstanceUid = options.seriesInstanceUid.empty() ? NewUid() : options.seriesInstanceUid;
    info.frameOfReferenceUid = options.frameOfReferenceUid.empty() ? NewUid() : options.frameOfReferenceUid;
    info.modality = "CT";
    info.seriesDescription = options.seriesDescription;
    info.manufacturer = options.manufacturer;
    info.stationName = options.stationName;
    info.imageType = options.derived ? "DERIVED\\SECONDARY\\AXIAL" : "ORIGINAL\\PRIMARY\\AXIAL";
    info.seriesNumber = options.seriesNumber;
    info.sopClassUid = UID_CTImageStorage;

    const std::string date = DicomDate();
    const std::string time = DicomTime();
    const size_t plane = static_cast<size_t>(g.size[0]) * static_cast<size_t>(g.size[1]);
    std::vector<Uint16> pixels;
    std::vector<double> orientation = Column(g, 0);
    const std::vector<double> columnCosines = Column(g, 1);
    orientation.insert(orientation.end(), columnCosines.begin(), columnCosines.end());
    // Slice Location: the position along the slice normal (row x column).
    const Vec3 normal{{g.direction[1][0] * g.direction[2][1] - g.direction[2][0] * g.direction[1][1],
                       g.direction[2][0] * g.direction[0][1] - g.direction[0][0] * g.direction[2][1],
                       g.direction[0][0] * g.direction[1][1] - g.direction[1][0] * g.direction[0][1]}};

    for (int k = 0; k < g.size[2]; k++)
    {
      DcmFileFormat file;
      DcmDataset& data = *file.getDataset();
      const std::string sopInstanceUid = NewUid();
      PutSopCommon(data, UID_CTImageStorage, sopInstanceUid, info.study.characterSet);
      PutPatientStudy(data, info.study);

      // General Series, Frame of Reference, General Equipment.
      PutString(data, DCM_Modality, "CT");
      PutString(data, DCM_SeriesInstanceUID, info.seriesInstanceUid);
      PutString(data, DCM_SeriesNumber, std::to_string(options.seriesNumber));
      PutString(data, DCM_SeriesDate, date);
      PutString(data, DCM_SeriesTime, time);
      if (!options.seriesDescription.empty())
      {
        PutString(data, DCM_SeriesDescription, options.seriesDescription);
      }
      PutString(data, DCM_Laterality, "");
      PutString(data, DCM_PatientPosition, "");
      PutString(data, DCM_FrameOfReferenceUID, info.frameOfReferenceUid);
      PutString(data, DCM_PositionReferenceIndicator, "");
      PutString(data, DCM_Manufacturer, options.manufacturer);
      if (!options.stationName.empty())
      {
        PutString(data, DCM_StationName, options.stationName);
      }
      if (!options.institutionName.empty())
      {
        PutString(data, DCM_InstitutionName, options.institutionName);
      }

      // General Image, CT Image.
      PutString(data, DCM_ImageType, info.imageType);
      PutString(data, DCM_InstanceNumber, std::to_string(k + 1));
      PutString(data, DCM_PatientOrientation, "");
      PutString(data, DCM_ContentDate, date);
      PutString(data, DCM_ContentTime, time);
      PutString(data, DCM_AcquisitionNumber, "");
      PutString(data, DCM_KVP, "");
      if (!options.derivationDescription.empty())
      {
        PutString(data, DCM_DerivationDescription, options.derivationDescription);
      }
      if (!options.sourceImages.empty())
      {
        PutSourceImage(data, options.sourceImages[k]);
      }

      // Image Plane.
      const Vec3 position = g.IndexToPoint({{0, 0, static_cast<double>(k)}});
      PutDecimals(data, DCM_PixelSpacing, {g.spacing[1], g.spacing[0]});
      PutDecimals(data, DCM_ImageOrientationPatient, orientation);
      PutDecimals(data, DCM_ImagePositionPatient, {position[0], position[1], position[2]});
      PutDecimals(data, DCM_SliceThickness, {g.spacing[2]});
      PutDecimals(data, DCM_SliceLocation,
                  {position[0] * normal[0] + position[1] * normal[1] + position[2] * normal[2]});

      PutPixels(data, g, image.voxels.data() + static_cast<size_t>(k) * plane, rescale, options.windowCenter,
                options.windowWidth, pixels);

      written.instances.push_back({sopInstanceUid, EncodeDicom(file)});
      info.sopInstanceUids.push_back(sopInstanceUid);
    }
    return written;
  }

  WrittenSeries WriteDerivedImageSeries(const Image& image, const SeriesInfo& source,
                                        const std::vector<std::string>& sourceFiles,
                                        const DerivedSeriesOptions& options)
  {
    CheckImage(image);
    const Geometry& g = image.geometry;
    if (source.sopInstanceUids.size() != static_cast<size_t>(g.size[2]))
    {
      throw Exception(ErrorKind::BadInput, "the image to write has " + std::to_string(g.size[2]) +
                                               " slices but its source series " +
                                               std::to_string(source.sopInstanceUids.size()));
    }
    std::map<std::string, const std::string*> filesByUid;
    for (const std::string& bytes : sourceFiles)
    {
      auto file = ParseDicom(bytes, "a source instance");
      filesByUid[GetString(*file->getDataset(), DCM_SOPInstanceUID)] = &bytes;
    }
    const Rescale rescale = ChooseRescale(image);

    WrittenSeries written;
    SeriesInfo& info = written.info;
    info = source;
    info.seriesInstanceUid = options.seriesInstanceUid.empty() ? NewUid() : options.seriesInstanceUid;
    info.seriesDescription = options.seriesDescription;
    info.seriesNumber = options.seriesNumber;
    info.imageType = DerivedImageType(source.imageType);
    info.sopClassUid = UID_CTImageStorage;
    info.sopInstanceUids.clear();

    const std::string date = DicomDate();
    const std::string time = DicomTime();
    const size_t plane = static_cast<size_t>(g.size[0]) * static_cast<size_t>(g.size[1]);
    std::vector<Uint16> pixels;
    for (int k = 0; k < g.size[2]; k++)
    {
      const std::string& sourceUid = source.sopInstanceUids[k];
      const auto found = filesByUid.find(sourceUid);
      if (found == filesByUid.end())
      {
        throw Exception(ErrorKind::BadInput, "no file holds slice " + std::to_string(k) + " (" + sourceUid +
                                                 ") of the source series");
      }
      std::unique_ptr<DcmFileFormat> file = ParseDicom(*found->second, "source slice " + sourceUid);
      file->getMetaInfo()->clear();
      DcmDataset& data = *file->getDataset();
      data.loadAllDataIntoMemory();
      for (const DcmTagKey& tag : kPixelDerived)
      {
        data.findAndDeleteElement(tag, true, true);
      }
      // Private elements may hold anything of the source's, pixels included; they cannot be
      // vouched for in a derived image.
      for (unsigned long e = data.card(); e-- > 0;)
      {
        if (data.getElement(e)->getTag().isPrivate())
        {
          delete data.remove(e);
        }
      }

      const std::string sopInstanceUid = NewUid();
      PutString(data, DCM_SOPClassUID, UID_CTImageStorage);
      PutString(data, DCM_SOPInstanceUID, sopInstanceUid);
      PutString(data, DCM_InstanceCreationDate, date);
      PutString(data, DCM_InstanceCreationTime, time);
      PutString(data, DCM_SeriesInstanceUID, info.seriesInstanceUid);
      PutString(data, DCM_SeriesNumber, std::to_string(options.seriesNumber));
      PutString(data, DCM_SeriesDate, date);
      PutString(data, DCM_SeriesTime, time);
      PutString(data, DCM_SeriesDescription, options.seriesDescription);
      PutString(data, DCM_ImageType, info.imageType);
      PutString(data, DCM_ContentDate, date);
      PutString(data, DCM_ContentTime, time);
      if (!options.derivationDescription.empty())
      {
        PutString(data, DCM_DerivationDescription, options.derivationDescription);
      }
      PutSourceImage(data, {source.sopClassUid, sourceUid});
      DcmItem& equipment = AppendItem(data, DCM_ContributingEquipmentSequence);
      AppendCode(equipment, DCM_PurposeOfReferenceCodeSequence, "109102", "DCM", "Processing Equipment");
      PutString(equipment, DCM_Manufacturer, options.manufacturer);
      if (!options.softwareVersions.empty())
      {
        PutString(equipment, DCM_SoftwareVersions, options.softwareVersions);
      }
      PutString(equipment, DCM_ContributionDateTime, date + time);
      if (!options.derivationDescription.empty())
      {
        PutString(equipment, DCM_ContributionDescription, options.derivationDescription);
      }
      PutPixels(data, g, image.voxels.data() + static_cast<size_t>(k) * plane, rescale, options.windowCenter,
                options.windowWidth, pixels);

      written.instances.push_back({sopInstanceUid, EncodeDicom(*file)});
      info.sopInstanceUids.push_back(sopInstanceUid);
    }
    return written;
  }

  int DerivedSeriesNumber(int base, int sourceSeriesNumber)
  {
    return base + ((sourceSeriesNumber % 1000) + 1000) % 1000;
  }

  std::string DerivedSeriesDescription(const std::string& prefix, const SeriesInfo& source)
  {
    const size_t kLongString = 64;
    const std::string number = " (series " + std::to_string(source.seriesNumber) + ")";
    if (source.seriesDescription.empty())
    {
      return (prefix + number).substr(0, kLongString);
    }
    const std::string head = prefix + " of ";
    const size_t room = kLongString > head.size() + number.size() ? kLongString - head.size() - number.size() : 0;
    return (head + source.seriesDescription.substr(0, room) + number).substr(0, kLongString);
  }
}
