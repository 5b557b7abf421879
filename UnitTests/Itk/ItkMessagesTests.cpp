// ITK's exception texts name objects by heap address; the messages the product shows must not.
#include "ItkBridge.h"

#include <itkMattesMutualInformationImageToImageMetricv4.h>
#include <gtest/gtest.h>

#include <regex>

namespace disc
{
  TEST(ItkMessages, OneLineDropsHeapAddresses)
  {
    EXPECT_EQ("itk::ERROR: MattesMutualInformationImageToImageMetricv4: All samples map outside moving image buffer",
              OneLine("itk::ERROR: MattesMutualInformationImageToImageMetricv4(0x55d0c3a8e2f0): All samples map "
                      "outside moving image buffer\n"));

    // A real ITK failure: a metric initialised without images.
    using Metric = itk::MattesMutualInformationImageToImageMetricv4<ItkImage, ItkImage>;
    auto metric = Metric::New();
    std::string description;
    try
    {
      metric->Initialize();
    }
    catch (const itk::ExceptionObject& e)
    {
      description = e.GetDescription();
    }
    ASSERT_FALSE(description.empty());
    const std::string message = OneLine(description);
    EXPECT_FALSE(std::regex_search(message, std::regex("0x[0-9a-fA-F]{4,}"))) << message;
    EXPECT_EQ(std::string::npos, message.find('\n')) << message;
  }
}
