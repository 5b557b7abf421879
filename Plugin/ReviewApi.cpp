#include "ReviewApi.h"

#include "AutomationEvents.h"
#include "BackgroundTasks.h"
#include "CaseReading.h"
#include "DiscPlugin.h"
#include "RegReader.h"
#include "RestCallback.h"
#include "ReviewCache.h"
#include "ReviewDecision.h"
#include "ReviewViews.h"
#include "RtStructReader.h"
#include "RunContext.h"
#include "WebApp.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <optional>

namespace disc
{
  namespace
  {
    constexpr size_t kCachedRegistrations = 2;

    Json::Value FindRecord(const std::string& registration)
    {
      for (const Json::Value& record : GetPlugin().GetRegistry().List("", ""))
      {
        if (record["Registration"].asString() == registration)
        {
          return record;
        }
      }
      throw Exception(ErrorKind::NotFound, "Unknown registration: " + registration);
    }

    std::vector<std::string> SeriesFiles(const Json::Value& record, const char* key, const char* what)
    {
      Json::Value series;
      if (!RestGetJsonIfExists(series, "/series/" + record[key].asString()))
      {
        throw Exception(ErrorKind::NotFound, std::string("The ") + what + " series of this registration is no longer in Orthanc");
      }
      std::vector<std::string> files;
      for (const Json::Value& instance : series["Instances"])
      {
        files.push_back(RestGetBytes("/instances/" + instance.asString() + "/file"));
      }
      return files;
    }

    std::optional<std::string> InstanceFile(const Json::Value& record, const char* key, const char* what)
    {
      if (!record[key].isString())
      {
        return std::nullopt;
      }
      std::string bytes;
      if (!RestGetIfExists(bytes, "/instances/" + record[key].asString() + "/file"))
      {
        throw Exception(ErrorKind::NotFound, std::string("The ") + what + " of this registration is no longer in Orthanc");
      }
      return bytes;
    }

    using Clock = std::chrono::steady_clock;

    double SecondsSince(Clock::time_point start)
    {
      return std::chrono::duration<double>(Clock::now() - start).count();
    }

    ReviewVolumes LoadVolumes(const std::string& registration)
    {
      const Clock::time_point start = Clock::now();
      const Json::Value record = FindRecord(registration);
      const std::vector<std::string> ctFiles = SeriesFiles(record, "CT", "CT");
      const std::vector<std::string> cbctFiles = SeriesFiles(record, "CBCT", "CBCT");
      const std::vector<std::string> correctedFiles = SeriesFiles(record, "CorrectedCBCT", "corrected CBCT");
      const std::optional<std::string> sourceStructures = InstanceFile(record, "SourceRTSTRUCT", "CT's RTSTRUCT");
      const std::optional<std::string> regFile = InstanceFile(record, "Registration", "REG");
      const std::optional<std::string> propagatedFile = InstanceFile(record, "RTSTRUCT", "propagated RTSTRUCT");
      const double download = SecondsSince(start);

      Clock::time_point step = Clock::now();
      const DicomCase input = ReadDicomCase(ctFiles, cbctFiles, sourceStructures);
      const CtSeries corrected = ReadCtSeries(correctedFiles);
      const DeformableRegistrationContents reg = ReadDeformableRegistration(*regFile);
      std::optional<StructureSet> propagated;
      if (propagatedFile)
      {
        propagated = ReadRtStruct(*propagatedFile);
      }
      const double decode = SecondsSince(step);
      ReviewInputs inputs;
      inputs.ct = &input.ct.image;
      inputs.cbct = &input.cbct.image;
      inputs.correctedCbct = &corrected.image;
      inputs.registration = &reg;
      inputs.ctStructures = input.structureSet ? &input.structureSet->structures : nullptr;
      inputs.cbctStructures = propagated ? &propagated->structures : nullptr;
      const Json::Value& padding = record["Parameters"]["CbctPaddingValue"];
      inputs.cbctPaddingValue = padding.isNumeric() ? padding.asDouble() : NAN;
      step = Clock::now();
      ReviewVolumes volumes = BuildReviewVolumes(inputs);
      const double build = SecondsSince(step);
      char line[240];
      std::snprintf(line, sizeof(line),
                    "review volumes of registration %s: %.0f MB in %.2f s (download %.2f s, decoding %.2f s, "
                    "resampling and rasterizing %.2f s)",
                    registration.c_str(), volumes.Bytes() / 1e6, SecondsSince(start), download, decode, build);
      LogInfo(line);
      return volumes;
    }

    ReviewCache& Cache()
    {
      static ReviewCache cache(kCachedRegistrations, LoadVolumes);
      return cache;
    }

    // One thread, so that warm-ups after a burst of jobs run one at a time.
    struct WarmUp
    {
      std::mutex mutex;
      bool stopped = false;
      BackgroundTasks tasks;
    };

    WarmUp& WarmUps()
    {
      static WarmUp warmUp;
      return warmUp;
    }

    std::optional<Decision> ReadDecision(const std::string& registration)
    {
      std::string text;
      if (!RestGetIfExists(text, "/instances/" + registration + "/metadata/" + std::to_string(kDecisionMetadata)))
      {
        return std::nullopt;
      }
      return DecisionFromJson(ParseJson(text));
    }

    Json::Value DecisionOrNull(const std::string& registration)
    {
      const std::optional<Decision> d = ReadDecision(registration);
      return d ? DecisionToJson(*d) : Json::Value(Json::nullValue);
    }

    std::string Header(const RestRequest& request, const std::string& name)  // name in lower case
    {
      for (uint32_t i = 0; i < request.http->headersCount; i++)
      {
        if (name == request.http->headersKeys[i])
        {
          return request.http->headersValues[i];
        }
      }
      return "";
    }

    // The MainDicomTags of a resource ({} when it is gone).
    Json::Value Tags(const std::string& uri)
    {
      Json::Value resource;
      return RestGetJsonIfExists(resource, uri) ? resource["MainDicomTags"] : Json::Value(Json::objectValue);
    }

    Json::Value GridJson(const Geometry& grid)
    {
      Json::Value planes(Json::objectValue);
      for (Plane plane : {Plane::Axial, Plane::Coronal, Plane::Sagittal})
      {
        const SliceShape shape = ShapeOf(grid, plane);
        Json::Value& p = planes[ToString(plane)];
        p["Slices"] = SliceCount(grid, plane);
        p["Width"] = shape.width;
        p["Height"] = shape.height;
        p["PixelWidthMm"] = shape.pixelWidthMm;
        p["PixelHeightMm"] = shape.pixelHeightMm;
      }
      return planes;
    }

    // For each plane, the CT slice at the position of each CBCT slice (the page's CT follows the CBCT).
    Json::Value CtSlicesOfCbctSlices(const ReviewVolumes& v)
    {
      Json::Value planes(Json::objectValue);
      for (Plane plane : {Plane::Axial, Plane::Coronal, Plane::Sagittal})
      {
        Json::Value& slices = planes[ToString(plane)] = Json::Value(Json::arrayValue);
        for (int index = 0; index < SliceCount(v.cbct.geometry, plane); index++)
        {
          slices.append(SliceAtSamePosition(v.cbct.geometry, plane, index, v.ct.geometry));
        }
      }
      return planes;
    }

    Json::Value ArrowScales(const ReviewVolumes& v)
    {
      Json::Value scales(Json::objectValue);
      for (Plane plane : {Plane::Axial, Plane::Coronal, Plane::Sagittal})
      {
        scales[ToString(plane)] = ArrowScale(v, plane, ViewRequest().step);
      }
      return scales;
    }

    Json::Value StructuresJson(const std::vector<StructureMask>& structures)
    {
      Json::Value list(Json::arrayValue);
      for (const StructureMask& s : structures)
      {
        Json::Value item(Json::objectValue);
        item["Name"] = s.name;
        item["Colour"].append(s.colour[0]);
        item["Colour"].append(s.colour[1]);
        item["Colour"].append(s.colour[2]);
        item["VolumeCc"] = s.volumeCc;
        list.append(item);
      }
      return list;
    }

    double NumberArgument(const RestRequest& request, const char* key, double fallback);

    // Integers beyond +-1e6 are no slice, tile or step of any image.
    int IntArgument(const RestRequest& request, const char* key, int fallback)
    {
      return static_cast<int>(std::lround(std::clamp(NumberArgument(request, key, fallback), -1e6, 1e6)));
    }

    double NumberArgument(const RestRequest& request, const char* key, double fallback)
    {
      const std::string text = request.GetArgument(key);
      if (text.empty())
      {
        return fallback;
      }
      try
      {
        size_t used = 0;
        const double value = std::stod(text, &used);
        if (used == text.size() && std::isfinite(value))
        {
          return value;
        }
      }
      catch (const std::exception&)
      {
      }
      throw Exception(ErrorKind::BadRequest, std::string("?") + key + "= must be a number, not \"" + text + "\"");
    }

    void ListReviews(const RestRequest& request)
    {
      Json::Value list(Json::arrayValue);
      for (const Json::Value& record : GetPlugin().GetRegistry().List("", ""))
      {
        const Json::Value patient = Tags("/patients/" + record["Patient"].asString());
        const Json::Value cbct = Tags("/series/" + record["CBCT"].asString());
        const Json::Value ct = Tags("/series/" + record["CT"].asString());
        Json::Value item(Json::objectValue);
        for (const char* key : {"Registration", "CT", "CBCT", "CorrectedCBCT", "RTSTRUCT", "PatientID", "Time",
                                "Seconds", "Device", "Node", "Automatic", "State"})
        {
          item[key] = record[key];
        }
        item["PatientName"] = patient["PatientName"];
        item["CBCTDate"] = cbct["SeriesDate"];
        item["CBCTTime"] = cbct["SeriesTime"];
        item["CBCTDescription"] = cbct["SeriesDescription"];
        item["CTDescription"] = ct["SeriesDescription"];
        item["Decision"] = DecisionOrNull(record["Registration"].asString());
        list.append(item);
      }
      AnswerJson(request.output, list);
    }

    void GetReview(const RestRequest& request)
    {
      const std::string id = request.Group(0);
      Json::Value answer(Json::objectValue);
      answer["Record"] = FindRecord(id);
      answer["Decision"] = DecisionOrNull(id);
      const std::shared_ptr<const ReviewVolumes> v = Cache().Get(id);
      answer["CTGrid"] = GridJson(v->ct.geometry);
      answer["CBCTGrid"] = GridJson(v->cbct.geometry);
      answer["CTSliceOfCBCTSlice"] = CtSlicesOfCbctSlices(*v);
      answer["CTStructures"] = StructuresJson(v->ctStructures);
      answer["CBCTStructures"] = StructuresJson(v->cbctStructures);
      answer["MaxDisplacementMm"] = v->maxDisplacementMm;
      answer["ArrowScale"] = ArrowScales(*v);
      answer["MinJacobian"] = std::isfinite(v->minJacobian) ? Json::Value(v->minJacobian) : Json::Value();
      answer["ShareFolded"] = std::isfinite(v->shareFolded) ? Json::Value(v->shareFolded) : Json::Value();
      for (const std::string& name : ViewNames())
      {
        answer["Views"].append(name);
      }
      for (Stage stage : AllStages())  // the record's "Stages" object comes back sorted by name
      {
        answer["StageOrder"].append(ToString(stage));
      }
      AnswerJson(request.output, answer);
    }

    void GetSlice(const RestRequest& request)
    {
      const auto start = std::chrono::steady_clock::now();
      const std::shared_ptr<const ReviewVolumes> volumes = Cache().Get(request.Group(0));
      ViewRequest view;
      view.view = request.GetArgument("view").empty() ? view.view : request.GetArgument("view");
      view.plane = request.GetArgument("plane").empty() ? Plane::Axial : ParsePlane(request.GetArgument("plane"));
      view.index = IntArgument(request, "index", 0);
      view.window.width = NumberArgument(request, "window", view.window.width);
      view.window.centre = NumberArgument(request, "level", view.window.centre);
      view.tile = IntArgument(request, "tile", view.tile);
      view.blend = NumberArgument(request, "blend", view.blend);
      view.range = NumberArgument(request, "range", view.range);
      view.step = IntArgument(request, "step", view.step);
      const RgbPicture picture = RenderView(*volumes, view);
      OrthancPluginContext* context = GetOrthancContext();
      MemoryBuffer png;
      if (OrthancPluginCompressPngImage(context, *png, OrthancPluginPixelFormat_RGB24, picture.width, picture.height,
                                        picture.width * 3, picture.pixels.data()) != OrthancPluginErrorCode_Success)
      {
        throw Exception(ErrorKind::Server, "Orthanc could not encode the slice as PNG");
      }
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
      // The server's time for the slice, rendering and encoding (browsers show it with the request).
      OrthancPluginSetHttpHeader(context, request.output, "Server-Timing", ("render;dur=" + std::to_string(ms)).c_str());
      OrthancPluginSetHttpHeader(context, request.output, "X-Content-Type-Options", "nosniff");
      OrthancPluginSetHttpHeader(context, request.output, "Cache-Control", "private, max-age=600");
      OrthancPluginAnswerBuffer(context, request.output, static_cast<const char*>((*png)->data), (*png)->size,
                                "image/png");
    }

    void PostDecision(const RestRequest& request)
    {
      const std::string id = request.Group(0);
      FindRecord(id);  // 404 for anything that is not one of our registrations
      Decision decision = ParseDecisionRequest(request.Body());
      decision.user = UserFromAuthorization(Header(request, "authorization"));
      decision.time = UtcTimestamp();
      const std::string text = WriteJson(DecisionToJson(decision), false);
      const std::string uri = "/instances/" + id + "/metadata/" + std::to_string(kDecisionMetadata);
      MemoryBuffer answer;
      if (OrthancPluginRestApiPut(GetOrthancContext(), *answer, uri.c_str(), text.data(), text.size()) !=
          OrthancPluginErrorCode_Success)
      {
        throw Exception(ErrorKind::Server, "PUT " + uri + " failed");
      }
      LogWarning("registration " + id + " " + decision.decision + (decision.user.empty() ? "" : " by " + decision.user));
      AnswerJson(request.output, DecisionToJson(decision));
    }
  }

  void WarmUpReview(const std::string& registration)
  {
    WarmUp& warmUp = WarmUps();
    std::lock_guard<std::mutex> lock(warmUp.mutex);
    if (warmUp.stopped)
    {
      return;
    }
    warmUp.tasks.Start();
    warmUp.tasks.Post([registration] {
      try
      {
        Cache().Get(registration);
      }
      catch (const std::exception& e)
      {
        LogWarning("the review of registration " + registration + " could not be prepared: " + e.what());
      }
    });
  }

  void StopReviewWarmUp()
  {
    WarmUp& warmUp = WarmUps();
    {
      std::lock_guard<std::mutex> lock(warmUp.mutex);
      warmUp.stopped = true;
    }
    warmUp.tasks.Stop();
  }

  void RegisterReviewRoutes(OrthancPluginContext* context)
  {
    OrthancPluginRegisterRestCallbackNoLock(context, "/disc/review",
                                            RestCallback<ListReviews, OrthancPluginHttpMethod_Get>);
    OrthancPluginRegisterRestCallbackNoLock(context, "/disc/review/([^/]+)",
                                            RestCallback<GetReview, OrthancPluginHttpMethod_Get>);
    OrthancPluginRegisterRestCallbackNoLock(context, "/disc/review/([^/]+)/slice",
                                            RestCallback<GetSlice, OrthancPluginHttpMethod_Get>);
    OrthancPluginRegisterRestCallbackNoLock(context, "/disc/review/([^/]+)/decision",
                                            RestCallback<PostDecision, OrthancPluginHttpMethod_Post>);
    OrthancPluginRegisterRestCallbackNoLock(context, "/disc/app/app.js",
                                            RestCallback<GetWebAppScript, OrthancPluginHttpMethod_Get>);
    OrthancPluginRegisterRestCallbackNoLock(context, "/disc/app/app.css",
                                            RestCallback<GetWebAppStyle, OrthancPluginHttpMethod_Get>);
  }
}
