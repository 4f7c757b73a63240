// Tests the message types: CDR round trips of every DDS type (arl.idl), protobuf of every arl.proto
// message.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <memory>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <fastdds/rtps/common/SerializedPayload.h>
#include <google/protobuf/descriptor.h>
#include <google/protobuf/message.h>
#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>

#include "arl.h"
#include "arl.pb.h"
#include "arlPubSubTypes.h"

namespace arl {
namespace {

// The DDS types this file round-trips; checked against the structs declared in idl/arl.idl.
const std::set<std::string> kTestedDdsTypes = {
    "DisplayTrajectory", "WorkerStatus",         "RolloutRequest", "RolloutResult",
    "RewardRequest",     "RewardReply",          "RewardQuery",    "ExpertRating",
    "RatingAck",         "ExperimentStatus",     "ModelStatus",    "EmergencyStop",
    "QueryClaim",        "DemonstrationRequest", "Demonstration",  "ExperimentHolder"};

// Serialises `in` with its PubSubType into a payload of the size the type asks for, then
// deserialises it into a fresh sample.
template <typename PubSub, typename T>
T cdrRoundTrip(const T& in) {
  PubSub type;
  const std::string name = type.getName();
  EXPECT_EQ(name.rfind("arl::dds::", 0), 0u) << name;
  EXPECT_TRUE(kTestedDdsTypes.count(name.substr(10))) << name;
  T copy = in;
  const std::uint32_t size = type.getSerializedSizeProvider(&copy)();
  eprosima::fastrtps::rtps::SerializedPayload_t payload(size);
  EXPECT_TRUE(type.serialize(&copy, &payload));
  EXPECT_GT(payload.length, 4u);  // more than the encapsulation header
  EXPECT_LE(payload.length, size);
  T out;
  EXPECT_TRUE(type.deserialize(&payload, &out));
  EXPECT_TRUE(out == in);
  return out;
}

const double kNaN = std::numeric_limits<double>::quiet_NaN();

dds::DisplayTrajectory trajectory() {
  dds::DisplayTrajectory t;
  t.duration(1.25);
  t.frame_count(3);
  t.joint_count(2);
  t.joint_angles({0.1, -0.2, 0.3, -0.4, 0.5, -0.6});
  t.end_effector({1.0, 2.0, 3.0, 4.0, 5.0, 6.0});
  return t;
}

void expectTrajectory(const dds::DisplayTrajectory& a, const dds::DisplayTrajectory& b) {
  EXPECT_EQ(a.duration(), b.duration());
  EXPECT_EQ(a.frame_count(), b.frame_count());
  EXPECT_EQ(a.joint_count(), b.joint_count());
  EXPECT_EQ(a.joint_angles(), b.joint_angles());
  EXPECT_EQ(a.end_effector(), b.end_effector());
}

TEST(DdsMessagesTest, DisplayTrajectory) {
  const dds::DisplayTrajectory in = trajectory();
  const dds::DisplayTrajectory out = cdrRoundTrip<dds::DisplayTrajectoryPubSubType>(in);
  expectTrajectory(out, in);
  EXPECT_EQ(out.joint_angles().size(), 6u);
}

TEST(DdsMessagesTest, WorkerStatus) {
  dds::WorkerStatus in;
  in.worker_id("sim-worker-7@host");
  in.experiment_id("exp-42");
  in.kind(dds::WORKER_HARDWARE);
  in.tasks({"five_link", "via_point", ""});
  in.capacity(4);
  in.outstanding(3);
  const dds::WorkerStatus out = cdrRoundTrip<dds::WorkerStatusPubSubType>(in);
  EXPECT_EQ(out.worker_id(), "sim-worker-7@host");
  EXPECT_EQ(out.experiment_id(), "exp-42");
  EXPECT_EQ(out.kind(), dds::WORKER_HARDWARE);
  EXPECT_EQ(out.tasks(), (std::vector<std::string>{"five_link", "via_point", ""}));
  EXPECT_EQ(out.capacity(), 4u);
  EXPECT_EQ(out.outstanding(), 3u);
}

TEST(DdsMessagesTest, RolloutRequest) {
  dds::RolloutRequest in;
  in.experiment_id("exp-42");
  in.episode_id(0xfedcba9876543210ULL);
  in.worker_id("w1");
  in.task_config("five_link {}");
  in.iteration(17);
  in.seed(0x0123456789abcdefULL);
  std::vector<double> omega(100);
  for (std::size_t i = 0; i < omega.size(); ++i) omega[i] = 0.01 * static_cast<double>(i) - 0.3;
  in.omega(omega);
  in.context_features({-1.5, 2.5});
  in.demonstration(true);
  const dds::RolloutRequest out = cdrRoundTrip<dds::RolloutRequestPubSubType>(in);
  EXPECT_EQ(out.experiment_id(), "exp-42");
  EXPECT_EQ(out.episode_id(), 0xfedcba9876543210ULL);
  EXPECT_EQ(out.worker_id(), "w1");
  EXPECT_EQ(out.task_config(), "five_link {}");
  EXPECT_EQ(out.iteration(), 17u);
  EXPECT_EQ(out.seed(), 0x0123456789abcdefULL);
  EXPECT_EQ(out.omega(), omega);
  EXPECT_EQ(out.context_features(), (std::vector<double>{-1.5, 2.5}));
  EXPECT_TRUE(out.demonstration());
}

TEST(DdsMessagesTest, RolloutResult) {
  dds::RolloutResult in;
  in.experiment_id("exp-42");
  in.episode_id(99);
  in.worker_id("w2");
  in.iteration(3);
  in.outcome({0.5, -0.25, 1e-300, 1e300, -0.0});
  in.trajectory(trajectory());
  in.simulation_seconds(0.0123);
  in.error("diverged: non-finite joint angles");
  in.demonstration(true);
  const dds::RolloutResult out = cdrRoundTrip<dds::RolloutResultPubSubType>(in);
  EXPECT_TRUE(out.demonstration());
  EXPECT_EQ(out.experiment_id(), "exp-42");
  EXPECT_EQ(out.episode_id(), 99u);
  EXPECT_EQ(out.worker_id(), "w2");
  EXPECT_EQ(out.iteration(), 3u);
  EXPECT_EQ(out.outcome(), in.outcome());
  EXPECT_TRUE(std::signbit(out.outcome()[4]));
  expectTrajectory(out.trajectory(), in.trajectory());
  EXPECT_EQ(out.simulation_seconds(), 0.0123);
  EXPECT_EQ(out.error(), "diverged: non-finite joint angles");
}

TEST(DdsMessagesTest, RewardRequest) {
  dds::RewardRequest in;
  in.experiment_id("exp-42");
  in.iteration(8);
  in.request_id(123456789012345ULL);
  in.outcome_dim(2);
  in.episode_ids({160, 161, 162});
  in.outcomes({1.0, 2.0, 3.0, 4.0, 5.0, 6.0});
  const dds::RewardRequest out = cdrRoundTrip<dds::RewardRequestPubSubType>(in);
  EXPECT_EQ(out.experiment_id(), "exp-42");
  EXPECT_EQ(out.iteration(), 8u);
  EXPECT_EQ(out.request_id(), 123456789012345ULL);
  EXPECT_EQ(out.outcome_dim(), 2u);
  EXPECT_EQ(out.episode_ids(), (std::vector<std::uint64_t>{160, 161, 162}));
  EXPECT_EQ(out.outcomes(), (std::vector<double>{1.0, 2.0, 3.0, 4.0, 5.0, 6.0}));
}

TEST(DdsMessagesTest, RewardReply) {
  dds::RewardReply in;
  in.experiment_id("exp-42");
  in.iteration(8);
  in.request_id(77);
  in.mean({812.5, 640.25, -3.0});
  in.stddev({1.5, 0.0, 20.0});
  in.queries(2);
  in.ratings(11);
  in.error("");
  const dds::RewardReply out = cdrRoundTrip<dds::RewardReplyPubSubType>(in);
  EXPECT_EQ(out.experiment_id(), "exp-42");
  EXPECT_EQ(out.iteration(), 8u);
  EXPECT_EQ(out.request_id(), 77u);
  EXPECT_EQ(out.mean(), (std::vector<double>{812.5, 640.25, -3.0}));
  EXPECT_EQ(out.stddev(), (std::vector<double>{1.5, 0.0, 20.0}));
  EXPECT_EQ(out.queries(), 2u);
  EXPECT_EQ(out.ratings(), 11u);
  EXPECT_EQ(out.error(), "");
}

TEST(DdsMessagesTest, RewardQuery) {
  dds::RewardQuery in;
  in.experiment_id("exp-42");
  in.query_id(5);
  in.episode_id(161);
  in.iteration(8);
  in.task_config("via_point {}");
  in.outcome({0.02});
  in.trajectory(trajectory());
  in.omega({0.1, 0.2, 0.3});
  in.seed(987654321);
  in.scale_min(-1000.0);
  in.scale_max(1000.0);
  in.closed(true);
  const dds::RewardQuery out = cdrRoundTrip<dds::RewardQueryPubSubType>(in);
  EXPECT_EQ(out.experiment_id(), "exp-42");
  EXPECT_EQ(out.query_id(), 5u);
  EXPECT_EQ(out.episode_id(), 161u);
  EXPECT_EQ(out.iteration(), 8u);
  EXPECT_EQ(out.task_config(), "via_point {}");
  EXPECT_EQ(out.outcome(), (std::vector<double>{0.02}));
  expectTrajectory(out.trajectory(), in.trajectory());
  EXPECT_EQ(out.omega(), (std::vector<double>{0.1, 0.2, 0.3}));
  EXPECT_EQ(out.seed(), 987654321u);
  EXPECT_EQ(out.scale_min(), -1000.0);
  EXPECT_EQ(out.scale_max(), 1000.0);
  EXPECT_TRUE(out.closed());
}

TEST(DdsMessagesTest, ExpertRating) {
  dds::ExpertRating in;
  in.experiment_id("exp-42");
  in.query_id(5);
  in.expert_id("alice");
  in.rating(-987.125);
  const dds::ExpertRating out = cdrRoundTrip<dds::ExpertRatingPubSubType>(in);
  EXPECT_EQ(out.experiment_id(), "exp-42");
  EXPECT_EQ(out.query_id(), 5u);
  EXPECT_EQ(out.expert_id(), "alice");
  EXPECT_EQ(out.rating(), -987.125);
}

TEST(DdsMessagesTest, ExpertRatingCarriesNaN) {
  // A NaN rating must arrive as NaN so that the reward service can reject it (RATING_NOT_FINITE).
  dds::ExpertRating in;
  in.rating(kNaN);
  dds::ExpertRatingPubSubType type;
  const std::uint32_t size = type.getSerializedSizeProvider(&in)();
  eprosima::fastrtps::rtps::SerializedPayload_t payload(size);
  ASSERT_TRUE(type.serialize(&in, &payload));
  dds::ExpertRating out;
  ASSERT_TRUE(type.deserialize(&payload, &out));
  EXPECT_TRUE(std::isnan(out.rating()));
}

TEST(DdsMessagesTest, RatingAck) {
  dds::RatingAck in;
  in.experiment_id("exp-42");
  in.query_id(5);
  in.expert_id("bob");
  in.verdict(dds::RATING_OUT_OF_RANGE);
  in.reason("rating 2000 outside [-1000, 1000]");
  const dds::RatingAck out = cdrRoundTrip<dds::RatingAckPubSubType>(in);
  EXPECT_EQ(out.experiment_id(), "exp-42");
  EXPECT_EQ(out.query_id(), 5u);
  EXPECT_EQ(out.expert_id(), "bob");
  EXPECT_EQ(out.verdict(), dds::RATING_OUT_OF_RANGE);
  EXPECT_EQ(out.reason(), "rating 2000 outside [-1000, 1000]");
}

TEST(DdsMessagesTest, ExperimentStatus) {
  dds::ExperimentStatus in;
  in.experiment_id("exp-42");
  in.task("five_link");
  in.iteration(12);
  in.rollouts(240);
  in.total_rollouts(800);
  in.queries(9);
  in.mean_predicted_reward(955.5);
  in.workers({"w1", "w2", "w3"});
  in.finished(true);
  const dds::ExperimentStatus out = cdrRoundTrip<dds::ExperimentStatusPubSubType>(in);
  EXPECT_EQ(out.experiment_id(), "exp-42");
  EXPECT_EQ(out.task(), "five_link");
  EXPECT_EQ(out.iteration(), 12u);
  EXPECT_EQ(out.rollouts(), 240u);
  EXPECT_EQ(out.total_rollouts(), 800u);
  EXPECT_EQ(out.queries(), 9u);
  EXPECT_EQ(out.mean_predicted_reward(), 955.5);
  EXPECT_EQ(out.workers(), (std::vector<std::string>{"w1", "w2", "w3"}));
  EXPECT_TRUE(out.finished());
}

TEST(DdsMessagesTest, ModelStatus) {
  dds::ModelStatus in;
  in.experiment_id("exp-42");
  in.ratings(11);
  in.candidates(240);
  in.pending_queries(1);
  in.signal_std(123.5);
  in.length_scales({0.5, 1.5, 2.5, 3.5, 4.5});
  in.noise_std(20.0);
  in.log_marginal_likelihood(-57.25);
  in.queries(12);
  const dds::ModelStatus out = cdrRoundTrip<dds::ModelStatusPubSubType>(in);
  EXPECT_EQ(out.experiment_id(), "exp-42");
  EXPECT_EQ(out.ratings(), 11u);
  EXPECT_EQ(out.candidates(), 240u);
  EXPECT_EQ(out.pending_queries(), 1u);
  EXPECT_EQ(out.signal_std(), 123.5);
  EXPECT_EQ(out.length_scales(), (std::vector<double>{0.5, 1.5, 2.5, 3.5, 4.5}));
  EXPECT_EQ(out.noise_std(), 20.0);
  EXPECT_EQ(out.log_marginal_likelihood(), -57.25);
  EXPECT_EQ(out.queries(), 12u);
}

TEST(DdsMessagesTest, EmergencyStop) {
  dds::EmergencyStop in;
  in.experiment_id("exp-42");
  in.source("arl estop");
  in.reason("hand in the cell");
  const dds::EmergencyStop out = cdrRoundTrip<dds::EmergencyStopPubSubType>(in);
  EXPECT_EQ(out.experiment_id(), "exp-42");
  EXPECT_EQ(out.source(), "arl estop");
  EXPECT_EQ(out.reason(), "hand in the cell");
}

TEST(DdsMessagesTest, QueryClaim) {
  dds::QueryClaim in;
  in.experiment_id("exp-42");
  in.query_id(7);
  in.expert_id("carol");
  in.lease_seconds(30.5);
  in.released(true);
  const dds::QueryClaim out = cdrRoundTrip<dds::QueryClaimPubSubType>(in);
  EXPECT_EQ(out.experiment_id(), "exp-42");
  EXPECT_EQ(out.query_id(), 7u);
  EXPECT_EQ(out.expert_id(), "carol");
  EXPECT_EQ(out.lease_seconds(), 30.5);
  EXPECT_TRUE(out.released());
}

TEST(DdsMessagesTest, ExperimentHolder) {
  dds::ExperimentHolder in;
  in.experiment_id("exp-42");
  in.role("reward");
  in.participant("arl-reward/exp-42");
  in.host("lab-pc");
  in.pid(4242);
  in.since_unix_ns(1766324402123456789LL);
  const dds::ExperimentHolder out = cdrRoundTrip<dds::ExperimentHolderPubSubType>(in);
  EXPECT_EQ(out.experiment_id(), "exp-42");
  EXPECT_EQ(out.role(), "reward");
  EXPECT_EQ(out.participant(), "arl-reward/exp-42");
  EXPECT_EQ(out.host(), "lab-pc");
  EXPECT_EQ(out.pid(), 4242);
  EXPECT_EQ(out.since_unix_ns(), 1766324402123456789LL);
}

TEST(DdsMessagesTest, DemonstrationRequest) {
  dds::DemonstrationRequest in;
  in.experiment_id("exp-42");
  in.expert_id("dana");
  in.request_id(1765000000123ULL);
  in.episode_id(17);
  const dds::DemonstrationRequest out = cdrRoundTrip<dds::DemonstrationRequestPubSubType>(in);
  EXPECT_EQ(out.experiment_id(), "exp-42");
  EXPECT_EQ(out.expert_id(), "dana");
  EXPECT_EQ(out.request_id(), 1765000000123ULL);
  EXPECT_EQ(out.episode_id(), 17u);
}

TEST(DdsMessagesTest, Demonstration) {
  dds::Demonstration in;
  in.experiment_id("exp-42");
  in.expert_id("dana");
  in.request_id(5);
  in.episode_id(17);
  in.verdict(dds::DEMONSTRATION_DONE);
  in.reason("re-executed on w1");
  in.worker_id("w1");
  in.outcome({0.25, -0.0});
  in.trajectory(trajectory());
  in.simulation_seconds(0.5);
  const dds::Demonstration out = cdrRoundTrip<dds::DemonstrationPubSubType>(in);
  EXPECT_EQ(out.experiment_id(), "exp-42");
  EXPECT_EQ(out.expert_id(), "dana");
  EXPECT_EQ(out.request_id(), 5u);
  EXPECT_EQ(out.episode_id(), 17u);
  EXPECT_EQ(out.verdict(), dds::DEMONSTRATION_DONE);
  EXPECT_EQ(out.reason(), "re-executed on w1");
  EXPECT_EQ(out.worker_id(), "w1");
  EXPECT_EQ(out.outcome(), in.outcome());
  expectTrajectory(out.trajectory(), in.trajectory());
  EXPECT_EQ(out.simulation_seconds(), 0.5);
}

TEST(DdsMessagesTest, EmptySampleRoundTrips) {
  const dds::RolloutResult out = cdrRoundTrip<dds::RolloutResultPubSubType>(dds::RolloutResult{});
  EXPECT_TRUE(out.outcome().empty());
  EXPECT_EQ(out.experiment_id(), "");
}

TEST(DdsMessagesTest, KeysFollowTheKeyFields) {
  // RolloutRequest is keyed on (experiment_id, episode_id): worker_id does not change the key.
  dds::RolloutRequestPubSubType type;
  auto key = [&](const std::string& experiment, std::uint64_t episode, const std::string& worker) {
    dds::RolloutRequest r;
    r.experiment_id(experiment);
    r.episode_id(episode);
    r.worker_id(worker);
    r.omega({1.0, 2.0});
    eprosima::fastrtps::rtps::InstanceHandle_t h;
    EXPECT_TRUE(type.getKey(&r, &h));
    return h;
  };
  EXPECT_EQ(key("exp", 1, "w1"), key("exp", 1, "w2"));
  EXPECT_NE(key("exp", 1, "w1"), key("exp", 2, "w1"));
  EXPECT_NE(key("exp", 1, "w1"), key("other", 1, "w1"));
}

std::set<std::string> idlStructs() {
  std::ifstream in(std::string(ARL_SOURCE_DIR) + "/idl/arl.idl");
  EXPECT_TRUE(in.good()) << "cannot read idl/arl.idl";
  std::stringstream text;
  text << in.rdbuf();
  const std::string s = text.str();
  std::set<std::string> names;
  const std::regex re(R"(\bstruct\s+(\w+))");
  for (auto it = std::sregex_iterator(s.begin(), s.end(), re); it != std::sregex_iterator(); ++it) {
    names.insert((*it)[1].str());
  }
  return names;
}

TEST(DdsMessagesTest, EveryIdlStructIsRoundTripped) {
  const std::set<std::string> declared = idlStructs();
  EXPECT_EQ(declared.size(), 16u);
  EXPECT_EQ(declared, kTestedDdsTypes);
}

// --- protobuf ---------------------------------------------------------------------------------

using google::protobuf::Descriptor;
using google::protobuf::FieldDescriptor;
using google::protobuf::Message;
using google::protobuf::Reflection;
using google::protobuf::util::MessageDifferencer;

// Sets every field of `m` (recursively) to a value different from its default; repeated fields
// get three elements; of each oneof, only member number `choice` (modulo its size) is set.
void fillAll(Message* m, int salt, int choice) {
  const Descriptor* d = m->GetDescriptor();
  const Reflection* r = m->GetReflection();
  for (int i = 0; i < d->field_count(); ++i) {
    const FieldDescriptor* f = d->field(i);
    if (const auto* oneof = f->containing_oneof()) {
      if (f->index_in_oneof() != choice % oneof->field_count()) continue;
    }
    const int count = f->is_repeated() ? 3 : 1;
    for (int k = 0; k < count; ++k) {
      const int v = salt + 10 * i + k + 1;
      const double real = v + 0.125;
      switch (f->cpp_type()) {
        case FieldDescriptor::CPPTYPE_INT32:
          f->is_repeated() ? r->AddInt32(m, f, -v) : r->SetInt32(m, f, -v);
          break;
        case FieldDescriptor::CPPTYPE_INT64:
          f->is_repeated() ? r->AddInt64(m, f, -(int64_t{1} << 40) - v)
                           : r->SetInt64(m, f, -(int64_t{1} << 40) - v);
          break;
        case FieldDescriptor::CPPTYPE_UINT32:
          f->is_repeated() ? r->AddUInt32(m, f, 1000u + static_cast<std::uint32_t>(v))
                           : r->SetUInt32(m, f, 1000u + static_cast<std::uint32_t>(v));
          break;
        case FieldDescriptor::CPPTYPE_UINT64:
          f->is_repeated()
              ? r->AddUInt64(m, f, (std::uint64_t{1} << 50) + static_cast<std::uint64_t>(v))
              : r->SetUInt64(m, f, (std::uint64_t{1} << 50) + static_cast<std::uint64_t>(v));
          break;
        case FieldDescriptor::CPPTYPE_DOUBLE:
          f->is_repeated() ? r->AddDouble(m, f, -real) : r->SetDouble(m, f, -real);
          break;
        case FieldDescriptor::CPPTYPE_FLOAT:
          f->is_repeated() ? r->AddFloat(m, f, static_cast<float>(real))
                           : r->SetFloat(m, f, static_cast<float>(real));
          break;
        case FieldDescriptor::CPPTYPE_BOOL:
          f->is_repeated() ? r->AddBool(m, f, k % 2 == 0)
                           : r->SetBool(m, f, !f->default_value_bool());
          break;
        case FieldDescriptor::CPPTYPE_ENUM: {
          // A value other than the field's default.
          const auto* value = f->enum_type()->value(f->enum_type()->value_count() - 1);
          if (value == f->default_value_enum()) value = f->enum_type()->value(0);
          f->is_repeated() ? r->AddEnum(m, f, value) : r->SetEnum(m, f, value);
          break;
        }
        case FieldDescriptor::CPPTYPE_STRING: {
          const std::string s = f->name() + " #" + std::to_string(v) + " with\nnewline";
          f->is_repeated() ? r->AddString(m, f, s) : r->SetString(m, f, s);
          break;
        }
        case FieldDescriptor::CPPTYPE_MESSAGE: {
          Message* sub = f->is_repeated() ? r->AddMessage(m, f) : r->MutableMessage(m, f);
          fillAll(sub, v * 7, choice);
          break;
        }
      }
    }
  }
}

// Every field that fillAll sets is present (recursively) in `m`.
void expectAllSet(const Message& m, int choice, const std::string& path) {
  const Descriptor* d = m.GetDescriptor();
  const Reflection* r = m.GetReflection();
  for (int i = 0; i < d->field_count(); ++i) {
    const FieldDescriptor* f = d->field(i);
    const std::string here = path + "." + f->name();
    if (const auto* oneof = f->containing_oneof()) {
      if (f->index_in_oneof() != choice % oneof->field_count()) {
        EXPECT_FALSE(r->HasField(m, f)) << here;
        continue;
      }
    }
    if (f->is_repeated()) {
      EXPECT_EQ(r->FieldSize(m, f), 3) << here;
    } else {
      EXPECT_TRUE(r->HasField(m, f)) << here;
    }
    if (f->cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE) {
      if (f->is_repeated()) {
        for (int k = 0; k < r->FieldSize(m, f); ++k)
          expectAllSet(r->GetRepeatedMessage(m, f, k), choice, here);
      } else if (r->HasField(m, f)) {
        expectAllSet(r->GetMessage(m, f), choice, here);
      }
    }
  }
}

int maxOneofSize(const Descriptor* d, int depth = 0) {
  int n = 1;
  for (int i = 0; i < d->oneof_decl_count(); ++i) n = std::max(n, d->oneof_decl(i)->field_count());
  if (depth < 4) {
    for (int i = 0; i < d->field_count(); ++i) {
      if (d->field(i)->message_type())
        n = std::max(n, maxOneofSize(d->field(i)->message_type(), depth + 1));
    }
  }
  return n;
}

TEST(ProtoMessagesTest, EveryMessageRoundTripsWithEveryFieldSet) {
  const google::protobuf::FileDescriptor* file = pb::ExperimentConfig::descriptor()->file();
  ASSERT_EQ(file->name(), "arl.proto");
  std::set<std::string> tested;
  // arl.proto and the tasks' messages it imports (sim/<task>/<task>.proto).
  std::vector<const Descriptor*> messages;
  std::vector<const google::protobuf::FileDescriptor*> files = {file};
  for (int k = 0; k < file->dependency_count(); ++k) files.push_back(file->dependency(k));
  for (const google::protobuf::FileDescriptor* f : files) {
    for (int m = 0; m < f->message_type_count(); ++m) messages.push_back(f->message_type(m));
  }
  for (int i = 0; i < static_cast<int>(messages.size()); ++i) {
    const Descriptor* d = messages[static_cast<std::size_t>(i)];
    const Message* prototype =
        google::protobuf::MessageFactory::generated_factory()->GetPrototype(d);
    ASSERT_NE(prototype, nullptr) << d->full_name();
    for (int choice = 0; choice < maxOneofSize(d); ++choice) {
      SCOPED_TRACE(d->full_name() + " oneof choice " + std::to_string(choice));
      std::unique_ptr<Message> in(prototype->New());
      fillAll(in.get(), 3 * i, choice);
      expectAllSet(*in, choice, d->name());
      std::string wire;
      ASSERT_TRUE(in->SerializeToString(&wire));
      EXPECT_FALSE(wire.empty());
      std::unique_ptr<Message> out(prototype->New());
      ASSERT_TRUE(out->ParseFromString(wire));
      EXPECT_TRUE(MessageDifferencer::Equals(*in, *out)) << "in:\n"
                                                         << in->DebugString() << "out:\n"
                                                         << out->DebugString();
      expectAllSet(*out, choice, d->name());
      // The comparison is sensitive: a different message is not Equal.
      std::unique_ptr<Message> other(prototype->New());
      fillAll(other.get(), 3 * i + 1, choice);
      EXPECT_FALSE(MessageDifferencer::Equals(*out, *other));
    }
    tested.insert(d->name());
  }
  // arl.proto's messages as of this writing; a new message is covered by the loop above.
  for (const char* name : {"FiveLinkConfig", "ViaPointConfig", "TaskConfig", "RewardModelConfig",
                           "QueryConfig", "PolicySearchConfig", "ExpertConfig", "ExperimentConfig",
                           "RatingRecord", "PolicyCheckpoint", "RewardModelCheckpoint",
                           "JointTrajectory", "StopCommand", "MeasuredOutcome", "BridgeFrame"}) {
    EXPECT_TRUE(tested.count(name)) << name;
  }
}

TEST(ProtoMessagesTest, TypedRatingRecordRoundTrip) {
  pb::RatingRecord in;
  in.set_experiment_id("exp-42");
  in.set_query_id(5);
  in.set_episode_id(161);
  in.set_iteration(8);
  in.add_outcome(0.25);
  in.add_outcome(-0.5);
  in.set_rating(987.5);
  in.set_expert_id("alice");
  in.set_unix_time_ns(1700000000123456789LL);
  std::string wire;
  ASSERT_TRUE(in.SerializeToString(&wire));
  pb::RatingRecord out;
  ASSERT_TRUE(out.ParseFromString(wire));
  EXPECT_TRUE(MessageDifferencer::Equals(in, out));
  EXPECT_EQ(out.experiment_id(), "exp-42");
  EXPECT_EQ(out.episode_id(), 161u);
  ASSERT_EQ(out.outcome_size(), 2);
  EXPECT_EQ(out.outcome(1), -0.5);
  EXPECT_EQ(out.rating(), 987.5);
  EXPECT_EQ(out.unix_time_ns(), 1700000000123456789LL);
}

TEST(ProtoMessagesTest, BridgeFrameOneofRoundTrip) {
  pb::BridgeFrame stop;
  stop.mutable_stop()->set_reason("operator pressed stop");
  pb::BridgeFrame trajectory;
  trajectory.mutable_trajectory()->set_episode_id(3);
  trajectory.mutable_trajectory()->set_joints(2);
  trajectory.mutable_trajectory()->set_time_step(0.002);
  for (double x : {0.0, 0.1, 0.2, 0.3}) trajectory.mutable_trajectory()->add_positions(x);
  for (const pb::BridgeFrame* in : {&stop, &trajectory}) {
    std::string wire;
    ASSERT_TRUE(in->SerializeToString(&wire));
    pb::BridgeFrame out;
    ASSERT_TRUE(out.ParseFromString(wire));
    EXPECT_TRUE(MessageDifferencer::Equals(*in, out));
    EXPECT_EQ(out.frame_case(), in->frame_case());
  }
  EXPECT_FALSE(MessageDifferencer::Equals(stop, trajectory));
}

}  // namespace
}  // namespace arl
