#pragma once
// The review station's page (GET /disc/app, its script /disc/app/app.js and style
// /disc/app/app.css) and the Orthanc Explorer button that opens it from a series, all embedded
// from Resources/WebApp at build time. Every answer carries the security headers: a
// Content-Security-Policy that allows only this origin's scripts, styles and images (no inline
// script, so that a DICOM value that slipped through as markup could not run), no framing
// and no content sniffing.
#include "RestCallback.h"

namespace disc
{
  void GetWebApp(const RestRequest& request);
  void GetWebAppScript(const RestRequest& request);
  void GetWebAppStyle(const RestRequest& request);
  const char* GetExplorerExtension();
}
