// disc-output-metrics: measures what the plugin's outputs keep of the engine's result, on the
// test bed's synthetic deformations or on a real case registered by disc-register.
//   reg-grid synthetic NX NY NZ SX SY SZ SPACING...
//       a smooth test-bed deformation (TruthMapping: 5 mm random field, 40-80 mm wavelengths,
//       3 degrees of flexion) on an NX x NY x NZ grid of SX x SY x SZ mm; for each REG grid
//       spacing (mm, 0: the CBCT grid) the trilinear interpolation error against the full field
//       (mean, p95, max, mm) and the size of the REG written with it
//   reg-grid field FIELD [MASK] SPACING...
//       the same for a field file (disc-register's field.mha), over the voxels of MASK if given
//   reg-case DIR SPACING [shared-frame]
//       writes DIR/reg.dcm (the REG of a 512x512x32 CBCT-like grid, that deformation and a
//       rigid pre-alignment) and DIR/points.json: CBCT points and the CT points the engine maps
//       them to, R(x + u(x)) on the full field, for a reader written from PS3.3 C.20.3
//   structures CT_DIR CBCT_DIR RTSTRUCT_FILE FIELD [PADDING]
//       propagates the RTSTRUCT through FIELD (CBCT x -> CT x + v(x)) without and with clipping
//       to the CBCT's field of view; per structure the share of contour points on padding or
//       beyond the slices, and the share of volume kept
// JSON on stdout.
#include "DicomDataset.h"
#include "DicomFiles.h"
#include "FieldOfView.h"
#include "RegGrid.h"
#include "RegWriter.h"
#include "RtStructReader.h"
#include "SeriesReader.h"
#include "TruthMapping.h"
#include "contours/RegionClipping.h"
#include "contours/StructurePropagation.h"
#include "itk/ItkImageIo.h"

#include <json/json.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <random>
#include <string>
#include <vector>

namespace disc
{
  namespace
  {
    Geometry CbctLikeGrid(int nx, int ny, int nz, double sx, double sy, double sz)
    {
      Geometry g;
      g.size = {{nx, ny, nz}};
      g.spacing = {{sx, sy, sz}};
      g.origin = {{-sx * (nx - 1) / 2, -sy * (ny - 1) / 2, -sz * (nz - 1) / 2}};
      return g;
    }

    TruthMapping SmoothDeformation()
    {
      DeformationOptions options;
      options.randomAmplitudeMm = 5;
      options.minWavelengthMm = 40;
      options.maxWavelengthMm = 80;
      return TruthMapping(options, RigidOffset(), 7, {{0, 60, -40}});
    }

    DisplacementField SampleDeformation(const Geometry& grid)
    {
      const TruthMapping mapping = SmoothDeformation();
      DisplacementField field(grid);
      for (int k = 0; k < grid.size[2]; k++)
      {
        for (int j = 0; j < grid.size[1]; j++)
        {
          for (int i = 0; i < grid.size[0]; i++)
          {
            const Vec3 d = grid.LpsToAxes(mapping.Deformation(grid.IndexToPoint({{double(i), double(j), double(k)}})));
            const size_t p = grid.Index(i, j, k);
            for (int a = 0; a < 3; a++)
            {
              field.axis[a][p] = static_cast<float>(d[a]);
            }
          }
        }
      }
      return field;
    }

    SeriesInfo FakeSeries(const std::string& modality, int slices, const std::string& frame, const PatientStudy& study)
    {
      SeriesInfo series;
      series.study = study;
      series.seriesInstanceUid = NewUid();
      series.frameOfReferenceUid = frame;
      series.modality = modality;
      series.sopClassUid = UID_CTImageStorage;
      for (int k = 0; k < slices; k++)
      {
        series.sopInstanceUids.push_back(NewUid());
      }
      return series;
    }

    RigidTransform TestRigid()
    {
      const double a = 3 * M_PI / 180;
      RigidTransform rigid;
      rigid.matrix = {{{{std::cos(a), -std::sin(a), 0}}, {{std::sin(a), std::cos(a), 0}}, {{0, 0, 1}}}};
      rigid.translation = {{2.5, -4.0, 12.0}};
      return rigid;
    }

    DicomInstance WriteReg(const DisplacementField& field, double spacing, bool sharedFrame,
                           const RigidTransform& rigid = RigidTransform())
    {
      PatientStudy study;
      study.patientId = "DISC-REG-GRID";
      study.patientName = "Reg^Grid";
      study.studyInstanceUid = NewUid();
      const std::string cbctFrame = NewUid();
      DeformableRegistrationInput input;
      input.fixed = FakeSeries("CT", field.geometry.size[2], cbctFrame, study);
      input.moving = FakeSeries("CT", 80, sharedFrame ? cbctFrame : NewUid(), study);
      input.cbctToCt = rigid;
      input.field = &field;
      input.gridSpacingMm = spacing;
      return WriteDeformableRegistration(input);
    }

    Json::Value ErrorJson(const InterpolationError& e)
    {
      Json::Value v(Json::objectValue);
      v["MeanMm"] = e.mean;
      v["P95Mm"] = e.p95;
      v["MaxMm"] = e.max;
      v["Voxels"] = static_cast<Json::UInt64>(e.voxels);
      return v;
    }

    Json::Value MeasureGrids(const DisplacementField& field, const Mask* mask, const std::vector<double>& spacings)
    {
      Json::Value out(Json::arrayValue);
      for (double spacing : spacings)
      {
        const auto start = std::chrono::steady_clock::now();
        const Geometry grid = CoarseVectorGrid(field.geometry, spacing);
        const DisplacementField coarse = ResampleField(field, grid);
        Json::Value row(Json::objectValue);
        row["SpacingMm"] = spacing;
        Json::Value& nodes = row["GridDimensions"];
        for (int a = 0; a < 3; a++)
        {
          nodes.append(grid.size[a]);
          row["GridResolutionMm"].append(grid.spacing[a]);
        }
        row["All"] = ErrorJson(MeasureInterpolationError(field, coarse));
        if (mask != nullptr)
        {
          row["InMask"] = ErrorJson(MeasureInterpolationError(field, coarse, mask));
        }
        row["RegMB"] = static_cast<double>(WriteReg(field, spacing, false).bytes.size()) / 1e6;
        row["Seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        out.append(row);
        std::cerr << "spacing " << spacing << " done" << std::endl;
      }
      return out;
    }

    std::vector<double> Numbers(char** begin, char** end)
    {
      std::vector<double> values;
      for (char** a = begin; a < end; a++)
      {
        values.push_back(std::atof(*a));
      }
      return values;
    }

    int RegGrid(int argc, char** argv)
    {
      const std::string source = argc > 2 ? argv[2] : "";
      Json::Value out(Json::objectValue);
      if (source == "synthetic" && argc > 9)
      {
        const Geometry grid = CbctLikeGrid(std::atoi(argv[3]), std::atoi(argv[4]), std::atoi(argv[5]), std::atof(argv[6]),
                                           std::atof(argv[7]), std::atof(argv[8]));
        out["Field"] = "TruthMapping: 5 mm random field, 40-80 mm wavelengths, 3 degrees flexion";
        out["Grids"] = MeasureGrids(SampleDeformation(grid), nullptr, Numbers(argv + 9, argv + argc));
      }
      else if (source == "field" && argc > 4)
      {
        const DisplacementField field = ReadField(argv[3]);
        const bool withMask = std::string(argv[4]).find(".mh") != std::string::npos;
        Mask mask;
        if (withMask)
        {
          mask = ReadMask(argv[4]);
        }
        out["Field"] = argv[3];
        out["Grids"] = MeasureGrids(field, withMask ? &mask : nullptr, Numbers(argv + (withMask ? 5 : 4), argv + argc));
      }
      else
      {
        return 2;
      }
      std::cout << out.toStyledString();
      return 0;
    }

    int RegCase(int argc, char** argv)
    {
      if (argc < 4)
      {
        return 2;
      }
      const std::string dir = argv[2];
      const double spacing = std::atof(argv[3]);
      const bool shared = argc > 4 && std::string(argv[4]) == "shared-frame";
      const DisplacementField field = SampleDeformation(CbctLikeGrid(512, 512, 32, 0.9, 0.9, 2.0));
      const RigidTransform rigid = TestRigid();
      const DicomInstance reg = WriteReg(field, spacing, shared, rigid);
      WriteInstances({reg}, dir, "reg");

      std::mt19937 random(11);
      Json::Value points(Json::arrayValue);
      Json::Value expected(Json::arrayValue);
      const Geometry& g = field.geometry;
      for (int n = 0; n < 2000; n++)
      {
        Vec3 index{};
        for (int a = 0; a < 3; a++)
        {
          index[a] = std::uniform_real_distribution<double>(0, g.size[a] - 1)(random);
        }
        const Vec3 x = g.IndexToPoint(index);
        const Vec3 u = SampleField(field, index);
        Json::Value p(Json::arrayValue);
        Json::Value q(Json::arrayValue);
        for (int r = 0; r < 3; r++)
        {
          p.append(x[r]);
          double ct = rigid.translation[r];
          for (int c = 0; c < 3; c++)
          {
            ct += rigid.matrix[r][c] * (x[c] + u[c]);
          }
          q.append(ct);
        }
        points.append(p);
        expected.append(q);
      }
      Json::Value out(Json::objectValue);
      out["CbctPoints"] = points;
      out["CtPoints"] = expected;
      out["SharedFrame"] = shared;
      std::ofstream(dir + "/points.json") << out.toStyledString();
      std::cout << dir << std::endl;
      return 0;
    }

    int Structures(int argc, char** argv)
    {
      if (argc < 6)
      {
        return 2;
      }
      const CtSeries ct = ReadCtSeriesDirectory(argv[2]);
      const CtSeries cbct = ReadCtSeriesDirectory(argv[3]);
      const StructureSet set = ReadRtStruct(ReadFileBytes(argv[4]));
      const DisplacementField field = ReadField(argv[5]);  // composite: CBCT x -> CT x + v(x)
      const double padding = argc > 6 ? std::atof(argv[6]) : NAN;
      const Mask fov = EstimateCbctFieldOfView(cbct.image, padding);
      const Mask clipRegion = ErodeInPlane(fov);
      PropagationOptions clipped;
      clipped.clipRegion = &clipRegion;
      Json::Value out(Json::arrayValue);
      for (const Structure& s : set.structures)
      {
        const Structure before = PropagateStructure(s, ct.image.geometry, field, RigidTransform());
        PropagationReport report;
        const Structure after = PropagateStructure(s, ct.image.geometry, field, RigidTransform(), clipped, &report);
        size_t pointsBefore = 0, pointsAfter = 0;
        for (const auto& c : before.contours)
        {
          pointsBefore += c.points.size();
        }
        for (const auto& c : after.contours)
        {
          pointsAfter += c.points.size();
        }
        Json::Value row(Json::objectValue);
        row["Name"] = s.name;
        row["PointsBefore"] = static_cast<Json::UInt64>(pointsBefore);
        row["ShareOfPointsOutsideBefore"] = ShareOfPointsOutside(before.contours, fov);
        row["PointsAfter"] = static_cast<Json::UInt64>(pointsAfter);
        row["ShareOfPointsOutsideAfter"] = ShareOfPointsOutside(after.contours, fov);
        row["ShareOfVolumeKept"] = report.ShareKept();
        out.append(row);
        std::cerr << s.name << " done" << std::endl;
      }
      std::cout << out.toStyledString();
      return 0;
    }
  }
}

int main(int argc, char** argv)
{
  try
  {
    const std::string command = argc > 1 ? argv[1] : "";
    int result = 2;
    if (command == "reg-grid")
    {
      result = disc::RegGrid(argc, argv);
    }
    else if (command == "reg-case")
    {
      result = disc::RegCase(argc, argv);
    }
    else if (command == "structures")
    {
      result = disc::Structures(argc, argv);
    }
    if (result == 2)
    {
      std::cerr << "usage: disc-output-metrics reg-grid synthetic NX NY NZ SX SY SZ SPACING... | reg-grid field FIELD "
                   "[MASK] SPACING... | reg-case DIR SPACING [shared-frame] | structures CT_DIR CBCT_DIR RTSTRUCT FIELD "
                   "[PADDING]"
                << std::endl;
    }
    return result;
  }
  catch (const std::exception& e)
  {
    std::cerr << "disc-output-metrics: " << e.what() << std::endl;
    return 1;
  }
}
