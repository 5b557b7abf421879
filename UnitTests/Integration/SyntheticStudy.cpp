#include "SyntheticStudy.h"

#include "DicomDataset.h"
#include "RtStructWriter.h"
#include "contours/ContourExtraction.h"

#include <cmath>
#include <stdexcept>

namespace disc
{
  namespace
  {
    const Vec3 kSphereCentre{{6, 5, 0}};
    const double kSphereRadius = 13;
    const Vec3 kBlockLow{{-32, -12, -10}};
    const Vec3 kBlockHigh{{-14, 8, 10}};

    bool InSphere(const Vec3& p)
    {
      return std::hypot(p[0] - kSphereCentre[0], p[1] - kSphereCentre[1], p[2] - kSphereCentre[2]) < kSphereRadius;
    }

    bool InBlock(const Vec3& p)
    {
      for (int a = 0; a < 3; a++)
      {
        if (p[a] < kBlockLow[a] || p[a] > kBlockHigh[a])
        {
          return false;
        }
      }
      return true;
    }

    // Elliptic body of soft tissue with a mild texture (demons needs gradients), a bright
    // sphere and a dark (fat-like) block.
    float Anatomy(const Vec3& p)
    {
      if (std::pow(p[0] / 50, 2) + std::pow(p[1] / 38, 2) > 1)
      {
        return -1000;
      }
      const float texture = static_cast<float>(25 * std::sin(p[0] / 4.5) * std::cos(p[1] / 5.5) +
                                               15 * std::sin(p[2] / 6.0));
      if (InSphere(p))
      {
        return 220 + texture;
      }
      if (InBlock(p))
      {
        return -110 + texture;
      }
      return 40 + texture;
    }

    Geometry Centred(int nx, int ny, int nz, double spacing, double sliceSpacing)
    {
      Geometry g;
      g.size = {{nx, ny, nz}};
      g.spacing = {{spacing, spacing, sliceSpacing}};
      g.origin = {{-spacing * (nx - 1) / 2, -spacing * (ny - 1) / 2, -sliceSpacing * (nz - 1) / 2}};
      return g;
    }

    template <typename F>
    Image Sample(const Geometry& grid, F f)
    {
      Image image(grid);
      for (int k = 0; k < grid.size[2]; k++)
        for (int j = 0; j < grid.size[1]; j++)
          for (int i = 0; i < grid.size[0]; i++)
          {
            image.At(i, j, k) = f(grid.IndexToPoint({{double(i), double(j), double(k)}}));
          }
      return image;
    }

    Vec3 Minus(const Vec3& p, const Vec3& shift)
    {
      return {{p[0] - shift[0], p[1] - shift[1], p[2] - shift[2]}};
    }

    // What a CBCT console writes besides the image: the corrected CBCT must keep it.
    void AddAcquisitionAttributes(WrittenSeries& series)
    {
      for (DicomInstance& instance : series.instances)
      {
        auto file = ParseDicom(instance.bytes, "synthetic CBCT slice");
        DcmDataset& data = *file->getDataset();
        PutString(data, DCM_PatientPosition, "HFS");
        PutString(data, DCM_KVP, "125");
        PutString(data, DCM_AcquisitionDate, "20240201");
        PutString(data, DCM_AcquisitionTime, "081500");
        PutString(data, DCM_BodyPartExamined, "ABDOMEN");
        data.findAndDeleteElement(DCM_Laterality);  // an unpaired body part has none
        data.putAndInsertString(DcmTag(0x0029, 0x0010, EVR_LO), "ACME CBCT");
        data.putAndInsertString(DcmTag(0x0029, 0x1001, EVR_LO), "reconstruction kernel 3");
        instance.bytes = EncodeDicom(*file);
      }
    }

    float MovedCbct(const SyntheticStudyOptions& options, const Vec3& p)
    {
      const float v = Anatomy(Minus(p, options.shiftMm));
      return v <= -1000 ? v : options.gain * v + options.offset;
    }
  }

  std::vector<std::string> SyntheticStructureNames()
  {
    return {"Sphere", "Block"};
  }

  Mask SyntheticStructureMask(const std::string& name, const Geometry& grid, const Vec3& shiftMm)
  {
    bool (*inside)(const Vec3&) = nullptr;
    if (name == "Sphere")
    {
      inside = InSphere;
    }
    else if (name == "Block")
    {
      inside = InBlock;
    }
    else
    {
      throw std::invalid_argument("no synthetic structure named " + name);
    }
    Mask mask(grid);
    for (int k = 0; k < grid.size[2]; k++)
      for (int j = 0; j < grid.size[1]; j++)
        for (int i = 0; i < grid.size[0]; i++)
        {
          mask.At(i, j, k) = inside(Minus(grid.IndexToPoint({{double(i), double(j), double(k)}}), shiftMm)) ? 1 : 0;
        }
    return mask;
  }

  double Dice(const Mask& a, const Mask& b)
  {
    size_t both = 0;
    size_t sum = 0;
    for (size_t n = 0; n < a.voxels.size() && n < b.voxels.size(); n++)
    {
      both += a.voxels[n] && b.voxels[n];
      sum += (a.voxels[n] != 0) + (b.voxels[n] != 0);
    }
    return sum == 0 ? 0 : 2.0 * both / sum;
  }

  SyntheticStudy MakeSyntheticStudy(const SyntheticStudyOptions& options)
  {
    SyntheticStudy study;
    study.options = options;
    study.ctGrid = Centred(48, 40, 16, 2.5, 3);
    study.cbctGrid = Centred(44, 36, 14, 2.6, 3);

    PatientStudy patient;
    patient.patientId = options.patientId;
    patient.patientName = options.patientName;
    patient.studyDescription = "DISC synthetic study";

    ImageSeriesOptions ct;
    ct.study = patient;
    ct.seriesNumber = 1;
    ct.seriesDescription = "Planning CT";
    ct.manufacturer = "Philips";
    ct.stationName = "CTSIM1";
    study.ct = WriteImageSeries(Sample(study.ctGrid, Anatomy), ct);

    ImageSeriesOptions cbct;
    cbct.study = study.ct.info.study;
    cbct.frameOfReferenceUid = study.ct.info.frameOfReferenceUid;
    cbct.seriesNumber = 2;
    cbct.seriesDescription = "CBCT fx1";
    cbct.manufacturer = "Varian Medical Systems";
    cbct.stationName = "TrueBeam1";
    const Image cbctImage = Sample(study.cbctGrid, [&](const Vec3& p) { return MovedCbct(options, p); });
    study.cbct = WriteImageSeries(cbctImage, cbct);
    AddAcquisitionAttributes(study.cbct);

    const std::vector<std::array<uint8_t, 3>> colours = {{{230, 40, 40}}, {{40, 90, 230}}};
    int number = 1;
    for (const std::string& name : SyntheticStructureNames())
    {
      Structure s;
      s.number = number;
      s.name = name;
      s.color = colours[number - 1];
      s.interpretedType = "ORGAN";
      s.generationAlgorithm = "MANUAL";
      s.contours = ExtractContours(SyntheticStructureMask(name, study.ctGrid, {{0, 0, 0}}), 1);
      study.structures.push_back(s);
      number++;
    }
    RtStructOptions rt;
    rt.label = "PLAN";
    rt.name = "Planning structures";
    rt.description = "Synthetic planning structures";
    rt.seriesDescription = "Planning structures";
    rt.manufacturer = "Philips";
    study.structureSet = WriteRtStruct(study.structures, study.ct.info, study.ctGrid, rt);
    return study;
  }

  WrittenSeries MakeWideCbct(const SyntheticStudy& study)
  {
    ImageSeriesOptions cbct;
    cbct.study = study.ct.info.study;
    cbct.frameOfReferenceUid = study.ct.info.frameOfReferenceUid;
    cbct.seriesNumber = 3;
    cbct.seriesDescription = "CBCT fx2";
    cbct.manufacturer = "Varian Medical Systems";
    cbct.stationName = "TrueBeam1";
    const Vec3& c = kWideFieldOfViewCentre;
    const Image image = Sample(Centred(512, 512, 14, 0.25, 3), [&](const Vec3& p) {
      return std::hypot(p[0] - c[0], p[1] - c[1]) <= kWideFieldOfViewRadiusMm ? MovedCbct(study.options, p) : -1000.0f;
    });
    WrittenSeries written = WriteImageSeries(image, cbct);
    AddAcquisitionAttributes(written);
    return written;
  }
}
