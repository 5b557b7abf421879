#include "FieldMetrics.h"

#include "Exception.h"
#include "JacobianDeterminant.h"

#include <algorithm>
#include <vector>

namespace disc
{
  namespace
  {
    void RequireSameGrid(const Geometry& a, const Geometry& b, const char* what)
    {
      if (!a.SameGridAs(b))
      {
        throw Exception(ErrorKind::BadInput, std::string(what) + ": the inputs are not on the same grid");
      }
    }

    ErrorStats FromValues(std::vector<double>& values)
    {
      ErrorStats s;
      s.count = values.size();
      if (values.empty())
      {
        return s;
      }
      double sum = 0;
      for (double v : values)
      {
        sum += v;
      }
      s.mean = sum / values.size();
      size_t rank = static_cast<size_t>(std::ceil(0.95 * values.size())) - 1;
      std::nth_element(values.begin(), values.begin() + rank, values.end());
      s.p95 = values[rank];
      s.max = *std::max_element(values.begin(), values.end());
      return s;
    }
  }

  Image FieldErrorMap(const DisplacementField& estimate, const DisplacementField& truth, const Mask& region)
  {
    RequireSameGrid(estimate.geometry, truth.geometry, "field error");
    RequireSameGrid(estimate.geometry, region.geometry, "field error");
    Image map(region.geometry, 0.0f);
    for (size_t v = 0; v < map.voxels.size(); v++)
    {
      if (region.voxels[v])
      {
        Vec3 e = estimate.LpsAt(v), t = truth.LpsAt(v);
        map.voxels[v] = static_cast<float>(std::sqrt((e[0] - t[0]) * (e[0] - t[0]) + (e[1] - t[1]) * (e[1] - t[1]) +
                                                     (e[2] - t[2]) * (e[2] - t[2])));
      }
    }
    return map;
  }

  ErrorStats Summarise(const Image& values, const Mask& region)
  {
    RequireSameGrid(values.geometry, region.geometry, "statistics");
    std::vector<double> selected;
    for (size_t v = 0; v < values.voxels.size(); v++)
    {
      if (region.voxels[v])
      {
        selected.push_back(values.voxels[v]);
      }
    }
    return FromValues(selected);
  }

  ErrorStats FieldError(const DisplacementField& estimate, const DisplacementField& truth, const Mask& region)
  {
    return Summarise(FieldErrorMap(estimate, truth, region), region);
  }

  JacobianStats JacobianDeterminant(const DisplacementField& field, const Mask& region)
  {
    RequireSameGrid(field.geometry, region.geometry, "Jacobian");
    const Image det = JacobianDeterminantMap(field);
    JacobianStats s;
    s.min = INFINITY;
    s.max = -INFINITY;
    size_t folded = 0;
    for (size_t index = 0; index < det.voxels.size(); index++)
    {
      if (!region.voxels[index])
      {
        continue;
      }
      const double d = det.voxels[index];
      s.min = std::min(s.min, d);
      s.max = std::max(s.max, d);
      folded += d <= 0;
      s.count++;
    }
    if (s.count == 0)
    {
      s.min = s.max = NAN;
      return s;
    }
    s.shareNonPositive = static_cast<double>(folded) / s.count;
    return s;
  }
}
