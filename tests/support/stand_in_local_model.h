#pragma once
// A LocalModel whose answer is known in closed form, for testing the slow-time driver and the consistency
// comparison without FE: the media-mean NO ratio m relaxes towards the endothelial ratio N with a first-order
// time constant tau_c (exactly, over each slow step), and a test-supplied map turns m into the response
// (surrogate, means, unloaded radius).
#include <cmath>
#include <functional>
#include <string>
#include <utility>

#include "runtime/local/local_model.h"

namespace vasotone_test {

class StandInLocal : public vasotone::LocalModel {
 public:
  using ResponseOf = std::function<vasotone::LocalResponse(double media_no)>;
  StandInLocal(ResponseOf response, double tau_c) : response_(std::move(response)), tau_c_(tau_c) {}

  vasotone::LocalResponse steady(const vasotone::LocalQuery& q) override { return response_(q.no_ratio); }
  vasotone::ChemistryState steady_state(const vasotone::LocalQuery& q) override {
    vasotone::ChemistryState s;
    s.no_ratio = q.no_ratio;
    s.media.no_ratio = q.no_ratio;
    return s;
  }
  vasotone::LocalResponse advance(const vasotone::ChemistryState& start, const vasotone::LocalQuery& q, double dt,
                                  vasotone::ChemistryState* end) override {
    const double m = start.media.no_ratio + (1.0 - std::exp(-dt / tau_c_)) * (q.no_ratio - start.media.no_ratio);
    if (end) {
      *end = start;
      end->no_ratio = q.no_ratio;
      end->media.no_ratio = m;
    }
    return response_(m);
  }
  std::string describe() const override { return "stand-in"; }

 private:
  ResponseOf response_;
  double tau_c_;
};

}  // namespace vasotone_test
