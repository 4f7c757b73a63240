// RAII around a Fast DDS DomainParticipant and typed endpoints on it. A service is one
// Participant; its Writers and Readers are deleted with it. Topics are registered once per name.
#pragma once

#include <chrono>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <fastcdr/exceptions/Exception.h>
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/ContentFilteredTopic.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "services/common/dds/qos.h"
#include "services/common/dds/types.h"

namespace arl::dds {

namespace fd = eprosima::fastdds::dds;

class Participant {
 public:
  // lease_seconds: how soon other participants notice that this one died.
  Participant(int domain, const std::string& name, double lease_seconds = 3.0);
  // security_dir: a --security DIR (security.h), checked before the participant is created;
  // empty: no DDS Security.
  Participant(int domain, const std::string& name, const std::string& security_dir,
              double lease_seconds = 3.0);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  template <class T>
  fd::Topic* topic(const std::string& name) {
    auto it = topics_.find(name);
    if (it != topics_.end()) return it->second;
    fd::TypeSupport type(new typename PubSub<T>::type());
    // No TypeObject / TypeInformation in discovery: Fast DDS 2.9 then builds remote types in
    // TypeObjectFactory on its discovery thread, unsynchronised with this thread registering
    // types, and a process starting among running peers crashed there (SIGSEGV in
    // TypeIdentifier::_d). Endpoints match by type name, as in classic DDS.
    type->auto_fill_type_object(false);
    type->auto_fill_type_information(false);
    if (!participant_->find_type(type.get_type_name())) type.register_type(participant_);
    return topics_[name] = createTopic(name, type.get_type_name());
  }
  // filter_class: a registered filter (FASTDDS_SQLFILTER_NAME, or kWorkerFilterClass).
  fd::ContentFilteredTopic* filteredTopic(fd::Topic* related, const std::string& name,
                                          const std::string& expression,
                                          const std::vector<std::string>& parameters,
                                          const char* filter_class);
  // listener: told of publication matches from the writer's first moment (none missed).
  fd::DataWriter* createWriter(fd::Topic* topic, TopicClass c,
                               fd::DataWriterListener* listener = nullptr);
  fd::DataReader* createReader(fd::TopicDescription* topic, TopicClass c,
                               fd::DataReaderListener* listener = nullptr);

  fd::DomainParticipant* get() const { return participant_; }
  const std::string& name() const { return name_; }
  bool secure() const { return !security_dir_.empty(); }

 private:
  fd::Topic* createTopic(const std::string& name, const std::string& type);

  // Why an endpoint could not be created, when access control may be the reason.
  std::string grantHint(const std::string& what, const std::string& topic) const;

  std::string name_;
  std::string security_dir_;
  fd::DomainParticipant* participant_ = nullptr;  // owned: deleted with its contents
  fd::Publisher* publisher_ = nullptr;
  fd::Subscriber* subscriber_ = nullptr;
  std::map<std::string, fd::Topic*> topics_;
};

// A process must not hang in Fast DDS's teardown once its work is over: 2.9.1 can deadlock while
// deleting a participant whose peers leave at the same moment (a secure participant, seen in
// bench/secure_start.sh: the event thread waits for a reader's mutex held by the thread handling
// a crypto token, which waits for the SecurityManager's lock, held by the thread removing a
// remote participant, which waits for the event thread; the family of eProsima/Fast-DDS#2500).
// Once this is called, a Participant whose deletion takes longer than `limit` ends the process
// with one line on stderr: exit code 0, or 2 if it was deleted while an exception unwound. Each
// executable calls it once its work is done, before its participants go (a participant replaced
// mid-work is not watched: leaving then would pass for the end); tests do not.
void leaveIfDeletionHangs(std::chrono::milliseconds limit = std::chrono::seconds(10));

// Ends the process with `code` once every Participant has been deleted. Fast DDS 2.9's factory
// destructor, run at exit, sleeps 100 ms with nothing left to tear down; a distributed run pays
// that once per process on its critical path, so DDS executables leave through here.
[[noreturn]] void exitProcess(int code);

// Waits until `writer` is matched with at least `count` readers (samples written before
// discovery completes are lost). Returns false on time-out.
bool waitForReaders(fd::DataWriter* writer, int count, std::chrono::milliseconds timeout);
bool waitForWriters(fd::DataReader* reader, int count, std::chrono::milliseconds timeout);

template <class T>
class Writer {
 public:
  Writer(Participant& p, const std::string& topic, TopicClass c,
         fd::DataWriterListener* listener = nullptr)
      : writer_(p.createWriter(p.topic<T>(topic), c, listener)) {}
  // False when the sample could not be queued within the reliability's max_blocking_time.
  bool write(const T& sample) { return writer_->write(const_cast<T*>(&sample)); }
  bool dispose(const T& sample) {
    const fd::InstanceHandle_t h = writer_->lookup_instance(const_cast<T*>(&sample));
    return writer_->dispose(const_cast<T*>(&sample), h) == ReturnCode_t::RETCODE_OK;
  }
  bool unregister(const T& sample) {
    const fd::InstanceHandle_t h = writer_->lookup_instance(const_cast<T*>(&sample));
    return writer_->unregister_instance(const_cast<T*>(&sample), h) == ReturnCode_t::RETCODE_OK;
  }
  bool waitForReaders(int count, std::chrono::milliseconds timeout) {
    return dds::waitForReaders(writer_, count, timeout);
  }
  // Every sample written so far has been acknowledged by every matched reader (no waiting).
  bool acknowledged() const {
    return writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(0, 0)) ==
           ReturnCode_t::RETCODE_OK;
  }
  int matched() const {
    fd::PublicationMatchedStatus s;
    writer_->get_publication_matched_status(s);
    return s.current_count;
  }
  fd::DataWriter* raw() const { return writer_; }

 private:
  fd::DataWriter* writer_;
};

template <class T>
struct Received {
  T data;
  fd::SampleInfo info;
  bool valid() const { return info.valid_data; }
};

template <class T>
class Reader {
 public:
  // listener: told of subscription matches from the reader's first moment (none missed).
  Reader(Participant& p, const std::string& topic, TopicClass c,
         fd::DataReaderListener* listener = nullptr)
      : reader_(p.createReader(p.topic<T>(topic), c, listener)) {}
  // A reader that only receives samples matching `expression` of the registered content filter
  // `filter_class` (kWorkerFilterClass, or FASTDDS_SQLFILTER_NAME for DDSSQL).
  Reader(Participant& p, const std::string& topic, TopicClass c, const std::string& filter_name,
         const std::string& expression, const std::vector<std::string>& parameters,
         const char* filter_class)
      : reader_(p.createReader(
            p.filteredTopic(p.topic<T>(topic), filter_name, expression, parameters, filter_class),
            c)) {}

  // Every available sample, valid or an instance-state change, in reception order. A sample
  // whose payload does not deserialise is dropped: fastddsgen's deserialize() catches only
  // NotEnoughMemoryException, so a malformed encapsulation header (found by
  // fuzz/dds_messages_fuzz) would otherwise throw out of take_next_sample and end the process.
  std::vector<Received<T>> take() {
    std::vector<Received<T>> out;
    Received<T> r;
    for (int malformed = 0; malformed < 1000;) {
      try {
        if (reader_->take_next_sample(&r.data, &r.info) != ReturnCode_t::RETCODE_OK) break;
      } catch (const eprosima::fastcdr::exception::Exception& e) {
        ++malformed;
        std::cerr << "[dds] dropped a malformed sample on "
                  << reader_->get_topicdescription()->get_name() << ": " << e.what() << "\n";
        r = Received<T>();
        continue;
      }
      out.push_back(std::move(r));
      r = Received<T>();
    }
    return out;
  }
  bool wait(std::chrono::milliseconds timeout) {
    return reader_->wait_for_unread_message(
        eprosima::fastrtps::Duration_t(static_cast<double>(timeout.count()) / 1000.0));
  }
  bool waitForWriters(int count, std::chrono::milliseconds timeout) {
    return dds::waitForWriters(reader_, count, timeout);
  }
  int matched() const {
    fd::SubscriptionMatchedStatus s;
    reader_->get_subscription_matched_status(s);
    return s.current_count;
  }
  fd::DataReader* raw() const { return reader_; }

 private:
  fd::DataReader* reader_;
};

// Blocks until one of the attached readers has data, or the time-out passes.
// How long a service's loop sleeps when nothing arrives. The readers it serves wake it at once;
// the time-out only paces its periodic checks (re-sends, re-announcements, time-outs), so a
// service that waits for hours for a rating costs a fraction of a percent of a core.
inline constexpr std::chrono::milliseconds kIdleWait{200};

class DataWaiter {
 public:
  void attach(fd::DataReader* reader);
  void wait(std::chrono::milliseconds timeout);

 private:
  fd::WaitSet waitset_;
};

}  // namespace arl::dds
