#include "StoppingRule.h"

#include <algorithm>

namespace disc
{
  StoppingRule::StoppingRule(int window, double epsilon, double relative) :
    window_(window),
    epsilon_(epsilon),
    relative_(relative)
  {
  }

  bool StoppingRule::AddAndCheck(double l)
  {
    history_.push_back(l);
    const size_t k = history_.size() - 1;
    if (k < static_cast<size_t>(window_))
    {
      return false;
    }
    return StopRuleFires(history_[k - window_], l, epsilon_, relative_);
  }

  std::vector<double> StoppingRule::Recent() const
  {
    std::vector<double> recent(window_, NAN);
    const size_t n = std::min(history_.size(), static_cast<size_t>(window_));
    std::copy(history_.end() - n, history_.end(), recent.end() - n);
    return recent;
  }
}
