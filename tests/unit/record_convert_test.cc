// The conversions between the wire types and the stored records (services/common/record_convert):
// a RewardReply answered again from the store, after a restart of either service, must be the
// reply first sent, provenance of each rating included (a resumed run's queries CSV lost the
// expert and client columns of every query before the restart).
#include "services/common/record_convert.h"

#include <gtest/gtest.h>

namespace arl {
namespace {

TEST(RecordConvertTest, ARewardReplyKeepsEveryFieldThroughItsRecord) {
  dds::RewardReply in;
  in.experiment_id("e1");
  in.iteration(3);
  in.mean({1.5, -2.0});
  in.stddev({0.5, 0.25});
  in.queries(4);
  in.ratings(2);
  in.query_episode_ids({7, 9});
  in.query_ratings({600.0, 450.0});
  in.query_sigma_ratios({2.5, 1.25});
  in.query_expert_ids({"carol", "programmed"});
  in.query_client_kinds({"tty", "programmed"});
  in.query_expert_seconds({12.5, 0.0});
  in.query_prediction_visible({true, false});
  in.signal_std(100.0);
  in.length_scales({0.3});
  in.noise_std(5.0);
  in.stops_rated_argmax(1);
  in.stops_threshold(2);
  in.stops_budget(3);
  in.stops_exhausted(4);
  in.loop_asked(2);
  in.loop_stop("threshold");
  in.loop_utility(0.125);
  in.loop_sigma_ratio(0.75);
  in.outcome_scale(2.0);
  dds::RewardReply out = fromRecord(toRecord(in), "e1");
  out.request_id(in.request_id());  // a correlation id: not stored
  EXPECT_EQ(out.query_expert_ids(), in.query_expert_ids());
  EXPECT_EQ(out.query_client_kinds(), in.query_client_kinds());
  EXPECT_EQ(out.query_expert_seconds(), in.query_expert_seconds());
  EXPECT_EQ(out.query_prediction_visible(), in.query_prediction_visible());
  EXPECT_TRUE(out == in) << "a field of RewardReply is lost in its record";
}

}  // namespace
}  // namespace arl
