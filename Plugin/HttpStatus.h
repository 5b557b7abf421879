#pragma once
// The one mapping from an error's kind to the HTTP status the plugin answers with, used by
// every REST handler and by a synchronous registration that failed.
#include "Exception.h"

#include <cstdint>

namespace disc
{
  inline uint16_t HttpStatusOf(ErrorKind kind)
  {
    switch (kind)
    {
      case ErrorKind::BadInput:
      case ErrorKind::BadParameter:
      case ErrorKind::BadRequest:
        return 400;
      case ErrorKind::NotFound:
        return 404;
      default:
        return 500;  // Device, Cancelled, Server, Internal: not the client's to fix
    }
  }
}
