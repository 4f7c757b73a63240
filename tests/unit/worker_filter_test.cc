// Guards the content filter that routes each RolloutRequest to the one worker it is assigned to
// (services/common/dds/worker_filter.h), on requests serialized by the generated type support
// as they are on the wire: the worker id read from the payload (after experiment_id and
// episode_id, in arl.idl's order), a malformed payload matching no one, the factory refusing
// another type, expression or parameter count, accepting the id quoted or not, and a filter
// given new parameters (a null expression) filtering for the new id.
#include "services/common/dds/worker_filter.h"

#include <cstring>
#include <initializer_list>
#include <memory>
#include <string>

#include <gtest/gtest.h>
#include <fastdds/dds/core/StackAllocatedSequence.hpp>
#include <fastdds/dds/topic/IContentFilter.hpp>

#include "arl.h"
#include "arlPubSubTypes.h"

namespace arl::dds {
namespace {

namespace fd = eprosima::fastdds::dds;
using Payload = eprosima::fastrtps::rtps::SerializedPayload_t;
using Params = fd::StackAllocatedSequence<const char*, 4>;

// A request for `worker` serialized as the writer does, with long members around worker_id so
// that a reader that skips or misreads one lands elsewhere.
std::unique_ptr<Payload> serialized(const std::string& worker, std::uint64_t episode = 77) {
  RolloutRequest r;
  r.experiment_id("experiment-with-a-long-name");
  r.episode_id(episode);
  r.worker_id(worker);
  r.task_config("five_link {}");
  r.seed(123456789);
  r.omega(std::vector<double>(100, 0.25));
  RolloutRequestPubSubType type;
  auto p = std::make_unique<Payload>(type.getSerializedSizeProvider(&r)());
  EXPECT_TRUE(type.serialize(&r, p.get()));
  return p;
}

// Whether a filter made for `param` by the factory passes a request for `worker`.
class FilterTest : public ::testing::Test {
 protected:
  void TearDown() override {
    if (filter_) factory_.delete_content_filter(kWorkerFilterClass, filter_);
  }
  WorkerFilterFactory::ReturnCode_t make(const char* type, const char* expression,
                                         std::initializer_list<const char*> parameters) {
    Params p;  // as Fast DDS passes them (not copyable)
    p.length(static_cast<Params::size_type>(parameters.size()));
    Params::size_type i = 0;
    for (const char* v : parameters) p[i++] = v;
    return factory_.create_content_filter(kWorkerFilterClass, type, &type_, expression, p, filter_);
  }
  bool passes(const std::string& worker) {
    const auto p = serialized(worker);
    return filter_->evaluate(*p, fd::IContentFilter::FilterSampleInfo{},
                             eprosima::fastrtps::rtps::GUID_t::unknown());
  }
  WorkerFilterFactory factory_;
  RolloutRequestPubSubType type_;
  fd::IContentFilter* filter_ = nullptr;
};

TEST(WorkerIdTest, ReadsTheWorkerIdAfterTheKeyMembers) {
  EXPECT_EQ(rolloutRequestWorkerId(*serialized("sim-worker-3")), "sim-worker-3");
  EXPECT_EQ(rolloutRequestWorkerId(*serialized("w", 0)), "w");
  EXPECT_EQ(rolloutRequestWorkerId(*serialized("")), "");
  EXPECT_EQ(rolloutRequestWorkerId(*serialized(std::string(200, 'x'), ~0ull)),
            std::string(200, 'x'));
}

TEST(WorkerIdTest, AMalformedPayloadNamesNoWorker) {
  EXPECT_EQ(rolloutRequestWorkerId(Payload()), "");
  auto p = serialized("sim-worker-3");
  p->length = 10;  // cut inside experiment_id
  EXPECT_EQ(rolloutRequestWorkerId(*p), "");
}

TEST_F(FilterTest, PassesOnlyTheAssignedWorkersRequests) {
  ASSERT_EQ(make("arl::dds::RolloutRequest", kWorkerFilterExpression, {"'w1'"}),
            WorkerFilterFactory::ReturnCode_t::RETCODE_OK);
  ASSERT_NE(filter_, nullptr);
  EXPECT_TRUE(passes("w1"));
  EXPECT_FALSE(passes("w2"));
  EXPECT_FALSE(passes("w1 "));
  EXPECT_FALSE(passes("'w1'"));
  EXPECT_FALSE(passes(""));
}

TEST_F(FilterTest, TheIdMayComeUnquoted) {
  ASSERT_EQ(make("arl::dds::RolloutRequest", kWorkerFilterExpression, {"w1"}),
            WorkerFilterFactory::ReturnCode_t::RETCODE_OK);
  EXPECT_TRUE(passes("w1"));
  EXPECT_FALSE(passes("w2"));
}

TEST_F(FilterTest, NewParametersFilterForTheNewId) {
  ASSERT_EQ(make("arl::dds::RolloutRequest", kWorkerFilterExpression, {"'w1'"}),
            WorkerFilterFactory::ReturnCode_t::RETCODE_OK);
  fd::IContentFilter* const first = filter_;
  ASSERT_EQ(make("arl::dds::RolloutRequest", nullptr, {"'w2'"}),
            WorkerFilterFactory::ReturnCode_t::RETCODE_OK);
  EXPECT_EQ(filter_, first) << "new parameters make no new filter";
  EXPECT_TRUE(passes("w2"));
  EXPECT_FALSE(passes("w1"));
}

TEST_F(FilterTest, RefusesAnotherTypeExpressionOrParameterCount) {
  const auto bad = WorkerFilterFactory::ReturnCode_t::RETCODE_BAD_PARAMETER;
  EXPECT_EQ(make("arl::dds::RolloutResult", kWorkerFilterExpression, {"'w1'"}), bad);
  EXPECT_EQ(make("arl::dds::RolloutRequest", "worker_id <> %0", {"'w1'"}), bad);
  EXPECT_EQ(make("arl::dds::RolloutRequest", kWorkerFilterExpression, {}), bad);
  EXPECT_EQ(make("arl::dds::RolloutRequest", kWorkerFilterExpression, {"'w1'", "'w2'"}), bad);
  EXPECT_EQ(filter_, nullptr) << "a refused filter was made all the same";
}

}  // namespace
}  // namespace arl::dds
