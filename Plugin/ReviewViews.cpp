#include "ReviewViews.h"

#include "Exception.h"

#include <algorithm>

namespace disc
{
  namespace
  {
    constexpr double kColourOpacity = 0.55;  // colour maps over the CBCT
    constexpr double kJacobianOctaves = 1.0;
    const Rgb kArrowColour{{255, 255, 255}};

    RgbPicture Grey(const DisplayVolume& volume, const ViewRequest& r)
    {
      return Greyscale(ExtractSlice(volume, r.plane, r.index), r.window);
    }

    const DisplayVolume& CtOnCbct(const ReviewVolumes& v, const std::string& view)
    {
      return view.size() > 6 && view.compare(view.size() - 6, 6, "-rigid") == 0 ? v.rigidCt : v.deformedCt;
    }

    void Outlines(RgbPicture& picture, const std::vector<StructureMask>& structures, const Geometry& grid,
                  const ViewRequest& r)
    {
      for (const StructureMask& s : structures)
      {
        DrawOutline(picture, s.SliceOf(grid, r.plane, r.index), s.colour);
      }
    }
  }

  const Rgb kFieldOfViewColour{{255, 221, 0}};

  const std::vector<std::string>& ViewNames()
  {
    static const std::vector<std::string> names{
      "ct",         "ct-structures",    "cbct",          "corrected",      "rigid",
      "deformed",   "checker-rigid",    "checker-deformed", "blend-rigid", "blend-deformed",
      "diff-rigid", "diff-deformed",    "diff-corrected", "field",         "jacobian",
      "cbct-structures"};
    return names;
  }

  bool OnCtGrid(const std::string& view)
  {
    return view == "ct" || view == "ct-structures";
  }

  double ArrowScale(const ReviewVolumes& v, Plane plane, int step)
  {
    const SliceShape shape = ShapeOf(v.cbct.geometry, plane);
    const double longestPixels = v.maxDisplacementMm / std::min(shape.pixelWidthMm, shape.pixelHeightMm);
    return longestPixels > 0 ? std::max(1.0, 0.8 * step / longestPixels) : 1.0;
  }

  RgbPicture RenderView(const ReviewVolumes& v, const ViewRequest& r)
  {
    const std::string& view = r.view;
    if (std::find(ViewNames().begin(), ViewNames().end(), view) == ViewNames().end())
    {
      throw Exception(ErrorKind::BadRequest, "Unknown view \"" + view + "\"");
    }
    if (OnCtGrid(view))
    {
      RgbPicture picture = Grey(v.ct, r);
      if (view == "ct-structures")
      {
        Outlines(picture, v.ctStructures, v.ct.geometry, r);
      }
      return picture;
    }
    if (view == "cbct" || view == "corrected" || view == "rigid" || view == "deformed")
    {
      const DisplayVolume& volume =
        view == "cbct" ? v.cbct : view == "corrected" ? v.corrected : view == "rigid" ? v.rigidCt : v.deformedCt;
      return Grey(volume, r);
    }
    if (view.rfind("checker-", 0) == 0)
    {
      return Checkerboard(Grey(v.cbct, r), Grey(CtOnCbct(v, view), r), r.tile);
    }
    if (view.rfind("blend-", 0) == 0)
    {
      return Blend(Grey(v.cbct, r), Grey(CtOnCbct(v, view), r), r.blend);
    }
    if (view == "diff-corrected")
    {
      return Difference(ExtractSlice(v.corrected, r.plane, r.index), ExtractSlice(v.cbct, r.plane, r.index), r.range);
    }
    if (view.rfind("diff-", 0) == 0)
    {
      return Difference(ExtractSlice(CtOnCbct(v, view), r.plane, r.index), ExtractSlice(v.cbct, r.plane, r.index),
                        r.range);
    }
    RgbPicture picture = Grey(v.cbct, r);
    const Slice<uint8_t> fov = ExtractSlice(v.fieldOfView, r.plane, r.index);
    if (view == "field")
    {
      const FieldSlice field = SampleFieldSlice(v, r.plane, r.index);
      Overlay(picture, MagnitudePicture(field.magnitude, v.maxDisplacementMm), kColourOpacity, &fov);
      DrawArrows(picture, field.dx, field.dy, r.step, ArrowScale(v, r.plane, r.step), kArrowColour);
    }
    else if (view == "jacobian")
    {
      const Slice<float> det = SampleJacobianSlice(v, r.plane, r.index);
      Overlay(picture, JacobianPicture(det, kJacobianOctaves), kColourOpacity, &fov);
      for (size_t n = 0; n < det.values.size(); n++)
      {
        if (det.values[n] <= 0 && fov.values[n])  // folding stays fully visible
        {
          picture.Set(static_cast<int>(n % det.width), static_cast<int>(n / det.width), kFoldedColour);
        }
      }
    }
    else  // cbct-structures
    {
      Outlines(picture, v.cbctStructures, v.cbct.geometry, r);
    }
    DrawOutline(picture, fov, kFieldOfViewColour);
    return picture;
  }
}
