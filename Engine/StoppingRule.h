#pragma once
// The method's stopping rule: stop a level once l(k - window) - l(k) <= epsilon, i.e. once the
// relative update size has stopped decreasing over the last `window` iterations; and, beyond
// the paper, once l fell by less than `relative` x l(k - window): while each update adds a
// similar amount, l = update / field falls as the field grows, so its relative fall is the
// field's relative growth over the window, which a biased force keeps up long after the
// images are matched (TestBed/results/2026-12-18-stopping). The formulas are shared with the
// CUDA back end, which evaluates the rule on the device.
#include "HostDevice.h"

#include <cmath>
#include <vector>

namespace disc
{
  // l = sum |dr(k)| / sum |r(k-1)|; 0 when nothing moves (a level with no force has
  // converged, whatever the field); NaN for an update of a zero field (undefined).
  DISC_HD inline double RelativeUpdate(double sumUpdate, double sumField)
  {
    return sumField > 0 ? sumUpdate / sumField : (sumUpdate == 0 ? 0.0 : NAN);
  }

  // x - x is 0 for finite x and NaN for NaN and infinities, on host and device alike.
  DISC_HD inline bool IsFinite(double x)
  {
    return x - x == 0;
  }

  // The rule for the l of `window` iterations ago and the latest one (NaN: no decision);
  // relative = 0 is the published rule.
  DISC_HD inline bool StopRuleFires(double earlier, double latest, double epsilon, double relative)
  {
    const double bound = relative * earlier > epsilon ? relative * earlier : epsilon;
    return IsFinite(earlier) && IsFinite(latest) && earlier - latest <= bound;
  }

  class StoppingRule
  {
  public:
    StoppingRule(int window, double epsilon, double relative);

    // Appends the next l (NaN while undefined, e.g. while the field is still zero) and tells
    // whether the level has converged.
    bool AddAndCheck(double l);

    // The last `window` values of l, oldest first, NaN where the level has fewer: with them a
    // back end can evaluate the rule for the iterations it runs next.
    std::vector<double> Recent() const;

  private:
    int window_;
    double epsilon_;
    double relative_;
    std::vector<double> history_;
  };
}
